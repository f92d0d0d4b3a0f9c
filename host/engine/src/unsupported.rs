//! The parts of the language the engine does not run yet, found before a program is compiled
//! so that a strategy using them is refused at load with a message naming the construct.

use profeta_syntax::{Agent, Literal, Step, Term};

/// The first construct in `agent` the engine cannot run yet, named for a message.
pub fn first_unsupported(agent: &Agent) -> Option<&'static str> {
    if !agent.rules.is_empty() {
        return Some("rules (`head :- body`)");
    }
    let terms = agent.beliefs.iter().chain(&agent.goals);
    if let Some(found) = terms.filter_map(in_term).next() {
        return Some(found);
    }
    for plan in &agent.plans {
        if !plan.annots.is_empty() {
            return Some("plan label annotations (`@l[atomic]`)");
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

fn in_term(term: &Term) -> Option<&'static str> {
    match term {
        Term::Cons { .. } => Some("lists with a tail (`[H|T]`)"),
        Term::Annotated { .. } => Some("annotations (`b[source(self)]`)"),
        _ => term.children().into_iter().find_map(in_term),
    }
}

fn in_literal(literal: &Literal) -> Option<&'static str> {
    match literal {
        Literal::Belief(t) | Literal::NotBelief(t) | Literal::Relation(t) => in_term(t),
        Literal::Guard { .. } => None,
        Literal::Internal(_) => Some("internal actions in a context (`.member(X, L)`)"),
        Literal::Not(_) => Some("negated conjunctions (`not (a & b)`)"),
        Literal::Or(_) => Some("disjunctions (`a | b`)"),
    }
}

fn in_step(step: &Step) -> Option<&'static str> {
    match step {
        Step::Act { args, .. } => args.iter().find_map(in_term),
        Step::Achieve(t)
        | Step::Test(t)
        | Step::AddBelief(t)
        | Step::DelBelief(t)
        | Step::Check(t) => in_term(t),
        Step::AchieveNew(_) => Some("new intentions (`!!g`)"),
        Step::ReplaceBelief(_) => Some("belief replacement (`-+b`)"),
        Step::AddBeliefLast(_) => Some("adding a belief last (`+>b`)"),
        Step::Internal(_) => Some("internal actions (`.print`)"),
        Step::If { .. } => Some("`if`"),
        Step::While(_) => Some("`while`"),
        Step::For(_) => Some("`for`"),
    }
}
