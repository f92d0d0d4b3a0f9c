//! Unification, instantiation and expression evaluation over one frame's bindings.

use std::sync::Arc;

use crate::symbol::{Sym, Symbols, op};
use crate::term::{Args, Struct, Term};

/// A frame's variable slots: `bindings[i]` is the value of `Term::Var(i)`, if bound.
pub type Bindings = Vec<Option<Term>>;

/// Follows variable bindings at the top of `term` until reaching a non-variable or an unbound
/// variable.
pub fn deref<'a>(mut term: &'a Term, env: &'a Bindings) -> &'a Term {
    while let Term::Var(v) = term {
        match env.get(*v as usize) {
            Some(Some(value)) => term = value,
            _ => break,
        }
    }
    term
}

/// Unifies `a` and `b` (both in `env`'s variable space), recording every new binding in
/// `trail` so that a caller can [`undo`] a failed attempt.
#[inline]
pub fn unify(a: &Term, b: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
    // Two formulas given as they are (not reached through a binding) can be walked without
    // holding on to them: `env` does not own them.
    if let (Term::Struct(s), Term::Struct(t)) = (a, b) {
        return s.functor == t.functor
            && s.args.len() == t.args.len()
            && (Arc::ptr_eq(s, t)
                || s.args.iter().zip(t.args.iter()).all(|(x, y)| unify_terms(x, y, env, trail)));
    }
    unify_terms(a, b, env, trail)
}

/// [`unify`] past two formulas given directly.
fn unify_terms(a: &Term, b: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
    let (da, db) = (deref(a, env), deref(b, env));
    // The common cases first, without copying anything but what gets bound.
    match (da, db) {
        (Term::Var(x), Term::Var(y)) if x == y => return true,
        (Term::Var(x), _) => {
            let (x, value) = (*x, db.clone());
            return bind(x, value, env, trail);
        }
        (_, Term::Var(y)) => {
            let (y, value) = (*y, da.clone());
            return bind(y, value, env, trail);
        }
        (Term::Int(x), Term::Int(y)) => return x == y,
        (Term::Atom(x), Term::Atom(y)) => return x == y,
        (Term::Struct(s), Term::Struct(t)) => {
            if s.functor != t.functor || s.args.len() != t.args.len() {
                return false;
            }
            if Arc::ptr_eq(s, t) {
                return true;
            }
            // Shared handles, so the bindings can change while the arguments are walked.
            let (s, t) = (s.clone(), t.clone());
            return s.args.iter().zip(t.args.iter()).all(|(x, y)| unify(x, y, env, trail));
        }
        _ => {}
    }
    let (a, b) = (da.clone(), db.clone());
    match (&a, &b) {
        (Term::List(s), Term::List(t)) => {
            s.len() == t.len() && s.iter().zip(t.iter()).all(|(x, y)| unify(x, y, env, trail))
        }
        (Term::Cons(_), Term::List(_) | Term::Cons(_)) | (Term::List(_), Term::Cons(_)) => {
            unify_lists(&a, &b, env, trail)
        }
        // Annotations are a pattern's: `a`'s must be among `b`'s.
        (Term::Annotated(x), _) => {
            let (term, annots) = b.split_annots();
            unify(&x.term, term, env, trail) && unify_annots(&x.annots, annots, env, trail)
        }
        (_, Term::Annotated(y)) => unify(&a, &y.term, env, trail),
        _ => same_constant(&a, &b),
    }
}

/// Whether every annotation in `wanted` unifies with one in `held` (the first that does, in
/// order), binding variables as it goes.
#[inline]
pub fn unify_annots(
    wanted: &[Term],
    held: &[Term],
    env: &mut Bindings,
    trail: &mut Vec<u32>,
) -> bool {
    if wanted.is_empty() {
        return true;
    }
    wanted.iter().all(|w| {
        held.iter().any(|h| {
            let mark = trail.len();
            let ok = unify(w, h, env, trail);
            if !ok {
                undo(env, trail, mark);
            }
            ok
        })
    })
}

/// Unifies two lists at least one of which has a tail: item by item while both have items,
/// then what remains of one with the other's tail.
fn unify_lists(a: &Term, b: &Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
    let split = |t: &Term| -> (Vec<Term>, Term) {
        match t {
            Term::Cons(c) => (c.items.to_vec(), c.tail.clone()),
            Term::List(items) => (items.to_vec(), Term::list(Vec::new())),
            _ => unreachable!("lists only"),
        }
    };
    let ((xs, x_tail), (ys, y_tail)) = (split(a), split(b));
    let n = xs.len().min(ys.len());
    if n == 0 {
        // The empty list against a list with at least one item.
        return false;
    }
    if !xs.iter().zip(&ys).all(|(x, y)| unify(x, y, env, trail)) {
        return false;
    }
    let rest = |items: &[Term], tail: Term| Term::cons(items.to_vec(), tail);
    unify(&rest(&xs[n..], x_tail), &rest(&ys[n..], y_tail), env, trail)
}

fn bind(var: u32, value: Term, env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
    // The occurs check: `X = f(X)` has no finite solution, and would make every later
    // instantiation recurse forever. (A constant, the usual value, holds no variable.)
    if !value.is_constant() && occurs(var, &value, env) {
        return false;
    }
    let slot = var as usize;
    if slot >= env.len() {
        env.resize(slot + 1, None);
    }
    env[slot] = Some(value);
    trail.push(var);
    true
}

/// Whether variable `var` occurs in `term` (following bindings).
fn occurs(var: u32, term: &Term, env: &Bindings) -> bool {
    match deref(term, env) {
        Term::Var(v) => *v == var,
        Term::Struct(s) => s.args.iter().any(|a| occurs(var, a, env)),
        t @ (Term::List(_) | Term::Cons(_) | Term::Annotated(_)) => {
            t.children().any(|a| occurs(var, a, env))
        }
        _ => false,
    }
}

/// Unbinds everything bound since the trail had length `mark`.
#[inline]
pub fn undo(env: &mut Bindings, trail: &mut Vec<u32>, mark: usize) {
    for var in trail.drain(mark..) {
        env[var as usize] = None;
    }
}

/// Equality of constants; numbers compare by value (`1 == 1.0`), as in Jason.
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

fn number(t: &Term) -> Option<f64> {
    match t {
        Term::Int(i) => Some(*i as f64),
        Term::Float(x) => Some(*x),
        _ => None,
    }
}

/// `term` with every bound variable replaced by its value and every arithmetic expression over
/// numbers evaluated (`N + 1` with `N = 2` gives `3`). Unbound variables stay.
pub fn instantiate(term: &Term, env: &Bindings) -> Term {
    if let Term::Struct(s) = term
        && !op::is_arithmetic(s.functor)
        && let Some(flat) = instantiate_flat(s, term, env)
    {
        return flat;
    }
    instantiate_deep(term, env)
}

/// The usual goal, belief or query, `count(I + 1)`, `fact(K mod 10, V)`: a formula whose
/// arguments are constants, variables, or integer arithmetic over bound ones, built in one
/// loop. `None` for anything else (the general walk handles it).
fn instantiate_flat(s: &Struct, term: &Term, env: &Bindings) -> Option<Term> {
    Some(match flat_args(s, env, true)? {
        Some(args) => Term::compound(s.functor, args),
        // Nothing substituted: the term itself, shared.
        None => term.clone(),
    })
}

/// The arguments of a formula of constants, variables bound to constants and integer
/// arithmetic over those, instantiated (so the formula is ground): `Some(None)` when nothing
/// is substituted, `None` when they are not all that simple.
pub(crate) fn instantiate_flat_args(s: &Struct, env: &Bindings) -> Option<Option<Args>> {
    flat_args(s, env, false)
}

/// [`instantiate_flat_args`], and unbound variables kept as they are if `keep_unbound`.
fn flat_args(s: &Struct, env: &Bindings, keep_unbound: bool) -> Option<Option<Args>> {
    let value = |arg: &Term| -> Option<(Term, bool)> {
        match arg {
            Term::Var(_) => match deref(arg, env) {
                c if c.is_constant() => Some((c.clone(), true)),
                // The end of the chain of bindings, as the general walk leaves it.
                unbound @ Term::Var(_) if keep_unbound => Some((unbound.clone(), unbound != arg)),
                _ => None,
            },
            Term::Struct(e) if e.args.len() == 2 && op::is_arithmetic(e.functor) => {
                let (Term::Int(x), Term::Int(y)) = (deref(&e.args[0], env), deref(&e.args[1], env))
                else {
                    return None;
                };
                Some((int_arithmetic(e.functor, *x, *y)?, true))
            }
            c if c.is_constant() => Some((c.clone(), false)),
            _ => None,
        }
    };
    let mut args = Args::new();
    let mut changed = false;
    for arg in &s.args {
        let (v, new) = value(arg)?;
        changed |= new;
        args.push(v);
    }
    Some(changed.then_some(args))
}

fn instantiate_deep(term: &Term, env: &Bindings) -> Term {
    // Parts with nothing to substitute are shared, not copied: most of a ground term is.
    match deref(term, env) {
        // An expression is evaluated from its operands on the stack: `I + 1` allocates
        // nothing when `I` is a number.
        Term::Struct(s) if op::is_arithmetic(s.functor) && s.args.len() <= 2 => {
            let operands: [Term; 2] = match &s.args[..] {
                [x, y] => [instantiate(x, env), instantiate(y, env)],
                [x] => [instantiate(x, env), Term::Var(u32::MAX)],
                _ => unreachable!("one or two operands"),
            };
            let used = &operands[..s.args.len()];
            arithmetic(s.functor, used).unwrap_or_else(|| Term::compound(s.functor, used.into()))
        }
        Term::Struct(s) => {
            let args = instantiate_all(&s.args, env);
            let shown = args.as_deref().unwrap_or(&s.args);
            arithmetic(s.functor, shown).unwrap_or_else(|| match args {
                Some(args) => Term::compound(s.functor, args),
                None => Term::Struct(s.clone()),
            })
        }
        Term::List(items) => match instantiate_all(items, env) {
            Some(items) => Term::list(items.into_vec()),
            None => Term::List(items.clone()),
        },
        Term::Cons(c) => {
            let items = c.items.iter().map(|a| instantiate(a, env)).collect();
            Term::cons(items, instantiate(&c.tail, env))
        }
        Term::Annotated(a) => {
            let annots = a.annots.iter().map(|t| instantiate(t, env)).collect();
            Term::annotated(instantiate(&a.term, env), annots)
        }
        other => other.clone(),
    }
}

/// `items` instantiated, or `None` when every one of them stays as it is.
fn instantiate_all(items: &[Term], env: &Bindings) -> Option<Args> {
    for (i, item) in items.iter().enumerate() {
        let new = instantiate(item, env);
        if !same(&new, item) {
            let mut out = Args::with_capacity(items.len());
            for item in &items[..i] {
                out.push(item.clone());
            }
            out.push(new);
            for item in &items[i + 1..] {
                out.push(instantiate(item, env));
            }
            return Some(out);
        }
    }
    None
}

/// Whether `a` is `b` itself (the same shared node, or the same scalar).
fn same(a: &Term, b: &Term) -> bool {
    match (a, b) {
        (Term::Atom(x), Term::Atom(y)) => x == y,
        (Term::Int(x), Term::Int(y)) => x == y,
        (Term::Float(x), Term::Float(y)) => x.to_bits() == y.to_bits(),
        (Term::Var(x), Term::Var(y)) => x == y,
        (Term::Str(x), Term::Str(y)) => Arc::ptr_eq(x, y),
        (Term::Struct(x), Term::Struct(y)) => Arc::ptr_eq(x, y),
        (Term::List(x), Term::List(y)) => Arc::ptr_eq(x, y),
        (Term::Cons(x), Term::Cons(y)) => Arc::ptr_eq(x, y),
        (Term::Annotated(x), Term::Annotated(y)) => Arc::ptr_eq(x, y),
        _ => false,
    }
}

/// Evaluates `functor(args)` if it is arithmetic over numbers.
fn arithmetic(functor: Sym, args: &[Term]) -> Option<Term> {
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
        // `div` and `mod` by zero have no value: the expression stays unevaluated.
        op::INT_DIV => return x.checked_div(y).map(Term::Int),
        // Truncated remainder, like Java's `%` that Jason uses: -7 mod 3 is -1.
        op::MOD => return x.checked_rem(y).map(Term::Int),
        _ => return None,
    };
    exact
        .map(Term::Int)
        .or_else(|| arithmetic(functor, &[Term::Float(x as f64), Term::Float(y as f64)]))
}

/// Evaluates a relational expression, binding variables for `=`. `None` means the term is not
/// a relation the engine knows, or an operand is still an unbound variable. Like Jason, the
/// ordering covers every term ([`order`]), so `b > a` and `"x" < f(1)` have answers.
#[inline]
pub fn relation(
    expr: &Term,
    env: &mut Bindings,
    trail: &mut Vec<u32>,
    symbols: &Symbols,
) -> Option<bool> {
    let Term::Struct(s) = expr else { return None };
    let [lhs, rhs] = &s.args[..] else { return None };
    // Two integers, the usual loop bound, compare as they are (inlined where it is asked).
    if let (Term::Int(x), Term::Int(y)) = (deref(lhs, env), deref(rhs, env)) {
        let (x, y) = (*x, *y);
        match s.functor {
            op::LT => return Some(x < y),
            op::LE => return Some(x <= y),
            op::GT => return Some(x > y),
            op::GE => return Some(x >= y),
            op::EQ | op::UNIFY => return Some(x == y),
            op::NE => return Some(x != y),
            _ => {}
        }
    }
    relation_of_terms(s.functor, lhs, rhs, env, trail, symbols)
}

/// [`relation`] beyond two integers.
fn relation_of_terms(
    functor: Sym,
    lhs: &Term,
    rhs: &Term,
    env: &mut Bindings,
    trail: &mut Vec<u32>,
    symbols: &Symbols,
) -> Option<bool> {
    let (l, r) = (instantiate(lhs, env), instantiate(rhs, env));
    if functor == op::UNIFY {
        return Some(unify(&l, &r, env, trail));
    }
    if !l.is_ground() || !r.is_ground() {
        return None;
    }
    let order = order(&l, &r, symbols);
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
pub fn order(a: &Term, b: &Term, symbols: &Symbols) -> std::cmp::Ordering {
    fn rank(t: &Term) -> u8 {
        match t {
            Term::Int(_) | Term::Float(_) => 0,
            Term::Atom(_) => 1,
            Term::Str(_) => 2,
            Term::List(_) | Term::Cons(_) => 3,
            Term::Struct(_) | Term::Annotated(_) => 4,
            Term::Var(_) => 5,
        }
    }
    let by_args = |x: &[Term], y: &[Term]| {
        let mut pairs = x.iter().zip(y).map(|(p, q)| order(p, q, symbols));
        pairs.find(|o| o.is_ne()).unwrap_or(x.len().cmp(&y.len()))
    };
    match (a, b) {
        (Term::Int(x), Term::Int(y)) => x.cmp(y),
        (Term::Atom(x), Term::Atom(y)) => symbols.name(*x).cmp(symbols.name(*y)),
        (Term::Str(x), Term::Str(y)) => x.cmp(y),
        (Term::List(x), Term::List(y)) => by_args(x, y),
        (Term::Struct(x), Term::Struct(y)) => x
            .args
            .len()
            .cmp(&y.args.len())
            .then_with(|| symbols.name(x.functor).cmp(symbols.name(y.functor)))
            .then_with(|| by_args(&x.args, &y.args)),
        (Term::Var(x), Term::Var(y)) => x.cmp(y),
        _ => match (number(a), number(b)) {
            (Some(x), Some(y)) => x.total_cmp(&y),
            _ => rank(a).cmp(&rank(b)),
        },
    }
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
        // Every ground term is ordered: atoms after numbers, by name among themselves.
        let (a, b) = (f(&mut s, "a", vec![]), f(&mut s, "b", vec![]));
        let cmp = Term::structure(op::GT, vec![a.clone(), Term::Int(1)]);
        assert_eq!(relation(&cmp, &mut env3, &mut Vec::new(), &s), Some(true));
        let cmp = Term::structure(op::GT, vec![b, a]);
        assert_eq!(relation(&cmp, &mut env3, &mut Vec::new(), &s), Some(true));
        let p1 = f(&mut s, "p", vec![Term::Int(1)]);
        let p1f = f(&mut s, "p", vec![Term::Float(1.0)]);
        let eq = Term::structure(op::EQ, vec![p1, p1f]);
        assert_eq!(relation(&eq, &mut env3, &mut Vec::new(), &s), Some(true));
        // An unbound operand has no order.
        let open = Term::structure(op::LT, vec![Term::Var(5), Term::Int(1)]);
        assert_eq!(relation(&open, &mut vec![None; 6], &mut Vec::new(), &s), None);
    }

    #[test]
    fn flat_formulas_instantiate_as_the_general_walk_does() {
        let mut s = Symbols::default();
        let x_plus_1 = Term::structure(op::ADD, vec![Term::Var(0), Term::Int(1)]);
        let goal = f(&mut s, "g", vec![x_plus_1, Term::Var(1)]);
        // Bound: evaluated in the flat loop.
        let env = vec![Some(Term::Int(4)), Some(Term::Int(7))];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Int(7)]));
        // An unbound variable stays; one bound to another gives the end of the chain.
        let env = vec![Some(Term::Int(4)), None];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Var(1)]));
        let env = vec![Some(Term::Int(4)), Some(Term::Var(2)), None];
        assert_eq!(instantiate(&goal, &env), f(&mut s, "g", vec![Term::Int(5), Term::Var(2)]));
        assert_eq!(instantiate(&goal, &env), instantiate_deep(&goal, &env));
        // `mod` by zero has no value: the expression stays.
        let by_zero = Term::structure(op::MOD, vec![Term::Var(0), Term::Int(0)]);
        let goal = f(&mut s, "g", vec![by_zero]);
        let env = vec![Some(Term::Int(4))];
        let kept = Term::structure(op::MOD, vec![Term::Int(4), Term::Int(0)]);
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
        // [X | T] = [1, 2, 3]
        let head_tail = Term::cons(vec![Term::Var(0)], Term::Var(1));
        assert!(unify(&head_tail, &list(&[1, 2, 3]), &mut env, &mut trail));
        assert_eq!(
            (instantiate(&Term::Var(0), &env), instantiate(&Term::Var(1), &env)),
            (Term::Int(1), list(&[2, 3]))
        );
        undo(&mut env, &mut trail, 0);
        assert!(!unify(&head_tail, &list(&[]), &mut env, &mut trail), "[] has no head");
        // [1, 2 | T] = [1 | U] binds U to [2 | T]
        let long = Term::cons(vec![Term::Int(1), Term::Int(2)], Term::Var(1));
        let short = Term::cons(vec![Term::Int(1)], Term::Var(2));
        assert!(unify(&long, &short, &mut env, &mut trail));
        let u = instantiate(&Term::Var(2), &env);
        assert_eq!(u, Term::cons(vec![Term::Int(2)], Term::Var(1)));
        // Binding the tail turns the whole into a plain list.
        env[1] = Some(list(&[3]));
        assert_eq!(instantiate(&long, &env), list(&[1, 2, 3]));
    }
}
