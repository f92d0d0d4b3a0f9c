//! The robot, for Rust actions: drive it, use its tools, read its sensors.
//!
//! Plan bodies drive the robot with actuator actions (`go_to(X, Y)`, `pick_corn`, ...); this
//! module gives Rust code the same commands and the raw sensor readings, through the WIT
//! interfaces `motion`, `manipulators` and `perception` (`docs/robot.md`).
//!
//! Everything is in the strategy's **own frame**: every strategy sees the table as if it played
//! blue, in millimetres and degrees (counter-clockwise from +x, in (-180, 180]).
//!
//! **Commands make the action durative.** [`go_to`], [`rotate_to`], [`stop`], [`pick_corn`],
//! [`pick_tomato`] and [`unload`] return at once: they queue a command. When the Rust action
//! returns `Ok`, the host sends the queue to the robot, in order, and the intention that ran the
//! action waits until every command has completed; the first that fails fails the action (its
//! reason is the failure's name, `blocked`, `superseded`, ...), and the plan with it. An action
//! that returns `Err` sends nothing. An action that issues no command ends at once, as before.
//!
//! ```no_run
//! use profeta_sdk::robot;
//!
//! /// A Rust action: drive halfway to the opponent (or stay put if it is not in sight).
//! fn chase() -> Result<(), String> {
//!     let now = robot::readings();
//!     let Some(them) = now.opponent else { return Ok(()) };
//!     robot::go_to((now.pose.x + them.x) / 2.0, (now.pose.y + them.y) / 2.0);
//!     Ok(())
//! }
//! # chase().unwrap();
//! ```
//!
//! Motion ([`go_to`], [`rotate_to`], [`stop`]) and the tools ([`pick_corn`], [`pick_tomato`],
//! [`unload`]) are two slots that run at the same time; a new command in a busy slot cancels the
//! running one, which fails with `superseded`: issue at most one of each per action (a
//! `go_to` and a `pick_corn` together are fine). A call issues at most 16 commands.
//!
//! **Where they may be called.** Commands only from Rust actions: a guard (or the strategy's
//! build function) that calls one faults the strategy. [`pose`] and [`readings`] may be called
//! from guards too. Without a robot (`profeta run` against a scripted scenario) every function
//! here faults the strategy: only `profeta match` has one. Like the other host services, they
//! exist only inside a running component: a native test that calls them panics.

use crate::robot::bindings::profeta::strategy::{geometry, manipulators, motion, perception};

/// Bindings generated from the WIT world `robot` (the robot's interfaces alone); the component
/// imports only the functions a strategy calls.
#[allow(missing_docs, clippy::all)]
mod bindings {
    wit_bindgen::generate!({
        world: "robot",
        path: "../wit",
    });
}

/// A point on the table, in millimetres (own frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Along the front edge, 0 at our side's border.
    pub x: f64,
    /// From the front edge towards the back.
    pub y: f64,
}

/// Where the robot's centre is (mm) and where it faces (degrees), in the own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Along the front edge.
    pub x: f64,
    /// From the front edge towards the back.
    pub y: f64,
    /// Counter-clockwise from +x, in (-180, 180].
    pub heading: f64,
}

/// What an element is, as the camera tells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementKind {
    /// A real ear of corn (pickable, 250 g).
    WhiteCorn,
    /// A fake ear, fixed to the table: an obstacle.
    BlackCorn,
    /// A tomato (a loose ball, pickable, 150 g).
    Tomato,
    /// An orange on a tree of the raised zone.
    Orange,
}

impl ElementKind {
    /// The kind's name in the perception beliefs: `white_corn`, `black_corn`, `tomato`,
    /// `orange`.
    pub fn name(self) -> &'static str {
        match self {
            ElementKind::WhiteCorn => "white_corn",
            ElementKind::BlackCorn => "black_corn",
            ElementKind::Tomato => "tomato",
            ElementKind::Orange => "orange",
        }
    }
}

/// An element in the camera cone (60 degrees, 1.2 m).
#[derive(Clone, Debug, PartialEq)]
pub struct Seen {
    /// What it is.
    pub kind: ElementKind,
    /// Its name, as in the `seen` beliefs: `c0`..`c17`, `t0`..`t13`, `o0`..`o11`.
    pub name: String,
    /// Where it is.
    pub at: Point,
}

/// Everything the sensors said before this step's reasoning: the readings the perception
/// beliefs come from, unrounded.
#[derive(Clone, Debug, PartialEq)]
pub struct Readings {
    /// Match time left, in milliseconds.
    pub time_left_ms: u32,
    /// Own pose (odometry).
    pub pose: Pose,
    /// The elements in the camera cone, in name order.
    pub seen: Vec<Seen>,
    /// The opponent's position from the beacon, if known.
    pub opponent: Option<Point>,
    /// The robot touches something.
    pub contact: bool,
    /// The robot is commanded to move but does not.
    pub blocked: bool,
    /// Elements in the tank (it holds 8).
    pub tank: u32,
    /// Grams in our bin.
    pub score: u32,
}

/// Turn to face (`x`, `y`), then drive the robot's centre there (mm, own frame). Fails the
/// action with `blocked` or `timeout` if the robot cannot get there.
pub fn go_to(x: f64, y: f64) {
    motion::go_to(x, y);
}

/// Turn on the spot to `heading` (degrees, own frame).
pub fn rotate_to(heading: f64) {
    motion::rotate_to(heading);
}

/// Brake to a standstill. A motion under way is cancelled (its action fails with
/// `superseded`).
pub fn stop() {
    motion::stop();
}

/// Pick the nearest white ear of corn in reach in front of the robot (edge within 60 mm of the
/// robot's, centre within 35 degrees of the heading) into the tank; fails the action with
/// `nothing_to_pick` or `tank_full`.
pub fn pick_corn() {
    manipulators::pick_corn();
}

/// Pick the nearest tomato in reach in front of the robot into the tank.
pub fn pick_tomato() {
    manipulators::pick_tomato();
}

/// Open the tank over the bin the robot stands at; fails the action with `not_at_bin`.
pub fn unload() {
    manipulators::unload();
}

/// The robot's pose as read before this step's reasoning (own frame). Commands issued in the
/// same call do not change it: they start at the next physics step.
pub fn pose() -> Pose {
    motion::current_pose().into()
}

/// The latest sensor readings (own frame).
pub fn readings() -> Readings {
    perception::read_sensors().into()
}

impl From<geometry::Pose> for Pose {
    fn from(p: geometry::Pose) -> Pose {
        Pose { x: p.x, y: p.y, heading: p.heading }
    }
}

impl From<geometry::Point> for Point {
    fn from(p: geometry::Point) -> Point {
        Point { x: p.x, y: p.y }
    }
}

impl From<perception::ElementKind> for ElementKind {
    fn from(k: perception::ElementKind) -> ElementKind {
        match k {
            perception::ElementKind::WhiteCorn => ElementKind::WhiteCorn,
            perception::ElementKind::BlackCorn => ElementKind::BlackCorn,
            perception::ElementKind::Tomato => ElementKind::Tomato,
            perception::ElementKind::Orange => ElementKind::Orange,
        }
    }
}

impl From<perception::Readings> for Readings {
    fn from(r: perception::Readings) -> Readings {
        Readings {
            time_left_ms: r.time_left_ms,
            pose: r.pose.into(),
            seen: (r.seen.into_iter())
                .map(|s| Seen { kind: s.kind.into(), name: s.name, at: s.at.into() })
                .collect(),
            opponent: r.opponent.map(Point::from),
            contact: r.contact,
            blocked: r.blocked,
            tank: r.tank,
            score: r.score,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_convert_from_wit() {
        let wit = perception::Readings {
            time_left_ms: 42_000,
            pose: geometry::Pose { x: 250.0, y: 1850.0, heading: -90.0 },
            seen: vec![perception::Seen {
                kind: perception::ElementKind::WhiteCorn,
                name: "c3".into(),
                at: geometry::Point { x: 600.0, y: 128.0 },
            }],
            opponent: Some(geometry::Point { x: 2750.0, y: 1850.0 }),
            contact: false,
            blocked: true,
            tank: 2,
            score: 400,
        };
        let r = Readings::from(wit);
        assert_eq!(r.pose, Pose { x: 250.0, y: 1850.0, heading: -90.0 });
        assert_eq!(r.seen[0].kind.name(), "white_corn");
        assert_eq!((r.seen[0].name.as_str(), r.seen[0].at), ("c3", Point { x: 600.0, y: 128.0 }));
        assert_eq!(r.opponent, Some(Point { x: 2750.0, y: 1850.0 }));
        assert_eq!((r.time_left_ms, r.blocked, r.tank, r.score), (42_000, true, 2, 400));
    }
}
