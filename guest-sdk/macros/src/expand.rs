//! From the shared parse tree (`profeta_syntax::ast`, with Rust spans) to operator-builder
//! calls on the functions that `declare!` generated. Every functor keeps the user's span, so
//! rustc reports an unknown name, a wrong arity or a goal used as a belief at the name itself;
//! internal actions become calls into `profeta_sdk::ia`, checked the same way.

use proc_macro2::{Delimiter, Group, Ident, Literal, Span, TokenStream, TokenTree};
use profeta_syntax::ast::{Block, Clause, Expr, ExprKind, Plan, Prefix, Step};
use profeta_syntax::{STRONG_NEGATION, TriggerKind, TriggerOp, parser};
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
    // Hygienic, so no name in the user's program can capture it.
    let strategy = Ident::new("strategy", Span::mixed_site());
    let clauses = clauses.iter().map(|c| {
        let (lets, call) = clause(c);
        quote!(let #strategy = { #lets #strategy #call };)
    });
    quote!({
        let #strategy = ::profeta_sdk::Strategy::new();
        #(#clauses)*
        #strategy
    })
}

/// A compile error at `span`, as an expression (so the expansion around it still parses).
fn error(span: Span, message: &str) -> TokenStream {
    let error = syn::Error::new(span, message).to_compile_error();
    quote!({ #error })
}

/// One clause: the `let`s declaring its variables, and the method call on the `Strategy`.
fn clause(clause: &Clause<Span>) -> (TokenStream, TokenStream) {
    let mut scope = Scope { vars: Vec::new(), ground: true };
    let call = match clause {
        Clause::InitialBelief(b) => {
            let (b, span) = call(b, &mut scope);
            quote_spanned!(span=> .belief(#b))
        }
        Clause::InitialGoal(g) => {
            let (g, span) = call(g, &mut scope);
            quote_spanned!(span=> .goal(#g))
        }
        Clause::Rule { head, body } => {
            scope.ground = false;
            let (head, span) = call(head, &mut scope);
            let body = condition_context(body, &mut scope);
            quote_spanned!(span=> .rule(#head, #body))
        }
        Clause::Plan(p) => {
            scope.ground = false;
            let p = plan(p, &mut scope);
            quote!(.plan(#p))
        }
    };
    (scope.declarations(), call)
}

/// The variables of one clause.
struct Scope {
    /// Named variables, each as first written.
    vars: Vec<Ident>,
    /// An initial belief or goal, where variables are errors.
    ground: bool,
}

impl Scope {
    /// A use of the named variable `name`, declared once per clause.
    fn var(&mut self, name: &str, span: Span) -> TokenStream {
        if self.ground {
            return error(span, "initial beliefs and goals must be ground: no variables");
        }
        if name.chars().all(|c| c == '_' || c.is_ascii_digit()) {
            // `_` is anonymous (`var("_")` is fresh at each use); `_1` would trip clippy's
            // `just_underscores_and_digits` as a Rust binding, so it is named in place too.
            return quote_spanned!(span=> ::profeta_sdk::var(#name));
        }
        let var = Ident::new(name, span);
        if !self.vars.contains(&var) {
            self.vars.push(var.clone());
        }
        quote!(#var)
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

/// The plan as a builder expression.
fn plan(plan: &Plan<Span>, scope: &mut Scope) -> TokenStream {
    let annots = exprs(&plan.annots, scope);
    let (trigger, span) = trigger(plan.op, plan.kind, &plan.atom, scope);
    let context = plan.context.as_ref().map(|c| context(c, scope));
    let body = body(&plan.body, plan.arrow.unwrap_or(span), scope);
    // Operator errors (a goal used as a belief trigger) point at the trigger's name.
    let mut built = match context {
        Some(Some(context)) => quote_spanned!(span=> (#trigger | #context) >> #body),
        _ => quote_spanned!(span=> #trigger >> #body),
    };
    if let Some((label, _)) = &plan.label {
        built = quote!(::profeta_sdk::Plan::label(#built, #label));
    }
    if !plan.annots.is_empty() {
        built = quote!(::profeta_sdk::Plan::annotated(#built, #annots));
    }
    built
}

/// A trigger as a builder expression (`!g`, `-!g`, `b`, `-b`, `test(b)`, `-test(b)`), and
/// its name's span.
fn trigger(
    op: TriggerOp,
    kind: TriggerKind,
    atom: &Expr<Span>,
    scope: &mut Scope,
) -> (TokenStream, Span) {
    let (atom, span) = call(atom, scope);
    let built = match (op, kind) {
        (TriggerOp::Add, TriggerKind::Achieve) => quote_spanned!(span=> !#atom),
        (TriggerOp::Del, TriggerKind::Achieve) => quote_spanned!(span=> -!#atom),
        (TriggerOp::Add, TriggerKind::Belief) => atom,
        (TriggerOp::Del, TriggerKind::Belief) => quote_spanned!(span=> -#atom),
        (TriggerOp::Add, TriggerKind::Test) => quote_spanned!(span=> ::profeta_sdk::test(#atom)),
        (TriggerOp::Del, TriggerKind::Test) => quote_spanned!(span=> -::profeta_sdk::test(#atom)),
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

/// A condition as something `IntoContext`: the conjunction, or `()` for `true`.
fn condition_context(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    context(e, scope).unwrap_or_else(|| quote_spanned!(e.span=> ()))
}

/// One context literal: a belief or guard, `not`, `|`, a relation or an internal action.
fn condition(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    match &e.kind {
        ExprKind::Unary { op: "not", arg } => {
            let arg = condition_context(arg, scope);
            quote_spanned!(e.span=> ::profeta_sdk::not(#arg))
        }
        ExprKind::Binary { op: "|", op_span, lhs, rhs } => {
            let (lhs, rhs) = (condition_context(lhs, scope), condition_context(rhs, scope));
            quote_spanned!(*op_span=> ::profeta_sdk::or(#lhs, #rhs))
        }
        ExprKind::Binary { .. } if relation_method(e).is_some() => relation(e, scope),
        ExprKind::Internal { name, args } => internal(name, args, e.span, scope),
        _ if is_formula(e) => call(e, scope).0,
        _ => error(e.span, "expected a belief, `not`, a guard, a relation or an internal action"),
    }
}

/// `()` for `true`, else a `Vec` of steps.
fn body(steps: &[Step<Span>], at: Span, scope: &mut Scope) -> TokenStream {
    let steps: Vec<TokenStream> = steps
        .iter()
        .filter(|s| !matches!(s, Step::Expr(e) if e.is_true()))
        .map(|s| {
            let (s, span) = step(s, scope);
            quote_spanned!(span=> ::profeta_sdk::plan::IntoStep::into_step(#s))
        })
        .collect();
    if steps.is_empty() {
        return quote_spanned!(at=> ());
    }
    quote_spanned!(at=> ::std::vec![#(#steps),*])
}

/// One body step, and where it is.
fn step(step: &Step<Span>, scope: &mut Scope) -> (TokenStream, Span) {
    let (prefix, atom) = match step {
        Step::Prefixed(prefix, _, atom) => (*prefix, atom),
        Step::Expr(e) => return (unprefixed(e, scope), e.span),
        Step::If { branches, otherwise, span } => {
            return (if_step(branches, otherwise.as_deref(), *span, scope), *span);
        }
        Step::While(block, span) => {
            let (condition, body) = block_parts(block, *span, scope);
            return (quote_spanned!(*span=> ::profeta_sdk::repeat_while(#condition, #body)), *span);
        }
        Step::For(block, span) => {
            let (condition, body) = block_parts(block, *span, scope);
            return (quote_spanned!(*span=> ::profeta_sdk::for_each(#condition, #body)), *span);
        }
    };
    let (f, span) = call(atom, scope);
    let built = match prefix {
        Prefix::Achieve => quote_spanned!(span=> !#f),
        Prefix::AchieveNew => quote_spanned!(span=> !!#f),
        Prefix::Test => quote_spanned!(span=> ::profeta_sdk::test(#f)),
        // `+b` must name a belief: an action there is a type error at the name.
        Prefix::Add => quote_spanned!(span=> ::profeta_sdk::plan::added(#f)),
        Prefix::AddLast => quote_spanned!(span=> ::profeta_sdk::add_last(#f)),
        Prefix::Del => quote_spanned!(span=> -#f),
        Prefix::Replace => quote_spanned!(span=> ::profeta_sdk::replace(#f)),
    };
    (built, span)
}

/// A step without a prefix: an action, an internal action or a relation.
fn unprefixed(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    match &e.kind {
        _ if relation_method(e).is_some() => relation(e, scope),
        ExprKind::Internal { name, args } => internal(name, args, e.span, scope),
        _ if is_formula(e) => call(e, scope).0,
        _ => error(
            e.span,
            "expected a body step (`!g`, `!!g`, `?b`, `+b`, `-b`, `-+b`, an action, an internal \
             action `.name(..)`, a relation, `if`, `while` or `for`)",
        ),
    }
}

/// `when(c, body).elif(c, body).otherwise(body)`.
fn if_step(
    branches: &[Block<Span>],
    otherwise: Option<&[Step<Span>]>,
    span: Span,
    scope: &mut Scope,
) -> TokenStream {
    let mut built = quote_spanned!(span=> ::profeta_sdk::when);
    for (i, branch) in branches.iter().enumerate() {
        let (condition, body) = block_parts(branch, span, scope);
        let args = quote!((#condition, #body));
        built = if i == 0 { quote!(#built #args) } else { quote!(#built.elif #args) };
    }
    if let Some(steps) = otherwise {
        let body = body(steps, span, scope);
        built = quote!(#built.otherwise(#body));
    }
    built
}

/// A block's condition and body.
fn block_parts(block: &Block<Span>, span: Span, scope: &mut Scope) -> (TokenStream, TokenStream) {
    let condition = condition_context(&block.condition, scope);
    (condition, body(&block.body, span, scope))
}

/// Internal actions whose number of arguments varies: their `ia` function takes a list.
const VARIADIC: &[&str] = &["print", "println", "concat", "wait", "drop_intention", "time"];

/// The arguments of each internal action that are formulas (a belief pattern or a goal), by
/// position: declared names there are checked.
const FORMULAS: &[(&str, usize)] = &[
    ("findall", 1),
    ("count", 0),
    ("intend", 0),
    ("desire", 0),
    ("drop_intention", 0),
    ("succeed_goal", 0),
    ("fail_goal", 0),
    ("abolish", 0),
];

/// `.name(args)` as `profeta_sdk::ia::name(args)`.
fn internal(name: &str, args: &[Expr<Span>], span: Span, scope: &mut Scope) -> TokenStream {
    let args: Vec<TokenStream> = args
        .iter()
        .enumerate()
        .map(|(i, a)| match FORMULAS.contains(&(name, i)) {
            true => formula(a, scope),
            false => term(a, scope),
        })
        .collect();
    let function = Ident::new(name, span);
    if VARIADIC.contains(&name) {
        let args = args.iter().map(|a| quote!(::profeta_sdk::IntoExpr::into_expr(#a)));
        return quote_spanned!(span=> ::profeta_sdk::ia::#function(::std::vec![#(#args),*]));
    }
    quote_spanned!(span=> ::profeta_sdk::ia::#function(#(#args),*))
}

/// A formula given as data (a query or goal argument): declared names are calls, `&`, `|`
/// and `not` compounds of formulas, anything else a term.
fn formula(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    match &e.kind {
        _ if is_formula(e) => call(e, scope).0,
        ExprKind::Binary { op: op @ ("&" | "|"), lhs, rhs, .. } => {
            let (lhs, rhs) = (formula(lhs, scope), formula(rhs, scope));
            quote_spanned!(e.span=> ::profeta_sdk::compound(#op, (#lhs, #rhs)))
        }
        ExprKind::Unary { op: "not", arg } => {
            let arg = formula(arg, scope);
            quote_spanned!(e.span=> ::profeta_sdk::compound("not", #arg))
        }
        _ => term(e, scope),
    }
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
        "=.." => "univ",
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

/// Whether `e` is `name`, `name(args)`, `~name(..)` or one of these annotated: what a
/// declared function can stand for.
fn is_formula(e: &Expr<Span>) -> bool {
    match &e.kind {
        ExprKind::Atom(_) | ExprKind::Compound { .. } => true,
        ExprKind::Annotated { term, .. } => is_formula(term),
        _ => false,
    }
}

/// A call of the declared function `name(args)`, with the user's name and parentheses;
/// strong negation and annotations wrap it.
fn call(e: &Expr<Span>, scope: &mut Scope) -> (TokenStream, Span) {
    let (name, args, parens) = match &e.kind {
        ExprKind::Atom(name) => (name, &[][..], e.span),
        ExprKind::Compound { functor, args, parens } => (functor, &args[..], *parens),
        ExprKind::Annotated { term, annots } if is_formula(term) => {
            let (atom, span) = call(term, scope);
            let annots = exprs(annots, scope);
            return (quote_spanned!(span=> ::profeta_sdk::Atom::annotated(#atom, #annots)), span);
        }
        _ => return (error(e.span, "expected a name (a lower-case identifier)"), e.span),
    };
    let (negated, name) = match name.strip_prefix(STRONG_NEGATION) {
        Some(name) => (true, name),
        None => (false, name.as_str()),
    };
    let Some(ident) = ident(name, e.span) else {
        return (error(e.span, "expected a name (a lower-case identifier)"), e.span);
    };
    let args: Vec<TokenStream> = args.iter().map(|a| term(a, scope)).collect();
    let mut args = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
    args.set_span(parens);
    let built = match negated {
        true => quote_spanned!(e.span=> ::profeta_sdk::strong_not(#ident #args)),
        false => quote!(#ident #args),
    };
    (built, e.span)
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

/// The arithmetic operators, as the trait and method the builder has for each.
fn arith(op: &str) -> Option<(TokenStream, &'static str)> {
    Some(match op {
        "+" => (quote!(::std::ops::Add), "add"),
        "-" => (quote!(::std::ops::Sub), "sub"),
        "*" => (quote!(::std::ops::Mul), "mul"),
        "/" => (quote!(::std::ops::Div), "div"),
        "mod" => (quote!(::std::ops::Rem), "rem"),
        "div" => (quote!(::profeta_sdk::Arith), "int_div"),
        "**" => (quote!(::profeta_sdk::Arith), "pow"),
        _ => return None,
    })
}

/// A term as something `IntoExpr`.
fn term(e: &Expr<Span>, scope: &mut Scope) -> TokenStream {
    let span = e.span;
    match &e.kind {
        ExprKind::Var(name) => scope.var(name, span),
        ExprKind::Anon => scope.var("_", span),
        ExprKind::Atom(name) | ExprKind::Quoted(name) => {
            quote_spanned!(span=> ::profeta_sdk::atom(#name))
        }
        ExprKind::Int(i) => number(Literal::i64_suffixed(*i), span),
        ExprKind::Float(x) => number(Literal::f64_suffixed(*x), span),
        ExprKind::Str(s) => {
            let s = syn::LitStr::new(s, span);
            quote!(#s)
        }
        ExprKind::Compound { functor, args, .. } => data(functor, args, span, scope),
        ExprKind::Internal { name, args } => data(&format!(".{name}"), args, span, scope),
        ExprKind::List { items, tail: None } => {
            let items = exprs(items, scope);
            quote_spanned!(span=> ::profeta_sdk::list::<::profeta_sdk::Expr>(#items))
        }
        ExprKind::List { items, tail: Some(tail) } => {
            let (items, tail) = (exprs(items, scope), term(tail, scope));
            quote_spanned!(span=> ::profeta_sdk::cons(#items, #tail))
        }
        ExprKind::Annotated { term: t, annots } => {
            let (t, annots) = (expr(t, scope), exprs(annots, scope));
            quote_spanned!(span=> ::profeta_sdk::Expr::annotated(#t, #annots))
        }
        ExprKind::Unary { op, arg } => unary(op, arg, span, scope),
        ExprKind::Binary { op, op_span, lhs, rhs } => match arith(op) {
            Some((op_trait, method)) => {
                let method = Ident::new(method, *op_span);
                let (lhs, rhs) = (expr(lhs, scope), term(rhs, scope));
                quote_spanned!(*op_span=> #op_trait::#method(#lhs, #rhs))
            }
            None => data(op, [&**lhs, &**rhs], span, scope),
        },
        ExprKind::Trigger { op, kind, atom } => {
            let (trigger, span) = trigger(*op, *kind, atom, scope);
            quote_spanned!(span=> ::profeta_sdk::event(#trigger))
        }
    }
}

/// `-X` and `not X` as terms; a negative number is a number.
fn unary(op: &str, arg: &Expr<Span>, span: Span, scope: &mut Scope) -> TokenStream {
    match (op, &arg.kind) {
        ("-", ExprKind::Int(i)) => number(Literal::i64_suffixed(-i), span),
        ("-", ExprKind::Float(x)) => number(Literal::f64_suffixed(-x), span),
        ("-", _) => {
            let arg = expr(arg, scope);
            quote_spanned!(span=> ::std::ops::Neg::neg(#arg))
        }
        _ => data(op, [arg], span, scope),
    }
}

/// `functor(args)` as a data term (not a declared name).
fn data<'e>(
    functor: &str,
    args: impl IntoIterator<Item = &'e Expr<Span>>,
    span: Span,
    scope: &mut Scope,
) -> TokenStream {
    let args: Vec<TokenStream> = args.into_iter().map(|a| expr(a, scope)).collect();
    quote_spanned!(span=> ::profeta_sdk::compound(#functor, ::std::vec![#(#args),*]))
}

/// Terms as a `Vec<Expr>`.
fn exprs(es: &[Expr<Span>], scope: &mut Scope) -> TokenStream {
    let es: Vec<TokenStream> = es.iter().map(|e| expr(e, scope)).collect();
    quote!(::std::vec![#(#es),*])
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
