//! The belief base: ground atomic formulas, indexed by functor and arity, each with its
//! annotations (`source(self)`, `source(percept)`, ...) kept beside it.

use std::collections::BTreeMap;
use std::ops::Bound;
use std::sync::Arc;

use rustc_hash::FxHashMap as HashMap;

use crate::symbol::{BySymbol, Sym, Symbols};
use crate::term::{ArgKey, Term, term_hash};
use crate::unify::{Bindings, deref, undo, unify, unify_annots};

/// Functor and arity: the index key of beliefs and plans.
pub type Signature = (Sym, u32);

/// Annotations, shared: most beliefs carry the same `[source(self)]` or `[source(percept)]`.
pub type Annots = Arc<[Term]>;

/// One belief: its formula and its annotations.
#[derive(Debug, Clone, PartialEq)]
pub struct Belief {
    /// The ground formula, without annotations.
    pub term: Term,
    /// Its annotations, in the order they came.
    pub annots: Annots,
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
///
/// Each group is indexed twice: by exact formula (adding and removing do not scan), and by
/// first argument when it is a constant, so that a query with a bound first argument
/// (`fact(42, V)`) looks only at the beliefs that could match.
#[derive(Default, Debug, Clone)]
pub struct BeliefBase {
    /// Group numbers by functor, then arity. Looked up only; iteration goes through
    /// `groups`, whose order is insertion order.
    index: BySymbol<u32, usize>,
    groups: Vec<Group>,
    len: usize,
}

/// Where a belief sits in its group: smaller comes first.
pub type Place = i64;

/// A group's beliefs by place, in order: a short sorted vector while the group is small (a
/// counter churned by `-+` holds one belief, and a B-tree would allocate and rebalance a node
/// for it at every change), a B-tree once it has grown past [`INDEX_FROM`].
#[derive(Debug, Clone)]
enum ByPlace {
    Few(Vec<(Place, Arc<Belief>)>),
    Many(BTreeMap<Place, Arc<Belief>>),
}

impl ByPlace {
    fn len(&self) -> usize {
        match self {
            ByPlace::Few(few) => few.len(),
            ByPlace::Many(many) => many.len(),
        }
    }

    /// The belief at `place`, which is held.
    fn get(&self, place: Place) -> &Arc<Belief> {
        match self {
            ByPlace::Few(few) => {
                &few[few.binary_search_by_key(&place, |(p, _)| *p).expect("held")].1
            }
            ByPlace::Many(many) => &many[&place],
        }
    }

    fn insert(&mut self, place: Place, belief: Arc<Belief>) {
        match self {
            ByPlace::Few(few) => {
                let at = few.partition_point(|(p, _)| *p < place);
                few.insert(at, (place, belief));
            }
            ByPlace::Many(many) => {
                many.insert(place, belief);
            }
        }
    }

    fn remove(&mut self, place: Place) -> Option<Arc<Belief>> {
        match self {
            ByPlace::Few(few) => {
                let at = few.binary_search_by_key(&place, |(p, _)| *p).ok()?;
                Some(few.remove(at).1)
            }
            ByPlace::Many(many) => many.remove(&place),
        }
    }

    /// The first belief at or after `from`.
    fn first_from(&self, from: Bound<Place>) -> Option<(Place, &Arc<Belief>)> {
        match self {
            ByPlace::Few(few) => {
                let at = match from {
                    Bound::Excluded(after) => few.partition_point(|(p, _)| *p <= after),
                    Bound::Included(at) => few.partition_point(|(p, _)| *p < at),
                    Bound::Unbounded => 0,
                };
                few.get(at).map(|(p, b)| (*p, b))
            }
            ByPlace::Many(many) => {
                many.range((from, Bound::Unbounded)).next().map(|(p, b)| (*p, b))
            }
        }
    }

    fn iter(&self) -> PlaceIter<'_> {
        match self {
            ByPlace::Few(few) => PlaceIter::Few(few.iter()),
            ByPlace::Many(many) => PlaceIter::Many(many.iter()),
        }
    }

    /// Into a B-tree, for good.
    fn grow(&mut self) {
        if let ByPlace::Few(few) = self {
            *self = ByPlace::Many(std::mem::take(few).into_iter().collect());
        }
    }
}

/// The beliefs of a [`ByPlace`], in order.
enum PlaceIter<'a> {
    Few(std::slice::Iter<'a, (Place, Arc<Belief>)>),
    Many(std::collections::btree_map::Iter<'a, Place, Arc<Belief>>),
}

impl<'a> Iterator for PlaceIter<'a> {
    type Item = (Place, &'a Arc<Belief>);

    fn next(&mut self) -> Option<Self::Item> {
        match self {
            PlaceIter::Few(few) => few.next().map(|(p, b)| (*p, b)),
            PlaceIter::Many(many) => many.next().map(|(p, b)| (*p, b)),
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        match self {
            PlaceIter::Few(few) => few.size_hint(),
            PlaceIter::Many(many) => many.size_hint(),
        }
    }
}

impl ExactSizeIterator for PlaceIter<'_> {}

/// The beliefs of one signature.
#[derive(Debug, Clone)]
struct Group {
    /// By place: iteration order is belief-base order.
    beliefs: ByPlace,
    /// Formula hash to the places of the beliefs with that hash.
    places: HashMap<u64, Places>,
    /// First-argument key to the places of the beliefs whose first argument has that key. In
    /// key order rather than hashed: lookups of neighbouring keys (a loop walking `fact(K, V)`
    /// for K = 0, 1, 2 ..) then touch neighbouring memory, which keeps a large group's lookups
    /// out of the cache misses that made them 1.8 times slower at 100,000 facts than at 10
    /// (1.4 times with the tree; `cargo bench -p profeta-bench --bench scaling`).
    by_first: BTreeMap<ArgKey, Places>,
    /// Whether `places` and `by_first` are kept (see [`INDEX_FROM`]); once a group has grown
    /// past it, it stays indexed.
    indexed: bool,
    /// How many beliefs have a first argument that is not a constant (a structure, a list):
    /// while there are any, a query cannot trust `by_first` alone.
    unkeyed: usize,
    /// The next place at the front (`+b`) and at the back (`+>b`).
    front: Place,
    back: Place,
    /// Changes made to the group: a belief in or out, annotations changed.
    revision: u64,
}

/// The beliefs under one index key, by place, each a handle to the group's own (so a lookup
/// goes straight to the belief): almost always a single one, kept without allocating.
#[derive(Debug, Clone)]
enum Places {
    One(Place, Arc<Belief>),
    Many(BTreeMap<Place, Arc<Belief>>),
}

impl Places {
    /// Adds `belief` at `place` to `this`; the new entry when there was none.
    fn add(this: Option<&mut Places>, place: Place, belief: &Arc<Belief>) -> Option<Places> {
        match this {
            None => return Some(Places::One(place, belief.clone())),
            Some(Places::Many(map)) => {
                map.insert(place, belief.clone());
            }
            Some(one @ Places::One(..)) => {
                let Places::One(held, first) = one else { unreachable!() };
                let map = BTreeMap::from([(*held, first.clone()), (place, belief.clone())]);
                *one = Places::Many(map);
            }
        }
        None
    }

    /// Removes `place`; true if none is left.
    fn remove(&mut self, place: Place) -> bool {
        match self {
            Places::One(held, _) => *held == place,
            Places::Many(map) => {
                map.remove(&place);
                if map.len() == 1 {
                    let (only, belief) = map.pop_first().expect("one left");
                    *self = Places::One(only, belief);
                }
                false
            }
        }
    }

    /// The first belief after `from`.
    fn first_after(&self, from: Bound<Place>) -> Option<(Place, &Arc<Belief>)> {
        match self {
            Places::One(held, belief) => match from {
                Bound::Excluded(after) if *held <= after => None,
                _ => Some((*held, belief)),
            },
            Places::Many(map) => map.range((from, Bound::Unbounded)).next().map(|(p, b)| (*p, b)),
        }
    }

    /// The place of the first belief `wanted` accepts.
    fn find(&self, mut wanted: impl FnMut(&Belief) -> bool) -> Option<Place> {
        match self {
            Places::One(held, belief) => Some(*held).filter(|_| wanted(belief)),
            Places::Many(map) => map.iter().find(|(_, b)| wanted(b)).map(|(p, _)| *p),
        }
    }
}

/// A group's index from a key (a formula hash, a first argument) to the places under it: a
/// hash map or, where neighbouring keys are looked up together, a B-tree.
trait PlaceIndex<K> {
    fn places_mut(&mut self, key: &K) -> Option<&mut Places>;
    fn put(&mut self, key: K, places: Places);
    fn take(&mut self, key: &K);
}

/// [`PlaceIndex`] for a map type, each method the map's own.
macro_rules! place_index {
    ($map:ident, $($bound:tt)+) => {
        impl<K: $($bound)+> PlaceIndex<K> for $map<K, Places> {
            fn places_mut(&mut self, key: &K) -> Option<&mut Places> {
                self.get_mut(key)
            }
            fn put(&mut self, key: K, places: Places) {
                self.insert(key, places);
            }
            fn take(&mut self, key: &K) {
                self.remove(key);
            }
        }
    };
}
place_index!(HashMap, std::hash::Hash + Eq);
place_index!(BTreeMap, Ord);

/// Adds `belief` at `place` under `key` in `index`.
fn index_place<K>(index: &mut impl PlaceIndex<K>, key: K, place: Place, belief: &Arc<Belief>) {
    let held = index.places_mut(&key);
    if let Some(new) = Places::add(held, place, belief) {
        index.put(key, new);
    }
}

/// Removes `place` from under `key` in `index`.
fn unindex_place<K>(index: &mut impl PlaceIndex<K>, key: K, place: Place) {
    let held = index.places_mut(&key).expect("indexed");
    if held.remove(place) {
        index.take(&key);
    }
}

/// Up to this many beliefs, a group is not indexed: looking through them all is quicker than
/// keeping two hash indexes up to date (a counter churned by `-+` is the common case).
const INDEX_FROM: usize = 8;

impl Group {
    fn new() -> Group {
        let (beliefs, places, by_first) = Default::default();
        let beliefs = ByPlace::Few(beliefs);
        let (indexed, unkeyed, front, back, revision) = (false, 0, -1, 0, 0);
        Group { beliefs, places, by_first, indexed, unkeyed, front, back, revision }
    }

    fn place_of(&self, term: &Term) -> Option<Place> {
        if !self.indexed {
            return self.beliefs.iter().find(|(_, b)| b.term == *term).map(|(p, _)| p);
        }
        self.places.get(&term_hash(term))?.find(|b| b.term == *term)
    }

    /// Adds a belief at the front, or at the back if `last`.
    fn insert(&mut self, belief: Belief, last: bool) {
        let place = if last { self.back } else { self.front };
        if last {
            self.back += 1
        } else {
            self.front -= 1
        }
        self.insert_at(place, belief);
    }

    fn insert_at(&mut self, place: Place, belief: Belief) {
        self.revision += 1;
        let belief = Arc::new(belief);
        if self.indexed {
            self.index(place, &belief);
        }
        self.beliefs.insert(place, belief);
        if !self.indexed && self.beliefs.len() > INDEX_FROM {
            self.indexed = true;
            self.beliefs.grow();
            let held: Vec<(Place, Arc<Belief>)> =
                self.beliefs.iter().map(|(p, b)| (p, b.clone())).collect();
            for (place, belief) in held {
                self.index(place, &belief);
            }
        }
    }

    fn index(&mut self, place: Place, belief: &Arc<Belief>) {
        index_place(&mut self.places, term_hash(&belief.term), place, belief);
        match belief.term.args().first().map(ArgKey::of) {
            Some(Some(key)) => index_place(&mut self.by_first, key, place, belief),
            Some(None) => self.unkeyed += 1,
            None => {}
        }
    }

    fn remove(&mut self, place: Place) -> Belief {
        self.revision += 1;
        let belief = self.beliefs.remove(place).expect("a held place");
        if self.indexed {
            unindex_place(&mut self.places, term_hash(&belief.term), place);
            match belief.term.args().first().map(ArgKey::of) {
                Some(Some(key)) => unindex_place(&mut self.by_first, key, place),
                Some(None) => self.unkeyed -= 1,
                None => {}
            }
        }
        Arc::unwrap_or_clone(belief)
    }

    /// The belief at `place` with new annotations, where it was.
    fn reannotate(&mut self, place: Place, annots: Annots) {
        let mut belief = self.remove(place);
        belief.annots = annots;
        self.insert_at(place, belief);
    }

    /// The first belief after `after` (from the start if `None`) that could match a pattern
    /// whose first argument is `first`.
    fn next(&self, first: Option<ArgKey>, after: Option<Place>) -> Option<(Place, &Arc<Belief>)> {
        let from = after.map_or(Bound::Unbounded, Bound::Excluded);
        match first {
            Some(key) if self.indexed && self.unkeyed == 0 => {
                self.by_first.get(&key)?.first_after(from)
            }
            _ => self.beliefs.first_from(from),
        }
    }
}

impl BeliefBase {
    /// The number of the group of signature `sig`, if there is one.
    fn group_of(&self, (functor, arity): Signature) -> Option<usize> {
        self.index.get(functor, &arity).copied()
    }

    /// How many changes the beliefs of signature `sig` have seen (beliefs added, removed or
    /// annotated): the same number means the same beliefs. 0 while there have been none.
    pub fn revision(&self, sig: Signature) -> u64 {
        self.group_of(sig).map_or(0, |g| self.groups[g].revision)
    }

    /// Adds a ground belief; false (and no change) if it is already held.
    pub fn add(&mut self, belief: Term) -> bool {
        self.add_annotated(belief, Annots::from([]), false)
    }

    /// Adds a ground belief after the others of its signature (`+>b`); false (and no change)
    /// if it is already held.
    pub fn add_last(&mut self, belief: Term) -> bool {
        self.add_annotated(belief, Annots::from([]), true)
    }

    /// Adds a ground belief with annotations, first of its signature (or `last`). If the
    /// formula is held already, the new annotations join its own and this returns false.
    pub fn add_annotated(&mut self, belief: Term, annots: Annots, last: bool) -> bool {
        let Some(sig) = signature(&belief) else {
            return false;
        };
        let group = match self.group_of(sig) {
            Some(group) => group,
            None => {
                let next = self.groups.len();
                self.index.insert(sig.0, sig.1, next);
                self.groups.push(Group::new());
                next
            }
        };
        let group = &mut self.groups[group];
        if let Some(place) = group.place_of(&belief) {
            let held = group.beliefs.get(place);
            let new: Vec<&Term> = annots.iter().filter(|a| !held.annots.contains(a)).collect();
            if !new.is_empty() {
                let joined = held.annots.iter().chain(new).cloned().collect();
                group.reannotate(place, joined);
            }
            return false;
        }
        group.insert(Belief { term: belief, annots }, last);
        self.len += 1;
        true
    }

    /// Removes this exact belief (its formula); false if it was not held.
    pub fn remove(&mut self, belief: &Term) -> bool {
        self.take(belief).is_some()
    }

    /// Removes the belief with this formula, returning it with its annotations.
    pub fn take(&mut self, belief: &Term) -> Option<Belief> {
        let group = self.group_of(signature(belief)?)?;
        let group = &mut self.groups[group];
        let place = group.place_of(belief)?;
        self.len -= 1;
        Some(group.remove(place))
    }

    /// Removes `annots` from the belief with this formula; when none is left, the belief goes
    /// too (then it is returned).
    pub fn remove_annots(&mut self, belief: &Term, annots: &[Term]) -> Option<Belief> {
        let group = self.group_of(signature(belief)?)?;
        let group = &mut self.groups[group];
        let place = group.place_of(belief)?;
        let held = group.beliefs.get(place);
        let left: Annots = held.annots.iter().filter(|a| !annots.contains(a)).cloned().collect();
        if left.is_empty() {
            self.len -= 1;
            return Some(group.remove(place));
        }
        group.reannotate(place, left);
        None
    }

    /// The beliefs that could unify with an atom of signature `sig`, newest first.
    pub fn candidates(&self, sig: Signature) -> impl ExactSizeIterator<Item = &Term> {
        self.beliefs(sig).map(|b| &b.term)
    }

    /// The beliefs of signature `sig` with their annotations, newest first.
    pub fn beliefs(&self, sig: Signature) -> impl ExactSizeIterator<Item = &Belief> {
        let group = self.group_of(sig).map(|g| &self.groups[g].beliefs);
        static EMPTY: ByPlace = ByPlace::Few(Vec::new());
        group.unwrap_or(&EMPTY).iter().map(|(_, b)| &**b)
    }

    /// The next belief after place `after` (from the first if `None`) that could match
    /// `pattern` (instantiated by `env`): the beliefs of its signature, only those with the
    /// same first argument when that is a constant. For a search that must not hold a borrow
    /// of the belief base while it goes on; the belief is shared, not copied.
    pub fn next_candidate(
        &self,
        pattern: &Term,
        env: &Bindings,
        after: Option<Place>,
    ) -> Option<(Place, Arc<Belief>)> {
        let group = &self.groups[self.group_of(signature(pattern)?)?];
        let first = pattern.args().first().and_then(|a| ArgKey::of(deref(a, env)));
        group.next(first, after).map(|(place, belief)| (place, belief.clone()))
    }

    /// The next belief of signature `sig` after place `after` (from the first if `None`) that
    /// could match a pattern whose first argument has key `first` (any when `None`), in
    /// belief-base order, and its place.
    #[inline]
    pub(crate) fn next_of(
        &self,
        sig: Signature,
        first: Option<ArgKey>,
        after: Option<Place>,
    ) -> Option<(Place, &Belief)> {
        let group = &self.groups[self.group_of(sig)?];
        group.next(first, after).map(|(place, belief)| (place, &**belief))
    }

    /// Like [`BeliefBase::next_candidate`], but matches the candidate against `pattern` in
    /// place (binding `env` when it matches, as [`Belief::matches`]): its place, and whether
    /// it matched.
    pub fn next_match(
        &self,
        pattern: &Term,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
        after: Option<Place>,
    ) -> Option<(Place, bool)> {
        let matches = |belief: &Belief, env: &mut Bindings, trail: &mut Vec<u32>| {
            belief.matches(pattern, env, trail)
        };
        self.next_match_by(pattern, env, trail, after, matches)
    }

    /// [`BeliefBase::next_match`], the candidate matched by `matches` (a compiled pattern
    /// that decides as [`Belief::matches`] would).
    #[inline]
    pub fn next_match_by(
        &self,
        pattern: &Term,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
        after: Option<Place>,
        matches: impl FnOnce(&Belief, &mut Bindings, &mut Vec<u32>) -> bool,
    ) -> Option<(Place, bool)> {
        let group = &self.groups[self.group_of(signature(pattern)?)?];
        let first = pattern.args().first().and_then(|a| ArgKey::of(deref(a, env)));
        let (place, belief) = group.next(first, after)?;
        Some((place, matches(belief, env, trail)))
    }

    /// Removes the first belief matching `pattern`, binding its variables in `env`.
    pub fn take_matching(
        &mut self,
        pattern: &Term,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
    ) -> Option<Belief> {
        let (place, belief) = self.find_matching(pattern, env, trail)?;
        drop(belief);
        let group = self.group_of(signature(pattern)?)?;
        let group = &mut self.groups[group];
        self.len -= 1;
        Some(group.remove(place))
    }

    /// The first belief of signature `sig`, to be replaced in place, when that is the same as
    /// removing it and adding the new one first: a small group, where nothing else holds the
    /// slot (no index, no other holder of the belief), and the new one (`is_new`) not held
    /// further on.
    fn first_to_replace(
        &mut self,
        sig: Signature,
        is_new: impl Fn(&Belief) -> bool,
    ) -> Option<&mut Belief> {
        let group = self.group_of(sig)?;
        let group = &mut self.groups[group];
        let ByPlace::Few(few) = &mut group.beliefs else { return None };
        if group.indexed || few.iter().skip(1).any(|(_, b)| is_new(b)) {
            return None;
        }
        // Counted whether or not the slot is then given: a revision only has to change when
        // the beliefs do.
        group.revision += 1;
        few.first_mut().and_then(|(_, b)| Arc::get_mut(b))
    }

    /// `-+b` in place: the first belief of signature `sig` gives its slot to `belief`, when
    /// that is the same as removing it and adding `belief` first (a small group, where nothing
    /// else holds the slot, and `belief` not held further on). The removed belief, or what was
    /// given back when it cannot be done so.
    pub fn replace_first(
        &mut self,
        sig: Signature,
        belief: Term,
        annots: Annots,
    ) -> Result<Belief, (Term, Annots)> {
        let Some(held) = self.first_to_replace(sig, |b| b.term == belief) else {
            return Err((belief, annots));
        };
        let term = std::mem::replace(&mut held.term, belief);
        let annots = std::mem::replace(&mut held.annots, annots);
        Ok(Belief { term, annots })
    }

    /// Removes the first belief of signature `sig`.
    pub fn take_first(&mut self, sig: Signature) -> Option<Belief> {
        let group = self.group_of(sig)?;
        let group = &mut self.groups[group];
        let (place, _) = group.beliefs.iter().next()?;
        self.len -= 1;
        Some(group.remove(place))
    }

    /// The first belief matching `pattern` (annotations in the pattern must be among the
    /// belief's), binding its variables in `env`.
    pub fn query(&self, pattern: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> Option<Term> {
        self.find_matching(pattern, env, trail).map(|(_, belief)| belief.term.clone())
    }

    /// The first belief matching `pattern`, and its place, binding its variables in `env`.
    fn find_matching(
        &self,
        pattern: &Term,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
    ) -> Option<(Place, Arc<Belief>)> {
        let mut after = None;
        while let Some((place, belief)) = self.next_candidate(pattern, env, after) {
            if belief.matches(pattern, env, trail) {
                return Some((place, belief));
            }
            after = Some(place);
        }
        None
    }

    /// Every belief's formula, group by group.
    pub fn iter(&self) -> impl Iterator<Item = &Term> {
        self.groups.iter().flat_map(|g| g.beliefs.iter().map(|(_, b)| &b.term))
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

    /// A small group keeps `+b` (first) and `+>b` (last) order, and removal from the middle,
    /// as the B-tree it turns into does.
    #[test]
    fn minus_zero_is_the_zero_held_in_a_large_group_too() {
        let mut symbols = Symbols::default();
        let p = symbols.intern("p");
        let b = |x: f64| Term::structure(p, vec![Term::Float(x)]);
        for size in [1, 2 * INDEX_FROM] {
            let mut bb = BeliefBase::default();
            assert!(bb.add(b(0.0)));
            (1..size).for_each(|i| assert!(bb.add(b(i as f64))));
            assert!(!bb.add(b(-0.0)), "{size} beliefs: -0.0 is held as 0.0");
            assert_eq!(bb.len(), size);
        }
    }

    #[test]
    fn a_small_group_orders_as_a_large_one() {
        let mut symbols = Symbols::default();
        let p = symbols.intern("p");
        let b = |i: i64| Term::structure(p, vec![Term::Int(i)]);
        let mut bb = BeliefBase::default();
        let order = |bb: &BeliefBase| -> Vec<Term> { bb.candidates((p, 1)).cloned().collect() };
        assert!(bb.add(b(1)) && bb.add_last(b(2)) && bb.add(b(3)) && bb.add_last(b(4)));
        assert_eq!(order(&bb), vec![b(3), b(1), b(2), b(4)]);
        assert!(bb.remove(&b(1)));
        assert_eq!(order(&bb), vec![b(3), b(2), b(4)]);
        let pattern = Term::structure(p, vec![Term::Var(0)]);
        let (first, _) = bb.next_candidate(&pattern, &vec![None], None).expect("three held");
        let (_, second) = bb.next_candidate(&pattern, &vec![None], Some(first)).expect("two more");
        assert_eq!(second.term, b(2));
        for i in 5..20 {
            assert!(bb.add(b(i)));
        }
        let mut expected: Vec<Term> = (5..20).rev().map(b).collect();
        expected.extend([b(3), b(2), b(4)]);
        assert_eq!(order(&bb), expected, "the same order once grown");
    }

    /// `-+b` in place leaves the group as removing the first belief and adding the new one
    /// first does, or declines (a belief held further on, a large group).
    #[test]
    fn replacing_in_place_is_removing_then_adding() {
        let mut symbols = Symbols::default();
        let p = symbols.intern("p");
        let b = |i: i64| Term::structure(p, vec![Term::Int(i)]);
        let annots = || Annots::from([Term::Atom(p)]);
        let (mut in_place, mut by_hand) = (BeliefBase::default(), BeliefBase::default());
        for i in [1, 2, 3] {
            assert!(in_place.add_last(b(i)) && by_hand.add_last(b(i)));
        }
        let order = |bb: &BeliefBase| -> Vec<Term> { bb.candidates((p, 1)).cloned().collect() };
        for new in [7, 7, 2, 8] {
            let removed = match in_place.replace_first((p, 1), b(new), annots()) {
                Ok(removed) => Some(removed),
                Err((belief, annots)) => {
                    let removed = in_place.take_first((p, 1));
                    in_place.add_annotated(belief, annots, false);
                    removed
                }
            };
            let expected = by_hand.take_first((p, 1));
            by_hand.add_annotated(b(new), annots(), false);
            assert_eq!(removed, expected, "-+p({new}) removes the same belief");
            assert_eq!(order(&in_place), order(&by_hand), "after -+p({new})");
        }
        // p(2) is held behind the first: not in place.
        assert!(in_place.replace_first((p, 1), b(3), annots()).is_err());
        let mut large = BeliefBase::default();
        (0..20).for_each(|i| assert!(large.add(b(i))));
        assert!(large.replace_first((p, 1), b(99), annots()).is_err(), "an indexed group");
    }

    /// Past [`INDEX_FROM`] beliefs a group is indexed: lookups by first argument, removal by
    /// formula and belief-base order must be what they were with a scan.
    #[test]
    fn an_indexed_group_finds_removes_and_orders_as_a_scan_does() {
        let mut symbols = Symbols::default();
        let (fact, other) = (symbols.intern("fact"), symbols.intern("other"));
        let f = |k: i64, v: i64| Term::structure(fact, vec![Term::Int(k), Term::Int(v)]);
        let mut bb = BeliefBase::default();
        for k in 0..100 {
            assert!(bb.add(f(k % 10, k)));
        }
        assert!(bb.add_last(Term::structure(fact, vec![Term::Atom(other), Term::Int(0)])));
        assert!(!bb.add(f(3, 13)), "held already");
        // fact(3, V): the newest first, only those with 3 first.
        let pattern = Term::structure(fact, vec![Term::Int(3), Term::Var(0)]);
        let mut found = Vec::new();
        let mut after = None;
        while let Some((place, belief)) = bb.next_candidate(&pattern, &vec![None], after) {
            found.push(belief.term.args()[1].clone());
            after = Some(place);
        }
        let expected: Vec<Term> = (0..10).rev().map(|i| Term::Int(i * 10 + 3)).collect();
        assert_eq!(found, expected);
        // 3.0 is the number 3.
        let float = Term::structure(fact, vec![Term::Float(3.0), Term::Var(0)]);
        assert_eq!(bb.query(&float, &mut vec![None], &mut Vec::new()), Some(f(3, 93)));
        assert!(bb.remove(&f(3, 93)));
        assert_eq!(bb.query(&pattern, &mut vec![None], &mut Vec::new()), Some(f(3, 83)));
        let first = bb.take_first((fact, 2)).map(|b| b.term);
        assert_eq!(first, Some(f(9, 99)), "the newest of all");
        assert_eq!(bb.len(), 99);
        let last = bb.candidates((fact, 2)).last().cloned();
        assert_eq!(last, Some(Term::structure(fact, vec![Term::Atom(other), Term::Int(0)])));
        // A structure as first argument: lookups by a constant still find everything right.
        let s = Term::structure(other, vec![Term::Int(1)]);
        assert!(bb.add(Term::structure(fact, vec![s, Term::Int(5)])));
        assert_eq!(bb.query(&pattern, &mut vec![None], &mut Vec::new()), Some(f(3, 83)));
    }
}
