//! The engine's terms: interned, cheap to clone (shared structure), variables as plan-local
//! slots.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use profeta_syntax as syntax;

use crate::symbol::{Sym, Symbols};

/// A constant first argument, as the index sees it. Numbers are keyed by value (`1` and
/// `1.0` unify); keys may collide, candidates are unified anyway.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum ArgKey {
    Atom(Sym),
    Number(u64),
    Str(u64),
}

impl Hash for ArgKey {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match *self {
            ArgKey::Atom(a) => {
                state.write_u8(0);
                a.hash(state);
            }
            // A number's key is its `f64` bits, whose low bits are zero for every small
            // integer: folded in, or a multiplicative hash (FxHash) puts `+!h(0)` ..
            // `+!h(99)` all in one bucket.
            ArgKey::Number(bits) => {
                state.write_u8(1);
                state.write_u64(bits ^ (bits >> 32));
            }
            ArgKey::Str(h) => {
                state.write_u8(2);
                state.write_u64(h);
            }
        }
    }
}

impl ArgKey {
    /// The key of `term`, if it is a constant.
    pub(crate) fn of(term: &Term) -> Option<ArgKey> {
        Some(match term {
            Term::Atom(a) => ArgKey::Atom(*a),
            Term::Int(i) => ArgKey::Number(number_bits(*i as f64)),
            Term::Float(f) => ArgKey::Number(number_bits(*f)),
            Term::Str(s) => ArgKey::Str(hash_str(s)),
            _ => return None,
        })
    }
}

/// The bits a number is keyed and hashed by: -0.0 and 0.0 are equal numbers, so they share
/// them.
pub(crate) fn number_bits(x: f64) -> u64 {
    if x == 0.0 { 0 } else { x.to_bits() }
}

fn hash_str(s: &str) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    s.hash(&mut h);
    h.finish()
}

/// A term inside the engine.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// An atom.
    Atom(Sym),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string (behind one more pointer, so that a term is two words).
    Str(Arc<Box<str>>),
    /// A variable: a slot in the bindings of the frame the term belongs to.
    Var(u32),
    /// `functor(args)`.
    Struct(Arc<Struct>),
    /// A list (its items behind one more pointer, so that a term is two words).
    List(Arc<Vec<Term>>),
    /// A list with a tail, `[a, b | T]` (at least one item); see [`Term::cons`].
    Cons(Arc<Cons>),
    /// An atomic formula with annotations, as a pattern: `b(X)[source(S)]`. Beliefs and
    /// events keep their annotations beside their term instead.
    Annotated(Arc<Annotated>),
}

/// What [`Term::extent`] finds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Extent {
    /// Nodes (up to the limit asked plus one).
    pub nodes: usize,
    /// Levels of nesting, an atom being 1 (up to the limit asked plus one).
    pub depth: usize,
    /// Whether no variable was seen (meaningful only within the limits).
    pub ground: bool,
}

/// The inside of an annotated formula.
#[derive(Debug, PartialEq)]
pub struct Annotated {
    /// The formula.
    pub term: Term,
    /// Its annotations.
    pub annots: Box<[Term]>,
}

/// The inside of a list with a tail.
#[derive(Debug, PartialEq)]
pub struct Cons {
    /// The first items (at least one).
    pub items: Box<[Term]>,
    /// The rest: a variable, a list, or another list with a tail.
    pub tail: Term,
}

/// The children of a term, in order.
pub type Children<'a> =
    std::iter::Chain<std::slice::Iter<'a, Term>, std::option::IntoIter<&'a Term>>;

/// Arguments kept inside their term's own allocation when there are few (most formulas have
/// one to three), so building `count(I + 1)` allocates once, and reading it follows one
/// pointer.
pub type Args = smallvec::SmallVec<[Term; 3]>;

/// Drops `args` without running the drop glue over them when there is nothing to free: kept
/// inline, every one a scalar (an atom, a number, a variable), which owns nothing. (An event's
/// arguments, once its plan has copied them, are dropped at every step.)
#[inline(always)]
pub(crate) fn discard(args: Args) {
    let scalar =
        |a: &Term| matches!(a, Term::Atom(_) | Term::Int(_) | Term::Float(_) | Term::Var(_));
    if !args.spilled() && args.iter().all(scalar) {
        std::mem::forget(args);
    }
}

/// Writes `value` over `slot`: without the call to the drop glue when the term written over
/// is a scalar, which owns nothing.
#[inline(always)]
pub(crate) fn overwrite(slot: &mut Term, value: Term) {
    let old = std::mem::replace(slot, value);
    if matches!(old, Term::Atom(_) | Term::Int(_) | Term::Float(_) | Term::Var(_)) {
        std::mem::forget(old);
    }
}

/// A copy of `args`: what cloning an [`Args`] makes, without the cost of the iterator it
/// clones through (50 instructions for none at all).
#[inline(always)]
pub(crate) fn copy_args(args: &[Term]) -> Args {
    let mut copy = Args::new();
    if args.is_empty() {
        return copy;
    }
    for arg in args {
        copy.push(arg.clone());
    }
    copy
}

/// An atomic formula held by value, its arguments inline: what an event carries, so that
/// posting `!count(I + 1)` builds no shared term (and touches no reference count).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Formula {
    pub functor: Sym,
    pub args: Args,
}

impl Formula {
    /// `term` as a formula, if it is an atom or a compound term.
    pub fn of(term: Term) -> Option<Formula> {
        match term {
            Term::Atom(functor) => Some(Formula { functor, args: Args::new() }),
            Term::Struct(s) => Some(match Arc::try_unwrap(s) {
                Ok(s) => Formula { functor: s.functor, args: s.args },
                Err(shared) => Formula { functor: shared.functor, args: shared.args.clone() },
            }),
            _ => None,
        }
    }

    /// The formula as a term (for traces, messages and the rare paths that need one).
    pub fn to_term(&self) -> Term {
        Term::compound(self.functor, self.args.clone())
    }

    /// Functor and arity.
    pub fn signature(&self) -> (Sym, u32) {
        (self.functor, self.args.len() as u32)
    }
}

/// The inside of a compound term.
#[derive(Debug, PartialEq)]
pub struct Struct {
    /// Functor.
    pub functor: Sym,
    /// Arguments (at least one).
    pub args: Args,
}

impl Term {
    /// A string.
    pub fn string(text: impl Into<Box<str>>) -> Term {
        Term::Str(Arc::new(text.into()))
    }

    /// A list of `items`.
    pub fn list(items: Vec<Term>) -> Term {
        Term::List(Arc::new(items))
    }

    /// `functor(args)`, or the atom when `args` is empty.
    pub fn structure(functor: Sym, args: Vec<Term>) -> Term {
        Term::compound(functor, Args::from_vec(args))
    }

    /// `functor(args)`, or the atom when `args` is empty.
    pub fn compound(functor: Sym, args: Args) -> Term {
        if args.is_empty() {
            Term::Atom(functor)
        } else {
            Term::Struct(Arc::new(Struct { functor, args }))
        }
    }

    /// Functor and arity of an atomic formula (annotations aside).
    pub fn signature(&self) -> Option<(Sym, usize)> {
        match self {
            Term::Atom(a) => Some((*a, 0)),
            Term::Struct(s) => Some((s.functor, s.args.len())),
            Term::Annotated(a) => a.term.signature(),
            _ => None,
        }
    }

    /// `term[annots]`, or just `term` when there are none.
    pub fn annotated(term: Term, annots: Vec<Term>) -> Term {
        if annots.is_empty() {
            term
        } else {
            Term::Annotated(Arc::new(Annotated { term, annots: annots.into() }))
        }
    }

    /// The formula and its annotations (none for a term that is not annotated).
    pub fn split_annots(&self) -> (&Term, &[Term]) {
        match self {
            Term::Annotated(a) => (&a.term, &a.annots),
            other => (other, &[]),
        }
    }

    /// The arguments of a compound term (empty for anything else).
    pub fn args(&self) -> &[Term] {
        match self {
            Term::Struct(s) => &s.args,
            _ => &[],
        }
    }

    /// `[items | tail]`, normalised: a list when the tail is a list, one list with a tail when
    /// the tail is one, the tail itself when there are no items.
    pub fn cons(mut items: Vec<Term>, tail: Term) -> Term {
        match tail {
            Term::List(rest) => {
                items.extend(rest.iter().cloned());
                Term::List(items.into())
            }
            Term::Cons(rest) => {
                items.extend(rest.items.iter().cloned());
                Term::cons(items, rest.tail.clone())
            }
            tail if items.is_empty() => tail,
            tail => Term::Cons(Arc::new(Cons { items: items.into(), tail })),
        }
    }

    /// The term's direct children: arguments, list items, and a list's tail.
    pub fn children(&self) -> Children<'_> {
        let (items, tail): (&[Term], Option<&Term>) = match self {
            Term::Struct(s) => (&s.args, None),
            Term::List(items) => (items, None),
            Term::Cons(c) => (&c.items, Some(&c.tail)),
            Term::Annotated(a) => (&a.annots, Some(&a.term)),
            _ => (&[], None),
        };
        items.iter().chain(tail)
    }

    /// The items of a list (empty for anything else).
    pub fn list_items(&self) -> &[Term] {
        match self {
            Term::List(items) => items,
            _ => &[],
        }
    }

    /// How many nodes the term has, counting no further than `cap`.
    pub fn nodes_up_to(&self, cap: usize) -> usize {
        fn count(t: &Term, n: &mut usize, cap: usize) {
            *n += 1;
            for child in t.children() {
                if *n >= cap {
                    return;
                }
                count(child, n, cap);
            }
        }
        let mut n = 0;
        count(self, &mut n, cap);
        n
    }

    /// How deeply the term nests (an atom is 1), looking no deeper than `cap`.
    pub fn depth_up_to(&self, cap: usize) -> usize {
        if cap == 0 {
            return 0;
        }
        1 + self.children().map(|c| c.depth_up_to(cap - 1)).max().unwrap_or(0)
    }

    /// How many nodes and levels the term has (counting no further than `max_nodes + 1` and
    /// `max_depth + 1`), and whether it is ground: one walk where the quotas need all three.
    pub fn extent(&self, max_nodes: usize, max_depth: usize) -> Extent {
        fn walk(t: &Term, level: usize, e: &mut Extent, max_nodes: usize, max_depth: usize) {
            e.nodes += 1;
            e.depth = e.depth.max(level);
            e.ground &= !matches!(t, Term::Var(_));
            for child in t.children() {
                if e.nodes > max_nodes || e.depth > max_depth {
                    return;
                }
                walk(child, level + 1, e, max_nodes, max_depth);
            }
        }
        // A formula of constants, the usual goal or belief, needs no walk. (The engine's size
        // check answers for a constant alone before it asks.)
        if let Term::Struct(s) = self {
            let nodes = 1 + s.args.len();
            if nodes <= max_nodes && max_depth >= 2 && s.args.iter().all(Term::is_constant) {
                return Extent { nodes, depth: 2, ground: true };
            }
        }
        let mut e = Extent { nodes: 0, depth: 0, ground: true };
        walk(self, 1, &mut e, max_nodes, max_depth);
        e
    }

    /// Whether the term is an atom, a number or a string.
    pub fn is_constant(&self) -> bool {
        matches!(self, Term::Atom(_) | Term::Int(_) | Term::Float(_) | Term::Str(_))
    }

    /// Whether the term has no variables.
    pub fn is_ground(&self) -> bool {
        match self {
            Term::Var(_) => false,
            _ => self.children().all(Term::is_ground),
        }
    }

    /// The same term with every variable index mapped through `f`.
    pub fn map_vars(&self, f: &mut impl FnMut(u32) -> Term) -> Term {
        match self {
            Term::Var(v) => f(*v),
            Term::Struct(s) => {
                let args = s.args.iter().map(|a| a.map_vars(f)).collect();
                Term::compound(s.functor, args)
            }
            Term::List(items) => Term::list(items.iter().map(|a| a.map_vars(f)).collect()),
            Term::Cons(c) => {
                let items = c.items.iter().map(|a| a.map_vars(f)).collect();
                Term::cons(items, c.tail.map_vars(f))
            }
            Term::Annotated(a) => {
                let term = a.term.map_vars(f);
                Term::annotated(term, a.annots.iter().map(|t| t.map_vars(f)).collect())
            }
            other => other.clone(),
        }
    }

    /// Interns a syntax term.
    pub fn from_syntax(term: &syntax::Term, symbols: &mut Symbols) -> Term {
        match term {
            syntax::Term::Atom(a) => Term::Atom(symbols.intern(a)),
            syntax::Term::Int(i) => Term::Int(*i),
            syntax::Term::Float(x) => Term::Float(*x),
            syntax::Term::Str(s) => Term::string(s.as_str()),
            syntax::Term::Var(v) => Term::Var(*v),
            syntax::Term::Compound { functor, args } => {
                let functor = symbols.intern(functor);
                Term::structure(
                    functor,
                    args.iter().map(|a| Term::from_syntax(a, symbols)).collect(),
                )
            }
            syntax::Term::List(items) => {
                Term::list(items.iter().map(|a| Term::from_syntax(a, symbols)).collect())
            }
            syntax::Term::Cons { items, tail } => {
                let items = items.iter().map(|a| Term::from_syntax(a, symbols)).collect();
                Term::cons(items, Term::from_syntax(tail, symbols))
            }
            syntax::Term::Annotated { term, annots } => {
                let annots = annots.iter().map(|a| Term::from_syntax(a, symbols)).collect();
                Term::annotated(Term::from_syntax(term, symbols), annots)
            }
        }
    }

    /// Converts a syntax term without interning: `None` if it names anything this table has
    /// never seen (such a pattern cannot match any belief), so untrusted queries cannot grow
    /// the table.
    pub fn from_syntax_known(term: &syntax::Term, symbols: &Symbols) -> Option<Term> {
        let all = |args: &[syntax::Term]| -> Option<Vec<Term>> {
            args.iter().map(|a| Term::from_syntax_known(a, symbols)).collect()
        };
        Some(match term {
            syntax::Term::Atom(a) => Term::Atom(symbols.get(a)?),
            syntax::Term::Int(i) => Term::Int(*i),
            syntax::Term::Float(x) => Term::Float(*x),
            syntax::Term::Str(s) => Term::string(s.as_str()),
            syntax::Term::Var(v) => Term::Var(*v),
            syntax::Term::Compound { functor, args } => {
                Term::structure(symbols.get(functor)?, all(args)?)
            }
            syntax::Term::List(items) => Term::List(all(items)?.into()),
            syntax::Term::Cons { items, tail } => {
                Term::cons(all(items)?, Term::from_syntax_known(tail, symbols)?)
            }
            syntax::Term::Annotated { term, annots } => {
                Term::annotated(Term::from_syntax_known(term, symbols)?, all(annots)?)
            }
        })
    }

    /// Back to a syntax term (for printing and for crossing to a strategy).
    pub fn to_syntax(&self, symbols: &Symbols) -> syntax::Term {
        match self {
            Term::Atom(a) => syntax::Term::Atom(symbols.name(*a).to_string()),
            Term::Int(i) => syntax::Term::Int(*i),
            Term::Float(x) => syntax::Term::Float(*x),
            Term::Str(s) => syntax::Term::Str(s.to_string()),
            Term::Var(v) => syntax::Term::Var(*v),
            Term::Struct(s) => syntax::Term::Compound {
                functor: symbols.name(s.functor).to_string(),
                args: s.args.iter().map(|a| a.to_syntax(symbols)).collect(),
            },
            Term::List(items) => {
                syntax::Term::List(items.iter().map(|a| a.to_syntax(symbols)).collect())
            }
            Term::Cons(c) => syntax::Term::Cons {
                items: c.items.iter().map(|a| a.to_syntax(symbols)).collect(),
                tail: Box::new(c.tail.to_syntax(symbols)),
            },
            Term::Annotated(a) => syntax::Term::Annotated {
                term: Box::new(a.term.to_syntax(symbols)),
                annots: a.annots.iter().map(|t| t.to_syntax(symbols)).collect(),
            },
        }
    }

    /// A printable view of this term in AgentSpeak syntax.
    pub fn show<'a>(&'a self, symbols: &'a Symbols) -> Show<'a> {
        Show { term: self, symbols }
    }
}

/// Display adapter returned by [`Term::show`].
pub struct Show<'a> {
    term: &'a Term,
    symbols: &'a Symbols,
}

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.term.to_syntax(self.symbols).fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Terms are copied into every binding, argument and event: two words each (a tag and one
    /// pointer or number), which the strings and lists behind one more pointer keep them to.
    #[test]
    fn a_term_is_two_words() {
        assert_eq!(std::mem::size_of::<Term>(), 16);
        assert_eq!(std::mem::size_of::<Option<Term>>(), 16);
    }

    /// Small integers as first arguments (`+!h(0)` .. `+!h(99)`) spread over a hash table's
    /// buckets, as the plan index needs: their `f64` bits alone would all share the low bits.
    #[test]
    fn numeric_keys_spread_over_buckets() {
        let bucket = |i: i64| {
            let mut h = rustc_hash::FxHasher::default();
            ArgKey::of(&Term::Int(i)).expect("a constant").hash(&mut h);
            h.finish() & 127
        };
        let buckets: std::collections::BTreeSet<u64> = (0..100).map(bucket).collect();
        assert!(buckets.len() >= 50, "100 keys in {} of 128 buckets", buckets.len());
        assert_eq!(ArgKey::of(&Term::Int(3)), ArgKey::of(&Term::Float(3.0)), "1 and 1.0 unify");
    }

    /// Discarded arguments free what they hold: only scalars skip the drop.
    #[test]
    fn discarded_arguments_free_what_they_hold() {
        let text = Arc::new(Box::<str>::from("held"));
        let args = |extra: Term| Args::from_vec(vec![Term::Int(1), extra, Term::Var(0)]);
        discard(args(Term::Str(text.clone())));
        assert_eq!(Arc::strong_count(&text), 1, "a string among scalars is freed");
        let spilled: Args = (0..5).map(|_| Term::Str(text.clone())).collect();
        discard(spilled);
        assert_eq!(Arc::strong_count(&text), 1, "arguments on the heap are freed");
        discard(args(Term::Atom(Sym(3))));
    }
}
