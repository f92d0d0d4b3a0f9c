//! Buffers the reasoning cycle keeps from one step to the next, so that a step in the common
//! case allocates nothing: bindings, the search's trail, and formulas no longer used.

use std::sync::Arc;

use crate::program::Compiled;
use crate::symbol::Sym;
use crate::term::{Args, Struct, Term};
use crate::unify::{Bindings, instantiate, instantiate_flat_args};

/// Buffers kept for the next plan instance, so that a reasoning step in the common case
/// allocates no bindings and no trail.
#[derive(Debug, Default)]
pub(super) struct Spare {
    envs: Vec<Bindings>,
    /// The search's trail, lent by [`Spare::trail`] and given back by assigning it.
    pub(super) trail: Vec<u32>,
    /// Goal formulas no longer used by anything, kept to build the next ones in.
    formulas: Vec<Arc<Struct>>,
}

impl Spare {
    /// Bindings with `slots` unbound slots.
    #[inline]
    pub(super) fn bindings(&mut self, slots: usize) -> Bindings {
        if slots == 0 {
            return Bindings::new();
        }
        let mut env = self.envs.pop().unwrap_or_default();
        // (Kept bindings are empty: pushing the slots inlines, `resize` does not.)
        env.reserve(slots);
        for _ in 0..slots {
            env.push(None);
        }
        env
    }

    /// An empty trail (give it back by assigning `spare.trail` when done).
    pub(super) fn trail(&mut self) -> Vec<u32> {
        let mut trail = std::mem::take(&mut self.trail);
        trail.clear();
        trail
    }

    /// `functor(args)`, built in a kept allocation when there is one (a loop posting
    /// `!count(I + 1)` then allocates nothing).
    pub(super) fn formula(&mut self, functor: Sym, args: Args) -> Term {
        if let Some(mut kept) = self.formulas.pop()
            && let Some(inside) = Arc::get_mut(&mut kept)
        {
            (inside.functor, inside.args) = (functor, args);
            return Term::Struct(kept);
        }
        Term::compound(functor, args)
    }

    /// Keeps `atom`'s allocation if nothing else holds it (an event's formula, once its plan
    /// has copied what it needs).
    #[inline]
    pub(super) fn recycle(&mut self, atom: Term) {
        if let Term::Struct(mut held) = atom
            && self.formulas.len() < 16
            && let Some(inside) = Arc::get_mut(&mut held)
        {
            inside.args.clear();
            self.formulas.push(held);
        }
    }

    /// Keeps `env`'s buffer for later (a few are enough: one per plan instance in flight).
    #[inline]
    pub(super) fn keep(&mut self, mut env: Bindings) {
        if env.capacity() == 0 {
            // Nothing allocated, nothing to free (a plan with no variables).
            std::mem::forget(env);
            return;
        }
        if self.envs.len() < 16 {
            env.clear();
            self.envs.push(env);
        }
    }
}

/// A belief's formula, instantiated in `env`; the usual flat one is built in a kept
/// allocation (from its template when it has one).
pub(super) fn goal_formula(goal: &Compiled, env: &Bindings, spare: &mut Spare) -> Term {
    if let Some(template) = &goal.template {
        return match template.args(env) {
            Some(args) => spare.formula(template.functor(), args),
            None => instantiate(&goal.term, env),
        };
    }
    let goal = &goal.term;
    match goal {
        Term::Atom(_) => goal.clone(),
        Term::Struct(s) if !crate::symbol::op::is_arithmetic(s.functor) => {
            match instantiate_flat_args(s, env) {
                Some(Some(args)) => spare.formula(s.functor, args),
                Some(None) => goal.clone(),
                None => instantiate(goal, env),
            }
        }
        _ => instantiate(goal, env),
    }
}
