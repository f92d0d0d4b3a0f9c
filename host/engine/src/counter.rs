//! Loops that rewrite a counter and go round again, compiled so that their first step can be
//! made straight from their event: a trigger of distinct variables and constants, a context of
//! one belief the plan binds then integer comparisons, and a body of a `-+b` and one goal
//! built from them (`+!churn : counter(C) & C < N <- -+counter(C + 1); !churn.`). The general
//! cycle, when such a plan's intention runs next, selects it with bindings, makes the `-+` in
//! place and keeps the plan on its intention (`agent/deferred.rs`); here
//! the same is done from the event's and the belief's arguments, read by position, with no
//! bindings, no trail and no frame (`Agent::handle_by_counter`).
//!
//! Everything is compiled with the plan's variables renumbered: the trigger's arguments
//! first, then the belief's.

use crate::belief_base::{Signature, signature};
use crate::program::{Literal, Plan, Step};
use crate::shortcut::{Trigger, renamed, same_constant};
use crate::template::{Comparison, Template, Values};
use crate::term::{ArgKey, Term};

/// A counter loop's first step; see the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct CounterStep {
    pub trigger: Trigger,
    /// The context's belief.
    sig: Signature,
    /// Its first argument's index key, when it is a constant.
    first: Option<ArgKey>,
    /// One per argument of the belief: `None` for a variable the plan binds, else the
    /// constant the candidate's argument must be.
    constants: Box<[Option<Term>]>,
    comparisons: Box<[Comparison]>,
    /// The `-+b`'s formula, of the belief's signature.
    pub rewrite: Template,
}

/// The values a counter step reads: the event's arguments, then the belief's.
pub(crate) struct Joined<'a> {
    pub event: &'a [Term],
    pub belief: &'a [Term],
}

impl Values for Joined<'_> {
    /// The argument at `slot` (the event's, then the belief's), unless it is a variable.
    #[inline]
    fn value(&self, slot: u32) -> Option<&Term> {
        let slot = slot as usize;
        let arg = match slot.checked_sub(self.event.len()) {
            None => &self.event[slot],
            Some(i) => self.belief.get(i)?,
        };
        (!matches!(arg, Term::Var(_))).then_some(arg)
    }
}

impl CounterStep {
    /// `plan`'s counter step, if it has the shape; its context is already known to be one
    /// belief the plan binds, then comparisons (`plan.belief_context`).
    pub(crate) fn compile(plan: &Plan) -> Option<CounterStep> {
        if plan.belief_context.is_none() || !plan.rewrite_then_goal {
            return None;
        }
        let (trigger, mut position) = Trigger::compile(plan)?;
        let [Literal::Belief(belief), rest @ ..] = &plan.context[..] else { return None };
        let arity = plan.trigger.args().len();
        let mut constants = Vec::new();
        for (j, arg) in belief.args().iter().enumerate() {
            constants.push(match arg {
                // (A variable the plan binds: `BeliefContext` checked it is new and distinct.)
                Term::Var(v) => {
                    *position.get_mut(*v as usize)? = Some((arity + j) as u32);
                    None
                }
                constant => Some(constant.clone()),
            });
        }
        let comparison = |literal: &Literal| match literal {
            Literal::Relation(expr) => Comparison::compile(&renamed(expr, &position)?),
            _ => None,
        };
        let comparisons = rest.iter().map(comparison).collect::<Option<_>>()?;
        let [Step::ReplaceBelief(rewritten), Step::Achieve(_)] = &plan.body[..] else {
            return None;
        };
        let rewrite = Template::compile(&renamed(&rewritten.term, &position)?)?;
        // The counter read is the one rewritten: it is rewritten from its own arguments.
        if signature(&rewritten.term)? != signature(belief)? {
            return None;
        }
        let (sig, first) = plan.belief_context.as_ref()?.candidates();
        Some(CounterStep { trigger, sig, first, constants: constants.into(), comparisons, rewrite })
    }

    /// The belief's signature and its first argument's key, which pick its candidates.
    #[inline]
    pub(crate) fn candidates(&self) -> (Signature, Option<ArgKey>) {
        (self.sig, self.first)
    }

    /// Whether the candidate with arguments `belief`, for an event with arguments `event`,
    /// satisfies the context: `None` when comparing constants and integers does not decide
    /// it, which the general solver then does.
    #[inline]
    pub(crate) fn holds(&self, event: &[Term], belief: &[Term]) -> Option<bool> {
        for (wanted, arg) in self.constants.iter().zip(belief) {
            let Some(c) = wanted else { continue };
            if !same_constant(c, arg)? {
                return Some(false);
            }
        }
        let values = Joined { event, belief };
        for comparison in &self.comparisons {
            if !comparison.holds(&values)? {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Writes the `-+b`'s arguments over `args`, the belief's own (for an event with
    /// arguments `event`): false, with `args` as they were, where the general instantiation
    /// would not give constants either.
    #[inline]
    pub(crate) fn rewrite(&self, event: &[Term], args: &mut [Term]) -> bool {
        // The usual counter, one argument: nothing built.
        if let [_] = args {
            let Some(value) = self.rewrite.arg(0, &Joined { event, belief: args }) else {
                return false;
            };
            crate::term::overwrite(&mut args[0], value);
            return true;
        }
        match self.rewrite.args(&Joined { event, belief: args }) {
            Some(new) if new.len() == args.len() => {
                for (arg, value) in args.iter_mut().zip(new) {
                    crate::term::overwrite(arg, value);
                }
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_a_loop_of_a_rewrite_then_a_goal_over_a_belief_context_has_a_counter_step() {
        let source = r#"
            +!churn : counter(C) & C < 10 <- -+counter(C + 1); !churn.
            +!w(N, M) : other(k, O) & O < N <- -+other(k, O + N); !w(N, M).
            +!g : counter(C) <- -+counter(C + 1); !g(C).
            +!g : counter(C) & C < 1.5 <- -+counter(C + 1); !g.
            +!g : counter(C) <- -+counter(f(C)); !g.
            +!g : counter(C) <- -+counter(C + 1); .print(C).
            +!g : counter(C) <- -+counter(C + 1); !g; !g.
            +!g(N) : counter(N) <- -+counter(N + 1); !g(N).
            +!g : counter(C) & t(T) <- -+counter(C + 1); !g.
            +!g : counter(C) <- -+other(C + 1); !g.
        "#;
        let (yes, no) = (true, false);
        let compiled = crate::plans_having(source, |plan| plan.counter.is_some());
        assert_eq!(compiled, [yes, yes, no, no, no, no, no, no, no, no]);
    }
}
