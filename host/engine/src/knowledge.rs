//! What actions and guards may touch while they run: the belief base and the name table. Every
//! change is recorded so the engine raises `+b` / `-b` events for it, whoever made it.

use profeta_syntax::TriggerOp;

use crate::belief_base::BeliefBase;
use crate::symbol::Symbols;
use crate::term::Term;
use crate::unify::{Bindings, undo, unify};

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
    changes: Vec<(TriggerOp, Term)>,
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

    /// Adds a ground belief, recording a `+b` event; false if already held.
    pub fn add(&mut self, belief: Term) -> bool {
        let added = self.beliefs.add(belief.clone());
        if added {
            self.added += 1;
            self.changes.push((TriggerOp::Add, belief));
        }
        added
    }

    /// Adds a ground belief after the others of its kind (`+>b`), recording a `+b` event;
    /// false if already held.
    pub fn add_last(&mut self, belief: Term) -> bool {
        let added = self.beliefs.add_last(belief.clone());
        if added {
            self.added += 1;
            self.changes.push((TriggerOp::Add, belief));
        }
        added
    }

    /// Removes the first belief unifying with `pattern` (binding its variables in `env`),
    /// recording a `-b` event; the removed belief, if any.
    pub fn remove_matching(&mut self, pattern: &Term, env: &mut Bindings) -> Option<Term> {
        let mut trail = Vec::new();
        let found = self.beliefs.query(pattern, env, &mut trail)?;
        self.beliefs.remove(&found);
        self.changes.push((TriggerOp::Del, found.clone()));
        Some(found)
    }

    /// Every belief unifying with `pattern`, in belief-base order.
    pub fn query_all(&self, pattern: &Term) -> Vec<Term> {
        let Some(sig) = crate::belief_base::signature(pattern) else {
            return Vec::new();
        };
        let (mut env, mut trail) = (Bindings::new(), Vec::new());
        let matches = |b: &&Term| {
            let ok = unify(pattern, b, &mut env, &mut trail);
            undo(&mut env, &mut trail, 0);
            ok
        };
        self.beliefs.candidates(sig).filter(matches).cloned().collect()
    }

    /// Records a change again (used to put changes back in a chosen order).
    pub(crate) fn replay(&mut self, change: (TriggerOp, Term)) {
        self.changes.push(change);
    }

    /// Takes the changes recorded since the last call.
    pub(crate) fn take_changes(&mut self) -> Vec<(TriggerOp, Term)> {
        std::mem::take(&mut self.changes)
    }
}
