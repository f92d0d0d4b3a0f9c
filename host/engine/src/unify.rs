//! Unification, instantiation, arithmetic and the order of terms, over cells.
//!
//! Variables live in cells: `cells[i]` is the value of variable `i`, if bound. A term is read
//! at a *base*: inside it, `Var(v)` is cell `base + v`. Values stored in cells are absolute
//! (base 0); a compiled pattern is read at its frame's base. So one routine unifies a plan's
//! trigger with an event, a context's pattern with a belief, and two runtime values.
//!
//! Every walk here uses an explicit stack and reports the nodes it visits to a work meter,
//! so that a term's depth is never the host's stack depth and a strategy pays for the work
//! its terms cause.

use std::cmp::Ordering;
use std::sync::Arc;

use crate::symbol::{Sym, Symbols, op};
use crate::term::{Args, List, Term, rebuild};

/// Variable cells: `bindings[i]` is the value of `Term::Var(i)`, if bound.
pub type Bindings = Vec<Option<Term>>;

/// A meter of the engine's work, in units of a node visited, built or compared, with the
/// limit past which every walk here gives up at once, and the most nodes a term built may
/// have. A walk that gives up returns an answer of no meaning (`false`, a term left as it
/// was); whoever called it checks [`Work::spent`] before acting on that answer, and faults.
/// So a term whose bindings share parts (`X2 = f(X1, X1)`, `X3 = f(X2, X2)`, ...),
/// exponential to walk and to build, costs a strategy its cycle's budget, not the host its
/// time and memory.
#[derive(Clone, Copy, Debug)]
pub struct Work {
    used: u64,
    limit: u64,
    /// The most nodes in one term built.
    term_nodes: u32,
    /// The nodes of a term built past `term_nodes` (0: none was).
    oversized: u32,
}

impl Work {
    /// A meter that allows `limit` units, and terms of any size.
    pub const fn new(limit: u64) -> Work {
        Work { used: 0, limit, term_nodes: u32::MAX, oversized: 0 }
    }

    /// This meter, building no term of more than `nodes` nodes.
    pub const fn with_term_nodes(mut self, nodes: u32) -> Work {
        self.term_nodes = nodes;
        self
    }

    /// A meter with no limit, for work whose size is already bounded.
    pub const fn unlimited() -> Work {
        Work::new(u64::MAX)
    }

    /// Counts `n` units.
    #[inline(always)]
    pub fn add(&mut self, n: u64) {
        self.used = self.used.saturating_add(n);
    }

    /// Whether a walk gave up: the work done is past the limit, or a term built grew past its
    /// size.
    #[inline(always)]
    pub fn spent(&self) -> bool {
        self.used > self.limit || self.oversized > 0
    }

    /// The nodes of a term built past the size allowed, if one was (rather than the work
    /// going past its limit).
    pub fn oversized(&self) -> Option<u32> {
        (self.oversized > 0).then_some(self.oversized)
    }

    /// The most nodes a term built may have.
    pub fn term_nodes(&self) -> u32 {
        self.term_nodes
    }

    /// Whether `term`, just built, is within the size allowed; if not, notes that it is not.
    #[inline(always)]
    fn fits(&mut self, term: &Term) -> bool {
        if term.meta().nodes > self.term_nodes {
            self.oversized = term.meta().nodes;
        }
        self.oversized == 0
    }

    /// The units counted.
    pub fn used(&self) -> u64 {
        self.used
    }

    /// Starts counting again from zero.
    pub fn reset(&mut self) {
        self.used = 0;
        self.oversized = 0;
    }
}

/// Annotation patterns nested deeper than this inside annotations do not match: the search
/// for each annotation's partner is the one recursion here, and it stays shallow.
const ANNOTATION_NESTING: u32 = 32;

/// Follows variable bindings at the top of `term` (read at `base`) until reaching a
/// non-variable or an unbound variable: the term found, and the base to read it at.
#[inline(always)]
pub(crate) fn deref_at<'a>(
    mut term: &'a Term,
    mut base: u32,
    cells: &'a [Option<Term>],
) -> (&'a Term, u32) {
    while let Term::Var(v) = term {
        match cells.get((base + v) as usize) {
            Some(Some(value)) => {
                term = value;
                base = 0;
            }
            _ => break,
        }
    }
    (term, base)
}

/// Follows variable bindings at the top of `term`, whose variables are `env`'s cells.
pub fn deref<'a>(term: &'a Term, env: &'a Bindings) -> &'a Term {
    deref_at(term, 0, env).0
}

/// `term` read at `base`, as a value: its variables renumbered to the cells they stand for
/// (ground parts shared).
#[inline]
pub(crate) fn materialize(term: &Term, base: u32) -> Term {
    if base == 0 || term.meta().ground {
        return term.clone();
    }
    if let Term::Var(v) = term {
        return Term::Var(base + v);
    }
    term.map_vars(&mut |v| Term::Var(base + v))
}

/// Binds cell `cell` to `value`, recording it on `trail`.
#[inline(always)]
fn bind(cell: u32, value: Term, cells: &mut Bindings, trail: &mut Vec<u32>) {
    let slot = cell as usize;
    if slot >= cells.len() {
        cells.resize(slot + 1, None);
    }
    cells[slot] = Some(value);
    trail.push(cell);
}

/// Unbinds everything bound since the trail had length `mark`.
#[inline]
pub fn undo(env: &mut Bindings, trail: &mut Vec<u32>, mark: usize) {
    for var in trail.drain(mark..) {
        if let Some(cell) = env.get_mut(var as usize) {
            *cell = None;
        }
    }
}

/// Unifies `a` and `b`, whose variables are both `env`'s cells, recording every new binding
/// in `trail` so that a caller can [`undo`] a failed attempt.
#[inline]
pub fn unify(a: &Term, b: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
    unify_at(a, 0, b, 0, env, trail, &mut Work::unlimited())
}

/// The pairs of terms left to unify, each with its base: inline while there are few.
type PairStack = smallvec::SmallVec<[(Term, u32, Term, u32); 6]>;

/// What one pair of terms asks for, once both are dereferenced.
enum Pair {
    Same,
    Differ,
    Bind(u32, Term),
    Children,
}

/// Unifies `a` read at `ab` with `b` read at `bb`. Every binding goes on `trail`; `work`
/// counts the nodes visited. On failure, some bindings may have been made: the caller undoes
/// them from its mark.
pub(crate) fn unify_at(
    a: &Term,
    ab: u32,
    b: &Term,
    bb: u32,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
) -> bool {
    unify_nested(a, ab, b, bb, cells, trail, work, 0)
}

/// [`unify_at`] inside `nesting` annotated patterns.
#[allow(clippy::too_many_arguments)]
fn unify_nested(
    a: &Term,
    ab: u32,
    b: &Term,
    bb: u32,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
    nesting: u32,
) -> bool {
    // Two formulas with the same functor, the usual call (a trigger and an event, a pattern
    // and a belief): their arguments are walked without putting the pair on the stack.
    if let (Term::Struct(s), Term::Struct(t)) = (a, b) {
        if s.functor != t.functor || s.args().len() != t.args().len() {
            return false;
        }
        let mut stack = PairStack::new();
        for (x, y) in s.args().iter().zip(t.args()) {
            if !unify_pair(x, ab, y, bb, cells, trail, work, &mut stack, nesting) {
                return false;
            }
        }
        return stack.is_empty() || unify_stack(stack, cells, trail, work, nesting);
    }
    let mut stack = PairStack::new();
    unify_pair(a, ab, b, bb, cells, trail, work, &mut stack, nesting)
        && (stack.is_empty() || unify_stack(stack, cells, trail, work, nesting))
}

/// The pairs left on `stack`, until none is left or one fails.
fn unify_stack(
    mut stack: PairStack,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
    nesting: u32,
) -> bool {
    while let Some((x, xb, y, yb)) = stack.pop() {
        if !unify_pair(&x, xb, &y, yb, cells, trail, work, &mut stack, nesting) {
            return false;
        }
    }
    true
}

/// One pair: decided here when it can be (constants, variables), else its children go on
/// `stack`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn unify_pair(
    a: &Term,
    ab: u32,
    b: &Term,
    bb: u32,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
    stack: &mut PairStack,
    nesting: u32,
) -> bool {
    work.add(1);
    if work.spent() {
        return false;
    }
    let pair = {
        let (da, dab) = deref_at(a, ab, cells);
        let (db, dbb) = deref_at(b, bb, cells);
        match (da, db) {
            (Term::Var(x), Term::Var(y)) => {
                let (x, y) = (dab + x, dbb + y);
                match x.cmp(&y) {
                    Ordering::Equal => Pair::Same,
                    // The younger cell points to the older, so that an older cell never
                    // holds a younger one's variable.
                    Ordering::Greater => Pair::Bind(x, Term::Var(y)),
                    Ordering::Less => Pair::Bind(y, Term::Var(x)),
                }
            }
            (Term::Var(x), _) => Pair::Bind(dab + x, materialize(db, dbb)),
            (_, Term::Var(y)) => Pair::Bind(dbb + y, materialize(da, dab)),
            (Term::Int(x), Term::Int(y)) => same(x == y),
            (Term::Atom(x), Term::Atom(y)) => same(x == y),
            (Term::Struct(s), Term::Struct(t)) => {
                if s.functor != t.functor || s.args().len() != t.args().len() {
                    Pair::Differ
                } else if Arc::ptr_eq(s, t) && dab == dbb {
                    Pair::Same
                } else {
                    for (x, y) in s.args().iter().zip(t.args()).rev() {
                        stack.push((x.clone(), dab, y.clone(), dbb));
                    }
                    Pair::Children
                }
            }
            (Term::List { .. }, Term::List { .. }) => {
                let (x, y) = (da.as_list().expect("a list"), db.as_list().expect("a list"));
                if unify_lists(x, dab, y, dbb, stack) { Pair::Children } else { Pair::Differ }
            }
            (Term::Annotated(x), _) => {
                let (term, annots) = db.split_annots();
                let (term, annots, x) = (term.clone(), annots.to_vec(), x.clone());
                // The formula first, then each annotation the pattern asks for among the
                // other's (the first that unifies).
                if nesting >= ANNOTATION_NESTING
                    || !unify_nested(&x.term, dab, &term, dbb, cells, trail, work, nesting + 1)
                {
                    return false;
                }
                let nested = nesting + 1;
                return unify_annots_at(&x.annots, dab, &annots, dbb, cells, trail, work, nested);
            }
            (_, Term::Annotated(y)) => {
                stack.push((da.clone(), dab, y.term.clone(), dbb));
                Pair::Children
            }
            _ => same(same_constant(da, db)),
        }
    };
    match pair {
        Pair::Same | Pair::Children => true,
        Pair::Differ => false,
        // The occurs check: `X = f(X)` has no finite solution, and every later walk of `X`
        // would go on forever. Only the parts of a value that are not ground are looked at.
        Pair::Bind(cell, value) if !value.meta().ground && !matches!(value, Term::Var(_)) => {
            if occurs_at(cell, &value, 0, cells, work) {
                return false;
            }
            bind(cell, value, cells, trail);
            true
        }
        Pair::Bind(cell, value) => {
            bind(cell, value, cells, trail);
            true
        }
    }
}

fn same(equal: bool) -> Pair {
    if equal { Pair::Same } else { Pair::Differ }
}

/// Two lists, item by item while both have items, then what remains of one with the other's
/// tail: the pairs pushed, or false when their lengths cannot agree.
fn unify_lists(x: List<'_>, xb: u32, y: List<'_>, yb: u32, stack: &mut PairStack) -> bool {
    let (xs, ys) = (x.items(), y.items());
    // A list whose first segment has no items is `[]` (views past their node's items are
    // its tail instead).
    if xs.is_empty() || ys.is_empty() {
        return xs.is_empty() && ys.is_empty();
    }
    let n = xs.len().min(ys.len());
    // What follows the common part of each side: the rest of its items, or its tail.
    let rest = |list: List<'_>, items: &[Term]| -> Option<Term> {
        if items.len() > n { Some(list.rest_after(n)) } else { list.tail().cloned() }
    };
    match (rest(x, xs), rest(y, ys)) {
        (None, None) => {}
        (Some(p), Some(q)) => stack.push((p, xb, q, yb)),
        // One ended (`[]`) where the other goes on.
        (Some(p), None) => stack.push((p, xb, Term::empty_list(), 0)),
        (None, Some(q)) => stack.push((Term::empty_list(), 0, q, yb)),
    }
    for (p, q) in xs[..n].iter().zip(&ys[..n]).rev() {
        stack.push((p.clone(), xb, q.clone(), yb));
    }
    true
}

/// Whether every annotation in `wanted` (read at `wb`) unifies with one in `held` (read at
/// `hb`), the first that does, in order, binding variables as it goes.
#[allow(clippy::too_many_arguments)]
pub(crate) fn unify_annots_at(
    wanted: &[Term],
    wb: u32,
    held: &[Term],
    hb: u32,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
    nesting: u32,
) -> bool {
    if nesting > ANNOTATION_NESTING {
        return false;
    }
    wanted.iter().all(|w| {
        held.iter().any(|h| {
            let mark = trail.len();
            let ok = unify_nested(w, wb, h, hb, cells, trail, work, nesting);
            if !ok {
                undo(cells, trail, mark);
            }
            ok
        })
    })
}

/// Whether every annotation in `wanted` unifies with one in `held` (the first that does, in
/// order), binding variables as it goes; both in `env`.
#[inline]
pub fn unify_annots(
    wanted: &[Term],
    held: &[Term],
    env: &mut Bindings,
    trail: &mut Vec<u32>,
) -> bool {
    wanted.is_empty() || unify_annots_at(wanted, 0, held, 0, env, trail, &mut Work::unlimited(), 0)
}

/// Adds `n` unbound cells after the last.
#[inline(always)]
pub(crate) fn grow(cells: &mut Bindings, n: u32) {
    cells.extend((0..n).map(|_| None));
}

/// Unifies `pattern`, a formula read at `base`, with `ground`, a formula with no variables
/// (a belief's): what [`unify_at`] decides, argument by argument, without its stack for the
/// usual arguments (a constant, a variable); a compound argument is left to `unify_at`.
#[inline]
pub(crate) fn match_ground(
    pattern: &Term,
    base: u32,
    ground: &Term,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    work: &mut Work,
) -> bool {
    let (Term::Struct(s), Term::Struct(t)) = (pattern, ground) else {
        return unify_at(pattern, base, ground, 0, cells, trail, work);
    };
    if s.functor != t.functor || s.args().len() != t.args().len() {
        return false;
    }
    for (x, y) in s.args().iter().zip(t.args()) {
        work.add(1);
        if work.spent() {
            return false;
        }
        let same = match x {
            Term::Var(v) => {
                let cell = base + v;
                match cells.get(cell as usize) {
                    Some(None) => {
                        cells[cell as usize] = Some(y.clone());
                        trail.push(cell);
                        true
                    }
                    Some(Some(value)) if value.is_constant() && y.is_constant() => {
                        same_constant(value, y)
                    }
                    _ => unify_at(x, base, y, 0, cells, trail, work),
                }
            }
            x if x.is_constant() && y.is_constant() => same_constant(x, y),
            _ => unify_at(x, base, y, 0, cells, trail, work),
        };
        if !same {
            return false;
        }
    }
    true
}

/// Equality of constants; numbers compare by value (`1 == 1.0`), as in Jason.
#[inline]
fn same_constant(a: &Term, b: &Term) -> bool {
    match (a, b) {
        (Term::Atom(x), Term::Atom(y)) => x == y,
        (Term::Str(x), Term::Str(y)) => x == y,
        (Term::Int(x), Term::Int(y)) => x == y,
        _ => match (number(a), number(b)) {
            (Some(x), Some(y)) => x == y,
            _ => false,
        },
    }
}

pub(crate) fn number(t: &Term) -> Option<f64> {
    match t {
        Term::Int(i) => Some(*i as f64),
        Term::Float(x) => Some(*x),
        _ => None,
    }
}

/// `term` with every bound variable replaced by its value and every arithmetic expression over
/// numbers evaluated (`N + 1` with `N = 2` gives `3`). Unbound variables stay.
pub fn instantiate(term: &Term, env: &Bindings) -> Term {
    instantiate_at(term, 0, env, &mut Work::unlimited())
}

/// [`instantiate`] for `term` read at `base`: unbound variables become the cells they stand
/// for. Parts with nothing to substitute or evaluate are shared; `work` counts the nodes
/// rebuilt. Past the work limit it gives up and returns a part of `term` as it is.
pub(crate) fn instantiate_at(term: &Term, base: u32, cells: &Bindings, work: &mut Work) -> Term {
    match term {
        Term::Var(_) => {
            let (value, at) = deref_at(term, base, cells);
            match value {
                Term::Var(v) => Term::Var(at + v),
                value if value.meta().ground && !value.meta().arith => value.clone(),
                value => instantiate_deep(value, at, cells, work),
            }
        }
        t if t.meta().ground && !t.meta().arith => t.clone(),
        Term::Struct(s) if s.args().len() <= 2 && op::is_arithmetic(s.functor) => {
            // `I + 1`: evaluated from its operands, nothing built when they are numbers.
            work.add(1);
            let x = deref_at(&s.args()[0], base, cells).0;
            let y = s.args().get(1).map(|y| deref_at(y, base, cells).0);
            let value = match y {
                Some(y) if number(x).is_some() && number(y).is_some() => {
                    arithmetic(s.functor, &[x.clone(), y.clone()])
                }
                None if number(x).is_some() => arithmetic(s.functor, std::slice::from_ref(x)),
                _ => None,
            };
            value.unwrap_or_else(|| instantiate_deep(term, base, cells, work))
        }
        Term::Struct(s) if s.meta().depth <= 2 => {
            // The usual formula, `count(I)`: its arguments in one loop, when each is a
            // constant, or a variable bound to one or unbound.
            work.add(1 + s.args().len() as u64);
            let mut args = Args::new();
            for arg in s.args() {
                match deref_at(arg, base, cells) {
                    (Term::Var(v), at) => args.push(Term::Var(at + v)),
                    (c, _) if c.is_constant() => args.push(c.clone()),
                    _ => return instantiate_deep(term, base, cells, work),
                }
            }
            let built = Term::compound(s.functor, args);
            work.fits(&built);
            built
        }
        t => instantiate_deep(t, base, cells, work),
    }
}

/// [`instantiate_at`] for a term of several levels, bottom-up with an explicit stack.
fn instantiate_deep(term: &Term, base: u32, cells: &Bindings, work: &mut Work) -> Term {
    // Bound variables whose values hold variables of their own are followed at their own
    // base (0: values are absolute).
    enum Task<'a> {
        Visit(&'a Term, u32),
        Struct(Sym, usize),
        List(usize, bool),
        Annotated(usize),
    }
    let mut todo: smallvec::SmallVec<[Task<'_>; 16]> = smallvec::smallvec![Task::Visit(term, base)];
    let mut done: smallvec::SmallVec<[Term; 16]> = smallvec::SmallVec::new();
    while let Some(task) = todo.pop() {
        work.add(1);
        if work.spent() {
            return term.clone();
        }
        match task {
            Task::Visit(t, at) => match t {
                Term::Var(_) => {
                    let (value, vat) = deref_at(t, at, cells);
                    match value {
                        Term::Var(v) => done.push(Term::Var(vat + v)),
                        value if value.meta().ground && !value.meta().arith => {
                            done.push(value.clone())
                        }
                        value => todo.push(Task::Visit(value, vat)),
                    }
                }
                t if t.meta().ground && !t.meta().arith => done.push(t.clone()),
                Term::Struct(s) => {
                    todo.push(Task::Struct(s.functor, s.args().len()));
                    todo.extend(s.args().iter().rev().map(|a| Task::Visit(a, at)));
                }
                Term::List { .. } => {
                    let l = t.as_list().expect("a list");
                    todo.push(Task::List(l.items().len(), l.tail().is_some()));
                    todo.extend(l.tail().map(|t| Task::Visit(t, at)));
                    todo.extend(l.items().iter().rev().map(|a| Task::Visit(a, at)));
                }
                Term::Annotated(a) => {
                    todo.push(Task::Annotated(a.annots.len()));
                    todo.extend(a.annots.iter().rev().map(|t| Task::Visit(t, at)));
                    todo.push(Task::Visit(&a.term, at));
                }
                other => done.push(other.clone()),
            },
            Task::Struct(functor, n) => {
                let args: Args = done.drain(done.len() - n..).collect();
                let value = if args.len() <= 2 && op::is_arithmetic(functor) {
                    arithmetic(functor, &args)
                } else {
                    None
                };
                done.push(value.unwrap_or_else(|| Term::compound(functor, args)));
                if !work.fits(done.last().expect("just built")) {
                    return term.clone();
                }
            }
            Task::List(n, has_tail) => {
                let tail = if has_tail { done.pop() } else { None };
                let items: Vec<Term> = done.drain(done.len() - n..).collect();
                done.push(match tail {
                    Some(tail) => Term::cons(items, tail),
                    None => Term::list(items),
                });
                if !work.fits(done.last().expect("just built")) {
                    return term.clone();
                }
            }
            Task::Annotated(n) => {
                let annots: Vec<Term> = done.drain(done.len() - n..).collect();
                let formula = done.pop().expect("the annotated formula");
                done.push(Term::annotated(formula, annots));
                if !work.fits(done.last().expect("just built")) {
                    return term.clone();
                }
            }
        }
    }
    done.pop().expect("one term")
}

/// Whether variable cell `cell` occurs in `term` read at `base`, bindings followed.
/// Past the work limit it answers `true`, so that the binding is not made.
pub(crate) fn occurs_at(
    cell: u32,
    term: &Term,
    base: u32,
    cells: &Bindings,
    work: &mut Work,
) -> bool {
    let mut stack: crate::term::Pending<(&Term, u32)> = smallvec::smallvec![(term, base)];
    while let Some((t, at)) = stack.pop() {
        work.add(1);
        if work.spent() {
            return true;
        }
        let (t, at) = deref_at(t, at, cells);
        match t {
            Term::Var(v) if at + v == cell => return true,
            t if t.meta().ground => {}
            t => stack.extend(t.children().map(|c| (c, at))),
        }
    }
    false
}

/// Evaluates `functor(args)` if it is arithmetic over numbers.
pub(crate) fn arithmetic(functor: Sym, args: &[Term]) -> Option<Term> {
    match args {
        [Term::Int(x), Term::Int(y)] => int_arithmetic(functor, *x, *y),
        [x, y] => {
            let (x, y) = (number(x)?, number(y)?);
            let value = match functor {
                op::ADD => x + y,
                op::SUB => x - y,
                op::MUL => x * y,
                op::DIV => x / y,
                op::POW => x.powf(y),
                op::MOD => x % y,
                op::INT_DIV => (x / y).trunc(),
                _ => return None,
            };
            Some(Term::Float(value))
        }
        [Term::Int(x)] if functor == op::SUB => Some(Term::Int(x.checked_neg()?)),
        [Term::Float(x)] if functor == op::SUB => Some(Term::Float(-x)),
        _ => None,
    }
}

/// Integer arithmetic; where the result is not an integer (overflow, a negative power, an
/// inexact or by-zero `/`) it is computed in floating point, as Jason (all doubles) would.
pub(crate) fn int_arithmetic(functor: Sym, x: i64, y: i64) -> Option<Term> {
    let exact = match functor {
        op::ADD => x.checked_add(y),
        op::SUB => x.checked_sub(y),
        op::MUL => x.checked_mul(y),
        op::POW => u32::try_from(y).ok().and_then(|y| x.checked_pow(y)),
        op::DIV => x.checked_rem(y).filter(|r| *r == 0).and_then(|_| x.checked_div(y)),
        // `div` by zero has no value (Jason's integer division throws): the expression stays
        // unevaluated.
        op::INT_DIV => return x.checked_div(y).map(Term::Int),
        // Truncated remainder, like Java's `%` that Jason uses: -7 mod 3 is -1; Jason takes it
        // in doubles, so `mod 0` is NaN.
        op::MOD if y == 0 => return Some(Term::Float(f64::NAN)),
        op::MOD => return Some(Term::Int(x.wrapping_rem(y))),
        _ => return None,
    };
    exact
        .map(Term::Int)
        .or_else(|| arithmetic(functor, &[Term::Float(x as f64), Term::Float(y as f64)]))
}

/// Evaluates a relational expression, binding variables for `=`. `None` means the term is not
/// a relation the engine knows, or an operand is still an unbound variable. Like Jason, the
/// ordering covers every term ([`order`]), so `b > a` and `"x" < f(1)` have answers.
pub fn relation(
    expr: &Term,
    env: &mut Bindings,
    trail: &mut Vec<u32>,
    symbols: &Symbols,
) -> Option<bool> {
    let Term::Struct(s) = expr else { return None };
    let [lhs, rhs] = s.args() else { return None };
    relation_at(s.functor, lhs, rhs, 0, env, trail, symbols, &mut Work::unlimited())
}

/// [`relation`] of `lhs` and `rhs` read at `base`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn relation_at(
    functor: Sym,
    lhs: &Term,
    rhs: &Term,
    base: u32,
    cells: &mut Bindings,
    trail: &mut Vec<u32>,
    symbols: &Symbols,
    work: &mut Work,
) -> Option<bool> {
    // Two integers, the usual loop bound, compare as they are.
    if let (Term::Int(x), Term::Int(y)) =
        (deref_at(lhs, base, cells).0, deref_at(rhs, base, cells).0)
    {
        let (x, y) = (*x, *y);
        match functor {
            op::LT => return Some(x < y),
            op::LE => return Some(x <= y),
            op::GT => return Some(x > y),
            op::GE => return Some(x >= y),
            op::EQ | op::UNIFY => return Some(x == y),
            op::NE => return Some(x != y),
            _ => {}
        }
    }
    let (l, r) = (instantiate_at(lhs, base, cells, work), instantiate_at(rhs, base, cells, work));
    if functor == op::UNIFY {
        return Some(unify_at(&l, 0, &r, 0, cells, trail, work));
    }
    if !l.is_ground() || !r.is_ground() {
        return None;
    }
    let order = order_counted(&l, &r, symbols, work);
    use std::cmp::Ordering::*;
    Some(match functor {
        op::EQ => order == Equal,
        op::NE => order != Equal,
        op::GT => order == Greater,
        op::GE => order != Less,
        op::LT => order == Less,
        op::LE => order != Greater,
        _ => return None,
    })
}

/// A total order on ground terms, in Jason's spirit: numbers (by value, so `1 == 1.0`) before
/// atoms (by name) before strings before lists before compound terms (by arity, then name,
/// then arguments left to right).
pub fn order(a: &Term, b: &Term, symbols: &Symbols) -> Ordering {
    order_counted(a, b, symbols, &mut Work::unlimited())
}

/// [`order`], counting the pairs compared in `work`.
pub(crate) fn order_counted(a: &Term, b: &Term, symbols: &Symbols, work: &mut Work) -> Ordering {
    fn rank(t: &Term) -> u8 {
        match t {
            Term::Int(_) | Term::Float(_) => 0,
            Term::Atom(_) => 1,
            Term::Str(_) => 2,
            Term::List { .. } => 3,
            Term::Struct(_) | Term::Annotated(_) => 4,
            Term::Var(_) => 5,
        }
    }
    enum Task<'a> {
        Pair(&'a Term, &'a Term),
        /// After the items of two lists: the shorter first.
        Lengths(usize, usize),
    }
    let mut stack: smallvec::SmallVec<[Task<'_>; 8]> = smallvec::smallvec![Task::Pair(a, b)];
    while let Some(task) = stack.pop() {
        work.add(1);
        if work.spent() {
            return Ordering::Equal;
        }
        let (a, b) = match task {
            Task::Lengths(x, y) => match x.cmp(&y) {
                Ordering::Equal => continue,
                other => return other,
            },
            Task::Pair(a, b) => (a, b),
        };
        let here = match (a, b) {
            (Term::Int(x), Term::Int(y)) => x.cmp(y),
            (Term::Atom(x), Term::Atom(y)) => symbols.name(*x).cmp(symbols.name(*y)),
            (Term::Str(x), Term::Str(y)) => x.cmp(y),
            (Term::List { .. }, Term::List { .. }) => {
                let xs: Vec<&Term> = a.list_items().collect();
                let ys: Vec<&Term> = b.list_items().collect();
                stack.push(Task::Lengths(xs.len(), ys.len()));
                for (p, q) in xs.iter().zip(&ys).rev() {
                    stack.push(Task::Pair(p, q));
                }
                continue;
            }
            (Term::Struct(x), Term::Struct(y)) => {
                let first = x
                    .args()
                    .len()
                    .cmp(&y.args().len())
                    .then_with(|| symbols.name(x.functor).cmp(symbols.name(y.functor)));
                if first.is_eq() {
                    for (p, q) in x.args().iter().zip(y.args()).rev() {
                        stack.push(Task::Pair(p, q));
                    }
                    continue;
                }
                first
            }
            (Term::Var(x), Term::Var(y)) => x.cmp(y),
            _ => match (number(a), number(b)) {
                (Some(x), Some(y)) => x.total_cmp(&y),
                _ => rank(a).cmp(&rank(b)),
            },
        };
        if here.is_ne() {
            return here;
        }
    }
    Ordering::Equal
}

/// `term` with `rename` applied to each variable, shared where nothing changes (a helper for
/// events and queries that renumber their variables).
pub(crate) fn renumber(term: &Term, rename: &mut impl FnMut(u32) -> u32) -> Term {
    rebuild(term, &mut |t| match t {
        Term::Var(v) => Some(Term::Var(rename(*v))),
        t if t.meta().ground => Some(t.clone()),
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbol::Symbols;

    fn f(symbols: &mut Symbols, name: &str, args: Vec<Term>) -> Term {
        Term::structure(symbols.intern(name), args)
    }

    #[test]
    fn unification_binds_both_sides_and_undoes() {
        let mut s = Symbols::default();
        let a = f(&mut s, "p", vec![Term::Var(0), Term::Int(2)]);
        let b = f(&mut s, "p", vec![Term::Int(1), Term::Var(1)]);
        let (mut env, mut trail) = (vec![None, None], Vec::new());
        assert!(unify(&a, &b, &mut env, &mut trail));
        assert_eq!(env, vec![Some(Term::Int(1)), Some(Term::Int(2))]);
        undo(&mut env, &mut trail, 0);
        assert_eq!(env, vec![None, None]);
    }

    #[test]
    fn unification_fails_on_functor_arity_and_constants() {
        let mut s = Symbols::default();
        let (mut env, mut trail) = (vec![None], Vec::new());
        let p1 = f(&mut s, "p", vec![Term::Int(1)]);
        let q1 = f(&mut s, "q", vec![Term::Int(1)]);
        let p12 = f(&mut s, "p", vec![Term::Int(1), Term::Int(2)]);
        let p2 = f(&mut s, "p", vec![Term::Int(2)]);
        assert!(!unify(&p1, &q1, &mut env, &mut trail));
        assert!(!unify(&p1, &p12, &mut env, &mut trail));
        assert!(!unify(&p1, &p2, &mut env, &mut trail));
        // A variable bound once must keep its value: p(X, X) against p(1, 2) fails.
        let xx = f(&mut s, "p", vec![Term::Var(0), Term::Var(0)]);
        assert!(!unify(&xx, &p12, &mut env, &mut trail));
        assert!(unify(&Term::Int(1), &Term::Float(1.0), &mut env, &mut trail));
    }

    /// A pattern read at a base binds the cells above it; values are absolute.
    #[test]
    fn patterns_are_read_at_their_base() {
        let mut s = Symbols::default();
        let pattern = f(&mut s, "g", vec![Term::Var(0), Term::Var(1)]);
        // Cells 0-1 belong to a caller; the pattern's variables are cells 2 and 3.
        let value = f(&mut s, "g", vec![Term::Int(5), Term::Var(0)]);
        let (mut cells, mut trail) = (vec![None; 4], Vec::new());
        assert!(unify_at(&pattern, 2, &value, 0, &mut cells, &mut trail, &mut Work::unlimited()));
        assert_eq!(cells[2], Some(Term::Int(5)));
        // The younger cell points at the older.
        assert_eq!(cells[3], Some(Term::Var(0)));
        assert_eq!(cells[0], None);
        let built = instantiate_at(&pattern, 2, &cells, &mut Work::unlimited());
        assert_eq!(built, f(&mut s, "g", vec![Term::Int(5), Term::Var(0)]));
    }

    #[test]
    fn arithmetic_and_relations_follow_bindings() {
        let mut s = Symbols::default();
        let env = vec![Some(Term::Int(4))];
        let sum = Term::structure(op::ADD, vec![Term::Var(0), Term::Int(1)]);
        assert_eq!(instantiate(&sum, &env), Term::Int(5));
        let half = Term::structure(op::DIV, vec![Term::Int(7), Term::Int(2)]);
        assert_eq!(instantiate(&half, &env), Term::Float(3.5));
        let mut env2 = env.clone();
        let gt = Term::structure(op::GT, vec![Term::Var(0), Term::Int(1)]);
        assert_eq!(relation(&gt, &mut env2, &mut Vec::new(), &s), Some(true));
        let le = Term::structure(op::LE, vec![Term::Var(0), Term::Int(1)]);
        assert_eq!(relation(&le, &mut env2, &mut Vec::new(), &s), Some(false));
        let mut env3: Bindings = vec![None, Some(Term::Int(2))];
        let bind = Term::structure(
            op::UNIFY,
            vec![Term::Var(0), Term::structure(op::MUL, vec![Term::Var(1), Term::Int(3)])],
        );
        assert_eq!(relation(&bind, &mut env3, &mut Vec::new(), &s), Some(true));
        assert_eq!(env3[0], Some(Term::Int(6)));
        let (a, b) = (f(&mut s, "a", vec![]), f(&mut s, "b", vec![]));
        let cmp = Term::structure(op::GT, vec![a.clone(), Term::Int(1)]);
        assert_eq!(relation(&cmp, &mut env3, &mut Vec::new(), &s), Some(true));
        let cmp = Term::structure(op::GT, vec![b, a]);
        assert_eq!(relation(&cmp, &mut env3, &mut Vec::new(), &s), Some(true));
        let p1 = f(&mut s, "p", vec![Term::Int(1)]);
        let p1f = f(&mut s, "p", vec![Term::Float(1.0)]);
        let eq = Term::structure(op::EQ, vec![p1, p1f]);
        assert_eq!(relation(&eq, &mut env3, &mut Vec::new(), &s), Some(true));
        let open = Term::structure(op::LT, vec![Term::Var(5), Term::Int(1)]);
        assert_eq!(relation(&open, &mut vec![None; 6], &mut Vec::new(), &s), None);
    }

    #[test]
    fn instantiating_evaluates_and_shares() {
        let mut s = Symbols::default();
        let x_plus_1 = Term::structure(op::ADD, vec![Term::Var(0), Term::Int(1)]);
        let goal = f(&mut s, "g", vec![x_plus_1, Term::Var(1)]);
        let env = vec![Some(Term::Int(4)), Some(Term::Int(7))];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Int(7)]));
        let env = vec![Some(Term::Int(4)), None];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Var(1)]));
        let env = vec![Some(Term::Int(4)), Some(Term::Var(2)), None];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Var(2)]));
        // `div` by zero has no value: the expression stays.
        let by_zero = Term::structure(op::INT_DIV, vec![Term::Var(0), Term::Int(0)]);
        let goal = f(&mut s, "g", vec![by_zero]);
        let env = vec![Some(Term::Int(4))];
        let kept = Term::structure(op::INT_DIV, vec![Term::Int(4), Term::Int(0)]);
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![kept]));
        // A ground formula is shared, not copied.
        let a = f(&mut s, "a", vec![]);
        let ground = f(&mut s, "g", vec![Term::Int(1), a]);
        let (Term::Struct(a), Term::Struct(b)) = (&ground, &instantiate(&ground, &env)) else {
            panic!("a formula")
        };
        assert!(Arc::ptr_eq(a, b));
    }

    #[test]
    fn lists_with_tails_unify_item_by_item() {
        let list = |items: &[i64]| Term::list(items.iter().map(|i| Term::Int(*i)).collect());
        let (mut env, mut trail) = (vec![None; 3], Vec::new());
        let head_tail = Term::cons(vec![Term::Var(0)], Term::Var(1));
        assert!(unify(&head_tail, &list(&[1, 2, 3]), &mut env, &mut trail));
        assert_eq!(
            (instantiate(&Term::Var(0), &env), instantiate(&Term::Var(1), &env)),
            (Term::Int(1), list(&[2, 3]))
        );
        undo(&mut env, &mut trail, 0);
        assert!(!unify(&head_tail, &list(&[]), &mut env, &mut trail), "[] has no head");
        let long = Term::cons(vec![Term::Int(1), Term::Int(2)], Term::Var(1));
        let short = Term::cons(vec![Term::Int(1)], Term::Var(2));
        assert!(unify(&long, &short, &mut env, &mut trail));
        let u = instantiate(&Term::Var(2), &env);
        assert_eq!(u, Term::cons(vec![Term::Int(2)], Term::Var(1)));
        env[1] = Some(list(&[3]));
        assert_eq!(instantiate(&long, &env), list(&[1, 2, 3]));
        // [X, Y] against [1]: lengths cannot agree.
        let two = Term::list(vec![Term::Var(0), Term::Var(1)]);
        let mut fresh = vec![None; 3];
        assert!(!unify(&two, &list(&[1]), &mut fresh, &mut Vec::new()));
    }

    /// Cells bound as `X1 = f(X0, X0)`, ..., `Xn = f(Xn-1, Xn-1)`: a term of 2^n nodes.
    fn shared(n: u32, f: Sym) -> Bindings {
        let mut cells: Bindings = vec![None];
        for i in 1..=n {
            cells.push(Some(Term::structure(f, vec![Term::Var(i - 1), Term::Var(i - 1)])));
        }
        cells
    }

    /// Walks over terms whose parts are shared give up at the work limit, or at the size
    /// limit when they build, instead of taking 2^60 steps.
    #[test]
    fn walks_over_shared_parts_give_up_at_the_limits() {
        let mut s = Symbols::default();
        let f = s.intern("f");
        let mut cells = shared(60, f);
        let top = Term::Var(60);
        let mut work = Work::new(10_000).with_term_nodes(1_000);
        instantiate_at(&top, 0, &cells, &mut work);
        assert_eq!(work.oversized(), Some(1023), "2^10 - 1 nodes: the first term over 1,000");
        let mut work = Work::new(10_000);
        instantiate_at(&top, 0, &cells, &mut work);
        assert!(work.spent() && work.oversized().is_none() && work.used() <= 10_001);
        // `same(X, X)` with X and Y both such terms: a walk of 2^60 pairs.
        let other = cells.len() as u32;
        cells
            .extend(shared(60, f).into_iter().map(|c| c.map(|t| renumber(&t, &mut |v| v + other))));
        let (mut trail, mut work) = (Vec::new(), Work::new(10_000));
        let y = Term::Var(other + 60);
        assert!(!unify_at(&top, 0, &y, 0, &mut cells, &mut trail, &mut work));
        assert!(work.spent() && work.used() <= 10_001);
        // The occurs check on binding a fresh cell to f(X60): it answers `true`, not bound.
        let fresh = cells.len() as u32;
        cells.push(None);
        let mut work = Work::new(10_000);
        assert!(occurs_at(fresh, &Term::structure(f, vec![top.clone()]), 0, &cells, &mut work));
        assert!(work.spent());
        // With work enough, a small one is built whole.
        let mut work = Work::new(10_000).with_term_nodes(1_000);
        let x3 = instantiate_at(&Term::Var(3), 0, &cells, &mut work);
        assert_eq!((x3.meta().nodes, work.spent()), (15, false));
        work.reset();
        assert_eq!(work.used(), 0);
    }

    /// Unifying two terms a million levels deep takes no native stack, and counts its work.
    #[test]
    fn deep_unification_uses_an_explicit_stack() {
        let mut s = Symbols::default();
        let g = s.intern("g");
        let deep = |leaf: Term| {
            let mut t = leaf;
            for _ in 0..1_000_000 {
                t = Term::structure(g, vec![t, Term::Int(1)]);
            }
            t
        };
        let (a, b) = (deep(Term::Var(0)), deep(Term::Int(9)));
        let mut env = vec![None];
        let mut work = Work::unlimited();
        assert!(unify_at(&a, 0, &b, 0, &mut env, &mut Vec::new(), &mut work));
        assert_eq!(env[0], Some(Term::Int(9)));
        assert!(work.used() >= 2_000_000);
        assert_eq!(order(&b, &b, &s), Ordering::Equal);
    }
}
