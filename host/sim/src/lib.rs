//! `profeta-sim`: the Eurobot 2010 "Feed the World" table, simulated.
//!
//! A deterministic 2D physics match (rapier2d, top view, no gravity) between two robots, blue
//! and yellow, on the 3000 x 2100 mm table with its 18 ears of corn, 14 tomatoes, 12 oranges,
//! walls and bins. Strategies drive the robots through one trait, [`Robot`], that a link to a
//! real robot can implement too. This crate knows nothing of wasm or of the AgentSpeak engine.
//!
//! ```
//! use profeta_sim::{FieldConfig, Outcome, Robot, Table, Team};
//!
//! let mut table = Table::new("4:2".parse().unwrap());
//! let id = table.robot(Team::Blue).go_to(400.0, 1378.0);
//! let mut done = None;
//! while done.is_none() {
//!     table.step();
//!     let report = table.robot(Team::Blue).poll();
//!     done = report.completions.into_iter().find(|c| c.id == id);
//! }
//! assert_eq!(done.unwrap().outcome, Outcome::Done);
//! ```
//!
//! # One step
//!
//! [`Table::step`] advances the match by [`STEP_MS`] (10 ms; 9000 steps make the 90 s match).
//! The match clock is the step count; nothing reads a wall clock. In order:
//!
//! 1. **Commands.** The commands issued since the previous step start, blue's then yellow's, in
//!    issue order. A command in a busy slot (motion, or manipulator) supersedes the running one.
//!    A pick with nothing in reach, or an unload away from a bin, fails at once.
//! 2. **Control.** Each robot's motion controller ([`model`] limits: turn on the spot, then
//!    drive with a speed profile) computes a forward speed and a turn rate from the pose. The
//!    drive sets the body's turn rate and moves its velocity toward the wanted one by at most
//!    what the wheels' grip allows in a step, so a robot pushing a wall or the other robot
//!    stalls. A controller that reaches its target completes its command here.
//! 3. **Physics.** One rapier step of 10 ms: robots, tomatoes, walls, fixed ears and trees
//!    collide.
//! 4. **Bins.** A tomato pushed over the front edge above a bin falls in and scores for the
//!    bin's team.
//! 5. **Progress.** A motion that has been stalled for [`model::BLOCKED_MS`] fails as blocked;
//!    one that runs past its timeout fails. A pick or an unload whose time is up takes effect:
//!    the nearest element in reach goes into the tank, or the tank goes into the bin.
//! 6. **End.** After step 9000 both robots stop and everything still running fails with
//!    [`FailReason::MatchOver`].
//! 7. **Sensors.** Each robot's readings: pose, what the camera cone sees, the opponent's
//!    position, contact, blocked, time left, tank, with optional seeded noise.
//!
//! Between steps, [`Robot::poll`] hands each robot's completions and readings to whoever drives
//! it, and [`Robot::command`] queues its next commands.
//!
//! # Determinism
//!
//! Same configuration, options and commands (issued between the same steps) give the same
//! state, bit for bit: rapier2d runs with `enhanced-determinism`, elements and robots live in
//! `Vec`s in a fixed order (no hash map is iterated), the controller uses `libm`, and the only
//! randomness is the optional sensor noise from a seeded generator ([`SensorNoise`]). The
//! field is symmetric and the simulation too: yellow's controller runs in a mirrored frame, so
//! mirrored commands give mirrored poses.
//!
//! # Units
//!
//! The public API uses field millimetres and radians with nalgebra types ([`field`] describes
//! the frame); rapier works in metres, centred on the table, with glam types. The conversion
//! lives in one private module.

#![warn(missing_docs)]

mod control;
mod convert;
pub mod field;
pub mod model;
mod noise;
pub mod robot;
mod table;
mod vec2;

pub use field::{
    ElementId, ElementKind, ElementSpec, FieldConfig, FieldConfigError, GridPoint, MATCH_MS,
    MATCH_STEPS, Rect, STEP_MS, TABLE_LENGTH, TABLE_WIDTH, Team, mirror_heading, mirror_point,
    mirror_pose,
};
pub use noise::SensorNoise;
pub use robot::{
    Command, CommandId, Completion, FailReason, Outcome, Robot, RobotReport, Seen, Sensors, Slot,
};
pub use table::{
    ElementSnapshot, Place, RobotSnapshot, Scored, Scores, SimRobot, Snapshot, StepReport, Table,
    TableOptions,
};
