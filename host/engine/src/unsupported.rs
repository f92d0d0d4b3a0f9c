//! The parts of the language the engine does not run (yet, or at all: an internal action
//! outside the library), found before a program is compiled so that a strategy using them is
//! refused at load with a message naming the construct.

use profeta_syntax::{Agent, Literal, Step, Term};

use crate::agent::internal_known;

/// The first construct in `agent` the engine cannot run, named for a message.
pub fn first_unsupported(agent: &Agent) -> Option<String> {
    let terms = agent.beliefs.iter().chain(&agent.goals);
    if let Some(found) = terms.filter_map(in_term).next() {
        return Some(found);
    }
    for rule in &agent.rules {
        let found = in_term(&rule.head).or_else(|| rule.body.iter().find_map(in_literal));
        if found.is_some() {
            return found;
        }
    }
    for plan in &agent.plans {
        if let Some(other) = plan.annots.iter().find(|a| **a != Term::Atom("atomic".into())) {
            return Some(format!("the plan annotation `{other}` (only `atomic` is known)"));
        }
        let found = in_term(&plan.trigger.atom)
            .or_else(|| plan.context.iter().find_map(in_literal))
            .or_else(|| plan.body.iter().find_map(in_step));
        if found.is_some() {
            return found;
        }
    }
    None
}

fn in_term(term: &Term) -> Option<String> {
    match term {
        Term::Annotated { .. } => Some("annotations (`b[source(self)]`)".into()),
        _ => term.children().into_iter().find_map(in_term),
    }
}

fn unknown(name: &str, arity: usize, in_body: bool) -> Option<String> {
    let known = internal_known(name, arity, in_body);
    (!known).then(|| {
        format!(
            "the internal action `.{name}` with {arity} argument(s), which is not in the library"
        )
    })
}

fn in_literal(literal: &Literal) -> Option<String> {
    match literal {
        Literal::Belief(t) | Literal::NotBelief(t) | Literal::Relation(t) => in_term(t),
        Literal::Guard { .. } => None,
        Literal::Internal(call) => unknown(&call.name, call.args.len(), false)
            .or_else(|| call.args.iter().find_map(in_term)),
        Literal::Not(literals) => literals.iter().find_map(in_literal),
        Literal::Or(alternatives) => alternatives.iter().flatten().find_map(in_literal),
    }
}

fn in_step(step: &Step) -> Option<String> {
    match step {
        Step::Act { args, .. } => args.iter().find_map(in_term),
        Step::Achieve(t)
        | Step::AchieveNew(t)
        | Step::Test(t)
        | Step::AddBelief(t)
        | Step::AddBeliefLast(t)
        | Step::DelBelief(t)
        | Step::ReplaceBelief(t)
        | Step::Check(t) => in_term(t),
        Step::Internal(call) => unknown(&call.name, call.args.len(), true)
            .or_else(|| call.args.iter().find_map(in_term)),
        Step::If { .. } | Step::While(_) | Step::For(_) => {
            let conditions = step.conditions().into_iter().flatten().find_map(in_literal);
            let mut nested = None;
            step.visit(&mut |s| {
                if nested.is_none() && !std::ptr::eq(s, step) {
                    nested = in_step(s);
                }
            });
            conditions.or(nested)
        }
    }
}
