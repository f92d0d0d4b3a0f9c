//! The engine's terms: interned, cheap to clone (shared structure), with the size, depth and
//! groundness of every compound part known at a glance.
//!
//! A strategy controls the shape of the terms it builds, so nothing here recurses on a term:
//! equality, hashing, dropping, printing and conversion walk an explicit stack. Every compound
//! node carries its [`Meta`], computed from its children's when it is made, so the quotas on
//! nodes, depth and bytes are checked without a walk, and a ground part is never walked to
//! find variables.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, LazyLock};

use profeta_syntax as syntax;

use crate::symbol::{Sym, Symbols};

/// A constant first argument, as the indexes see it. Numbers are keyed by value (`1` and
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

/// A term inside the engine: two words.
#[derive(Clone)]
pub enum Term {
    /// An atom.
    Atom(Sym),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string (behind one more pointer, so that a term is two words).
    Str(Arc<Box<str>>),
    /// A variable: inside an intention, the index of one of its cells; in a compiled plan or
    /// rule, a slot counted from the frame's first cell.
    Var(u32),
    /// `functor(args)`.
    Struct(Arc<Struct>),
    /// A list, `[a, b]`, or a list with a tail, `[a, b | T]`: the items of `node` from
    /// `start` on, then its tail (read through [`Term::as_list`]). Taking the first item off
    /// (`[H | T]`) makes a view one item further into the same node: no copy, no allocation.
    List {
        /// The first item of the node that belongs to this list.
        start: u32,
        /// The items and the tail.
        node: Arc<ListNode>,
    },
    /// An atomic formula with annotations, as a pattern: `b(X)[source(S)]`. Beliefs and
    /// events keep their annotations beside their term instead.
    Annotated(Arc<Annotated>),
}

/// What every compound node knows of itself: an upper bound of its size in bytes and nodes,
/// its depth (an atom is 1), and whether it is ground. Counts saturate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Meta {
    /// Bytes the term holds, counting 16 for each node and the text of strings.
    pub bytes: u32,
    /// Nodes.
    pub nodes: u32,
    /// Levels of nesting.
    pub depth: u16,
    /// Whether no variable occurs in it.
    pub ground: bool,
    /// Whether an arithmetic expression (`+`, `-`, `*`, `/`, `div`, `mod`, `**` with one or
    /// two arguments) occurs in it, which instantiating evaluates.
    pub arith: bool,
}

/// Bytes counted for one node of a term.
pub const NODE_BYTES: u32 = 16;

impl Meta {
    const SCALAR: Meta = Meta { bytes: NODE_BYTES, nodes: 1, depth: 1, ground: true, arith: false };

    /// The meta of a node with `children` under it (`nested`: the children are one level
    /// down; a list's tail is not).
    fn of_parts<'a>(children: impl Iterator<Item = &'a Term>, same_level: Option<&Term>) -> Meta {
        let mut meta = Meta::SCALAR;
        for child in children {
            let m = child.meta();
            meta.bytes = meta.bytes.saturating_add(m.bytes);
            meta.nodes = meta.nodes.saturating_add(m.nodes);
            meta.depth = meta.depth.max(m.depth.saturating_add(1));
            meta.ground &= m.ground;
            meta.arith |= m.arith;
        }
        if let Some(tail) = same_level {
            let m = tail.meta();
            meta.bytes = meta.bytes.saturating_add(m.bytes);
            meta.nodes = meta.nodes.saturating_add(m.nodes);
            meta.depth = meta.depth.max(m.depth);
            meta.ground &= m.ground;
            meta.arith |= m.arith;
        }
        meta
    }
}

/// The meta a formula `f(args)` would have.
#[inline]
pub(crate) fn formula_meta(functor: Sym, args: &[Term]) -> Meta {
    if args.is_empty() {
        return Meta::SCALAR;
    }
    let mut meta = Meta::of_parts(args.iter(), None);
    meta.arith |= args.len() <= 2 && crate::symbol::op::is_arithmetic(functor);
    meta
}

/// The inside of a compound term.
pub struct Struct {
    /// Functor.
    pub functor: Sym,
    meta: Meta,
    args: Args,
}

impl Struct {
    /// The arguments (at least one).
    #[inline(always)]
    pub fn args(&self) -> &[Term] {
        &self.args
    }

    /// Its meta.
    pub fn meta(&self) -> Meta {
        self.meta
    }
}

impl fmt::Debug for Struct {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Struct").field("functor", &self.functor).field("args", &self.args).finish()
    }
}

/// Arguments kept inside their term's own allocation when there are few (most formulas have
/// one to three), so building `count(I + 1)` allocates once.
pub type Args = smallvec::SmallVec<[Term; 3]>;

/// A list term, borrowed: the items of its node from `start` on, then its tail.
#[derive(Clone, Copy)]
pub struct List<'a> {
    start: u32,
    node: &'a Arc<ListNode>,
}

/// The shared part of a [`List`].
pub struct ListNode {
    meta: Meta,
    items: Vec<Term>,
    /// What follows the items: `None` for the end of the list, `[]`; else a variable, or
    /// another list.
    tail: Option<Term>,
}

/// The inside of an annotated formula.
pub struct Annotated {
    meta: Meta,
    /// The formula.
    pub term: Term,
    /// Its annotations.
    pub annots: Box<[Term]>,
}

impl fmt::Debug for Annotated {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Annotated").field("term", &self.term).field("annots", &self.annots).finish()
    }
}

impl fmt::Debug for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Term::Atom(a) => f.debug_tuple("Atom").field(a).finish(),
            Term::Int(i) => f.debug_tuple("Int").field(i).finish(),
            Term::Float(x) => f.debug_tuple("Float").field(x).finish(),
            Term::Str(s) => f.debug_tuple("Str").field(s).finish(),
            Term::Var(v) => f.debug_tuple("Var").field(v).finish(),
            Term::Struct(s) => s.fmt(f),
            Term::List { .. } => self.as_list().expect("a list").fmt(f),
            Term::Annotated(a) => a.fmt(f),
        }
    }
}

impl fmt::Debug for List<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("List").field("items", &self.items()).field("tail", &self.tail()).finish()
    }
}

static EMPTY_LIST: LazyLock<Arc<ListNode>> =
    LazyLock::new(|| Arc::new(ListNode { meta: Meta::SCALAR, items: Vec::new(), tail: None }));

impl<'a> List<'a> {
    /// The items of this segment, from the view's start.
    #[inline]
    pub fn items(&self) -> &'a [Term] {
        &self.node.items[self.start as usize..]
    }

    /// What follows this segment's items: `None` for `[]`.
    #[inline]
    pub fn tail(&self) -> Option<&'a Term> {
        self.node.tail.as_ref()
    }

    /// Whether this is `[]`.
    pub fn is_empty_list(&self) -> bool {
        self.items().is_empty() && self.tail().is_none()
    }

    /// The first item and the rest (`[H | T]`), if this segment has an item.
    #[inline]
    pub fn split_first(&self) -> Option<(&'a Term, Term)> {
        let first = self.items().first()?;
        Some((first, self.rest_after(1)))
    }

    /// What follows the first `n` items of this segment (at most its length): a view further
    /// into the node, or the tail.
    pub(crate) fn rest_after(&self, n: usize) -> Term {
        let at = self.start as usize + n;
        debug_assert!(at <= self.node.items.len());
        match self.tail() {
            Some(tail) if at == self.node.items.len() => tail.clone(),
            _ => Term::List { start: at as u32, node: self.node.clone() },
        }
    }

    /// The same view, if both are views of one node from one place.
    fn same_view(&self, other: &List<'_>) -> bool {
        self.start == other.start && Arc::ptr_eq(self.node, other.node)
    }
}

/// The items of a list across its segments, as far as its tails are lists.
pub struct ListItems<'a> {
    segment: &'a [Term],
    next: Option<&'a Term>,
    /// Set when the walk ends at a tail that is not a list (a variable, or anything else).
    pub open_tail: Option<&'a Term>,
}

impl<'a> Iterator for ListItems<'a> {
    type Item = &'a Term;

    #[inline]
    fn next(&mut self) -> Option<&'a Term> {
        loop {
            if let Some((first, rest)) = self.segment.split_first() {
                self.segment = rest;
                return Some(first);
            }
            match self.next.take()? {
                Term::List { start, node } => {
                    let list = List { start: *start, node };
                    self.segment = list.items();
                    self.next = list.tail();
                }
                other => {
                    self.open_tail = Some(other);
                    return None;
                }
            }
        }
    }
}

/// An atomic formula held by value, its arguments inline: what an event carries, so that
/// posting `!count(I + 1)` builds no shared term.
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
            Term::Struct(s) => Some(Formula { functor: s.functor, args: copy_args(&s.args) }),
            _ => None,
        }
    }

    /// Functor and arity.
    pub fn signature(&self) -> (Sym, u32) {
        (self.functor, self.args.len() as u32)
    }
}

/// A copy of `args`.
#[inline(always)]
pub(crate) fn copy_args(args: &[Term]) -> Args {
    let mut copy = Args::new();
    for arg in args {
        copy.push(arg.clone());
    }
    copy
}

impl Term {
    /// A string.
    pub fn string(text: impl Into<Box<str>>) -> Term {
        Term::Str(Arc::new(text.into()))
    }

    /// A list of `items`.
    pub fn list(items: Vec<Term>) -> Term {
        if items.is_empty() {
            return Term::empty_list();
        }
        let meta = Meta::of_parts(items.iter(), None);
        Term::List { start: 0, node: Arc::new(ListNode { meta, items, tail: None }) }
    }

    /// `[]`.
    pub fn empty_list() -> Term {
        Term::List { start: 0, node: EMPTY_LIST.clone() }
    }

    /// `[items | tail]`: the tail itself when there are no items, a plain list when the tail
    /// is `[]`. Nothing is copied: the tail, a list or not, follows the items.
    pub fn cons(items: Vec<Term>, tail: Term) -> Term {
        if items.is_empty() {
            return tail;
        }
        if tail.is_empty_list() {
            return Term::list(items);
        }
        let meta = Meta::of_parts(items.iter(), Some(&tail));
        let node = ListNode { meta, items, tail: Some(tail) };
        Term::List { start: 0, node: Arc::new(node) }
    }

    /// `functor(args)`, or the atom when `args` is empty.
    pub fn structure(functor: Sym, args: Vec<Term>) -> Term {
        Term::compound(functor, Args::from_vec(args))
    }

    /// `functor(args)`, or the atom when `args` is empty.
    pub fn compound(functor: Sym, args: Args) -> Term {
        if args.is_empty() {
            return Term::Atom(functor);
        }
        let meta = formula_meta(functor, &args);
        Term::Struct(Arc::new(Struct { functor, meta, args }))
    }

    /// `term[annots]`, or just `term` when there are none.
    pub fn annotated(term: Term, annots: Vec<Term>) -> Term {
        if annots.is_empty() {
            return term;
        }
        let meta = Meta::of_parts(annots.iter(), Some(&term));
        Term::Annotated(Arc::new(Annotated { meta, term, annots: annots.into() }))
    }

    /// What the term knows of itself ([`Meta`]); for a view into a list, the whole node's
    /// (an upper bound, and `ground` only a lower bound).
    #[inline]
    pub fn meta(&self) -> Meta {
        match self {
            Term::Atom(_) | Term::Int(_) | Term::Float(_) => Meta::SCALAR,
            Term::Str(s) => Meta {
                bytes: NODE_BYTES.saturating_add(s.len().try_into().unwrap_or(u32::MAX)),
                ..Meta::SCALAR
            },
            Term::Var(_) => Meta { ground: false, ..Meta::SCALAR },
            Term::Struct(s) => s.meta,
            Term::List { node, .. } => node.meta,
            Term::Annotated(a) => a.meta,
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

    /// The formula and its annotations (none for a term that is not annotated).
    pub fn split_annots(&self) -> (&Term, &[Term]) {
        match self {
            Term::Annotated(a) => (&a.term, &a.annots),
            other => (other, &[]),
        }
    }

    /// The arguments of a compound term (empty for anything else).
    #[inline]
    pub fn args(&self) -> &[Term] {
        match self {
            Term::Struct(s) => &s.args,
            _ => &[],
        }
    }

    /// The items of a list, across its segments, as far as its tails are lists (empty for
    /// anything else); `open_tail` says where the walk stopped, if not at `[]`.
    pub fn list_items(&self) -> ListItems<'_> {
        match self.as_list() {
            Some(list) => ListItems { segment: list.items(), next: list.tail(), open_tail: None },
            None => ListItems { segment: &[], next: None, open_tail: None },
        }
    }

    /// The term as a list, if it is one.
    #[inline]
    pub fn as_list(&self) -> Option<List<'_>> {
        match self {
            Term::List { start, node } => Some(List { start: *start, node }),
            _ => None,
        }
    }

    /// The items of a proper list (`None` for anything else, a list with an open tail
    /// included).
    pub fn proper_list(&self) -> Option<Vec<Term>> {
        let Term::List { .. } = self else { return None };
        let mut walk = self.list_items();
        let items: Vec<Term> = walk.by_ref().cloned().collect();
        walk.open_tail.is_none().then_some(items)
    }

    /// Whether the term is `[]`.
    pub fn is_empty_list(&self) -> bool {
        self.as_list().is_some_and(|l| l.is_empty_list())
    }

    /// The term's direct children: arguments, list items and tail, the annotated formula
    /// and its annotations.
    pub fn children(&self) -> Children<'_> {
        match self {
            Term::Struct(s) => Children { items: &s.args, last: None },
            Term::List { start, node } => {
                let l = List { start: *start, node };
                Children { items: l.items(), last: l.tail() }
            }
            Term::Annotated(a) => Children { items: &a.annots, last: Some(&a.term) },
            _ => Children { items: &[], last: None },
        }
    }

    /// Whether the term is an atom, a number or a string.
    #[inline]
    pub fn is_constant(&self) -> bool {
        matches!(self, Term::Atom(_) | Term::Int(_) | Term::Float(_) | Term::Str(_))
    }

    /// Whether the term has no variables.
    pub fn is_ground(&self) -> bool {
        let meta = self.meta();
        if meta.ground {
            return true;
        }
        // A view into a list whose earlier items hold a variable may still be ground.
        if !matches!(self, Term::List { start, .. } if *start > 0) {
            return false;
        }
        let mut stack: Pending<&Term> = smallvec::smallvec![self];
        while let Some(t) = stack.pop() {
            match t {
                Term::Var(_) => return false,
                t if t.meta().ground => {}
                t => stack.extend(t.children()),
            }
        }
        true
    }

    /// The same term with every variable index mapped through `f` (ground parts shared).
    pub fn map_vars(&self, f: &mut impl FnMut(u32) -> Term) -> Term {
        rebuild(self, &mut |t| match t {
            Term::Var(v) => Some(f(*v)),
            t if t.meta().ground => Some(t.clone()),
            _ => None,
        })
    }

    /// Interns a syntax term.
    pub fn from_syntax(term: &syntax::Term, symbols: &mut Symbols) -> Term {
        from_syntax_with(term, &mut |name| Some(symbols.intern(name))).expect("interns")
    }

    /// Converts a syntax term without interning: `None` if it names anything this table has
    /// never seen (such a pattern cannot match any belief), so untrusted queries cannot grow
    /// the table.
    pub fn from_syntax_known(term: &syntax::Term, symbols: &Symbols) -> Option<Term> {
        from_syntax_with(term, &mut |name| symbols.get(name))
    }

    /// Back to a syntax term (for crossing to a strategy).
    pub fn to_syntax(&self, symbols: &Symbols) -> syntax::Term {
        to_syntax(self, symbols)
    }

    /// A hash of the term, the same for terms that are `==` (for sets of terms keyed by it:
    /// the order of such a set must decide nothing).
    pub fn fingerprint(&self) -> u64 {
        term_hash(self)
    }

    /// A printable view of this term in AgentSpeak syntax.
    pub fn show<'a>(&'a self, symbols: &'a Symbols) -> Show<'a> {
        Show { term: self, symbols }
    }
}

/// The children of a term, in order.
pub struct Children<'a> {
    items: &'a [Term],
    last: Option<&'a Term>,
}

impl<'a> Iterator for Children<'a> {
    type Item = &'a Term;

    #[inline]
    fn next(&mut self) -> Option<&'a Term> {
        if let Some((first, rest)) = self.items.split_first() {
            self.items = rest;
            return Some(first);
        }
        self.last.take()
    }
}

/// What [`rebuild`] does at one node, in post-order.
enum Build<'a> {
    Visit(&'a Term),
    Struct(Sym, usize),
    List(usize, bool),
    Annotated(usize),
}

/// `term` rebuilt bottom-up with an explicit stack: `leaf` answers for a node it replaces
/// whole (`Some`), and the others are rebuilt from their rebuilt children.
pub(crate) fn rebuild(term: &Term, leaf: &mut impl FnMut(&Term) -> Option<Term>) -> Term {
    let mut todo = vec![Build::Visit(term)];
    let mut done: Vec<Term> = Vec::new();
    while let Some(task) = todo.pop() {
        match task {
            Build::Visit(t) => {
                if let Some(value) = leaf(t) {
                    done.push(value);
                    continue;
                }
                match t {
                    Term::Struct(s) => {
                        todo.push(Build::Struct(s.functor, s.args.len()));
                        todo.extend(s.args.iter().rev().map(Build::Visit));
                    }
                    Term::List { start, node } => {
                        let l = List { start: *start, node };
                        todo.push(Build::List(l.items().len(), l.tail().is_some()));
                        todo.extend(l.tail().map(Build::Visit));
                        todo.extend(l.items().iter().rev().map(Build::Visit));
                    }
                    Term::Annotated(a) => {
                        todo.push(Build::Annotated(a.annots.len()));
                        todo.extend(a.annots.iter().rev().map(Build::Visit));
                        todo.push(Build::Visit(&a.term));
                    }
                    other => done.push(other.clone()),
                }
            }
            Build::Struct(functor, n) => {
                let args: Args = done.drain(done.len() - n..).collect();
                done.push(Term::compound(functor, args));
            }
            Build::List(n, has_tail) => {
                let tail = if has_tail { done.pop() } else { None };
                let items: Vec<Term> = done.drain(done.len() - n..).collect();
                done.push(match tail {
                    Some(tail) => Term::cons(items, tail),
                    None => Term::list(items),
                });
            }
            Build::Annotated(n) => {
                let annots: Vec<Term> = done.drain(done.len() - n..).collect();
                let term = done.pop().expect("the annotated formula");
                done.push(Term::annotated(term, annots));
            }
        }
    }
    done.pop().expect("one term")
}

/// [`Term::from_syntax`] with `intern` naming symbols; `None` when it names none.
fn from_syntax_with(
    term: &syntax::Term,
    intern: &mut impl FnMut(&str) -> Option<Sym>,
) -> Option<Term> {
    enum Task<'a> {
        Visit(&'a syntax::Term),
        Struct(Sym, usize),
        List(usize, bool),
        Annotated(usize),
    }
    let mut todo = vec![Task::Visit(term)];
    let mut done: Vec<Term> = Vec::new();
    while let Some(task) = todo.pop() {
        match task {
            Task::Visit(t) => match t {
                syntax::Term::Atom(a) => done.push(Term::Atom(intern(a)?)),
                syntax::Term::Int(i) => done.push(Term::Int(*i)),
                syntax::Term::Float(x) => done.push(Term::Float(*x)),
                syntax::Term::Str(s) => done.push(Term::string(s.as_str())),
                syntax::Term::Var(v) => done.push(Term::Var(*v)),
                syntax::Term::Compound { functor, args } => {
                    todo.push(Task::Struct(intern(functor)?, args.len()));
                    todo.extend(args.iter().rev().map(Task::Visit));
                }
                syntax::Term::List(items) => {
                    todo.push(Task::List(items.len(), false));
                    todo.extend(items.iter().rev().map(Task::Visit));
                }
                syntax::Term::Cons { items, tail } => {
                    todo.push(Task::List(items.len(), true));
                    todo.push(Task::Visit(tail));
                    todo.extend(items.iter().rev().map(Task::Visit));
                }
                syntax::Term::Annotated { term, annots } => {
                    todo.push(Task::Annotated(annots.len()));
                    todo.extend(annots.iter().rev().map(Task::Visit));
                    todo.push(Task::Visit(term));
                }
            },
            Task::Struct(functor, n) => {
                let args: Args = done.drain(done.len() - n..).collect();
                done.push(Term::compound(functor, args));
            }
            Task::List(n, has_tail) => {
                let tail = if has_tail { done.pop() } else { None };
                let items: Vec<Term> = done.drain(done.len() - n..).collect();
                done.push(match tail {
                    Some(tail) => Term::cons(items, tail),
                    None => Term::list(items),
                });
            }
            Task::Annotated(n) => {
                let annots: Vec<Term> = done.drain(done.len() - n..).collect();
                let term = done.pop().expect("the annotated formula");
                done.push(Term::annotated(term, annots));
            }
        }
    }
    done.pop()
}

/// [`Term::to_syntax`], bottom-up with an explicit stack.
fn to_syntax(term: &Term, symbols: &Symbols) -> syntax::Term {
    enum Task<'a> {
        Visit(&'a Term),
        Compound(Sym, usize),
        List(usize, bool),
        Annotated(usize),
    }
    let mut todo = vec![Task::Visit(term)];
    let mut done: Vec<syntax::Term> = Vec::new();
    while let Some(task) = todo.pop() {
        match task {
            Task::Visit(t) => match t {
                Term::Atom(a) => done.push(syntax::Term::Atom(symbols.name(*a).to_string())),
                Term::Int(i) => done.push(syntax::Term::Int(*i)),
                Term::Float(x) => done.push(syntax::Term::Float(*x)),
                Term::Str(s) => done.push(syntax::Term::Str(s.to_string())),
                Term::Var(v) => done.push(syntax::Term::Var(*v)),
                Term::Struct(s) => {
                    todo.push(Task::Compound(s.functor, s.args.len()));
                    todo.extend(s.args.iter().rev().map(Task::Visit));
                }
                Term::List { .. } => {
                    let mut walk = t.list_items();
                    let items: Vec<&Term> = walk.by_ref().collect();
                    todo.push(Task::List(items.len(), walk.open_tail.is_some()));
                    todo.extend(walk.open_tail.map(Task::Visit));
                    todo.extend(items.into_iter().rev().map(Task::Visit));
                }
                Term::Annotated(a) => {
                    todo.push(Task::Annotated(a.annots.len()));
                    todo.extend(a.annots.iter().rev().map(Task::Visit));
                    todo.push(Task::Visit(&a.term));
                }
            },
            Task::Compound(functor, n) => {
                let args = done.split_off(done.len() - n);
                done.push(syntax::Term::Compound {
                    functor: symbols.name(functor).to_string(),
                    args,
                });
            }
            Task::List(n, has_tail) => {
                let tail = if has_tail { done.pop() } else { None };
                let items = done.split_off(done.len() - n);
                done.push(match tail {
                    Some(tail) if items.is_empty() => tail,
                    Some(tail) => syntax::Term::Cons { items, tail: Box::new(tail) },
                    None => syntax::Term::List(items),
                });
            }
            Task::Annotated(n) => {
                let annots = done.split_off(done.len() - n);
                let term = done.pop().expect("the annotated formula");
                done.push(syntax::Term::Annotated { term: Box::new(term), annots });
            }
        }
    }
    done.pop().expect("one term")
}

/// The explicit stack of a walk over a term: inline for the usual term, whose walk never has
/// more than a few dozen nodes pending, so that comparing or hashing one allocates nothing.
pub(crate) type Pending<T> = smallvec::SmallVec<[T; 24]>;

impl PartialEq for Term {
    /// Structural equality (`1` and `1.0` differ; lists compare item by item, however their
    /// segments are cut), with an explicit stack that only compound arguments go on.
    fn eq(&self, other: &Term) -> bool {
        let mut stack: Pending<(&Term, &Term)> = Pending::new();
        let (mut a, mut b) = (self, other);
        loop {
            match (a, b) {
                (Term::Struct(x), Term::Struct(y)) => {
                    if !Arc::ptr_eq(x, y) {
                        if x.functor != y.functor || x.args.len() != y.args.len() {
                            return false;
                        }
                        if !pairs_eq(x.args.iter().zip(y.args.iter()), &mut stack) {
                            return false;
                        }
                    }
                }
                (Term::List { .. }, Term::List { .. }) => {
                    let (x, y) = (a.as_list().expect("a list"), b.as_list().expect("a list"));
                    if !x.same_view(&y) {
                        let (mut xs, mut ys) = (a.list_items(), b.list_items());
                        loop {
                            match (xs.next(), ys.next()) {
                                (Some(p), Some(q)) => stack.push((p, q)),
                                (None, None) => break,
                                _ => return false,
                            }
                        }
                        match (xs.open_tail, ys.open_tail) {
                            (None, None) => {}
                            (Some(p), Some(q)) => stack.push((p, q)),
                            _ => return false,
                        }
                    }
                }
                (Term::Annotated(x), Term::Annotated(y)) => {
                    if x.annots.len() != y.annots.len() {
                        return false;
                    }
                    stack.push((&x.term, &y.term));
                    stack.extend(x.annots.iter().zip(y.annots.iter()));
                }
                (a, b) => {
                    if scalar_eq(a, b) != Some(true) {
                        return false;
                    }
                }
            }
            match stack.pop() {
                Some((x, y)) => (a, b) = (x, y),
                None => return true,
            }
        }
    }
}

/// Compares the scalar pairs of `pairs` at once and leaves the compound ones on `stack`;
/// false as soon as a pair differs.
#[inline]
fn pairs_eq<'a>(
    pairs: impl Iterator<Item = (&'a Term, &'a Term)>,
    stack: &mut Pending<(&'a Term, &'a Term)>,
) -> bool {
    for (x, y) in pairs {
        match scalar_eq(x, y) {
            Some(true) => {}
            Some(false) => return false,
            None => stack.push((x, y)),
        }
    }
    true
}

/// `a == b` when either is a scalar (an atom, number, string or variable); `None` when both
/// are compound.
#[inline(always)]
fn scalar_eq(a: &Term, b: &Term) -> Option<bool> {
    Some(match (a, b) {
        (Term::Atom(x), Term::Atom(y)) => x == y,
        (Term::Int(x), Term::Int(y)) => x == y,
        (Term::Float(x), Term::Float(y)) => x == y,
        (Term::Str(x), Term::Str(y)) => x == y,
        (Term::Var(x), Term::Var(y)) => x == y,
        (Term::Struct(_) | Term::List { .. } | Term::Annotated(_), _)
            if matches!(b, Term::Struct(_) | Term::List { .. } | Term::Annotated(_)) =>
        {
            return None;
        }
        _ => false,
    })
}

/// A hash of a term, consistent with `==`, with an explicit stack.
pub(crate) fn term_hash(term: &Term) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    let mut stack: Pending<&Term> = smallvec::smallvec![term];
    while let Some(t) = stack.pop() {
        match t {
            Term::Atom(a) => {
                h.write_u8(0);
                a.hash(&mut h);
            }
            Term::Int(i) => {
                h.write_u8(1);
                i.hash(&mut h);
            }
            Term::Float(f) => {
                h.write_u8(2);
                number_bits(*f).hash(&mut h);
            }
            Term::Str(s) => {
                h.write_u8(3);
                s.hash(&mut h);
            }
            Term::Var(v) => {
                h.write_u8(4);
                v.hash(&mut h);
            }
            Term::Struct(s) => {
                h.write_u8(5);
                s.functor.hash(&mut h);
                h.write_usize(s.args.len());
                stack.extend(s.args.iter().rev());
            }
            Term::List { .. } => {
                h.write_u8(6);
                let mut walk = t.list_items();
                let items: Vec<&Term> = walk.by_ref().collect();
                h.write_usize(items.len());
                stack.extend(walk.open_tail);
                stack.extend(items.into_iter().rev());
            }
            Term::Annotated(a) => {
                h.write_u8(7);
                h.write_usize(a.annots.len());
                stack.extend(a.annots.iter().rev());
                stack.push(&a.term);
            }
        }
    }
    h.finish()
}

/// Moves the compound children that only `args` hold into `stack`, for a drop that does not
/// recurse (the children left behind are scalars, or shared, and drop without recursing).
fn take_owned_children(args: &mut [Term], stack: &mut Vec<Term>) {
    for arg in args {
        let owned = match arg {
            Term::Struct(s) => Arc::strong_count(s) == 1,
            Term::List { node, .. } => {
                Arc::strong_count(node) == 1 && !Arc::ptr_eq(node, &EMPTY_LIST)
            }
            Term::Annotated(a) => Arc::strong_count(a) == 1,
            _ => false,
        };
        if owned {
            stack.push(std::mem::replace(arg, Term::Int(0)));
        }
    }
}

/// Drops a term whose children were moved out to `stack`, and theirs, without recursing.
fn drop_iteratively(mut stack: Vec<Term>) {
    while let Some(term) = stack.pop() {
        match term {
            Term::Struct(s) => {
                if let Some(mut inner) = Arc::into_inner(s) {
                    take_owned_children(&mut inner.args, &mut stack);
                }
            }
            Term::List { node, .. } => {
                if let Some(mut inner) = Arc::into_inner(node) {
                    take_owned_children(&mut inner.items, &mut stack);
                    if let Some(tail) = inner.tail.as_mut() {
                        take_owned_children(std::slice::from_mut(tail), &mut stack);
                    }
                }
            }
            Term::Annotated(a) => {
                if let Some(mut inner) = Arc::into_inner(a) {
                    take_owned_children(&mut inner.annots, &mut stack);
                    take_owned_children(std::slice::from_mut(&mut inner.term), &mut stack);
                }
            }
            _ => {}
        }
    }
}

impl Drop for Struct {
    fn drop(&mut self) {
        // The usual formula holds scalars only: nothing to do.
        if self.meta.depth <= 2 {
            return;
        }
        let mut stack = Vec::new();
        take_owned_children(&mut self.args, &mut stack);
        drop_iteratively(stack);
    }
}

impl Drop for ListNode {
    fn drop(&mut self) {
        if self.meta.depth <= 2 && self.tail.is_none() {
            return;
        }
        let mut stack = Vec::new();
        take_owned_children(&mut self.items, &mut stack);
        if let Some(tail) = self.tail.as_mut() {
            take_owned_children(std::slice::from_mut(tail), &mut stack);
        }
        drop_iteratively(stack);
    }
}

impl Drop for Annotated {
    fn drop(&mut self) {
        let mut stack = Vec::new();
        take_owned_children(&mut self.annots, &mut stack);
        take_owned_children(std::slice::from_mut(&mut self.term), &mut stack);
        drop_iteratively(stack);
    }
}

/// Display adapter returned by [`Term::show`].
pub struct Show<'a> {
    term: &'a Term,
    symbols: &'a Symbols,
}

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        write_term(&mut out, self.term, self.symbols);
        f.write_str(&out)
    }
}

/// Binary operators written infix.
const INFIX: &[&str] = &[
    "+", "-", "*", "/", "div", "mod", "**", "<", "<=", ">", ">=", "==", "\\==", "=", "=..", "&",
    "|",
];

/// Words the parser reads as operators or statements, so atoms spelt so are quoted.
const KEYWORDS: &[&str] = &["not", "div", "mod", "if", "elif", "else", "while", "for"];

fn is_plain_atom(name: &str) -> bool {
    if KEYWORDS.contains(&name) {
        return false;
    }
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn write_quoted(out: &mut String, s: &str, quote: char) {
    out.push(quote);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c == quote => {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out.push(quote);
}

/// Whether an atom spelt `name` prints without quotes.
pub(crate) fn prints_plain(name: &str) -> bool {
    let negated = name.strip_prefix(profeta_syntax::STRONG_NEGATION).is_some_and(is_plain_atom);
    is_plain_atom(name) || negated
}

/// Appends the atom `sym`, quoted unless its name (checked once, when interned) is plain.
fn write_symbol(out: &mut String, sym: Sym, symbols: &Symbols) {
    let name = symbols.name(sym);
    if symbols.prints_plain(sym) {
        out.push_str(name);
    } else {
        write_quoted(out, name, '\'');
    }
}

/// Appends `i` in decimal, without the formatting machinery (traces print many numbers).
/// `x` as Java's `Double.toString` writes it, which is how Jason shows a number: plain from
/// 10^-3 up to 10^7 (with at least one digit after the point), `d.dddE±n` outside, and
/// `Infinity`, `-Infinity`, `NaN`. The digits are the shortest that read back to `x` (JDK 17,
/// which Jason 3.2.2 runs on, can give one more for a few subnormal numbers).
fn write_double(out: &mut String, x: f64) {
    if x.is_nan() {
        return out.push_str("NaN");
    }
    if x.is_infinite() {
        return out.push_str(if x > 0.0 { "Infinity" } else { "-Infinity" });
    }
    if x.is_sign_negative() {
        out.push('-');
    }
    if x == 0.0 {
        return out.push_str("0.0");
    }
    let scientific = format!("{:e}", x.abs());
    let (mantissa, exponent) = scientific.split_once('e').expect("`{:e}` writes an exponent");
    let exponent: i32 = exponent.parse().expect("a decimal exponent");
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    match exponent {
        0..7 => {
            let whole = exponent as usize + 1;
            if digits.len() <= whole {
                out.push_str(&digits);
                (digits.len()..whole).for_each(|_| out.push('0'));
                out.push_str(".0");
            } else {
                out.push_str(&digits[..whole]);
                out.push('.');
                out.push_str(&digits[whole..]);
            }
        }
        -3..0 => {
            out.push_str("0.");
            (1..-exponent).for_each(|_| out.push('0'));
            out.push_str(&digits);
        }
        _ => {
            out.push_str(&digits[..1]);
            out.push('.');
            out.push_str(if digits.len() > 1 { &digits[1..] } else { "0" });
            out.push('E');
            write_int(out, i64::from(exponent));
        }
    }
}

fn write_int(out: &mut String, i: i64) {
    let mut digits = [0u8; 20];
    let mut at = digits.len();
    let mut n = i.unsigned_abs();
    loop {
        at -= 1;
        digits[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    if i < 0 {
        out.push('-');
    }
    out.push_str(std::str::from_utf8(&digits[at..]).expect("ASCII digits"));
}

/// Whether `name` as a functor prints as `name(args)`: not an operator, a negation or a
/// trigger in braces.
fn plain_functor(name: &str, arity: usize) -> bool {
    match arity {
        1 => name != "-" && name != "not" && syntax::trigger_functor(name).is_none(),
        2 => !INFIX.contains(&name),
        _ => true,
    }
}

/// Appends the formula `functor(args)` as [`write_term`] prints it, without building it.
pub(crate) fn write_formula(out: &mut String, functor: Sym, args: &[Term], symbols: &Symbols) {
    let name = symbols.name(functor);
    if args.is_empty() {
        return write_symbol(out, functor, symbols);
    }
    if !plain_functor(name, args.len()) {
        return write_term(out, &Term::compound(functor, args.iter().cloned().collect()), symbols);
    }
    write_symbol(out, functor, symbols);
    out.push('(');
    for (i, arg) in args.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        write_term(out, arg, symbols);
    }
    out.push(')');
}

/// Appends `term` in AgentSpeak syntax, as `profeta_syntax` prints it (Jason's style), with
/// an explicit stack.
pub fn write_term(out: &mut String, term: &Term, symbols: &Symbols) {
    use std::fmt::Write;
    enum Task<'a> {
        Term(&'a Term),
        Text(&'static str),
        Owned(String),
    }
    // Constants, the arguments of most formulas a trace shows, need no stack.
    match term {
        Term::Atom(a) => return write_symbol(out, *a, symbols),
        Term::Int(i) => return write_int(out, *i),
        _ => {}
    }
    let mut todo: smallvec::SmallVec<[Task<'_>; 16]> = smallvec::smallvec![Task::Term(term)];
    while let Some(task) = todo.pop() {
        let t = match task {
            Task::Text(s) => {
                out.push_str(s);
                continue;
            }
            Task::Owned(s) => {
                out.push_str(&s);
                continue;
            }
            Task::Term(t) => t,
        };
        match t {
            Term::Atom(a) => write_symbol(out, *a, symbols),
            Term::Int(i) => write_int(out, *i),
            Term::Float(x) => write_double(out, *x),
            Term::Str(s) => write_quoted(out, s, '"'),
            Term::Var(v) => {
                let _ = write!(out, "_{v}");
            }
            Term::Struct(s) => {
                let name = symbols.name(s.functor);
                let args = &s.args[..];
                // As Jason shows expressions: each in parentheses, symbolic arithmetic without
                // spaces (`(X+1)`), word operators and relations with them (`(X div 2)`,
                // `(1 < 2)`), `(-X)`, `not (X)`.
                if args.len() == 2 && INFIX.contains(&name) {
                    todo.push(Task::Text(")"));
                    todo.push(Task::Term(&args[1]));
                    match name {
                        "+" | "-" | "*" | "/" | "**" => todo.push(Task::Owned(name.to_string())),
                        _ => todo.push(Task::Owned(format!(" {name} "))),
                    }
                    todo.push(Task::Term(&args[0]));
                    todo.push(Task::Text("("));
                } else if args.len() == 1 && name == "-" {
                    todo.push(Task::Text(")"));
                    todo.push(Task::Term(&args[0]));
                    todo.push(Task::Text("(-"));
                } else if args.len() == 1 && name == "not" {
                    todo.push(Task::Text(")"));
                    todo.push(Task::Term(&args[0]));
                    todo.push(Task::Text("not ("));
                } else if args.len() == 1 && syntax::trigger_functor(name).is_some() {
                    // `{+!g}`: the functor is the prefix in braces.
                    todo.push(Task::Text("}"));
                    todo.push(Task::Term(&args[0]));
                    todo.push(Task::Owned(name[..name.len() - 1].to_string()));
                } else {
                    todo.push(Task::Text(")"));
                    for (i, arg) in args.iter().enumerate().rev() {
                        todo.push(Task::Term(arg));
                        if i > 0 {
                            todo.push(Task::Text(","));
                        }
                    }
                    todo.push(Task::Text("("));
                    write_symbol(out, s.functor, symbols);
                }
            }
            Term::List { .. } => {
                let mut walk = t.list_items();
                let items: Vec<&Term> = walk.by_ref().collect();
                todo.push(Task::Text("]"));
                if let Some(tail) = walk.open_tail {
                    todo.push(Task::Term(tail));
                    todo.push(Task::Text("|"));
                }
                for (i, item) in items.iter().enumerate().rev() {
                    todo.push(Task::Term(item));
                    if i > 0 {
                        todo.push(Task::Text(","));
                    }
                }
                todo.push(Task::Text("["));
            }
            Term::Annotated(a) => {
                todo.push(Task::Text("]"));
                for (i, annot) in a.annots.iter().enumerate().rev() {
                    todo.push(Task::Term(annot));
                    if i > 0 {
                        todo.push(Task::Text(","));
                    }
                }
                todo.push(Task::Text("["));
                todo.push(Task::Term(&a.term));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Terms are copied into every cell, argument and event: two words each.
    #[test]
    fn a_term_is_two_words() {
        assert_eq!(std::mem::size_of::<Term>(), 16);
        assert_eq!(std::mem::size_of::<Option<Term>>(), 16);
    }

    /// Small integers as first arguments spread over a hash table's buckets, as the plan
    /// index needs: their `f64` bits alone would all share the low bits.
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

    fn ints(items: &[i64]) -> Vec<Term> {
        items.iter().map(|i| Term::Int(*i)).collect()
    }

    /// A list is equal, hashed and printed the same however its segments are cut.
    #[test]
    fn lists_are_one_sequence_across_segments_and_views() {
        let symbols = Symbols::default();
        let whole = Term::list(ints(&[1, 2, 3]));
        let cut = Term::cons(ints(&[1]), Term::list(ints(&[2, 3])));
        assert_eq!(whole, cut);
        assert_eq!(term_hash(&whole), term_hash(&cut));
        let view = whole.as_list().expect("a list");
        let (first, rest) = view.split_first().expect("an item");
        assert_eq!(first, &Term::Int(1));
        assert_eq!(rest, Term::list(ints(&[2, 3])));
        assert_eq!(rest.show(&symbols).to_string(), "[2,3]");
        let open = Term::cons(ints(&[1, 2]), Term::Var(7));
        assert_eq!(open.show(&symbols).to_string(), "[1,2|_7]");
        assert!(!open.is_ground() && whole.is_ground());
        assert_ne!(open, whole);
        let empty = Term::cons(Vec::new(), Term::empty_list());
        assert!(empty.is_empty_list());
        assert_eq!(empty.show(&symbols).to_string(), "[]");
    }

    /// Meta is what a walk would count.
    #[test]
    fn meta_counts_nodes_depth_and_groundness() {
        let mut symbols = Symbols::default();
        let f = symbols.intern("f");
        let inner = Term::structure(f, vec![Term::Int(1), Term::Var(0)]);
        let outer = Term::structure(f, vec![inner.clone(), Term::string("abc")]);
        let meta = outer.meta();
        assert_eq!((meta.nodes, meta.depth, meta.ground, meta.arith), (5, 3, false, false));
        let sum = Term::structure(crate::symbol::op::ADD, vec![Term::Int(1), Term::Int(2)]);
        assert!(Term::structure(f, vec![sum]).meta().arith);
        assert_eq!(meta.bytes, 5 * NODE_BYTES + 3);
    }

    /// A term a million levels deep drops, compares and prints without a stack overflow.
    #[test]
    fn deep_terms_drop_compare_and_print_without_recursing() {
        let mut symbols = Symbols::default();
        let f = symbols.intern("f");
        let deep = |n: usize| {
            let mut t = Term::Int(0);
            for _ in 0..n {
                t = Term::structure(f, vec![t]);
            }
            t
        };
        let (a, b) = (deep(1_000_000), deep(1_000_000));
        assert!(a == b);
        assert_eq!(term_hash(&a), term_hash(&b));
        let mut out = String::new();
        write_term(&mut out, &a, &symbols);
        assert_eq!(out.len(), 1_000_000 * 3 + 1);
        let mut list = Term::empty_list();
        for i in 0..1_000_000 {
            list = Term::cons(vec![Term::Int(i)], list);
        }
        assert_eq!(list.list_items().count(), 1_000_000);
        drop((a, b, list));
    }

    /// Conversion to and from the syntax keeps the term.
    #[test]
    fn syntax_round_trip() {
        let mut symbols = Symbols::default();
        let text = "f(a, [1, 2 | T], \"s\", 1.5, b[source(self)])";
        let parsed = profeta_syntax::parse_term(text).expect("parses");
        let term = Term::from_syntax(&parsed.term, &mut symbols);
        assert_eq!(term.to_syntax(&symbols), parsed.term);
        assert_eq!(term.show(&symbols).to_string(), parsed.term.to_string());
    }
}
