//! The operator builder: the paper's method in Rust, extended to Jason's language.
//!
//! | AgentSpeak          | builder                                               |
//! |---------------------|-------------------------------------------------------|
//! | `+!g` / `-!g`       | `!g()` / `-!g()` (triggers)                           |
//! | `+b` / `-b`         | `b()` / `-b()` (triggers and body steps)              |
//! | `+?b` / `-?b`       | `test(b())` / `-test(b())` (triggers)                 |
//! | `t : c1 & c2`       | `t \| c1 & c2`                                        |
//! | `t : c1 \| c2`      | `t \| c1 \| c2`; nested: `or(c1, c2)`                 |
//! | `not b`, `not (a & b)` | `not(b())`, `not(a() & b())`                       |
//! | `X > 1`             | `x.gt(1)`, or a Rust guard `guard(x, \|n: i64\| n > 1)` |
//! | `<- s1; s2`         | `>> (s1, s2)`; `<- true` is `>> ()`                   |
//! | `!g` / `!!g` / `?b` | `!g()` / `!!g()` / `test(b())` (body steps)           |
//! | `-+b` / `+>b`       | `replace(b())` / `add_last(b())`                      |
//! | `.print(X)`, `.member(X, L)` | `ia::print(x)`, `ia::member(x, l)` (see [`crate::ia`]) |
//! | `if (c) {..} elif (c) {..} else {..}` | `when(c, (..)).elif(c, (..)).otherwise((..))` |
//! | `while (c) {..}` / `for (c) {..}` | `repeat_while(c, (..))` / `for_each(c, (..))` |
//! | `@l[atomic] +!g ..` | `(!g() >> ..).label("l").atomic()`                    |
//! | `b(X)[source(S)]`   | `b(x).annotated(source(s))`                           |
//! | `~b`                | `strong_not(b())`                                     |
//! | `{+b}` (a term)     | `event(b())`                                          |
//! | `head :- body.`     | `Strategy::rule(head, body)`                          |
//!
//! Rust has no unary `+`, so **a bare belief or goal means addition** everywhere (addition is
//! what nearly every trigger and belief update is); unary `-` marks deletion (or goal failure).
//! Precedence matches the paper's Python: `&` binds tighter than `|`, and the head needs
//! parentheses before `>>`: `(!grab_corn(x) | white_corn(x)) >> (reach_corn(x), pick_corn())`.

use std::marker::PhantomData;
use std::ops::{BitOr, Neg, Not, Shr};
use std::rc::Rc;

use profeta_syntax as syntax;
use syntax::{Term, TriggerKind, TriggerOp};

pub use crate::body::{If, IntoBody, IntoStep, Step, add_last, for_each, repeat_while, replace};
pub use crate::body::{added, when};
pub use crate::context::{Condition, Context, IntoContext, not, or};
use crate::term::{Expr, IntoArgs, IntoExpr, Var, VarTable};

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
    /// Strong negation: `~functor(args)`.
    negated: bool,
    annots: Vec<Expr>,
    kind: PhantomData<K>,
}

impl<K> Atom<K> {
    /// An atom; normally called by the functions that [`declare!`](crate::declare) generates.
    pub fn new(functor: &'static str, args: Vec<Expr>) -> Self {
        Atom { functor, args, negated: false, annots: Vec::new(), kind: PhantomData }
    }

    /// The atom with Jason annotations, `b(X)[source(S)]`: one annotation or a tuple of them.
    /// As a pattern (trigger, context, test goal) its annotations must be among the belief's.
    pub fn annotated(mut self, annots: impl IntoArgs) -> Self {
        self.annots.extend(annots.into_args());
        self
    }

    pub(crate) fn expr(self) -> Expr {
        let functor = match self.negated {
            true => format!("{}{}", syntax::STRONG_NEGATION, self.functor),
            false => self.functor.to_string(),
        };
        Expr::Compound(functor, self.args).annotated(self.annots)
    }
}

/// `~b`: the strong negation of `b`, a belief (or goal) of its own with its own events
/// (`+~b`), as in Jason. The negation of a negation is the atom itself.
pub fn strong_not<K>(mut atom: Atom<K>) -> Atom<K> {
    atom.negated = !atom.negated;
    atom
}

/// `!g`: an achievement goal, as a trigger (`+!g`) or a body step.
pub struct Achieve(pub(crate) Expr);

/// `!!g`: an achievement goal posted as a new intention, as a body step.
pub struct AchieveNew(pub(crate) Expr);

/// `-!g`: the failure of an achievement goal, as a trigger.
pub struct GoalFailure(Expr);

/// `-b`: a belief deletion, as a trigger or a body step.
pub struct Deletion(pub(crate) Expr);

/// `?b`: a test goal, as a trigger (`+?b`) or a body step.
pub struct TestGoal(pub(crate) Expr);

/// `-?b`: the failure of a test goal, as a trigger.
pub struct TestFailure(Expr);

impl<K: kind::IsGoal> Not for Atom<K> {
    type Output = Achieve;
    fn not(self) -> Achieve {
        Achieve(self.expr())
    }
}

impl Not for Achieve {
    type Output = AchieveNew;
    fn not(self) -> AchieveNew {
        AchieveNew(self.0)
    }
}

impl Neg for Achieve {
    type Output = GoalFailure;
    fn neg(self) -> GoalFailure {
        GoalFailure(self.0)
    }
}

impl Neg for TestGoal {
    type Output = TestFailure;
    fn neg(self) -> TestFailure {
        TestFailure(self.0)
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

/// A guard's code: receives the values of its variables, in order.
pub type GuardFn = Rc<dyn Fn(&[Term]) -> bool>;

/// A Rust action's code: receives its evaluated arguments.
pub type ActionFn = Rc<dyn Fn(&[Term]) -> Result<(), String>>;

/// The name closure guards carry until they are numbered (`guard#3`).
pub(crate) const CLOSURE_GUARD: &str = "guard";

/// A Rust guard in a context: code that runs in the strategy with the current bindings.
pub struct Guard {
    pub(crate) name: String,
    pub(crate) vars: Vec<&'static str>,
    pub(crate) code: GuardFn,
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
    pub(crate) name: &'static str,
    pub(crate) args: Vec<Expr>,
    pub(crate) code: Option<ActionFn>,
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

/// A triggering event with its variables still named.
pub struct Trigger {
    pub(crate) op: TriggerOp,
    pub(crate) kind: TriggerKind,
    pub(crate) atom: Expr,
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
                Head { trigger: self.into_trigger(), context: Context::default() } >> body
            }
        }
    )*};
}
trigger!(
    [] Achieve => Add Achieve |s| s.0,
    [] GoalFailure => Del Achieve |s| s.0,
    [K: kind::IsBelief,] Atom<K> => Add Belief |s| s.expr(),
    [] Deletion => Del Belief |s| s.0,
    [] TestGoal => Add Test |s| s.0,
    [] TestFailure => Del Test |s| s.0
);

/// A trigger written as a term, `{+b}`, for internal actions that take events:
/// `ia::wait(event(b()))` is `.wait({+b})`, `event(!g())` is `{+!g}`.
pub fn event(trigger: impl IntoTrigger) -> Expr {
    let Trigger { op, kind, atom } = trigger.into_trigger();
    let prefix = syntax::Trigger { op, kind, atom: Term::Int(0) }.prefix();
    Expr::Compound(format!("{{{prefix}}}"), vec![atom])
}

/// `trigger | context`, waiting for its body.
pub struct Head {
    pub(crate) trigger: Trigger,
    pub(crate) context: Context,
}

/// `trigger | c1 | c2`: the context so far, or another alternative (`+t : c1 | c2`).
impl<C: IntoContext> BitOr<C> for Head {
    type Output = Head;
    fn bitor(self, alternative: C) -> Head {
        Head { trigger: self.trigger, context: or(self.context, alternative) }
    }
}

impl<B: IntoBody> Shr<B> for Head {
    type Output = Plan;
    fn shr(self, body: B) -> Plan {
        Plan { label: None, annots: Vec::new(), head: self, body: body.into_body() }
    }
}

/// A plan, ready to join a [`Strategy`](crate::Strategy).
pub struct Plan {
    pub(crate) label: Option<String>,
    pub(crate) annots: Vec<Expr>,
    pub(crate) head: Head,
    pub(crate) body: Vec<Step>,
}

impl Plan {
    /// Gives the plan a label (`@name` in AgentSpeak).
    pub fn label(mut self, label: impl Into<String>) -> Plan {
        self.label = Some(label.into());
        self
    }

    /// Annotates the plan's label (`@name[annots]`): one annotation or a tuple of them. The
    /// engine runs `atomic` (see [`Plan::atomic`]) and refuses the others at load.
    pub fn annotated(mut self, annots: impl IntoArgs) -> Plan {
        self.annots.extend(annots.into_args());
        self
    }

    /// `@name[atomic]`: while this plan runs, its intention is the only one to advance.
    pub fn atomic(self) -> Plan {
        self.annotated(crate::atom("atomic"))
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
