//! Between the WIT records and the syntax and engine types. Everything coming from a guest is
//! checked here: a malformed term is an error, never a panic.

use profeta_engine::{Symbols, Term};
use profeta_syntax::{self as syntax, FlatError, LiteralNode, Node, StepNode};

use super::bindings::profeta::strategy::types as wit;

/// The deepest term a guest may send.
pub const MAX_TERM_DEPTH: usize = 64;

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

/// A guest's term as a syntax term.
pub fn syntax_from_wit(term: &wit::Term) -> Result<syntax::Term, FlatError> {
    let nodes: Vec<Node> = term.iter().map(node_from_wit).collect();
    syntax::unflatten(&nodes, MAX_TERM_DEPTH)
}

/// An engine term for a guest.
pub fn term_to_wit(term: &Term, symbols: &Symbols) -> wit::Term {
    let mut nodes = Vec::new();
    syntax::flatten(&term.to_syntax(symbols), &mut nodes);
    nodes.into_iter().map(node_to_wit).collect()
}

/// A guest's program as syntax, refusing malformed terms with the place they are in
/// (validation of references happens afterwards, in `syntax::Agent::validate`).
pub fn program_from_wit(p: &wit::Program) -> Result<syntax::Agent, String> {
    let terms = |ts: &[wit::Term], what: &str| {
        let read = |(i, t): (usize, &wit::Term)| at(syntax_from_wit(t), || format!("{what} {i}"));
        ts.iter().enumerate().map(read).collect::<Result<Vec<_>, _>>()
    };
    let rules = p.rules.iter().enumerate().map(|(i, rule)| {
        Ok(syntax::Rule {
            head: at(syntax_from_wit(&rule.head), || format!("rule {i}, head"))?,
            body: conjunction_from_wit(&rule.body).map_err(|e| format!("rule {i}, {e}"))?,
            var_names: rule.var_names.clone(),
        })
    });
    let plans = p
        .plans
        .iter()
        .enumerate()
        .map(|(i, plan)| plan_from_wit(plan).map_err(|e| format!("plan {i}, {e}")));
    Ok(syntax::Agent {
        beliefs: terms(&p.beliefs, "initial belief")?,
        rules: rules.collect::<Result<_, String>>()?,
        goals: terms(&p.goals, "initial goal")?,
        plans: plans.collect::<Result<_, _>>()?,
        actions: (p.actions.iter())
            .map(|a| syntax::ActionDecl { name: a.name.clone(), arity: a.arity, rust: a.rust })
            .collect(),
        guards: (p.guards.iter())
            .map(|g| syntax::GuardDecl { name: g.name.clone(), arity: g.arity })
            .collect(),
    })
}

/// Prefixes an error with where it is.
fn at<T>(result: Result<T, FlatError>, place: impl FnOnce() -> String) -> Result<T, String> {
    result.map_err(|e| format!("{}: {e}", place()))
}

/// How deeply contexts and bodies may nest (`if` in `while` in ..., `not (a | (b & ..))`).
const MAX_BLOCK_DEPTH: usize = 64;

fn plan_from_wit(p: &wit::Plan) -> Result<syntax::Plan, String> {
    let trigger = syntax::Trigger {
        op: match p.trigger.op {
            wit::TriggerOp::Add => syntax::TriggerOp::Add,
            wit::TriggerOp::Del => syntax::TriggerOp::Del,
        },
        kind: match p.trigger.kind {
            wit::TriggerKind::Belief => syntax::TriggerKind::Belief,
            wit::TriggerKind::Achieve => syntax::TriggerKind::Achieve,
            wit::TriggerKind::Test => syntax::TriggerKind::Test,
        },
        atom: at(syntax_from_wit(&p.trigger.atom), || "trigger".into())?,
    };
    let annots = p.annots.iter().enumerate();
    let annots = annots.map(|(i, t)| at(syntax_from_wit(t), || format!("label annotation {i}")));
    let body = p
        .body
        .iter()
        .enumerate()
        .map(|(i, s)| step_from_wit(s).map_err(|e| format!("body step {i}: {e}")));
    let body = body.collect::<Result<Vec<_>, String>>()?;
    Ok(syntax::Plan {
        label: p.label.clone(),
        annots: annots.collect::<Result<_, String>>()?,
        trigger,
        context: conjunction_from_wit(&p.context)?,
        body: at(syntax::unflatten_body(&body, MAX_BLOCK_DEPTH), || "body".into())?,
        var_names: p.var_names.clone(),
    })
}

fn internal_from_wit(call: &wit::InternalCall) -> Result<syntax::InternalCall, FlatError> {
    let args = call.args.iter().map(syntax_from_wit).collect::<Result<_, _>>()?;
    Ok(syntax::InternalCall { name: call.name.clone(), args })
}

fn conjunction_from_wit(literals: &[wit::Literal]) -> Result<Vec<syntax::Literal>, String> {
    let nodes = literals.iter().enumerate().map(|(i, l)| {
        let node = literal_from_wit(l);
        at(node, || format!("context literal {i}"))
    });
    let nodes = nodes.collect::<Result<Vec<_>, String>>()?;
    at(syntax::unflatten_conjunction(&nodes, MAX_BLOCK_DEPTH), || "context".into())
}

fn literal_from_wit(literal: &wit::Literal) -> Result<LiteralNode, FlatError> {
    Ok(match literal {
        wit::Literal::Belief(t) => LiteralNode::Belief(syntax_from_wit(t)?),
        wit::Literal::NotBelief(t) => LiteralNode::NotBelief(syntax_from_wit(t)?),
        wit::Literal::Relation(t) => LiteralNode::Relation(syntax_from_wit(t)?),
        wit::Literal::Guard(g) => LiteralNode::Guard { guard: g.guard, args: g.args.clone() },
        wit::Literal::Internal(call) => LiteralNode::Internal(internal_from_wit(call)?),
        wit::Literal::Negation(n) => LiteralNode::Negation(*n),
        wit::Literal::Disjunction(n) => LiteralNode::Disjunction(*n),
        wit::Literal::Conjunction(n) => LiteralNode::Conjunction(*n),
    })
}

fn step_from_wit(step: &wit::Step) -> Result<StepNode, String> {
    let term = |t| syntax_from_wit(t).map_err(|e| e.to_string());
    let simple = |s| Ok(StepNode::Simple(s));
    let block = |b: &wit::Block| -> Result<(Vec<LiteralNode>, u32), String> {
        let condition = b.condition.iter().map(literal_from_wit).collect::<Result<_, _>>();
        Ok((condition.map_err(|e| e.to_string())?, b.steps))
    };
    match step {
        wit::Step::Act(a) => simple(syntax::Step::Act {
            action: a.action,
            args: a.args.iter().map(term).collect::<Result<_, _>>()?,
        }),
        wit::Step::Achieve(t) => simple(syntax::Step::Achieve(term(t)?)),
        wit::Step::AchieveNew(t) => simple(syntax::Step::AchieveNew(term(t)?)),
        wit::Step::Test(t) => simple(syntax::Step::Test(term(t)?)),
        wit::Step::AddBelief(t) => simple(syntax::Step::AddBelief(term(t)?)),
        wit::Step::AddBeliefLast(t) => simple(syntax::Step::AddBeliefLast(term(t)?)),
        wit::Step::DelBelief(t) => simple(syntax::Step::DelBelief(term(t)?)),
        wit::Step::ReplaceBelief(t) => simple(syntax::Step::ReplaceBelief(term(t)?)),
        wit::Step::Check(t) => simple(syntax::Step::Check(term(t)?)),
        wit::Step::Internal(call) => {
            simple(syntax::Step::Internal(internal_from_wit(call).map_err(|e| e.to_string())?))
        }
        wit::Step::IfBlock(b) => {
            block(b).map(|(condition, steps)| StepNode::If { condition, steps })
        }
        wit::Step::ElifBlock(b) => {
            block(b).map(|(condition, steps)| StepNode::Elif { condition, steps })
        }
        wit::Step::ElseBlock(n) => Ok(StepNode::Else(*n)),
        wit::Step::WhileBlock(b) => {
            block(b).map(|(condition, steps)| StepNode::While { condition, steps })
        }
        wit::Step::ForBlock(b) => {
            block(b).map(|(condition, steps)| StepNode::For { condition, steps })
        }
    }
}
