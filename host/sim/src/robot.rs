//! The robot interface: one trait, [`Robot`], that the simulated table implements
//! ([`SimRobot`](crate::SimRobot)) and the robot link (`profeta-link`) implements too.
//!
//! # Contract
//!
//! - **Frame.** Field millimetres and radians ([`field`](crate::field)): positions from the
//!   front-left corner, headings counter-clockwise from +x. Both teams use the same frame; a
//!   strategy that wants its own side's view mirrors with [`mirror_point`](crate::mirror_point).
//! - **Durative commands.** Every command returns at once with a [`CommandId`] (1, 2, 3, .. per
//!   robot, in issue order) and finishes later: its [`Completion`] arrives in a later
//!   [`RobotReport`], [`Outcome::Done`] or [`Outcome::Failed`] with a [`FailReason`]. Every
//!   command issued gets exactly one completion.
//! - **Two slots.** Motion commands (`go_to`, `rotate_to`, `stop`) share one slot and
//!   manipulator commands (`pick_corn`, `pick_tomato`, `unload`) another; the slots run at the
//!   same time. A new command in a busy slot cancels the running one, which fails with
//!   [`FailReason::Superseded`], even if the new one then fails at once (a pick with nothing
//!   in reach). A command whose argument is not finite fails alone
//!   ([`FailReason::InvalidArgument`]).
//! - **Reports.** [`Robot::poll`] returns the completions since the previous poll, oldest first,
//!   and the latest sensor readings.

use std::fmt;

use nalgebra::{Isometry2, Point2};
use serde::{Deserialize, Serialize};

use crate::field::{ElementId, ElementKind};

/// Identifies a command issued to one robot: 1 for the first, then 2, 3, ...
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct CommandId(pub u32);

impl fmt::Display for CommandId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// A command to a robot's actuators.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "snake_case")]
pub enum Command {
    /// Turn on the spot to face `target`, then drive to it (field mm). Done when the robot's
    /// centre is there; fails if blocked or too slow.
    GoTo {
        /// Where the robot's centre should end, in field millimetres.
        target: Point2<f64>,
    },
    /// Turn on the spot to `heading` (radians, counter-clockwise from +x).
    RotateTo {
        /// The heading to face.
        heading: f64,
    },
    /// Brake to a standstill; done when the robot no longer moves.
    Stop,
    /// Pick the nearest white ear of corn within reach in front of the robot into the tank.
    PickCorn,
    /// Pick the nearest tomato within reach in front of the robot into the tank.
    PickTomato,
    /// Open the tank over a bin: everything in the tank goes into that bin.
    Unload,
}

/// The two groups of actuators, each running at most one command at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Slot {
    /// The drive: `go_to`, `rotate_to`, `stop`.
    Motion,
    /// The grabber and the tank: `pick_corn`, `pick_tomato`, `unload`.
    Manipulator,
}

impl Command {
    /// The slot the command runs in.
    pub fn slot(&self) -> Slot {
        match self {
            Command::GoTo { .. } | Command::RotateTo { .. } | Command::Stop => Slot::Motion,
            Command::PickCorn | Command::PickTomato | Command::Unload => Slot::Manipulator,
        }
    }

    /// The command's name in snake case (`go_to`, `rotate_to`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Command::GoTo { .. } => "go_to",
            Command::RotateTo { .. } => "rotate_to",
            Command::Stop => "stop",
            Command::PickCorn => "pick_corn",
            Command::PickTomato => "pick_tomato",
            Command::Unload => "unload",
        }
    }
}

/// Why a command failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailReason {
    /// A newer command in the same slot replaced it.
    Superseded,
    /// The robot pushed against something (wall, fixed ear, tree, the other robot) and could
    /// not move on.
    Blocked,
    /// The motion took far longer than expected (pushed around, or pushing a heavy load).
    Timeout,
    /// Nothing pickable of the asked kind was within reach, at the start or at the end of the
    /// pick. Fake ears are never pickable.
    NothingToPick,
    /// The tank is full.
    TankFull,
    /// The robot was not at a bin, at the start or at the end of the unload.
    NotAtBin,
    /// The match is over: commands still running at 90 s, and any issued afterwards, fail.
    MatchOver,
    /// An argument was not a finite number. Such a command is rejected on its own: it does not
    /// supersede the running one.
    InvalidArgument,
    /// The link to a real robot failed (dropped, stalled, or garbled) while the command was
    /// under way, or was down when it was issued (`docs/link.md`). The simulator never says it.
    LinkDown,
    /// The robot reported a fault in the actuators running the command (`docs/link.md`).
    ActuatorFault,
    /// The robot's emergency stop was pressed while the command was under way.
    EmergencyStop,
}

impl FailReason {
    /// The reason in snake case (`blocked`, `nothing_to_pick`, ...), as a strategy sees it.
    pub fn name(self) -> &'static str {
        match self {
            FailReason::Superseded => "superseded",
            FailReason::Blocked => "blocked",
            FailReason::Timeout => "timeout",
            FailReason::NothingToPick => "nothing_to_pick",
            FailReason::TankFull => "tank_full",
            FailReason::NotAtBin => "not_at_bin",
            FailReason::MatchOver => "match_over",
            FailReason::InvalidArgument => "invalid_argument",
            FailReason::LinkDown => "link_down",
            FailReason::ActuatorFault => "actuator_fault",
            FailReason::EmergencyStop => "emergency_stop",
        }
    }
}

impl fmt::Display for FailReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a command ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "outcome", content = "reason", rename_all = "snake_case")]
pub enum Outcome {
    /// It did what it was asked.
    Done,
    /// It did not, for this reason.
    Failed(FailReason),
}

/// The end of one command.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Completion {
    /// The command's id.
    pub id: CommandId,
    /// The command itself.
    pub command: Command,
    /// How it ended.
    pub outcome: Outcome,
    /// Match time at which it ended, in milliseconds.
    pub time_ms: u32,
}

/// An element in the camera's view.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seen {
    /// Which element.
    pub element: ElementId,
    /// What it is (the camera tells white ears from black ones).
    pub kind: ElementKind,
    /// Where it is, in field millimetres.
    pub position: Point2<f64>,
}

/// What a robot's sensors read at one instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    /// Match time of the reading, in milliseconds.
    pub time_ms: u32,
    /// Match time left, in milliseconds.
    pub time_left_ms: u32,
    /// The robot's own pose (odometry): position in field millimetres, heading.
    pub pose: Isometry2<f64>,
    /// Elements in the camera cone, in id order.
    pub seen: Vec<Seen>,
    /// The opponent's position from the beacon, if known.
    pub opponent: Option<Point2<f64>>,
    /// The robot touches something (a wall, an element, the other robot).
    pub contact: bool,
    /// The robot is commanded to move but does not.
    pub blocked: bool,
    /// What the tank holds, in the order it was picked.
    pub tank: Vec<ElementKind>,
}

/// What [`Robot::poll`] returns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotReport {
    /// Commands that ended since the previous poll, oldest first.
    pub completions: Vec<Completion>,
    /// The latest sensor readings.
    pub sensors: Sensors,
}

/// A robot as a strategy drives it: durative commands out, completions and sensor readings in.
///
/// Implemented by the simulated table ([`SimRobot`](crate::SimRobot)); a link to a real robot
/// implements the same two required methods. See the [module docs](self) for the contract.
pub trait Robot {
    /// Issues `command` and returns its id; it ends in a later report.
    fn command(&mut self, command: Command) -> CommandId;

    /// The completions since the previous poll, oldest first, and the latest sensor readings.
    fn poll(&mut self) -> RobotReport;

    /// Drive the robot's centre to (`x`, `y`), in field millimetres.
    fn go_to(&mut self, x: f64, y: f64) -> CommandId {
        self.command(Command::GoTo { target: Point2::new(x, y) })
    }

    /// Turn on the spot to `heading`, in radians.
    fn rotate_to(&mut self, heading: f64) -> CommandId {
        self.command(Command::RotateTo { heading })
    }

    /// Brake to a standstill (cancels the running motion).
    fn stop(&mut self) -> CommandId {
        self.command(Command::Stop)
    }

    /// Pick a white ear of corn in reach into the tank.
    fn pick_corn(&mut self) -> CommandId {
        self.command(Command::PickCorn)
    }

    /// Pick a tomato in reach into the tank.
    fn pick_tomato(&mut self) -> CommandId {
        self.command(Command::PickTomato)
    }

    /// Open the tank over the bin the robot stands at.
    fn unload(&mut self) -> CommandId {
        self.command(Command::Unload)
    }
}
