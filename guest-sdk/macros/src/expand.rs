//! From the shared parse tree (`profeta_syntax::ast`, with Rust spans) to operator-builder
//! calls on the functions that `declare!` generated. Every functor keeps the user's span, so
//! rustc reports an unknown name, a wrong arity or a goal used as a belief at the name itself.
//! Constructs the builder has no operator for are compile errors pointing to `include_asl!`.

use std::collections::HashSet;

use proc_macro2::{Delimiter, Group, Ident, Literal, Span, TokenStream, TokenTree};
use profeta_syntax::ast::{Clause, Expr, ExprKind, Plan, Prefix, Step};
use profeta_syntax::{TriggerKind, TriggerOp, parser};
use quote::{quote, quote_spanned};

/// The macro: a `Strategy` expression, or the syntax errors.
pub fn expand(input: TokenStream) -> TokenStream {
    let tokens = match crate::tokens::tokens(input) {
        Ok(tokens) => tokens,
        Err(e) => return e.to_compile_error(),
    };
    let (clauses, errors) = parser::clauses(&tokens);
    if !errors.is_empty() {
        let errors =
            errors.into_iter().map(|e| syn::Error::new(e.span, e.message).to_compile_error());
        return quote!({ #(#errors)* });
    }
    let clauses = clauses.iter().map(clause);
    quote!(::profeta_sdk::Strategy::new() #(#clauses)*)
}

/// A compile error at `span`, as an expression (so the expansion around it still parses).
fn error(span: Span, message: &str) -> TokenStream {
    let error = syn::Error::new(span, message).to_compile_error();
    quote!({ #error })
}

/// A construct `agentspeak!` cannot expand, as a compile error at `span`.
fn unsupported(span: Span, what: &str) -> TokenStream {
    let message = format!(
        "{what} not supported by `agentspeak!` (the builder has no operator for it); write \
         the program in an .asl file and use `include_asl!`"
    );
    error(span, &message)
}

/// One method call on the `Strategy`.
fn clause(clause: &Clause<Span>) -> TokenStream {
    match clause {
        Clause::InitialBelief(b) => {
            let (b, span) = call(b, &mut Scope::ground());
            quote_spanned!(span=> .belief(#b))
        }
        Clause::InitialGoal(g) => {
            let (g, span) = call(g, &mut Scope::ground());
            quote_spanned!(span=> .goal(#g))
        }
        Clause::Rule { head, .. } => {
            let error = unsupported(head.span, "rules are");
            quote!(.plan(#error))
        }
        Clause::Plan(p) => {
            let p = plan(p, &named_vars(p));
            quote!(.plan(#p))
        }
    }
}

/// The variables a plan names (fresh names for `_` must avoid them).
fn named_vars(plan: &Plan<Span>) -> HashSet<String> {
    let mut names = HashSet::new();
    let mut exprs: Vec<&Expr<Span>> = plan.annots.iter().chain([&plan.atom]).collect();
    exprs.extend(&plan.context);
    let mut steps: Vec<&Step<Span>> = plan.body.iter().collect();
    while let Some(step) = steps.pop() {
        match step {
            Step::Prefixed(_, _, e) | Step::Expr(e) => exprs.push(e),
            Step::If { branches, otherwise, .. } => {
                for b in branches {
                    exprs.push(&b.condition);
                    steps.extend(&b.body);
                }
                steps.extend(otherwise.iter().flatten());
            }
            Step::While(b, _) | Step::For(b, _) => {
                exprs.push(&b.condition);
                steps.extend(&b.body);
            }
        }
    }
    while let Some(e) = exprs.pop() {
        match &e.kind {
            ExprKind::Var(name) => {
                names.insert(name.clone());
            }
            ExprKind::Compound { args, .. } | ExprKind::Internal { args, .. } => exprs.extend(args),
            ExprKind::List { items, tail } => exprs.extend(items.iter().chain(tail.as_deref())),
            ExprKind::Annotated { term, annots } => exprs.extend(annots.iter().chain([&**term])),
            ExprKind::Unary { arg, .. } | ExprKind::Trigger { atom: arg, .. } => exprs.push(arg),
            ExprKind::Binary { lhs, rhs, .. } => exprs.extend([&**lhs, &**rhs]),
            _ => {}
        }
    }
    names
}

/// The variables of one clause.
struct Scope<'a> {
    /// Named variables, each as first written.
    vars: Vec<Ident>,
    /// How many anonymous variables have been numbered.
    anon: usize,
    /// Names a fresh anonymous variable must avoid; `None` in a ground clause (an initial
    /// belief or goal), where variables are errors.
    taken: Option<&'a HashSet<String>>,
}

impl<'a> Scope<'a> {
    fn ground() -> Scope<'a> {
        Scope { vars: Vec::new(), anon: 0, taken: None }
    }

    fn plan(taken: &'a HashSet<String>) -> Scope<'a> {
        Scope { vars: Vec::new(), anon: 0, taken: Some(taken) }
    }

    /// A use of the named variable `name`, declared once per plan.
    fn var(&mut self, name: &str, span: Span) -> TokenStream {
        if self.taken.is_none() {
            return ground_error(span);
        }
        if name.chars().all(|c| c == '_' || c.is_ascii_digit()) {
            // `_1` would trip clippy's `just_underscores_and_digits` as a Rust binding, and
            // `allow` on the `let` does not reach it: name it in place, like `_`.
            return quote_spanned!(span=> ::profeta_sdk::var(#name));
        }
        let var = Ident::new(name, span);
        if !self.vars.contains(&var) {
            self.vars.push(var.clone());
        }
        quote!(#var)
    }

    /// A fresh variable for `_`.
    fn anon(&mut self, span: Span) -> TokenStream {
        let Some(taken) = self.taken else {
            return ground_error(span);
        };
        let name = loop {
            self.anon += 1;
            let name = format!("_{}", self.anon);
            if !taken.contains(&name) {
                break name;
            }
        };
        quote_spanned!(span=> ::profeta_sdk::var(#name))
    }

    /// `let X = var("X");` for every named variable.
    fn declarations(&self) -> TokenStream {
        let lets = self.vars.iter().map(|var| {
            let name = var.to_string();
            quote! {
                #[allow(non_snake_case, unused_variables)]
                let #var = ::profeta_sdk::var(#name);
            }
        });
        quote!(#(#lets)*)
    }
}

fn ground_error(span: Span) -> TokenStream {
    error(span, "initial beliefs and goals must be ground: no variables")
}

/// A block declaring the plan's variables and building the plan.
fn plan(plan: &Plan<Span>, taken: &HashSet<String>) -> TokenStream {
    let mut scope = Scope::plan(taken);
    if let Some(annot) = plan.annots.first() {
        return unsupported(annot.span, "plan annotations are");
    }
    let (trigger, span) = trigger(plan, &mut scope);
    let context = plan.context.as_ref().map(|c| context(c, &mut scope));
    let body = body(&plan.body, plan.arrow.unwrap_or(span), &mut scope);
    // Operator errors (a goal used as a belief trigger) point at the trigger's name.
    let mut built = match context {
        Some(Some(context)) => quote_spanned!(span=> (#trigger | #context) >> #body),
        _ => quote_spanned!(span=> #trigger >> #body),
    };
    if let Some((label, _)) = &plan.label {
        built = quote!(::profeta_sdk::Plan::label(#built, #label));
    }
    let lets = scope.declarations();
    quote!({ #lets #built })
}

/// The trigger as a builder expression (`!g`, `-!g`, `b`, `-b`, `test(b)`), and its name's span.
fn trigger(plan: &Plan<Span>, scope: &mut Scope) -> (TokenStream, Span) {
    let (atom, span) = call(&plan.atom, scope);
    let built = match (plan.op, plan.kind) {
        (TriggerOp::Add, TriggerKind::Achieve) => quote_spanned!(span=> !#atom),
        (TriggerOp::Del, TriggerKind::Achieve) => quote_spanned!(span=> -!#atom),
        (TriggerOp::Add, TriggerKind::Belief) => atom,
        (TriggerOp::Del, TriggerKind::Belief) => quote_spanned!(span=> -#atom),
        (TriggerOp::Add, TriggerKind::Test) => quote_spanned!(span=> ::profeta_sdk::test(#atom)),
        (TriggerOp::Del, TriggerKind::Test) => unsupported(plan.trigger_span, "`-?g` triggers are"),
    };
    (built, span)
}

/// The conjunction `c1 & c2 & ...`, or `None` for `true`.
fn context(e: &Expr<Span>, scope: &mut Scope) -> Option<TokenStream> {
    let parts: Vec<&Expr<Span>> = e.conjuncts().into_iter().filter(|c| !c.is_true()).collect();
    if parts.is_empty() {
        return None;
    }
    let conditions = parts.into_iter().map(|c| {
        let span = c.span;
        let c = condition(c, scope);
        quote_spanned!(span=> ::profeta_sdk::plan::IntoContext::into_context(#c))
    });
    Some(quote!(#(#conditions)&*))
}

/// One context literal: a belief or guard, `not` a belief, or a relation.
fn condition(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    match &e.kind {
        ExprKind::Unary { op: "not", arg } if is_functor(arg) => {
            let (f, _) = call(arg, scope);
            quote!(::profeta_sdk::not(#f))
        }
        ExprKind::Unary { op: "not", .. } => unsupported(e.span, "`not` of a formula is"),
        ExprKind::Binary { op: "|", op_span, .. } => unsupported(*op_span, "`|` in a context is"),
        ExprKind::Binary { .. } if relation_method(e).is_some() => relation(e, scope),
        ExprKind::Internal { .. } => unsupported(e.span, "internal actions are"),
        _ if is_functor(e) => call(e, scope).0,
        _ => error(e.span, "expected a belief, `not` a belief, a guard or a relation"),
    }
}

/// `()` for `true`, else a `Vec` of steps.
fn body(steps: &[Step<Span>], arrow: Span, scope: &mut Scope) -> TokenStream {
    let steps: Vec<TokenStream> = steps
        .iter()
        .filter(|s| !matches!(s, Step::Expr(e) if e.is_true()))
        .map(|s| {
            let (s, span) = step(s, scope);
            quote_spanned!(span=> ::profeta_sdk::plan::IntoStep::into_step(#s))
        })
        .collect();
    if steps.is_empty() {
        return quote_spanned!(arrow=> ());
    }
    quote_spanned!(arrow=> ::std::vec![#(#steps),*])
}

/// One body step, and where it is.
fn step(step: &Step<Span>, scope: &mut Scope) -> (TokenStream, Span) {
    let (prefix, atom) = match step {
        Step::Prefixed(prefix, _, atom) => (*prefix, atom),
        Step::Expr(e) if relation_method(e).is_some() => return (relation(e, scope), e.span),
        Step::Expr(e @ Expr { kind: ExprKind::Internal { .. }, .. }) => {
            return (unsupported(e.span, "internal actions are"), e.span);
        }
        Step::Expr(e) if is_functor(e) => return call(e, scope),
        Step::Expr(e) => {
            let what = "expected a body step (`!g`, `?b`, `+b`, `-b`, an action or a relation)";
            return (error(e.span, what), e.span);
        }
        Step::If { span, .. } | Step::While(_, span) | Step::For(_, span) => {
            return (unsupported(*span, "`if`, `while` and `for` are"), *span);
        }
    };
    let (f, span) = call(atom, scope);
    let built = match prefix {
        Prefix::Achieve => quote_spanned!(span=> !#f),
        Prefix::Test => quote_spanned!(span=> ::profeta_sdk::test(#f)),
        // `+b` must name a belief: an action there is a type error at the name.
        Prefix::Add => quote_spanned!(span=> ::profeta_sdk::plan::added(#f)),
        Prefix::Del => quote_spanned!(span=> -#f),
        Prefix::AchieveNew | Prefix::AddLast | Prefix::Replace => {
            unsupported(span, "`!!g`, `+>b` and `-+b` are")
        }
    };
    (built, span)
}

/// The `Relate` method for a relational expression, if `e` is one.
fn relation_method(e: &Expr<Span>) -> Option<&'static str> {
    let ExprKind::Binary { op, .. } = &e.kind else { return None };
    Some(match *op {
        ">" => "gt",
        ">=" => "ge",
        "<" => "lt",
        "<=" => "le",
        "==" => "equals",
        "\\==" => "differs",
        "=" => "unify",
        _ => return None,
    })
}

/// `lhs op rhs` as `Relate::op(into_expr(lhs), rhs)`.
fn relation(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    let ExprKind::Binary { op_span, lhs, rhs, .. } = &e.kind else { unreachable!("a relation") };
    let method = Ident::new(relation_method(e).expect("a relation"), *op_span);
    let (lhs, rhs) = (expr(lhs, scope), term(rhs, scope));
    quote_spanned!(*op_span=> ::profeta_sdk::Relate::#method(#lhs, #rhs))
}

/// Whether `e` is `name` or `name(args)` that a declared function can stand for.
fn is_functor(e: &Expr<Span>) -> bool {
    matches!(&e.kind, ExprKind::Atom(_) | ExprKind::Compound { .. })
}

/// A call of the declared function `name(args)`, with the user's name and parentheses.
fn call(e: &Expr<Span>, scope: &mut Scope) -> (TokenStream, Span) {
    let (name, args, parens) = match &e.kind {
        ExprKind::Atom(name) => (name, &[][..], e.span),
        ExprKind::Compound { functor, args, parens } => (functor, &args[..], *parens),
        ExprKind::Annotated { .. } => return (unsupported(e.span, "annotations are"), e.span),
        _ => return (error(e.span, "expected a name (a lower-case identifier)"), e.span),
    };
    let Some(ident) = ident(name, e.span) else {
        return (unsupported(e.span, "strong negation (`~b`) is"), e.span);
    };
    let args: Vec<TokenStream> = args.iter().map(|a| term(a, scope)).collect();
    let mut args = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
    args.set_span(parens);
    (quote!(#ident #args), e.span)
}

/// `name` as a Rust identifier at `span` (raw for keywords), if it can be one.
fn ident(name: &str, span: Span) -> Option<Ident> {
    if !name.starts_with(|c: char| c.is_alphabetic() || c == '_') {
        return None;
    }
    Some(match syn::parse_str::<Ident>(name) {
        Ok(_) => Ident::new(name, span),
        Err(_) => Ident::new_raw(name, span),
    })
}

/// The arithmetic operators the builder has, as `std::ops` traits and methods.
fn arith(op: &str) -> Option<(&'static str, &'static str)> {
    Some(match op {
        "+" => ("Add", "add"),
        "-" => ("Sub", "sub"),
        "*" => ("Mul", "mul"),
        "/" => ("Div", "div"),
        "mod" => ("Rem", "rem"),
        _ => return None,
    })
}

/// A term as something `IntoExpr`.
fn term(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    let span = e.span;
    match &e.kind {
        ExprKind::Var(name) => scope.var(name, span),
        ExprKind::Anon => scope.anon(span),
        ExprKind::Atom(name) => quote_spanned!(span=> ::profeta_sdk::atom(#name)),
        ExprKind::Int(i) => number(Literal::i64_suffixed(*i), span),
        ExprKind::Float(x) => number(Literal::f64_suffixed(*x), span),
        ExprKind::Str(s) => {
            let s = syn::LitStr::new(s, span);
            quote!(#s)
        }
        ExprKind::Compound { functor, args, .. } => {
            let args: Vec<TokenStream> = args.iter().map(|a| expr(a, scope)).collect();
            quote_spanned! {span=>
                ::profeta_sdk::Expr::Compound(::std::string::String::from(#functor), ::std::vec![#(#args),*])
            }
        }
        ExprKind::List { items, tail: None } => {
            let items: Vec<TokenStream> = items.iter().map(|i| expr(i, scope)).collect();
            quote_spanned!(span=> ::profeta_sdk::list::<::profeta_sdk::Expr>(::std::vec![#(#items),*]))
        }
        ExprKind::List { .. } => unsupported(span, "list tails (`[H|T]`) are"),
        ExprKind::Unary { op: "-", arg } => match &arg.kind {
            ExprKind::Int(i) => number(Literal::i64_suffixed(-i), span),
            ExprKind::Float(x) => number(Literal::f64_suffixed(-x), span),
            _ => error(arg.span, "unary `-` applies to numbers only; write `0 - X`"),
        },
        ExprKind::Binary { op, op_span, lhs, rhs } if arith(op).is_some() => {
            let (op_trait, method) = arith(op).expect("checked");
            let (op_trait, method) = (Ident::new(op_trait, *op_span), Ident::new(method, *op_span));
            let (lhs, rhs) = (expr(lhs, scope), term(rhs, scope));
            quote_spanned!(*op_span=> ::std::ops::#op_trait::#method(#lhs, #rhs))
        }
        _ => unsupported(span, "this term is"),
    }
}

/// A term converted to an `Expr`.
fn expr(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    let t = term(e, scope);
    quote!(::profeta_sdk::IntoExpr::into_expr(#t))
}

/// A number literal at `span`.
fn number(mut literal: Literal, span: Span) -> TokenStream {
    literal.set_span(span);
    TokenTree::Literal(literal).into()
}
