//! The belief base: ground atomic formulas, indexed by functor and arity.

use std::collections::{HashMap, VecDeque};

use crate::symbol::{Sym, Symbols};
use crate::term::Term;
use crate::unify::{Bindings, undo, unify};

/// Functor and arity: the index key of beliefs and plans.
pub type Signature = (Sym, u32);

/// Beliefs grouped by signature. Within a group the newest belief comes first, as in Jason
/// (`+b` adds at the beginning); groups keep the order in which their signature first appeared.
#[derive(Default, Debug, Clone)]
pub struct BeliefBase {
    // Looked up only; iteration goes through `groups`, whose order is insertion order.
    index: HashMap<Signature, usize>,
    groups: Vec<(Signature, VecDeque<Term>)>,
    len: usize,
}

impl BeliefBase {
    /// Adds a ground belief; false (and no change) if it is already held.
    pub fn add(&mut self, belief: Term) -> bool {
        let Some(sig) = signature(&belief) else {
            return false;
        };
        let next = self.groups.len();
        let group = *self.index.entry(sig).or_insert(next);
        if group == next {
            self.groups.push((sig, VecDeque::new()));
        }
        let beliefs = &mut self.groups[group].1;
        if beliefs.contains(&belief) {
            return false;
        }
        beliefs.push_front(belief);
        self.len += 1;
        true
    }

    /// Adds a ground belief after the others of its signature (`+>b`); false (and no change)
    /// if it is already held.
    pub fn add_last(&mut self, belief: Term) -> bool {
        if !self.add(belief.clone()) {
            return false;
        }
        let group = self.index[&signature(&belief).expect("added")];
        let beliefs = &mut self.groups[group].1;
        let first = beliefs.pop_front().expect("just added");
        beliefs.push_back(first);
        true
    }

    /// Removes this exact belief; false if it was not held.
    pub fn remove(&mut self, belief: &Term) -> bool {
        let Some(sig) = signature(belief) else {
            return false;
        };
        let Some(&group) = self.index.get(&sig) else {
            return false;
        };
        let beliefs = &mut self.groups[group].1;
        match beliefs.iter().position(|b| b == belief) {
            Some(i) => {
                beliefs.remove(i);
                self.len -= 1;
                true
            }
            None => false,
        }
    }

    /// The beliefs that could unify with an atom of signature `sig`, newest first.
    pub fn candidates(&self, sig: Signature) -> impl ExactSizeIterator<Item = &Term> {
        let group = self.index.get(&sig).map(|&g| &self.groups[g].1);
        static EMPTY: VecDeque<Term> = VecDeque::new();
        group.unwrap_or(&EMPTY).iter()
    }

    /// The `i`-th candidate for `sig` (for iteration that must not hold a borrow).
    pub fn candidate(&self, sig: Signature, i: usize) -> Option<&Term> {
        self.index.get(&sig).and_then(|&g| self.groups[g].1.get(i))
    }

    /// The first belief unifying with `pattern`, binding its variables in `env`.
    pub fn query(&self, pattern: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> Option<Term> {
        let sig = signature(pattern)?;
        for belief in self.candidates(sig) {
            let mark = trail.len();
            if unify(pattern, belief, env, trail) {
                return Some(belief.clone());
            }
            undo(env, trail, mark);
        }
        None
    }

    /// Every belief, group by group.
    pub fn iter(&self) -> impl Iterator<Item = &Term> {
        self.groups.iter().flat_map(|(_, beliefs)| beliefs.iter())
    }

    /// How many beliefs are held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no belief is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// All beliefs as AgentSpeak text, sorted, one per entry (for reports and tests).
    pub fn to_strings(&self, symbols: &Symbols) -> Vec<String> {
        let mut all: Vec<String> = self.iter().map(|b| b.show(symbols).to_string()).collect();
        all.sort();
        all
    }
}

/// The signature of an atomic formula.
pub fn signature(term: &Term) -> Option<Signature> {
    term.signature().map(|(f, n)| (f, n as u32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newest_first_no_duplicates_exact_removal() {
        let mut symbols = Symbols::default();
        let p = symbols.intern("p");
        let mut bb = BeliefBase::default();
        let p1 = Term::structure(p, vec![Term::Int(1)]);
        let p2 = Term::structure(p, vec![Term::Int(2)]);
        assert!(bb.add(p1.clone()));
        assert!(bb.add(p2.clone()));
        assert!(!bb.add(p1.clone()));
        assert_eq!(bb.len(), 2);
        let order: Vec<&Term> = bb.candidates((p, 1)).collect();
        assert_eq!(order, vec![&p2, &p1]);
        let mut env = vec![None];
        let pattern = Term::structure(p, vec![Term::Var(0)]);
        assert_eq!(bb.query(&pattern, &mut env, &mut Vec::new()), Some(p2.clone()));
        assert_eq!(env[0], Some(Term::Int(2)));
        assert!(bb.remove(&p2));
        assert!(!bb.remove(&p2));
        assert_eq!(bb.candidates((p, 0)).len(), 0);
        assert_eq!(bb.to_strings(&symbols), vec!["p(1)".to_string()]);
    }
}
