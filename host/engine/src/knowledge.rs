//! What actions and guards may touch while they run: the belief base and the name table. Every
//! change is recorded so the engine raises `+b` / `-b` events for it, whoever made it.

use profeta_syntax::TriggerOp;

use crate::belief_base::{Annots, BeliefBase};
use crate::symbol::{Symbols, op};
use crate::term::Term;
use crate::unify::{Bindings, instantiate, undo};

/// Where a belief comes from, for its `source(..)` annotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The agent itself: its plans, its Rust actions (`source(self)`).
    Agent,
    /// Its perception, or the world it acts in (`source(percept)`).
    Percept,
}

/// A change to the belief base, for the event it raises.
#[derive(Debug, Clone)]
pub(crate) struct Change {
    pub op: TriggerOp,
    /// The belief's formula.
    pub belief: Term,
    /// Its annotations (the added ones, or all of them when it goes).
    pub annots: Annots,
}

/// The belief base, the symbol table, and the changes not yet turned into events.
///
/// It is a plain owned value so a host can move it into a wasm store for the duration of a
/// guest call (the guest's `knowledge` imports operate on it) and move it back afterwards.
#[derive(Debug, Clone)]
pub struct Knowledge {
    /// The beliefs.
    pub beliefs: BeliefBase,
    /// The agent's names.
    pub symbols: Symbols,
    changes: Vec<Change>,
    /// `[source(self)]`, `[source(percept)]` and `[]`, made once and shared.
    pub(crate) self_annots: Annots,
    percept_annots: Annots,
    no_annots: Annots,
    /// Beliefs added since the engine last reset the count (once per cycle).
    pub(crate) added: usize,
    /// The agent's quota on `added`; see [`Knowledge::may_add`].
    pub(crate) added_limit: usize,
}

impl Default for Knowledge {
    fn default() -> Self {
        Knowledge {
            beliefs: BeliefBase::default(),
            symbols: Symbols::default(),
            changes: Vec::new(),
            self_annots: Annots::from([source_annot(op::SELF)]),
            percept_annots: Annots::from([source_annot(op::PERCEPT)]),
            no_annots: Annots::from([]),
            added: 0,
            added_limit: usize::MAX,
        }
    }
}

impl Knowledge {
    /// Whether one more belief may be added this cycle; the quota and the count so far if not.
    /// Hosts check it before adding on a strategy's behalf, to stop a flood mid-call.
    pub fn may_add(&self) -> Result<(), (usize, usize)> {
        if self.added < self.added_limit { Ok(()) } else { Err((self.added_limit, self.added)) }
    }

    /// Adds a ground belief from `source` (annotated `source(self)` or `source(percept)`),
    /// recording a `+b` event; false if already held.
    pub fn add_from(&mut self, belief: Term, source: Source) -> bool {
        let (belief, annots) = self.sourced(belief, source);
        self.add_with(belief, annots, false)
    }

    /// A belief's or goal's formula and its annotations, `source(..)` added unless it names
    /// a source already (`+b[source(other)]`). Shared, not copied, when it has no others.
    #[inline]
    pub(crate) fn sourced(&self, term: Term, source: Source) -> (Term, Annots) {
        let from = match source {
            Source::Agent => &self.self_annots,
            Source::Percept => &self.percept_annots,
        };
        let Term::Annotated(_) = term else {
            return (term, from.clone());
        };
        let (formula, annots) = term.split_annots();
        if annots.is_empty() {
            return (formula.clone(), from.clone());
        }
        let named = annots.iter().any(|a| matches!(a, Term::Struct(s) if s.functor == op::SOURCE));
        let own = annots.iter().cloned();
        let all = if named { own.collect() } else { own.chain(from.iter().cloned()).collect() };
        (formula.clone(), all)
    }

    /// A goal's formula and its annotations, as [`Knowledge::sourced`] from the agent, but
    /// `None` for the usual `[source(self)]` alone (which the engine then need not share).
    pub(crate) fn goal_annots(&self, goal: Term) -> (Term, Option<Annots>) {
        match goal {
            Term::Annotated(_) => {
                let (goal, annots) = self.sourced(goal, Source::Agent);
                (goal, Some(annots))
            }
            goal => (goal, None),
        }
    }

    /// Adds a ground belief with no annotations, recording a `+b` event; false if already held.
    pub fn add(&mut self, belief: Term) -> bool {
        self.add_with(belief, self.no_annots.clone(), false)
    }

    /// Adds a ground belief after the others of its kind (`+>b`), recording a `+b` event;
    /// false if already held.
    pub fn add_last(&mut self, belief: Term) -> bool {
        self.add_with(belief, self.no_annots.clone(), true)
    }

    /// Adds a ground belief with annotations (first, or `last`), recording a `+b` event if
    /// the formula is new; if it is held, the annotations join its own.
    pub fn add_with(&mut self, belief: Term, annots: Annots, last: bool) -> bool {
        let added = self.beliefs.add_annotated(belief.clone(), annots.clone(), last);
        if added {
            self.record_addition(belief, annots);
        }
        added
    }

    /// Removes the first belief matching `pattern` (binding its variables in `env`), recording
    /// a `-b` event; the removed belief, if any. A pattern with annotations (`-b[source(self)]`)
    /// removes just those, and the belief only when it has none left.
    pub fn remove_matching(&mut self, pattern: &Term, env: &mut Bindings) -> Option<Term> {
        self.remove_matching_with(pattern, env, &mut Vec::new())
    }

    /// [`Knowledge::remove_matching`], recording the bindings it makes on `trail`.
    pub fn remove_matching_with(
        &mut self,
        pattern: &Term,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
    ) -> Option<Term> {
        let (_, wanted) = pattern.split_annots();
        if wanted.is_empty() {
            let removed = self.beliefs.take_matching(pattern, env, trail)?;
            let found = removed.term.clone();
            self.record_removal(removed);
            return Some(found);
        }
        let found = self.beliefs.query(pattern, env, trail)?;
        let removed = {
            let wanted: Vec<Term> = wanted.iter().map(|a| instantiate(a, env)).collect();
            self.beliefs.remove_annots(&found, &wanted)
        };
        self.record_removal(removed?);
        Some(found)
    }

    /// Removes the first belief of signature `sig` (what `-+b` replaces), recording a `-b`
    /// event.
    pub(crate) fn remove_first(&mut self, sig: crate::belief_base::Signature) {
        if let Some(removed) = self.beliefs.take_first(sig) {
            self.record_removal(removed);
        }
    }

    /// `-+b`: removes the first belief of `belief`'s signature `sig` (recording `-b`), then
    /// adds `belief` first (recording `+b`); in the removed one's place when that is the same.
    pub(crate) fn replace_first(
        &mut self,
        sig: crate::belief_base::Signature,
        belief: Term,
        annots: Annots,
    ) {
        match self.beliefs.replace_first(sig, belief.clone(), annots.clone()) {
            Ok(removed) => {
                self.record_removal(removed);
                self.record_addition(belief, annots);
            }
            Err((belief, annots)) => {
                self.remove_first(sig);
                self.add_with(belief, annots, false);
            }
        }
    }

    /// [`Knowledge::replace_first`] in place, for changes nothing would see (no plan reacts
    /// to them, no intention waits for one, no detailed trace): neither is recorded, and the
    /// addition still counts towards the cycle's quota. The removed belief, whose formula can
    /// be reused; what was given back, with nothing changed, when it cannot be done in place.
    pub(crate) fn replace_first_unheard(
        &mut self,
        sig: crate::belief_base::Signature,
        belief: Term,
        annots: Annots,
    ) -> Result<crate::belief_base::Belief, (Term, Annots)> {
        let removed = self.beliefs.replace_first(sig, belief, annots)?;
        self.added += 1;
        Ok(removed)
    }

    fn record_addition(&mut self, belief: Term, annots: Annots) {
        self.added += 1;
        self.changes.push(Change { op: TriggerOp::Add, belief, annots });
    }

    fn record_removal(&mut self, removed: crate::belief_base::Belief) {
        let (belief, annots) = (removed.term, removed.annots);
        self.changes.push(Change { op: TriggerOp::Del, belief, annots });
    }

    /// Every belief unifying with `pattern`, in belief-base order.
    pub fn query_all(&self, pattern: &Term) -> Vec<Term> {
        let Some(sig) = crate::belief_base::signature(pattern) else {
            return Vec::new();
        };
        let (mut env, mut trail) = (Bindings::new(), Vec::new());
        let matches = |b: &&crate::belief_base::Belief| {
            let ok = b.matches(pattern, &mut env, &mut trail);
            undo(&mut env, &mut trail, 0);
            ok
        };
        self.beliefs.beliefs(sig).filter(matches).map(|b| b.term.clone()).collect()
    }

    /// Records a change again (used to put changes back in a chosen order).
    pub(crate) fn replay(&mut self, change: Change) {
        self.changes.push(change);
    }

    /// Whether any change is recorded and not yet taken.
    pub(crate) fn has_changes(&self) -> bool {
        !self.changes.is_empty()
    }

    /// Takes the changes recorded since the last call.
    pub(crate) fn take_changes(&mut self) -> Vec<Change> {
        std::mem::take(&mut self.changes)
    }

    /// Gives back the (emptied) buffer [`Knowledge::take_changes`] returned, so that recording
    /// the next changes allocates nothing.
    pub(crate) fn return_changes(&mut self, mut buffer: Vec<Change>) {
        if self.changes.is_empty() {
            buffer.clear();
            self.changes = buffer;
        }
    }
}

/// `source(of)`.
pub(crate) fn source_annot(of: crate::Sym) -> Term {
    Term::structure(op::SOURCE, vec![Term::Atom(of)])
}
