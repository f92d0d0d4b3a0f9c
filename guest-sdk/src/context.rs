//! Contexts and conditions: conjunctions (`&`), disjunctions (`|`, [`or`]), negation as
//! failure ([`not`]), relations, Rust guards and internal actions that answer questions.

use std::ops::{BitAnd, BitOr};

use crate::ia::Query;
use crate::plan::{Atom, Guard, kind};
use crate::term::{Expr, Relation};

/// One literal of a context.
pub enum Condition {
    /// `b`.
    Belief(Expr),
    /// `not b`.
    NotBelief(Expr),
    /// `X > 1`.
    Relation(Expr),
    /// A Rust guard.
    Guard(Guard),
    /// `.member(X, L)`: an internal action as a condition.
    Internal(Query),
    /// `not (a & b)`: the conjunction has no solution.
    Not(Vec<Condition>),
    /// `a | (b & c)`: the solutions of each conjunction in turn.
    Or(Vec<Vec<Condition>>),
}

/// A conjunction of context literals, built with `&`; empty is `true`.
#[derive(Default)]
pub struct Context(pub(crate) Vec<Condition>);

/// What can stand in a context (or a rule body, or the condition of `if`, `while`, `for`).
pub trait IntoContext {
    /// Converts into a conjunction.
    fn into_context(self) -> Context;
}

impl IntoContext for Context {
    fn into_context(self) -> Context {
        self
    }
}

/// `()` is `true`: `p :- true.` is `rule(p(), ())`.
impl IntoContext for () {
    fn into_context(self) -> Context {
        Context::default()
    }
}

impl<K: kind::IsBelief> IntoContext for Atom<K> {
    fn into_context(self) -> Context {
        Context(vec![Condition::Belief(self.expr())])
    }
}

impl IntoContext for Relation {
    fn into_context(self) -> Context {
        Context(vec![Condition::Relation(self.0)])
    }
}

impl IntoContext for Guard {
    fn into_context(self) -> Context {
        Context(vec![Condition::Guard(self)])
    }
}

impl IntoContext for Query {
    fn into_context(self) -> Context {
        Context(vec![Condition::Internal(self)])
    }
}

/// `not b` or `not (a & b)`, negation as failure: holds when the condition has no solution.
pub fn not(condition: impl IntoContext) -> Context {
    let mut conditions = condition.into_context().0;
    // A single belief is Jason's `not b`, the rest `not (..)`, as the parser reads them.
    let negation = match conditions.as_slice() {
        [Condition::Belief(_)] => match conditions.pop() {
            Some(Condition::Belief(b)) => Condition::NotBelief(b),
            _ => unreachable!("matched a single belief"),
        },
        _ => Condition::Not(conditions),
    };
    Context(vec![negation])
}

/// `a | b`: the solutions of `a`, then those of `b`. Nested disjunctions are flattened, as
/// the parser flattens `(a | b) | c` into three alternatives.
pub fn or(lhs: impl IntoContext, rhs: impl IntoContext) -> Context {
    let mut alternatives = alternatives(lhs.into_context());
    alternatives.extend(self::alternatives(rhs.into_context()));
    Context(vec![Condition::Or(alternatives)])
}

/// The alternatives of a context: its own if it is one disjunction, else just itself.
fn alternatives(context: Context) -> Vec<Vec<Condition>> {
    let mut conditions = context.0;
    match conditions.as_slice() {
        [Condition::Or(_)] => match conditions.pop() {
            Some(Condition::Or(alternatives)) => alternatives,
            _ => unreachable!("matched a single disjunction"),
        },
        _ => vec![conditions],
    }
}

/// `c1 & c2` and `c1 | c2` for the context literal types. Atoms have `&` only: `b | c`
/// after a belief is a trigger and its context (write a nested disjunction with [`or`]).
macro_rules! connectives {
    ($([$($g:tt)*] $t:ty $(, $or:ident)?);*) => {$(
        impl<$($g)* R: IntoContext> BitAnd<R> for $t {
            type Output = Context;
            fn bitand(self, rhs: R) -> Context {
                let mut all = self.into_context();
                all.0.extend(rhs.into_context().0);
                all
            }
        }
        $(
            impl<R: IntoContext> BitOr<R> for $t {
                type Output = Context;
                fn bitor(self, rhs: R) -> Context {
                    $or(self, rhs)
                }
            }
        )?
    )*};
}
connectives!(
    [] Context, or;
    [K: kind::IsBelief,] Atom<K>;
    [] Relation, or;
    [] Guard, or;
    [] Query, or
);
