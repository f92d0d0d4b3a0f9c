//! What the engine shows the host: the environment it acts through, what actions return,
//! the trace of what happened, views of intentions, quotas, and load errors.

use profeta_syntax::{self as syntax, ActionDecl};

use crate::knowledge::Knowledge;
use crate::term::Term;
#[cfg(doc)]
use crate::{Agent, Program};

/// A fault in the strategy's code (a trap, an exhausted budget): the agent cannot go on.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Fault(pub String);

/// How an action ended, or that it is still under way.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// It succeeded.
    Done,
    /// It failed; the plan fails with this reason.
    Failed(String),
    /// It takes time (a durative action): the intention waits until the environment calls
    /// [`Agent::finish_action`] with the request's ticket. Other intentions keep running.
    Pending,
}

/// An action the engine asks the environment to perform.
pub struct ActionRequest<'a> {
    /// The action's id in the program's table.
    pub id: u32,
    /// Its declaration.
    pub decl: &'a ActionDecl,
    /// Its evaluated arguments.
    pub args: &'a [Term],
    /// Identifies the request if the outcome is [`Outcome::Pending`].
    pub ticket: u64,
}

/// Everything the engine cannot do by itself.
pub trait Environment {
    /// Performs an action. Belief changes made through `kb` raise events.
    fn act(&mut self, kb: &mut Knowledge, request: ActionRequest<'_>) -> Result<Outcome, Fault>;

    /// Evaluates Rust guard `id` on `args` (values of the guard's variables; unbound ones are
    /// `Term::Var`).
    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault>;

    /// What `.nano_time` answers, read when it is called; `None` (the default) answers the
    /// clock set with [`Agent::set_clock`](crate::Agent::set_clock). `profeta run
    /// --wall-clock` and the benchmarks read the wall clock here, so that no cycle pays for
    /// reading it.
    fn nano_time(&mut self) -> Option<i64> {
        None
    }
}

/// What happened, for logs and replays.
#[derive(Debug, Clone, PartialEq)]
pub enum Trace {
    /// An event was generated: an external goal, a belief change some plan is relevant for,
    /// a sub-goal (`!g`, `?g`), or a goal's failure when a failure plan is relevant for it.
    /// Shown as a trigger: `+!go`, `+white_corn("c0")`, `-!grab("c1")`.
    Event(String),
    /// A belief was added (by a plan, an action or perception).
    BeliefAdded(String),
    /// A belief was removed.
    BeliefRemoved(String),
    /// A plan was chosen for an event.
    PlanSelected {
        /// The event, e.g. `+!grab_corn("c0")`.
        event: String,
        /// Index of the plan in source order.
        plan: usize,
        /// The intention it runs in.
        intention: u64,
    },
    /// A new intention was created.
    IntentionStarted(u64),
    /// An intention finished its last plan.
    IntentionEnded(u64),
    /// An intention was dropped after a failure nothing handled.
    IntentionDropped {
        /// The intention.
        intention: u64,
        /// Why.
        reason: String,
    },
    /// An action was issued. Its outcome ([`Trace::ActionDone`], [`Trace::ActionFailed`])
    /// follows in the same cycle, or, for a durative action, when [`Agent::finish_action`]
    /// reports it (the intention is [`Trace::IntentionSuspended`] meanwhile).
    Action {
        /// The intention issuing it.
        intention: u64,
        /// The request's [`ActionRequest::ticket`], which names the action in its outcome.
        ticket: u64,
        /// The action, e.g. `reach_corn("c0")`.
        action: String,
    },
    /// An action succeeded.
    ActionDone {
        /// The [`Trace::Action`] ticket.
        ticket: u64,
        /// The action, as in [`Trace::Action`].
        action: String,
    },
    /// An action failed; the plan that issued it fails.
    ActionFailed {
        /// The [`Trace::Action`] ticket.
        ticket: u64,
        /// The action, as in [`Trace::Action`].
        action: String,
        /// Why.
        reason: String,
    },
    /// An intention waits for a durative action (its outcome was [`Outcome::Pending`]).
    IntentionSuspended {
        /// The intention.
        intention: u64,
        /// What it waits for: the action, as in [`Trace::Action`], e.g. `go_to(1200,800)`.
        reason: String,
    },
    /// An intention suspended for a durative action goes on, now that
    /// [`Agent::finish_action`] reported the action's end (on a failure, failure handling
    /// follows).
    IntentionResumed(u64),
    /// A goal failed and a `-!g` plan takes over.
    GoalFailed {
        /// The goal.
        goal: String,
        /// Why.
        reason: String,
    },
    /// Something the strategy's author should know (e.g. an external goal with no plan).
    Warning(String),
    /// A line the program printed (`.print`, `.println`).
    Print(String),
    /// The program ended the run (`.stopMAS`).
    Stopped,
}

/// A read-only view of an intention, from [`Agent::intentions`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IntentionView {
    /// The intention's id, as in [`Trace`].
    pub id: u64,
    /// Whether it can run, or what it waits for.
    pub state: IntentionStatus,
    /// Its plan instances, the bottom one (the plan for the event that started it) first and
    /// the running one last. Empty for a moment when a tail call replaced the only plan and
    /// its event is not yet handled.
    pub stack: Vec<FrameView>,
}

/// Whether an intention can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntentionStatus {
    /// It can run its next step.
    Runnable,
    /// It waits for a plan for the event it posted (a sub-goal, or a belief change its plan
    /// made, handled on top of it).
    AwaitingPlan,
    /// It waits for a durative action to end ([`Agent::finish_action`]).
    AwaitingAction,
    /// It waits for time to pass (`.wait(ms)`).
    AwaitingTime,
}

/// One plan instance on an intention's stack.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameView {
    /// The plan's index in source order (in [`Program::plans`]).
    pub plan: usize,
    /// The plan's trigger with the instance's bindings, e.g. `+!grab_corn("c0")`.
    pub event: String,
    /// Index of the body step it is at (0 is the first): the one running (a pending action,
    /// or a sub-goal or belief change being handled by the plans above), or else the next to
    /// run. Equal to the body's length when no step is left (an empty plan about to end).
    pub step: usize,
}

/// Limits on what one agent may use, so a runaway program is stopped with a message instead
/// of exhausting the host. Checked where they can be exceeded; see [`Agent::cycle`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Quotas {
    /// Plans in the program, checked at load.
    pub plans: usize,
    /// Live intentions.
    pub intentions: usize,
    /// Plans on one intention's stack.
    pub stack_depth: usize,
    /// Pending events.
    pub events: usize,
    /// Beliefs held.
    pub beliefs: usize,
    /// Beliefs added in one reasoning cycle (by plans, actions, guards or perception).
    pub beliefs_per_cycle: usize,
    /// Beliefs tried against context literals in one reasoning cycle: the engine's own work,
    /// which no fuel counts (a context of k literals over n beliefs can cost n^k).
    pub matches_per_cycle: usize,
    /// Nodes in one term a plan adds as a belief, posts as a goal, passes to an action or
    /// builds in a query (`.concat`, `.findall`).
    pub term_nodes: usize,
    /// Nesting depth of such a term.
    pub term_depth: usize,
    /// Bytes in such a term: 16 a node, and the text of its strings.
    pub term_bytes: usize,
    /// Rule calls nested in one search (a rule whose body calls a rule, and so on).
    pub rule_depth: usize,
    /// Work the engine does for the agent in one reasoning cycle, in units: one per
    /// instruction run, per belief or rule tried, per node unified, copied or compared. It
    /// stops a runaway deterministically, at the same cycle whatever the machine's speed.
    pub work_per_cycle: u64,
}

impl Quotas {
    /// The most nodes in any term the engine builds along the way (to print, compare or
    /// match it): 16 times [`Quotas::term_nodes`], and at least 65,536. Terms kept stay
    /// within `term_nodes`; this is the net under the memory one step can take, when
    /// bindings that share their parts would unfold into a term of 2^n nodes.
    pub fn built_term_nodes(&self) -> u32 {
        let nodes = self.term_nodes.saturating_mul(16).max(1 << 16);
        u32::try_from(nodes).unwrap_or(u32::MAX)
    }
}

impl Default for Quotas {
    fn default() -> Self {
        Quotas {
            plans: 10_000,
            intentions: 1_000,
            stack_depth: 10_000,
            events: 10_000,
            beliefs: 1_000_000,
            beliefs_per_cycle: 10_000,
            matches_per_cycle: 10_000_000,
            term_nodes: 10_000,
            term_depth: 100,
            term_bytes: 1 << 20,
            rule_depth: 10_000,
            work_per_cycle: 50_000_000,
        }
    }
}

/// Why a program cannot run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProgramError {
    /// A broken reference in the plan data.
    #[error("invalid program: {0}")]
    Invalid(#[from] syntax::ValidationError),
    /// A construct this engine does not run yet.
    #[error("the program uses {0}, which this engine does not run")]
    Unsupported(String),
    /// More plans than [`Quotas::plans`].
    #[error("the program has {plans} plans, over the limit of {limit}")]
    TooManyPlans {
        /// Plans in the program.
        plans: usize,
        /// The quota.
        limit: usize,
    },
}
