//! The belief base: ground atomic formulas, indexed by functor and arity, each with its
//! annotations (`source(self)`, `source(percept)`, ...) kept beside it.

use std::collections::{HashMap, VecDeque};

use crate::symbol::{Sym, Symbols};
use crate::term::Term;
use crate::unify::{Bindings, undo, unify, unify_annots};

/// Functor and arity: the index key of beliefs and plans.
pub type Signature = (Sym, u32);

/// One belief: its formula and its annotations.
#[derive(Debug, Clone, PartialEq)]
pub struct Belief {
    /// The ground formula, without annotations.
    pub term: Term,
    /// Its annotations, in the order they came.
    pub annots: Vec<Term>,
}

impl Belief {
    /// Whether `pattern` (annotated or not) matches this belief, binding its variables.
    pub fn matches(&self, pattern: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
        let (term, annots) = pattern.split_annots();
        let mark = trail.len();
        if unify(term, &self.term, env, trail) && unify_annots(annots, &self.annots, env, trail) {
            return true;
        }
        undo(env, trail, mark);
        false
    }
}

/// Beliefs grouped by signature. Within a group the newest belief comes first, as in Jason
/// (`+b` adds at the beginning); groups keep the order in which their signature first appeared.
#[derive(Default, Debug, Clone)]
pub struct BeliefBase {
    // Looked up only; iteration goes through `groups`, whose order is insertion order.
    index: HashMap<Signature, usize>,
    groups: Vec<(Signature, VecDeque<Belief>)>,
    len: usize,
}

impl BeliefBase {
    /// Adds a ground belief; false (and no change) if it is already held.
    pub fn add(&mut self, belief: Term) -> bool {
        self.add_annotated(belief, Vec::new(), false)
    }

    /// Adds a ground belief after the others of its signature (`+>b`); false (and no change)
    /// if it is already held.
    pub fn add_last(&mut self, belief: Term) -> bool {
        self.add_annotated(belief, Vec::new(), true)
    }

    /// Adds a ground belief with annotations, first of its signature (or `last`). If the
    /// formula is held already, the new annotations join its own and this returns false.
    pub fn add_annotated(&mut self, belief: Term, annots: Vec<Term>, last: bool) -> bool {
        let Some(sig) = signature(&belief) else {
            return false;
        };
        let next = self.groups.len();
        let group = *self.index.entry(sig).or_insert(next);
        if group == next {
            self.groups.push((sig, VecDeque::new()));
        }
        let beliefs = &mut self.groups[group].1;
        if let Some(held) = beliefs.iter_mut().find(|b| b.term == belief) {
            for annot in annots {
                if !held.annots.contains(&annot) {
                    held.annots.push(annot);
                }
            }
            return false;
        }
        let belief = Belief { term: belief, annots };
        if last {
            beliefs.push_back(belief);
        } else {
            beliefs.push_front(belief);
        }
        self.len += 1;
        true
    }

    /// Removes this exact belief (its formula); false if it was not held.
    pub fn remove(&mut self, belief: &Term) -> bool {
        self.take(belief).is_some()
    }

    /// Removes the belief with this formula, returning it with its annotations.
    pub fn take(&mut self, belief: &Term) -> Option<Belief> {
        let sig = signature(belief)?;
        let group = *self.index.get(&sig)?;
        let beliefs = &mut self.groups[group].1;
        let i = beliefs.iter().position(|b| b.term == *belief)?;
        self.len -= 1;
        beliefs.remove(i)
    }

    /// Removes `annots` from the belief with this formula; when none is left, the belief goes
    /// too (then it is returned).
    pub fn remove_annots(&mut self, belief: &Term, annots: &[Term]) -> Option<Belief> {
        let sig = signature(belief)?;
        let group = *self.index.get(&sig)?;
        let held = self.groups[group].1.iter_mut().find(|b| b.term == *belief)?;
        held.annots.retain(|a| !annots.contains(a));
        if held.annots.is_empty() { self.take(belief) } else { None }
    }

    /// The beliefs that could unify with an atom of signature `sig`, newest first.
    pub fn candidates(&self, sig: Signature) -> impl ExactSizeIterator<Item = &Term> {
        self.beliefs(sig).map(|b| &b.term)
    }

    /// The beliefs of signature `sig` with their annotations, newest first.
    pub fn beliefs(&self, sig: Signature) -> impl ExactSizeIterator<Item = &Belief> {
        let group = self.index.get(&sig).map(|&g| &self.groups[g].1);
        static EMPTY: VecDeque<Belief> = VecDeque::new();
        group.unwrap_or(&EMPTY).iter()
    }

    /// The `i`-th candidate for `sig` (for iteration that must not hold a borrow).
    pub fn candidate(&self, sig: Signature, i: usize) -> Option<&Belief> {
        self.index.get(&sig).and_then(|&g| self.groups[g].1.get(i))
    }

    /// The first belief matching `pattern` (annotations in the pattern must be among the
    /// belief's), binding its variables in `env`.
    pub fn query(&self, pattern: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> Option<Term> {
        let sig = signature(pattern)?;
        let found = self.beliefs(sig).find(|b| b.matches(pattern, env, trail));
        found.map(|b| b.term.clone())
    }

    /// Every belief's formula, group by group.
    pub fn iter(&self) -> impl Iterator<Item = &Term> {
        self.groups.iter().flat_map(|(_, beliefs)| beliefs.iter().map(|b| &b.term))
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
