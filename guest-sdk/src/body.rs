//! Plan bodies: steps, and the blocks `if`/`elif`/`else`, `while` and `for`.

use crate::context::{Context, IntoContext};
use crate::ia::{Command, Query};
use crate::plan::{Achieve, AchieveNew, Action, Atom, Deletion, TestGoal, kind};
use crate::term::{Expr, Relation, with_tuples};

/// One body step.
pub enum Step {
    /// An action.
    Act(Action),
    /// `!g`.
    Achieve(Expr),
    /// `!!g`.
    AchieveNew(Expr),
    /// `?b`.
    Test(Expr),
    /// `+b`.
    AddBelief(Expr),
    /// `+>b`.
    AddBeliefLast(Expr),
    /// `-b`.
    DelBelief(Expr),
    /// `-+b`.
    ReplaceBelief(Expr),
    /// A relation that must hold.
    Check(Expr),
    /// `.name(args)`: an internal action.
    Internal(Command),
    /// `if (c) {..} elif (c) {..} else {..}`.
    If(If),
    /// `while (c) {..}`.
    While(Context, Vec<Step>),
    /// `for (c) {..}`.
    For(Context, Vec<Step>),
}

/// `+b` as a body step; what `agentspeak!` writes for `+b`, so that only a belief fits.
#[doc(hidden)]
pub fn added<K: kind::IsBelief>(belief: Atom<K>) -> Step {
    Step::AddBelief(belief.expr())
}

/// `-+b(X)`: removes the first belief with `b`'s functor and arity, then adds `b(X)`.
pub fn replace<K: kind::IsBelief>(belief: Atom<K>) -> Step {
    Step::ReplaceBelief(belief.expr())
}

/// `+>b`: adds the belief after all the others (a bare `b` adds it first, as `+b` does).
pub fn add_last<K: kind::IsBelief>(belief: Atom<K>) -> Step {
    Step::AddBeliefLast(belief.expr())
}

/// `if (condition) { body }`, to which [`If::elif`] and [`If::otherwise`] add branches.
pub fn when(condition: impl IntoContext, body: impl IntoBody) -> If {
    If { branches: vec![(condition.into_context(), body.into_body())], otherwise: Vec::new() }
}

/// `while (condition) { body }`: the body again and again while the condition holds.
pub fn repeat_while(condition: impl IntoContext, body: impl IntoBody) -> Step {
    Step::While(condition.into_context(), body.into_body())
}

/// `for (condition) { body }`: the body once per solution of the condition, in order.
pub fn for_each(condition: impl IntoContext, body: impl IntoBody) -> Step {
    Step::For(condition.into_context(), body.into_body())
}

/// `if (c) {..} elif (c) {..} else {..}`: the first branch whose condition holds runs.
pub struct If {
    pub(crate) branches: Vec<(Context, Vec<Step>)>,
    pub(crate) otherwise: Vec<Step>,
}

impl If {
    /// `elif (condition) { body }`: tried when the branches before it do not hold.
    pub fn elif(mut self, condition: impl IntoContext, body: impl IntoBody) -> If {
        self.branches.push((condition.into_context(), body.into_body()));
        self
    }

    /// `else { body }`: runs when no branch holds.
    pub fn otherwise(mut self, body: impl IntoBody) -> If {
        self.otherwise = body.into_body();
        self
    }
}

/// What can be a body step.
pub trait IntoStep {
    /// Converts into a step.
    fn into_step(self) -> Step;
}

macro_rules! steps {
    ($([$($g:tt)*] $t:ty => |$s:ident| $step:expr),*) => {$(
        impl<$($g)*> IntoStep for $t {
            fn into_step(self) -> Step {
                let $s = self;
                $step
            }
        }
    )*};
}
steps!(
    [] Step => |s| s,
    [] Action => |s| Step::Act(s),
    [] Achieve => |s| Step::Achieve(s.0),
    [] AchieveNew => |s| Step::AchieveNew(s.0),
    [] TestGoal => |s| Step::Test(s.0),
    [K: kind::IsBelief] Atom<K> => |s| Step::AddBelief(s.expr()),
    [] Deletion => |s| Step::DelBelief(s.0),
    [] Relation => |s| Step::Check(s.0),
    [] Command => |s| Step::Internal(s),
    [] Query => |s| Step::Internal(s.0),
    [] If => |s| Step::If(s)
);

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

macro_rules! body_tuples {
    ($(($($t:ident $i:tt),*))*) => {$(
        impl<$($t: IntoStep),*> IntoBody for ($($t,)*) {
            fn into_body(self) -> Vec<Step> {
                vec![$(self.$i.into_step()),*]
            }
        }
    )*};
}
with_tuples!(body_tuples);
