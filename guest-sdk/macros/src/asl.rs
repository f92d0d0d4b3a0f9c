//! `include_asl!`: an `.asl` file parsed at compile time by `profeta_syntax::parse_agent`, and
//! the parsed agent written out as Rust code that builds the same `profeta_syntax::Agent`, so
//! the component does no parsing at load.

use std::path::{Path, PathBuf};

use proc_macro2::TokenStream;
use profeta_syntax::{
    ActionDecl, Agent, Branch, InternalCall, Literal, Plan, Rule, Step, Term, Trigger, TriggerKind,
    TriggerOp, parse_agent,
};
use quote::quote;
use syn::LitStr;

/// The macro: a `Strategy` expression, or the file's first error as a `compile_error!`.
pub fn expand(input: TokenStream) -> TokenStream {
    match include(input) {
        Ok(tokens) => tokens,
        Err(e) => e.to_compile_error(),
    }
}

fn include(input: TokenStream) -> syn::Result<TokenStream> {
    let lit: LitStr = syn::parse2(input)?;
    let path = resolve(&lit.value());
    let text = std::fs::read_to_string(&path).map_err(|e| {
        syn::Error::new(lit.span(), format!("cannot read `{}`: {e}", path.display()))
    })?;
    let agent = parse_agent(&text).map_err(|e| {
        let message = format!("{}:{}:{}: {}", lit.value(), e.line, e.column, e.message);
        syn::Error::new(lit.span(), message)
    })?;
    let file = path.to_string_lossy().into_owned();
    let agent = agent_code(&agent);
    // `include_str!` makes cargo rebuild the crate when the file changes.
    Ok(quote! {{
        const _: &str = ::core::include_str!(#file);
        ::profeta_sdk::Strategy::from_agent(#agent)
    }})
}

/// `path` relative to the crate's `CARGO_MANIFEST_DIR`, or else to the directory of the file
/// the macro is called in (where compile-fail tests, built in another directory, keep theirs).
fn resolve(path: &str) -> PathBuf {
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from).unwrap_or_default();
    let in_crate = manifest.join(path);
    if in_crate.exists() {
        return in_crate;
    }
    let caller = proc_macro::Span::call_site().local_file();
    match caller.as_deref().and_then(Path::parent) {
        Some(dir) if dir.join(path).exists() => dir.join(path),
        _ => in_crate,
    }
}

/// The path of the syntax crate as the strategy sees it.
fn syntax() -> TokenStream {
    quote!(::profeta_sdk::syntax)
}

fn string(s: &str) -> TokenStream {
    quote!(::std::string::String::from(#s))
}

fn vec<T>(items: &[T], code: impl Fn(&T) -> TokenStream) -> TokenStream {
    let items = items.iter().map(code);
    quote!(::std::vec![#(#items),*])
}

fn agent_code(agent: &Agent) -> TokenStream {
    let s = syntax();
    let beliefs = vec(&agent.beliefs, term);
    let rules = vec(&agent.rules, rule);
    let goals = vec(&agent.goals, term);
    let plans = vec(&agent.plans, plan);
    let actions = vec(&agent.actions, action);
    quote! {
        #s::Agent {
            beliefs: #beliefs,
            rules: #rules,
            goals: #goals,
            plans: #plans,
            actions: #actions,
            guards: ::std::vec::Vec::new(),
        }
    }
}

fn action(a: &ActionDecl) -> TokenStream {
    let (s, name, arity, rust) = (syntax(), string(&a.name), a.arity, a.rust);
    quote!(#s::ActionDecl { name: #name, arity: #arity, rust: #rust })
}

fn rule(r: &Rule) -> TokenStream {
    let (s, head, body) = (syntax(), term(&r.head), vec(&r.body, literal));
    let names = vec(&r.var_names, |n| string(n));
    quote!(#s::Rule { head: #head, body: #body, var_names: #names })
}

fn plan(p: &Plan) -> TokenStream {
    let s = syntax();
    let label = match &p.label {
        Some(label) => {
            let label = string(label);
            quote!(::std::option::Option::Some(#label))
        }
        None => quote!(::std::option::Option::None),
    };
    let (annots, trigger) = (vec(&p.annots, term), trigger(&p.trigger));
    let (context, body) = (vec(&p.context, literal), vec(&p.body, step));
    let names = vec(&p.var_names, |n| string(n));
    quote! {
        #s::Plan {
            label: #label,
            annots: #annots,
            trigger: #trigger,
            context: #context,
            body: #body,
            var_names: #names,
        }
    }
}

fn trigger(t: &Trigger) -> TokenStream {
    let s = syntax();
    let op = match t.op {
        TriggerOp::Add => quote!(#s::TriggerOp::Add),
        TriggerOp::Del => quote!(#s::TriggerOp::Del),
    };
    let kind = match t.kind {
        TriggerKind::Belief => quote!(#s::TriggerKind::Belief),
        TriggerKind::Achieve => quote!(#s::TriggerKind::Achieve),
        TriggerKind::Test => quote!(#s::TriggerKind::Test),
    };
    let atom = term(&t.atom);
    quote!(#s::Trigger { op: #op, kind: #kind, atom: #atom })
}

fn literal(l: &Literal) -> TokenStream {
    let s = syntax();
    match l {
        Literal::Belief(t) => wrap(quote!(#s::Literal::Belief), term(t)),
        Literal::NotBelief(t) => wrap(quote!(#s::Literal::NotBelief), term(t)),
        Literal::Relation(t) => wrap(quote!(#s::Literal::Relation), term(t)),
        Literal::Guard { guard, args } => {
            let args = vec(args, |a| quote!(#a));
            quote!(#s::Literal::Guard { guard: #guard, args: #args })
        }
        Literal::Internal(call) => wrap(quote!(#s::Literal::Internal), internal(call)),
        Literal::Not(literals) => wrap(quote!(#s::Literal::Not), vec(literals, literal)),
        Literal::Or(alternatives) => {
            let alternatives = vec(alternatives, |c| vec(c, literal));
            wrap(quote!(#s::Literal::Or), alternatives)
        }
    }
}

fn wrap(variant: TokenStream, inner: TokenStream) -> TokenStream {
    quote!(#variant(#inner))
}

fn internal(call: &InternalCall) -> TokenStream {
    let (s, name, args) = (syntax(), string(&call.name), vec(&call.args, term));
    quote!(#s::InternalCall { name: #name, args: #args })
}

fn branch(b: &Branch) -> TokenStream {
    let (s, condition, body) = (syntax(), vec(&b.condition, literal), vec(&b.body, step));
    quote!(#s::Branch { condition: #condition, body: #body })
}

fn step(step: &Step) -> TokenStream {
    let s = syntax();
    match step {
        Step::Act { action, args } => {
            let args = vec(args, term);
            quote!(#s::Step::Act { action: #action, args: #args })
        }
        Step::Achieve(t) => wrap(quote!(#s::Step::Achieve), term(t)),
        Step::Test(t) => wrap(quote!(#s::Step::Test), term(t)),
        Step::AddBelief(t) => wrap(quote!(#s::Step::AddBelief), term(t)),
        Step::DelBelief(t) => wrap(quote!(#s::Step::DelBelief), term(t)),
        Step::Check(t) => wrap(quote!(#s::Step::Check), term(t)),
        Step::AchieveNew(t) => wrap(quote!(#s::Step::AchieveNew), term(t)),
        Step::ReplaceBelief(t) => wrap(quote!(#s::Step::ReplaceBelief), term(t)),
        Step::AddBeliefLast(t) => wrap(quote!(#s::Step::AddBeliefLast), term(t)),
        Step::Internal(call) => wrap(quote!(#s::Step::Internal), internal(call)),
        Step::If { branches, otherwise } => {
            let (branches, otherwise) = (vec(branches, branch), vec(otherwise, self::step));
            quote!(#s::Step::If { branches: #branches, otherwise: #otherwise })
        }
        Step::While(b) => wrap(quote!(#s::Step::While), branch(b)),
        Step::For(b) => wrap(quote!(#s::Step::For), branch(b)),
    }
}

fn term(t: &Term) -> TokenStream {
    let s = syntax();
    match t {
        Term::Atom(a) => wrap(quote!(#s::Term::Atom), string(a)),
        Term::Int(i) => quote!(#s::Term::Int(#i)),
        Term::Float(x) => quote!(#s::Term::Float(#x)),
        Term::Str(text) => wrap(quote!(#s::Term::Str), string(text)),
        Term::Var(v) => quote!(#s::Term::Var(#v)),
        Term::Compound { functor, args } => {
            let (functor, args) = (string(functor), vec(args, term));
            quote!(#s::Term::Compound { functor: #functor, args: #args })
        }
        Term::List(items) => wrap(quote!(#s::Term::List), vec(items, term)),
        Term::Cons { items, tail } => {
            let (items, tail) = (vec(items, term), term(tail));
            quote!(#s::Term::Cons { items: #items, tail: ::std::boxed::Box::new(#tail) })
        }
        Term::Annotated { term: inner, annots } => {
            let (inner, annots) = (term(inner), vec(annots, term));
            quote!(#s::Term::Annotated { term: ::std::boxed::Box::new(#inner), annots: #annots })
        }
    }
}
