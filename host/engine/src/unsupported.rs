//! What the engine refuses to run, found before a program is compiled so that a strategy is
//! refused at load with a message naming the construct: internal actions outside the library,
//! and plan annotations the engine does not know.

use profeta_syntax::{Agent, Literal, Step, Term};

use crate::program::Ia;

/// The first construct in `agent` the engine cannot run, named for a message.
pub fn first_unsupported(agent: &Agent) -> Option<String> {
    let rules = agent.rules.iter().flat_map(|r| &r.body);
    if let Some(found) = rules.clone().find_map(in_literal) {
        return Some(found);
    }
    for plan in &agent.plans {
        if let Some(other) = plan.annots.iter().find(|a| **a != Term::Atom("atomic".into())) {
            return Some(format!("the plan annotation `{other}` (only `atomic` is known)"));
        }
        let found = plan.context.iter().find_map(in_literal);
        if found.is_some() {
            return found;
        }
        let mut in_body = None;
        for step in &plan.body {
            step.visit(&mut |s| {
                if in_body.is_none() {
                    in_body = in_step(s);
                }
            });
        }
        if in_body.is_some() {
            return in_body;
        }
    }
    None
}

fn unknown(name: &str, arity: usize, in_body: bool) -> Option<String> {
    let known = Ia::lookup(name, arity, in_body).is_some();
    (!known).then(|| {
        format!(
            "the internal action `.{name}` with {arity} argument(s), which is not in the library"
        )
    })
}

fn in_literal(literal: &Literal) -> Option<String> {
    let mut found = None;
    literal.visit(&mut |l| {
        if let (None, Literal::Internal(call)) = (&found, l) {
            found = unknown(&call.name, call.args.len(), false);
        }
    });
    found
}

/// One step (not the steps nested in it, which `visit` reaches).
fn in_step(step: &Step) -> Option<String> {
    match step {
        Step::Internal(call) => unknown(&call.name, call.args.len(), true),
        _ => step.conditions().into_iter().flatten().find_map(in_literal),
    }
}
