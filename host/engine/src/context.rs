//! The usual context of a belief-updating loop, compiled: one belief whose variables the plan
//! has not bound yet, then comparisons (`+!churn : counter(C) & C < N`). Each candidate belief
//! binds those variables straight from its arguments, and a candidate the comparisons turn
//! down unbinds them again: no trail, no search, no look at the literal's shape at run time.
//! It finds what the solver's loop finds (the same candidates, in the same order, each
//! counted), which `tests/contexts.rs` checks.

use crate::belief_base::{Signature, signature};
use crate::program::{Literal, Plan};
use crate::template::Comparison;
use crate::term::{ArgKey, Term};
use crate::unify::{Bindings, unify};

/// A plan's context of one fresh belief and comparisons; see the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct BeliefContext {
    sig: Signature,
    /// One per argument of the belief.
    args: Box<[BeliefArg]>,
    /// The first argument's index key, when it is a constant.
    first: Option<ArgKey>,
    /// The comparisons after the belief, compiled where they compare variables and integers;
    /// `None` for one the general evaluation decides (`X < 1.5`, `A == b`).
    comparisons: Box<[Option<Comparison>]>,
}

#[derive(Debug, Clone)]
enum BeliefArg {
    /// A variable the plan has not bound when its context is solved (not in the trigger, not
    /// seen before in the belief): it takes the candidate's argument.
    Fresh(u32),
    /// A constant the candidate's argument must unify with.
    Constant(Term),
}

impl BeliefContext {
    /// `plan`'s belief context, if its context has the shape and its belief is one no rule
    /// defines (`loop_context`, which the caller has decided).
    pub(crate) fn compile(plan: &Plan) -> Option<BeliefContext> {
        if !plan.loop_context {
            return None;
        }
        let [Literal::Belief(belief), rest @ ..] = &plan.context[..] else { return None };
        let Term::Struct(formula) = belief else { return None };
        let sig = signature(belief)?;
        let bound = |slot: u32| {
            mentions(&plan.trigger, slot) || plan.trigger_annots.iter().any(|a| mentions(a, slot))
        };
        let mut args = Vec::new();
        for (i, arg) in formula.args.iter().enumerate() {
            args.push(match arg {
                Term::Var(v)
                    if !bound(*v) && !formula.args[..i].iter().any(|a| mentions(a, *v)) =>
                {
                    BeliefArg::Fresh(*v)
                }
                c if c.is_constant() => BeliefArg::Constant(c.clone()),
                _ => return None,
            });
        }
        // The solver's loop compiles the same comparisons (`Plan::comparisons`).
        let comparison = |literal: &Literal| match literal {
            Literal::Relation(expr) => Some(Comparison::compile(expr)),
            _ => None,
        };
        let comparisons = rest.iter().map(comparison).collect::<Option<_>>()?;
        let first = formula.args.first().and_then(ArgKey::of);
        Some(BeliefContext { sig, args: args.into(), first, comparisons })
    }

    /// The belief's signature and its first argument's key, which pick its candidates.
    #[inline]
    pub(crate) fn candidates(&self) -> (Signature, Option<ArgKey>) {
        (self.sig, self.first)
    }

    /// Whether a candidate with arguments `args` matches the belief, binding its fresh
    /// variables in `env` if so (some may be bound if not: [`BeliefContext::unbind`]).
    #[inline]
    pub(crate) fn bind(&self, args: &[Term], env: &mut Bindings) -> bool {
        for (wanted, arg) in self.args.iter().zip(args) {
            match wanted {
                BeliefArg::Fresh(slot) => env[*slot as usize] = Some(arg.clone()),
                BeliefArg::Constant(c) => {
                    if !unify(c, arg, env, &mut Vec::new()) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Unbinds what [`BeliefContext::bind`] bound, for the next candidate.
    #[inline]
    pub(crate) fn unbind(&self, env: &mut Bindings) {
        for wanted in &self.args {
            if let BeliefArg::Fresh(slot) = wanted {
                env[*slot as usize] = None;
            }
        }
    }

    /// Whether the comparisons hold in `env`: by their compiled form where they compare two
    /// integers, by `general` (given the literal's place in the context) otherwise.
    #[inline]
    pub(crate) fn comparisons_hold(
        &self,
        env: &mut Bindings,
        general: impl Fn(usize, &mut Bindings) -> bool,
    ) -> bool {
        for (i, comparison) in self.comparisons.iter().enumerate() {
            let holds = match comparison.as_ref().and_then(|c| c.holds(env)) {
                Some(holds) => holds,
                None => general(i + 1, env),
            };
            if !holds {
                return false;
            }
        }
        true
    }
}

/// Whether variable `slot` occurs in `term`.
fn mentions(term: &Term, slot: u32) -> bool {
    match term {
        Term::Var(v) => *v == slot,
        _ => term.children().any(|child| mentions(child, slot)),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_a_context_of_one_belief_the_plan_binds_then_comparisons_is_compiled() {
        let source = r#"
            ruled(X) :- p(X).
            +!churn : counter(C) & C < 10 <- -+counter(C + 1).
            +!g(N) : fact(1, V) & V > N & N \== V <- .print(V).
            +!g : p(X) & X == a <- .print(X).
            +!g(N) : p(N) <- .print(N).
            +!g : r(X, X) <- .print(X).
            +!g : p(X)[source(self)] <- .print(X).
            +!g : p(X) & q(X) <- .print(X).
            +!g : ruled(X) <- .print(X).
            +!g : p(f(X)) <- .print(X).
            +!g : X < 1 & p(X) <- .print(X).
            +!g[source(A)] : p(A) <- .print(A).
        "#;
        let (yes, no) = (true, false);
        let compiled = crate::plans_having(source, |plan| plan.belief_context.is_some());
        assert_eq!(compiled, [yes, yes, yes, no, no, no, no, no, no, no, no]);
    }
}
