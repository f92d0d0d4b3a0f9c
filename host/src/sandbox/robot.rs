//! The host side of the robot's imports (`motion`, `manipulators`, `perception`): the commands
//! a Rust action queues and the readings the match loop leaves for the guest each step.
//!
//! The guest sees everything in its own frame (`docs/robot.md`); the match loop converts both
//! ways (`arena::actuators`). Commands are only queued here: the caller of [`Guest::act`] takes
//! them with [`Guest::take_commands`] once the action has returned `ok`.
//!
//! [`Guest::act`]: super::Guest::act
//! [`Guest::take_commands`]: super::Guest::take_commands

use nalgebra::Point2;
use profeta_sim::{Command, ElementKind};

use super::bindings::profeta::strategy::{geometry, manipulators, motion, perception};
use super::state::{GuestState, trap};

/// Which export the guest is in: only Rust actions may command the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Call {
    /// `agent.load`.
    #[default]
    Load,
    /// `agent.guard`.
    Guard,
    /// `agent.act`.
    Action,
}

/// The robot as one guest reaches it.
#[derive(Debug, Default)]
pub(super) struct RobotLink {
    /// The latest readings, in the strategy's own frame; `None` while there is no robot.
    pub(super) readings: Option<Readings>,
    /// The export being called.
    pub(super) call: Call,
    /// The commands the current action issued, in order, in the strategy's own frame.
    pub(super) commands: Vec<Command>,
    /// How many commands one call may issue.
    pub(super) command_cap: u32,
}

/// What the robot's sensors say, in the strategy's own frame: what `perception.read-sensors`
/// returns. Positions in millimetres, headings in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Readings {
    /// Match time left, in milliseconds.
    pub time_left_ms: u32,
    /// Own position (odometry).
    pub position: Point2<f64>,
    /// Own heading, in (-180, 180].
    pub heading: f64,
    /// The elements in the camera cone, in name order.
    pub seen: Vec<Sighting>,
    /// The opponent's position from the beacon, if known.
    pub opponent: Option<Point2<f64>>,
    /// The robot touches something.
    pub contact: bool,
    /// The robot is commanded to move but does not.
    pub blocked: bool,
    /// Elements in the tank.
    pub tank: u32,
    /// Grams in our bin.
    pub score: u32,
}

/// An element in the camera cone.
#[derive(Clone, Debug, PartialEq)]
pub struct Sighting {
    /// What it is.
    pub kind: ElementKind,
    /// Its name in the strategy's frame (`c3`).
    pub name: &'static str,
    /// Where it is.
    pub at: Point2<f64>,
}

/// A misuse of the robot's imports: the guest traps, and the fault quotes this message whole
/// (`strategy `s` in action a: motion.go-to needs a robot: ...`).
#[derive(Debug)]
pub(super) struct Misuse(pub(super) String);

impl std::fmt::Display for Misuse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Misuse {}

fn misuse(message: String) -> wasmtime::Error {
    wasmtime::Error::new(Misuse(message))
}

impl GuestState {
    /// The latest readings, or a trap naming `what` when there is no robot.
    fn readings(&self, what: &str) -> wasmtime::Result<&Readings> {
        self.robot
            .readings
            .as_ref()
            .ok_or_else(|| misuse(format!("{what} needs a robot: only `profeta match` has one")))
    }

    /// Queues `command` for the current action; traps in a guard or at load, without a robot,
    /// or past the per-call limit. Counts as host work like the other imports.
    fn issue(&mut self, what: &str, command: Command) -> wasmtime::Result<()> {
        self.charge(0)?;
        let from = match self.robot.call {
            Call::Action => None,
            Call::Guard => Some("a guard"),
            Call::Load => Some("loading"),
        };
        if let Some(from) = from {
            return Err(misuse(format!(
                "{what} moves the robot, which {from} must not do (only Rust actions may)"
            )));
        }
        self.readings(what)?;
        let cap = self.robot.command_cap;
        if self.robot.commands.len() >= cap as usize {
            return Err(trap(format!("exceeded its limit of {cap} robot commands per call")));
        }
        self.robot.commands.push(command);
        Ok(())
    }
}

impl geometry::Host for GuestState {}

impl motion::Host for GuestState {
    fn go_to(&mut self, x: f64, y: f64) -> wasmtime::Result<()> {
        self.issue("motion.go-to", Command::GoTo { target: Point2::new(x, y) })
    }

    fn rotate_to(&mut self, heading: f64) -> wasmtime::Result<()> {
        self.issue("motion.rotate-to", Command::RotateTo { heading: heading.to_radians() })
    }

    fn stop(&mut self) -> wasmtime::Result<()> {
        self.issue("motion.stop", Command::Stop)
    }

    fn current_pose(&mut self) -> wasmtime::Result<geometry::Pose> {
        self.charge(0)?;
        let r = self.readings("motion.current-pose")?;
        Ok(geometry::Pose { x: r.position.x, y: r.position.y, heading: r.heading })
    }
}

impl manipulators::Host for GuestState {
    fn pick_corn(&mut self) -> wasmtime::Result<()> {
        self.issue("manipulators.pick-corn", Command::PickCorn)
    }

    fn pick_tomato(&mut self) -> wasmtime::Result<()> {
        self.issue("manipulators.pick-tomato", Command::PickTomato)
    }

    fn unload(&mut self) -> wasmtime::Result<()> {
        self.issue("manipulators.unload", Command::Unload)
    }
}

impl perception::Host for GuestState {
    fn read_sensors(&mut self) -> wasmtime::Result<perception::Readings> {
        let seen = self.robot.readings.as_ref().map_or(0, |r| r.seen.len());
        self.charge(seen)?;
        let r = self.readings("perception.read-sensors")?;
        let point = |p: &Point2<f64>| geometry::Point { x: p.x, y: p.y };
        let kind = |k: ElementKind| match k {
            ElementKind::WhiteCorn => perception::ElementKind::WhiteCorn,
            ElementKind::BlackCorn => perception::ElementKind::BlackCorn,
            ElementKind::Tomato => perception::ElementKind::Tomato,
            ElementKind::Orange => perception::ElementKind::Orange,
        };
        Ok(perception::Readings {
            time_left_ms: r.time_left_ms,
            pose: geometry::Pose { x: r.position.x, y: r.position.y, heading: r.heading },
            seen: (r.seen.iter())
                .map(|s| perception::Seen {
                    kind: kind(s.kind),
                    name: s.name.to_string(),
                    at: point(&s.at),
                })
                .collect(),
            opponent: r.opponent.as_ref().map(point),
            contact: r.contact,
            blocked: r.blocked,
            tank: r.tank,
            score: r.score,
        })
    }
}
