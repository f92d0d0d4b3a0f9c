//! The component side of the WIT world: converting the program to WIT records, dispatching the
//! host's guard and action calls, and the host services strategy code may use.
//!
//! Everything here compiles natively too (wit-bindgen stubs the imports), so conversions are
//! unit-tested with `cargo test`; calling a host service natively panics.

use std::cell::RefCell;

use profeta_syntax::{self as syntax, LiteralNode, Node, StepNode, Term, TriggerKind, TriggerOp};

use crate::bindings::profeta::strategy::{clock, knowledge, log, types as wit};
use crate::strategy::{Compiled, Strategy};

thread_local! {
    /// The loaded strategy; a component instance is single-threaded.
    static LOADED: RefCell<Option<Compiled>> = const { RefCell::new(None) };
}

/// `agent.load`: builds the strategy, keeps its code for later calls, returns its program.
#[doc(hidden)]
pub fn load(build: fn() -> Strategy) -> wit::Program {
    // One line, so the host can quote it in the fault it reports.
    std::panic::set_hook(Box::new(|info| {
        let message = match info.payload().downcast_ref::<&str>() {
            Some(s) => s.to_string(),
            None => info.payload().downcast_ref::<String>().cloned().unwrap_or_default(),
        };
        let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line()));
        let message = message.replace('\n', " ");
        log::write(
            log::Level::Error,
            &format!("strategy panicked{}: {message}", place.unwrap_or_default()),
        );
    }));
    let compiled = build().compile();
    let program = program_to_wit(&compiled.program);
    LOADED.with(|l| *l.borrow_mut() = Some(compiled));
    program
}

/// `agent.guard`.
#[doc(hidden)]
pub fn guard(id: u32, args: Vec<wit::Value>) -> bool {
    let args = values_from_wit(&args);
    LOADED.with(|l| l.borrow().as_ref().is_some_and(|c| c.guard(id, &args)))
}

/// `agent.act`.
#[doc(hidden)]
pub fn act(id: u32, args: Vec<wit::Value>) -> Result<(), String> {
    let args = values_from_wit(&args);
    LOADED.with(|l| match l.borrow().as_ref() {
        Some(c) => c.act(id, &args),
        None => Err("strategy not loaded".into()),
    })
}

fn values_from_wit(args: &[wit::Value]) -> Vec<Term> {
    let read = |v: &wit::Value| match v {
        wit::Value::Int(i) => Term::Int(*i),
        wit::Value::Float(x) => Term::Float(*x),
        wit::Value::Term(t) => term_from_wit(t),
    };
    args.iter().map(read).collect()
}

fn term_from_wit(term: &wit::Term) -> Term {
    // The host only sends terms it flattened itself; a bad one becomes an unbound marker.
    let nodes: Vec<Node> = term.iter().map(node_from_wit).collect();
    syntax::unflatten(&nodes, usize::MAX).unwrap_or(Term::Atom("$malformed".into()))
}

/// Flattens a term into WIT nodes.
pub fn term_to_wit(term: &Term) -> wit::Term {
    let mut nodes = Vec::new();
    syntax::flatten(term, &mut nodes);
    nodes.into_iter().map(node_to_wit).collect()
}

fn node_to_wit(node: Node) -> wit::Node {
    match node {
        Node::Atom(a) => wit::Node::Atom(a),
        Node::Int(i) => wit::Node::Int(i),
        Node::Float(x) => wit::Node::Float(x),
        Node::Str(s) => wit::Node::Str(s),
        Node::Var(v) => wit::Node::Var(v),
        Node::Compound(name, arity) => wit::Node::Compound(wit::Functor { name, arity }),
        Node::List(n) => wit::Node::Seq(n),
        Node::Cons(n) => wit::Node::Cons(n),
        Node::Annotated(n) => wit::Node::Annotated(n),
    }
}

fn node_from_wit(node: &wit::Node) -> Node {
    match node {
        wit::Node::Atom(a) => Node::Atom(a.clone()),
        wit::Node::Int(i) => Node::Int(*i),
        wit::Node::Float(x) => Node::Float(*x),
        wit::Node::Str(s) => Node::Str(s.clone()),
        wit::Node::Var(v) => Node::Var(*v),
        wit::Node::Compound(f) => Node::Compound(f.name.clone(), f.arity),
        wit::Node::Seq(n) => Node::List(*n),
        wit::Node::Cons(n) => Node::Cons(*n),
        wit::Node::Annotated(n) => Node::Annotated(*n),
    }
}

fn program_to_wit(p: &syntax::Agent) -> wit::Program {
    wit::Program {
        beliefs: p.beliefs.iter().map(term_to_wit).collect(),
        rules: p.rules.iter().map(rule_to_wit).collect(),
        goals: p.goals.iter().map(term_to_wit).collect(),
        plans: p.plans.iter().map(plan_to_wit).collect(),
        actions: (p.actions.iter())
            .map(|a| wit::ActionDecl { name: a.name.clone(), arity: a.arity, rust: a.rust })
            .collect(),
        guards: (p.guards.iter())
            .map(|g| wit::GuardDecl { name: g.name.clone(), arity: g.arity })
            .collect(),
    }
}

fn rule_to_wit(r: &syntax::Rule) -> wit::Rule {
    wit::Rule {
        head: term_to_wit(&r.head),
        body: conjunction_to_wit(&r.body),
        var_names: r.var_names.clone(),
    }
}

fn plan_to_wit(p: &syntax::Plan) -> wit::Plan {
    let trigger = wit::Trigger {
        op: match p.trigger.op {
            TriggerOp::Add => wit::TriggerOp::Add,
            TriggerOp::Del => wit::TriggerOp::Del,
        },
        kind: match p.trigger.kind {
            TriggerKind::Belief => wit::TriggerKind::Belief,
            TriggerKind::Achieve => wit::TriggerKind::Achieve,
            TriggerKind::Test => wit::TriggerKind::Test,
        },
        atom: term_to_wit(&p.trigger.atom),
    };
    wit::Plan {
        label: p.label.clone(),
        annots: p.annots.iter().map(term_to_wit).collect(),
        trigger,
        context: conjunction_to_wit(&p.context),
        body: syntax::flatten_body(&p.body).iter().map(step_to_wit).collect(),
        var_names: p.var_names.clone(),
    }
}

fn internal_to_wit(call: &syntax::InternalCall) -> wit::InternalCall {
    wit::InternalCall { name: call.name.clone(), args: call.args.iter().map(term_to_wit).collect() }
}

fn conjunction_to_wit(literals: &[syntax::Literal]) -> Vec<wit::Literal> {
    literals_to_wit(&syntax::flatten_conjunction(literals))
}

fn literals_to_wit(nodes: &[LiteralNode]) -> Vec<wit::Literal> {
    let literal = |l: &LiteralNode| match l {
        LiteralNode::Belief(t) => wit::Literal::Belief(term_to_wit(t)),
        LiteralNode::NotBelief(t) => wit::Literal::NotBelief(term_to_wit(t)),
        LiteralNode::Relation(t) => wit::Literal::Relation(term_to_wit(t)),
        LiteralNode::Guard { guard, args } => {
            wit::Literal::Guard(wit::GuardCall { guard: *guard, args: args.clone() })
        }
        LiteralNode::Internal(call) => wit::Literal::Internal(internal_to_wit(call)),
        LiteralNode::Negation(n) => wit::Literal::Negation(*n),
        LiteralNode::Disjunction(n) => wit::Literal::Disjunction(*n),
        LiteralNode::Conjunction(n) => wit::Literal::Conjunction(*n),
    };
    nodes.iter().map(literal).collect()
}

fn step_to_wit(node: &StepNode) -> wit::Step {
    match node {
        StepNode::Simple(step) => simple_step_to_wit(step),
        StepNode::If { condition, steps } => wit::Step::IfBlock(block_to_wit(condition, *steps)),
        StepNode::Elif { condition, steps } => {
            wit::Step::ElifBlock(block_to_wit(condition, *steps))
        }
        StepNode::Else(n) => wit::Step::ElseBlock(*n),
        StepNode::While { condition, steps } => {
            wit::Step::WhileBlock(block_to_wit(condition, *steps))
        }
        StepNode::For { condition, steps } => wit::Step::ForBlock(block_to_wit(condition, *steps)),
    }
}

fn block_to_wit(condition: &[LiteralNode], steps: u32) -> wit::Block {
    wit::Block { condition: literals_to_wit(condition), steps }
}

fn simple_step_to_wit(step: &syntax::Step) -> wit::Step {
    match step {
        syntax::Step::Act { action, args } => wit::Step::Act(wit::ActionCall {
            action: *action,
            args: args.iter().map(term_to_wit).collect(),
        }),
        syntax::Step::Achieve(t) => wit::Step::Achieve(term_to_wit(t)),
        syntax::Step::AchieveNew(t) => wit::Step::AchieveNew(term_to_wit(t)),
        syntax::Step::Test(t) => wit::Step::Test(term_to_wit(t)),
        syntax::Step::AddBelief(t) => wit::Step::AddBelief(term_to_wit(t)),
        syntax::Step::AddBeliefLast(t) => wit::Step::AddBeliefLast(term_to_wit(t)),
        syntax::Step::DelBelief(t) => wit::Step::DelBelief(term_to_wit(t)),
        syntax::Step::ReplaceBelief(t) => wit::Step::ReplaceBelief(term_to_wit(t)),
        syntax::Step::Check(t) => wit::Step::Check(term_to_wit(t)),
        syntax::Step::Internal(call) => wit::Step::Internal(internal_to_wit(call)),
        syntax::Step::If { .. } | syntax::Step::While(_) | syntax::Step::For(_) => {
            unreachable!("flatten_body turns blocks into block nodes")
        }
    }
}

/// Host services for Rust actions and guards. They exist only inside a running component:
/// calling them from a native test panics.
pub mod host {
    use super::*;

    /// Writes an informational line to the run's log.
    pub fn info(message: &str) {
        log::write(log::Level::Info, message);
    }

    /// Writes a warning to the run's log.
    pub fn warn(message: &str) {
        log::write(log::Level::Warn, message);
    }

    /// The first belief unifying with `pattern` (`Term::Var` are wildcards).
    pub fn query(pattern: &Term) -> Option<Term> {
        let found = knowledge::query(&term_to_wit(pattern))?;
        Some(term_from_wit(&found))
    }

    /// Adds a ground belief (raising `+b`); false if it was already held.
    pub fn add_belief(belief: &Term) -> bool {
        knowledge::add_belief(&term_to_wit(belief))
    }

    /// Removes the first belief unifying with `pattern` (raising `-b`).
    pub fn remove_belief(pattern: &Term) -> bool {
        knowledge::remove_belief(&term_to_wit(pattern))
    }

    /// Milliseconds of match time (never the wall clock).
    pub fn now_ms() -> u64 {
        clock::now_ms()
    }
}
