//! The operator builder: the paper's method in Rust.
//!
//! | AgentSpeak        | builder                                   |
//! |-------------------|-------------------------------------------|
//! | `+!g`  (trigger)  | `!g()`                                    |
//! | `-!g`  (trigger)  | `-!g()`                                   |
//! | `+b` / `-b`       | `b()` / `-b()`                            |
//! | `+?b`             | `test(b())`                               |
//! | `t : c1 & c2`     | `t \| c1 & c2`                            |
//! | `not b`           | `not(b())`                                |
//! | `X > 1`           | `x.gt(1)`, or a Rust guard `guard(x, \|n: i64\| n > 1)` |
//! | `<- s1; s2`       | `>> (s1, s2)`; `<- true` is `>> ()`       |
//! | `!g` / `?b` (body)| `!g()` / `test(b())`                      |
//! | `+b` / `-b` (body)| `b()` / `-b()`                            |
//!
//! Rust has no unary `+`, so **a bare belief or goal means addition** everywhere (addition is
//! what nearly every trigger and belief update is); unary `-` marks deletion (or goal failure).
//! Precedence matches the paper's Python: `&` binds tighter than `|`, and the head needs
//! parentheses before `>>`: `(!grab_corn(x) | white_corn(x)) >> (reach_corn(x), pick_corn())`.

use std::marker::PhantomData;
use std::ops::{BitAnd, BitOr, Neg, Not, Shr};
use std::rc::Rc;

use profeta_syntax as syntax;
use syntax::{Term, TriggerKind, TriggerOp};

use crate::term::{Expr, IntoExpr, Relation, Var, VarTable};

/// Marker types saying what a declared functor may be used as.
pub mod kind {
    /// A belief.
    pub struct Belief;
    /// An achievement goal.
    pub struct Goal;
    /// Both a belief and a goal (`+!at(P) : at(P)`).
    pub struct BeliefGoal;

    /// Kinds usable as beliefs.
    pub trait IsBelief {}
    impl IsBelief for Belief {}
    impl IsBelief for BeliefGoal {}
    /// Kinds usable as goals.
    pub trait IsGoal {}
    impl IsGoal for Goal {}
    impl IsGoal for BeliefGoal {}
}

/// An atomic formula `functor(args)` of a declared belief or goal; `K` says which.
pub struct Atom<K> {
    functor: &'static str,
    args: Vec<Expr>,
    kind: PhantomData<K>,
}

impl<K> Atom<K> {
    /// An atom; normally called by the functions that [`declare!`](crate::declare) generates.
    pub fn new(functor: &'static str, args: Vec<Expr>) -> Self {
        Atom { functor, args, kind: PhantomData }
    }

    fn expr(self) -> Expr {
        Expr::Compound(self.functor.to_string(), self.args)
    }
}

/// `!g`: an achievement goal, as a trigger (`+!g`) or a body step.
pub struct Achieve(Expr);

/// `-!g`: the failure of an achievement goal, as a trigger.
pub struct GoalFailure(Expr);

/// `-b`: a belief deletion, as a trigger or a body step.
pub struct Deletion(Expr);

/// `?b`: a test goal, as a trigger (`+?b`) or a body step.
pub struct TestGoal(Expr);

/// `not b`: negation as failure in a context.
pub struct NotBelief(Expr);

impl<K: kind::IsGoal> Not for Atom<K> {
    type Output = Achieve;
    fn not(self) -> Achieve {
        Achieve(self.expr())
    }
}

impl Neg for Achieve {
    type Output = GoalFailure;
    fn neg(self) -> GoalFailure {
        GoalFailure(self.0)
    }
}

impl<K: kind::IsBelief> Neg for Atom<K> {
    type Output = Deletion;
    fn neg(self) -> Deletion {
        Deletion(self.expr())
    }
}

/// `?b`: a test goal on belief `b`.
pub fn test<K: kind::IsBelief>(belief: Atom<K>) -> TestGoal {
    TestGoal(belief.expr())
}

/// `+b` as a body step; what `agentspeak!` writes for `+b`, so that only a belief fits.
#[doc(hidden)]
pub fn added<K: kind::IsBelief>(belief: Atom<K>) -> Step {
    Step::AddBelief(belief.expr())
}

/// `not b`.
pub fn not<K: kind::IsBelief>(belief: Atom<K>) -> NotBelief {
    NotBelief(belief.expr())
}

/// A guard's code: receives the values of its variables, in order.
pub type GuardFn = Rc<dyn Fn(&[Term]) -> bool>;

/// A Rust action's code: receives its evaluated arguments.
pub type ActionFn = Rc<dyn Fn(&[Term]) -> Result<(), String>>;

/// The name closure guards carry until they are numbered (`guard#3`).
pub(crate) const CLOSURE_GUARD: &str = "guard";

/// A Rust guard in a context: code that runs in the strategy with the current bindings.
pub struct Guard {
    name: String,
    vars: Vec<&'static str>,
    code: GuardFn,
}

impl Guard {
    /// A guard named `name` over `vars`; normally built by [`guard`] or [`declare!`](crate::declare).
    pub fn new(name: impl Into<String>, vars: Vec<Var>, code: GuardFn) -> Guard {
        Guard { name: name.into(), vars: vars.into_iter().map(|v| v.0).collect(), code }
    }
}

/// Variables a closure guard can receive: one [`Var`] or a tuple of them, matching the
/// closure's parameters (annotate them: `|n: i64| n > 1`).
pub trait GuardVars<F, Args> {
    /// Wraps `code` so it reads its arguments from terms.
    fn guard(self, code: F) -> Guard;
}

macro_rules! guard_vars {
    ($(($($v:ident $t:ident $i:tt),+))*) => {$(
        impl<F, $($t: crate::FromTerm),+> GuardVars<F, ($($t,)+)> for ($(guard_vars!(@var $v)),+,)
        where F: Fn($($t),+) -> bool + 'static {
            fn guard(self, code: F) -> Guard {
                let vars = vec![$(self.$i),+];
                let call = move |args: &[Term]| -> bool {
                    let mut args = args.iter();
                    // A value of the wrong type (or a missing one) makes the guard false.
                    $(let Some(Ok($v)) = args.next().map($t::from_term) else { return false; };)+
                    code($($v),+)
                };
                Guard::new(CLOSURE_GUARD, vars, Rc::new(call))
            }
        }
    )*};
    (@var $v:ident) => { Var };
}
guard_vars!((a A 0) (a A 0, b B 1) (a A 0, b B 1, c C 2) (a A 0, b B 1, c C 2, d D 3));

impl<F, A: crate::FromTerm> GuardVars<F, A> for Var
where
    F: Fn(A) -> bool + 'static,
{
    fn guard(self, code: F) -> Guard {
        (self,).guard(code)
    }
}

/// A Rust guard over `vars` (a variable or a tuple of them): `guard(x, |n: i64| n > 1)`.
pub fn guard<V: GuardVars<F, Args>, F, Args>(vars: V, code: F) -> Guard {
    vars.guard(code)
}

/// An action step: performed by the environment, or by Rust code in the strategy.
pub struct Action {
    name: &'static str,
    args: Vec<Expr>,
    code: Option<ActionFn>,
}

impl Action {
    /// An environment action (the host's world performs it).
    pub fn external(name: &'static str, args: Vec<Expr>) -> Action {
        Action { name, args, code: None }
    }

    /// An action implemented by `code` in the strategy.
    pub fn rust(name: &'static str, args: Vec<Expr>, code: ActionFn) -> Action {
        Action { name, args, code: Some(code) }
    }
}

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
}

/// A conjunction of context literals, built with `&`.
pub struct Context(Vec<Condition>);

/// What can stand in a context.
pub trait IntoContext {
    /// Converts into a conjunction.
    fn into_context(self) -> Context;
}

impl IntoContext for Context {
    fn into_context(self) -> Context {
        self
    }
}

impl<K: kind::IsBelief> IntoContext for Atom<K> {
    fn into_context(self) -> Context {
        Context(vec![Condition::Belief(self.expr())])
    }
}

impl IntoContext for NotBelief {
    fn into_context(self) -> Context {
        Context(vec![Condition::NotBelief(self.0)])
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

/// `c1 & c2` for every context literal type.
macro_rules! conjunction {
    ($([$($g:tt)*] $t:ty),*) => {$(
        impl<$($g)* R: IntoContext> BitAnd<R> for $t {
            type Output = Context;
            fn bitand(self, rhs: R) -> Context {
                let mut all = self.into_context();
                all.0.extend(rhs.into_context().0);
                all
            }
        }
    )*};
}
conjunction!([] Context, [K: kind::IsBelief,] Atom<K>, [] NotBelief, [] Relation, [] Guard);

/// A triggering event with its variables still named.
pub struct Trigger {
    op: TriggerOp,
    kind: TriggerKind,
    atom: Expr,
}

/// What can trigger a plan.
pub trait IntoTrigger {
    /// Converts into a trigger.
    fn into_trigger(self) -> Trigger;
}

macro_rules! trigger {
    ($([$($g:tt)*] $t:ty => $op:ident $kind:ident |$s:ident| $atom:expr),*) => {$(
        impl<$($g)*> IntoTrigger for $t {
            fn into_trigger(self) -> Trigger {
                let $s = self;
                Trigger { op: TriggerOp::$op, kind: TriggerKind::$kind, atom: $atom }
            }
        }
        impl<$($g)* C: IntoContext> BitOr<C> for $t {
            type Output = Head;
            fn bitor(self, context: C) -> Head {
                Head { trigger: self.into_trigger(), context: context.into_context() }
            }
        }
        impl<$($g)* B: IntoBody> Shr<B> for $t {
            type Output = Plan;
            fn shr(self, body: B) -> Plan {
                Head { trigger: self.into_trigger(), context: Context(Vec::new()) } >> body
            }
        }
    )*};
}
trigger!(
    [] Achieve => Add Achieve |s| s.0,
    [] GoalFailure => Del Achieve |s| s.0,
    [K: kind::IsBelief,] Atom<K> => Add Belief |s| s.expr(),
    [] Deletion => Del Belief |s| s.0,
    [] TestGoal => Add Test |s| s.0
);

/// `trigger | context`, waiting for its body.
pub struct Head {
    trigger: Trigger,
    context: Context,
}

/// One body step.
pub enum Step {
    /// An action.
    Act(Action),
    /// `!g`.
    Achieve(Expr),
    /// `?b`.
    Test(Expr),
    /// `+b`.
    AddBelief(Expr),
    /// `-b`.
    DelBelief(Expr),
    /// A relation that must hold.
    Check(Expr),
}

/// What can be a body step.
pub trait IntoStep {
    /// Converts into a step.
    fn into_step(self) -> Step;
}

impl IntoStep for Step {
    fn into_step(self) -> Step {
        self
    }
}
impl IntoStep for Action {
    fn into_step(self) -> Step {
        Step::Act(self)
    }
}
impl IntoStep for Achieve {
    fn into_step(self) -> Step {
        Step::Achieve(self.0)
    }
}
impl IntoStep for TestGoal {
    fn into_step(self) -> Step {
        Step::Test(self.0)
    }
}
impl<K: kind::IsBelief> IntoStep for Atom<K> {
    fn into_step(self) -> Step {
        Step::AddBelief(self.expr())
    }
}
impl IntoStep for Deletion {
    fn into_step(self) -> Step {
        Step::DelBelief(self.0)
    }
}
impl IntoStep for Relation {
    fn into_step(self) -> Step {
        Step::Check(self.0)
    }
}

/// A plan body: `()` for `true`, a tuple of steps, or a `Vec<Step>`.
pub trait IntoBody {
    /// Converts into the list of steps.
    fn into_body(self) -> Vec<Step>;
}

impl IntoBody for Vec<Step> {
    fn into_body(self) -> Vec<Step> {
        self
    }
}

impl IntoBody for () {
    fn into_body(self) -> Vec<Step> {
        Vec::new()
    }
}

macro_rules! body_tuples {
    ($(($($t:ident $i:tt),+))*) => {$(
        impl<$($t: IntoStep),+> IntoBody for ($($t,)+) {
            fn into_body(self) -> Vec<Step> {
                vec![$(self.$i.into_step()),+]
            }
        }
    )*};
}
body_tuples!(
    (A 0)
    (A 0, B 1)
    (A 0, B 1, C 2)
    (A 0, B 1, C 2, D 3)
    (A 0, B 1, C 2, D 3, E 4)
    (A 0, B 1, C 2, D 3, E 4, F 5)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9, K 10)
    (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9, K 10, L 11)
);

impl<B: IntoBody> Shr<B> for Head {
    type Output = Plan;
    fn shr(self, body: B) -> Plan {
        Plan { label: None, head: self, body: body.into_body() }
    }
}

/// A plan, ready to join a [`Strategy`](crate::Strategy).
pub struct Plan {
    label: Option<String>,
    head: Head,
    body: Vec<Step>,
}

impl Plan {
    /// Gives the plan a label (`@name` in AgentSpeak).
    pub fn label(mut self, label: impl Into<String>) -> Plan {
        self.label = Some(label.into());
        self
    }

    /// Numbers this plan's variables and actions, registering guards and actions in `tables`.
    pub(crate) fn compile(self, tables: &mut crate::strategy::Tables) -> syntax::Plan {
        let mut vars = VarTable::default();
        let trigger = syntax::Trigger {
            op: self.head.trigger.op,
            kind: self.head.trigger.kind,
            atom: self.head.trigger.atom.to_term(&mut vars),
        };
        let context = self.head.context.0.into_iter().map(|c| match c {
            Condition::Belief(e) => syntax::Literal::Belief(e.to_term(&mut vars)),
            Condition::NotBelief(e) => syntax::Literal::NotBelief(e.to_term(&mut vars)),
            Condition::Relation(e) => syntax::Literal::Relation(e.to_term(&mut vars)),
            Condition::Guard(g) => syntax::Literal::Guard {
                args: g.vars.iter().map(|v| vars.index(v)).collect(),
                guard: tables.guard(g.name, g.vars.len() as u32, g.code),
            },
        });
        let context = context.collect();
        let body = self.body.into_iter().map(|s| match s {
            Step::Act(a) => syntax::Step::Act {
                args: a.args.iter().map(|e| e.to_term(&mut vars)).collect(),
                action: tables.action(a.name, a.args.len() as u32, a.code),
            },
            Step::Achieve(e) => syntax::Step::Achieve(e.to_term(&mut vars)),
            Step::Test(e) => syntax::Step::Test(e.to_term(&mut vars)),
            Step::AddBelief(e) => syntax::Step::AddBelief(e.to_term(&mut vars)),
            Step::DelBelief(e) => syntax::Step::DelBelief(e.to_term(&mut vars)),
            Step::Check(e) => syntax::Step::Check(e.to_term(&mut vars)),
        });
        let body = body.collect();
        syntax::Plan {
            label: self.label,
            annots: Vec::new(),
            trigger,
            context,
            body,
            var_names: vars.0,
        }
    }
}

/// Converts declared beliefs and goals into ground terms, for initial beliefs and goals.
pub(crate) fn ground<K>(atom: Atom<K>) -> Term {
    atom.expr().to_term(&mut VarTable::default())
}

impl<K> IntoExpr for Atom<K> {
    fn into_expr(self) -> Expr {
        self.expr()
    }
}

/// What a Rust action may return: `()` (always succeeds) or a `Result` whose error fails it.
pub trait ActionResult {
    /// Converts into the action's outcome.
    fn into_result(self) -> Result<(), String>;
}

impl ActionResult for () {
    fn into_result(self) -> Result<(), String> {
        Ok(())
    }
}

impl<E: std::fmt::Display> ActionResult for Result<(), E> {
    fn into_result(self) -> Result<(), String> {
        self.map_err(|e| e.to_string())
    }
}
