//! The replay's data, field by field. `docs/replay.md` describes the same format as JSON.
//!
//! Units: millimetres for lengths and positions, radians for angles, steps for time (a step is
//! [`Header::step_ms`] milliseconds of match time). The table's origin is one corner, `x` runs
//! along its 3000 mm side, `y` along its 2100 mm side, and angles turn counter-clockwise from
//! `+x` towards `+y` (the viewer draws `y` upwards).
//!
//! Only steps where something changed are recorded, plus a keyframe every
//! [`Header::keyframe_every`] steps that holds the whole state (every pose, every element,
//! each robot's beliefs, intentions and score). The state at step `n` is the last keyframe at
//! or before `n` with the recorded steps after it, up to `n`, applied in order.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// What a replay says before its first step: the table, the field configuration and the teams.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The table's geometry, as far as the viewer needs it to draw.
    pub table: Table,
    /// The field configuration, `SIDE:CENTRE` (Eurobot 2010's side card 1-9 and centre card
    /// 1-4, e.g. `"3:2"`).
    pub config: String,
    /// The seed of the match's documented sources of variation.
    pub seed: u64,
    /// Match time per step, in milliseconds (10 for the 100 Hz simulation).
    pub step_ms: u32,
    /// A keyframe is recorded at every step whose index is a multiple of this (at least 1).
    pub keyframe_every: u32,
    /// The teams, in display order; each has one robot.
    pub teams: Vec<Team>,
    /// Every element on the table; each step refers to them by id.
    pub elements: Vec<ElementInfo>,
}

/// The table: a `width` x `height` mm rectangle with its marked areas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// Along `x`, in mm (3000).
    pub width: f64,
    /// Along `y`, in mm (2100).
    pub height: f64,
    /// Where each team's robot starts.
    pub start_areas: Vec<Area>,
    /// Where each team's robot unloads what it scores.
    pub bins: Vec<Area>,
}

/// An axis-aligned rectangle belonging to a team.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// The team's [`Team::id`].
    pub team: String,
    /// The corner with the smallest coordinates, in mm.
    pub x: f64,
    /// The corner with the smallest coordinates, in mm.
    pub y: f64,
    /// Along `x`, in mm.
    pub width: f64,
    /// Along `y`, in mm.
    pub height: f64,
}

/// A team: its colour, its strategy and its robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Team {
    /// How steps refer to the team and its robot: `"blue"`, `"yellow"`.
    pub id: String,
    /// A CSS colour for drawing it, e.g. `"#1f5fbf"`.
    pub colour: String,
    /// The strategy's name (its component's), e.g. `"corn2010"`.
    pub strategy: String,
    /// The robot's footprint.
    pub robot: RobotShape,
}

/// A robot's footprint: a rectangle centred on its pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotShape {
    /// Across the robot, in mm.
    pub width: f64,
    /// Along its heading, in mm.
    pub length: f64,
}

/// What an element is, for as long as the replay lasts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementInfo {
    /// How steps refer to it, e.g. `"c7"`.
    pub id: String,
    /// What it is.
    pub kind: ElementKind,
    /// Its radius seen from above, in mm.
    pub radius: f64,
}

/// The kinds of element on a Eurobot 2010 table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// A real ear of corn (scores).
    CornWhite,
    /// A fake ear of corn (scores nothing).
    CornBlack,
    /// A tomato.
    Tomato,
    /// An orange.
    Orange,
}

/// A robot's position and heading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// In mm.
    pub x: f64,
    /// In mm.
    pub y: f64,
    /// Heading in radians, counter-clockwise from `+x`.
    pub theta: f64,
}

/// Where an element is at the end of a step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementState {
    /// The element's [`ElementInfo::id`].
    pub id: String,
    /// Its centre, in mm (for a carried element, where it is in or under the robot).
    pub x: f64,
    /// Its centre, in mm.
    pub y: f64,
    /// Whether it lies on the table, is carried, or has been unloaded in a bin.
    pub place: Place,
}

/// Where an element is. In JSON: `"table"`, `{"carried_by": "blue"}`, `{"in_bin": "blue"}`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Place {
    /// On the table.
    Table,
    /// Carried by this team's robot.
    CarriedBy(String),
    /// In this team's bin.
    InBin(String),
}

/// One recorded step: what changed during it, and the state at its end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The step's index: it happens at match time `step * step_ms` ms (what the strategies'
    /// clock reads during it). Recorded steps are in increasing order; the first is 0.
    pub step: u64,
    /// Whether this is a keyframe: every pose, element, belief base, intention list and
    /// score is recorded in full. Absent means `false`.
    #[serde(default, skip_serializing_if = "is_false")]
    pub keyframe: bool,
    /// The robots with something recorded in this step (all of them in a keyframe), in the
    /// header's team order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub robots: Vec<RobotStep>,
    /// The elements whose state changed (all of them in a keyframe), in the header's order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub elements: Vec<ElementState>,
}

/// One robot in one step. Absent fields are unchanged (or, for lists, empty).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotStep {
    /// The robot's team.
    pub team: String,
    /// Its pose at the end of the step, when it changed (always in a keyframe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// What happened in its mind during the step, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mind: Vec<MindEvent>,
    /// Changes to the team's score during the step, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scored: Vec<ScoreChange>,
    /// Keyframes only: the team's score at the end of the step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<i64>,
    /// Keyframes only: the whole belief base at the end of the step, in AgentSpeak syntax,
    /// in the engine's order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beliefs: Option<Vec<String>>,
    /// The intentions at the end of the step, when they changed (always in a keyframe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intentions: Option<Vec<Intention>>,
}

/// A change of a team's score.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScoreChange {
    /// Points won (negative: lost).
    pub points: i64,
    /// Why, for humans: `"tomato t3 in the bin"`.
    pub reason: String,
}

/// One thing that happened in a robot's mind. In JSON an object whose `"kind"` is the
/// variant's name in snake case (`{"kind": "belief_added", "belief": "at(1,2)"}`). All text is
/// AgentSpeak syntax as the engine prints it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MindEvent {
    /// An event was generated and queued: `+white_corn("c0")`, `+!go`.
    Event {
        /// The event.
        event: String,
    },
    /// A belief was added (by a plan, an action or perception).
    BeliefAdded {
        /// The belief.
        belief: String,
    },
    /// A belief was removed.
    BeliefRemoved {
        /// The belief.
        belief: String,
    },
    /// A plan was chosen for an event.
    PlanSelected {
        /// The event, instantiated: `+!grab_corn("c0")`.
        event: String,
        /// The plan's index in source order.
        plan: u32,
        /// The plan's source: `+!grab_corn(X) : white_corn(X) <- reach_corn(X); pick_corn.`
        source: String,
        /// The intention it runs in.
        intention: u64,
    },
    /// A new intention was created.
    IntentionStarted {
        /// The intention.
        intention: u64,
    },
    /// An intention stopped running until something happens.
    IntentionSuspended {
        /// The intention.
        intention: u64,
        /// What it waits for: `go_to(1200,800)`.
        reason: String,
    },
    /// A suspended intention can run again.
    IntentionResumed {
        /// The intention.
        intention: u64,
    },
    /// An intention finished its last plan.
    IntentionEnded {
        /// The intention.
        intention: u64,
    },
    /// An intention was dropped after a failure nothing handled.
    IntentionDropped {
        /// The intention.
        intention: u64,
        /// Why.
        reason: String,
    },
    /// An action was issued. Its outcome follows, in this step or (a durative action) later.
    ActionIssued {
        /// Identifies the action in its outcome.
        id: u64,
        /// The intention issuing it.
        intention: u64,
        /// The action: `reach_corn("c0")`.
        action: String,
    },
    /// An action succeeded.
    ActionDone {
        /// The [`MindEvent::ActionIssued`] id.
        id: u64,
        /// The action.
        action: String,
    },
    /// An action failed; the plan that issued it fails.
    ActionFailed {
        /// The [`MindEvent::ActionIssued`] id.
        id: u64,
        /// The action.
        action: String,
        /// Why: `"blocked by the opponent"`.
        reason: String,
    },
    /// A goal failed and a `-!g` plan is looked for.
    GoalFailed {
        /// The goal.
        goal: String,
        /// Why.
        reason: String,
    },
    /// A line the strategy logged.
    Log {
        /// The line.
        message: String,
    },
    /// Something the strategy's author should know (the engine's warnings).
    Warning {
        /// The warning.
        message: String,
    },
    /// The strategy faulted (a trap, an exhausted budget): its robot thinks no more.
    Fault {
        /// The fault, naming the strategy, the limit and where.
        message: String,
    },
}

/// An intention: a stack of plan instances.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intention {
    /// The intention's id, as in [`MindEvent`]s.
    pub id: u64,
    /// Whether it can run.
    pub state: IntentionState,
    /// Its plans, the bottom (the plan for the event that started it) first and the running
    /// one last.
    pub stack: Vec<PlanInstance>,
}

/// Whether an intention can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntentionState {
    /// It can run its next step.
    Runnable,
    /// It waits for a plan for the sub-goal it posted.
    AwaitingPlan,
    /// It waits for a durative action to end.
    AwaitingAction,
    /// It waits for time to pass (`.wait`).
    AwaitingTime,
}

/// One plan on an intention's stack.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanInstance {
    /// The plan's index in source order.
    pub plan: u32,
    /// The plan's source, as in [`MindEvent::PlanSelected`].
    pub source: String,
    /// The event it handles, instantiated: `+!grab_corn("c0")`.
    pub event: String,
    /// Index of the body formula it is at (0 is the first): the one running, such as a pending
    /// action or a sub-goal being achieved, or else the next to run.
    pub step: u32,
}

/// How the match ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct End {
    /// Steps played: the match lasted `steps * step_ms` ms and its last step is `steps - 1`.
    pub steps: u64,
    /// Each team's final score, by team id.
    pub score: BTreeMap<String, i64>,
}

fn is_false(b: &bool) -> bool {
    !*b
}
