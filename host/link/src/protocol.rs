//! The link's messages, one JSON object per line (`docs/link.md` is the reference).
//!
//! Every message is an object whose `"type"` names it in snake case. Positions are field
//! millimetres as `[x, y]`, headings radians, times match milliseconds.

use nalgebra::{Complex, Isometry2, Point2, Translation2, UnitComplex};
use profeta_sim::{Command, CommandId, ElementKind, FailReason, Seen, Sensors, Slot};
use serde::{Deserialize, Serialize};

/// The protocol version this crate speaks; both sides send it in `hello`.
pub const VERSION: u32 = 1;

/// A message from the host to the robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ToRobot {
    /// The first line on a connection: the host's protocol version.
    Hello {
        /// The protocol version.
        version: u32,
    },
    /// Start `command`; its end comes back as `done` or `failed` with the same `id`.
    Command {
        /// The host's id for the command: 1, 2, 3, .. over the whole match.
        id: CommandId,
        /// The command, its name under `"command"` and its arguments beside it.
        #[serde(flatten)]
        command: Command,
    },
    /// Safe stop: brake to a standstill and drop every running command without reporting it
    /// (the host has already failed them).
    Stop,
    /// Ask for the next reading: the robot answers, at its next control tick, with the
    /// completions and signals since the previous poll and then one `sensors` line.
    Poll,
}

/// A message from the robot to the host.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum FromRobot {
    /// The answer to the host's `hello`: the robot's protocol version.
    Hello {
        /// The protocol version.
        version: u32,
    },
    /// Command `id` did what it was asked.
    Done {
        /// The command's id.
        id: CommandId,
        /// Match time at which it ended.
        time_ms: u32,
    },
    /// Command `id` failed.
    Failed {
        /// The command's id.
        id: CommandId,
        /// Why, as the simulator names it (`blocked`, `timeout`, ...).
        reason: FailReason,
        /// Match time at which it ended.
        time_ms: u32,
    },
    /// An actuator failed: the robot has stopped it, and the host fails what runs in `slot`.
    Fault {
        /// The actuators that failed.
        slot: Slot,
        /// What the robot says about it.
        message: String,
    },
    /// The match start signal (the pull-cord was pulled).
    Start,
    /// The emergency stop was pressed: the robot has stopped on its own.
    EmergencyStop,
    /// The reading that ends the answer to a `poll`.
    Sensors(Reading),
}

/// One sensor reading on the wire.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reading {
    /// Match time of the reading.
    pub time_ms: u32,
    /// Match time left.
    pub time_left_ms: u32,
    /// Own position, field mm.
    pub position: Point2<f64>,
    /// Own heading as a unit vector `[cos, sin]` (counter-clockwise from +x): sent as the
    /// robot holds it, so no conversion through an angle changes a bit.
    pub heading: [f64; 2],
    /// Elements in the camera cone, in id order.
    pub seen: Vec<Seen>,
    /// The opponent's position from the beacon, if known.
    pub opponent: Option<Point2<f64>>,
    /// The robot touches something.
    pub contact: bool,
    /// The robot is commanded to move but does not.
    pub blocked: bool,
    /// What the tank holds, in pick order.
    pub tank: Vec<ElementKind>,
    /// Our bin's score in grams, if the robot knows it (the emulator does; a real robot may
    /// leave it out, and the host then perceives 0).
    #[serde(default)]
    pub score: Option<u32>,
}

impl Reading {
    /// The wire form of `sensors`, with our bin's `score`.
    pub fn new(sensors: &Sensors, score: Option<u32>) -> Reading {
        Reading {
            time_ms: sensors.time_ms,
            time_left_ms: sensors.time_left_ms,
            position: sensors.pose.translation.vector.into(),
            heading: [sensors.pose.rotation.re, sensors.pose.rotation.im],
            seen: sensors.seen.clone(),
            opponent: sensors.opponent,
            contact: sensors.contact,
            blocked: sensors.blocked,
            tank: sensors.tank.clone(),
            score,
        }
    }

    /// The reading as the [`Robot`](profeta_sim::Robot) trait hands it out.
    pub fn sensors(&self) -> Sensors {
        let at = Translation2::new(self.position.x, self.position.y);
        let [re, im] = self.heading;
        let heading = UnitComplex::new_unchecked(Complex::new(re, im));
        Sensors {
            time_ms: self.time_ms,
            time_left_ms: self.time_left_ms,
            pose: Isometry2::from_parts(at, heading),
            seen: self.seen.clone(),
            opponent: self.opponent,
            contact: self.contact,
            blocked: self.blocked,
            tank: self.tank.clone(),
        }
    }
}

/// One message as a line, newline included.
pub fn line<T: Serialize>(message: &T) -> String {
    let mut text = serde_json::to_string(message).expect("link messages always serialize");
    text.push('\n');
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_carry_their_id_and_name_on_one_line() {
        let go = ToRobot::Command {
            id: CommandId(3),
            command: Command::GoTo { target: Point2::new(600.0, 378.5) },
        };
        let text = line(&go);
        assert_eq!(
            text,
            "{\"type\":\"command\",\"id\":3,\"command\":\"go_to\",\"target\":[600.0,378.5]}\n"
        );
        assert_eq!(serde_json::from_str::<ToRobot>(&text).unwrap(), go);
        assert_eq!(line(&ToRobot::Stop), "{\"type\":\"stop\"}\n");
    }

    #[test]
    fn failures_use_the_simulators_reason_names() {
        let failed = FromRobot::Failed {
            id: CommandId(2),
            reason: FailReason::NothingToPick,
            time_ms: 1500,
        };
        let text = line(&failed);
        assert_eq!(
            text,
            "{\"type\":\"failed\",\"id\":2,\"reason\":\"nothing_to_pick\",\"time_ms\":1500}\n"
        );
        assert_eq!(serde_json::from_str::<FromRobot>(&text).unwrap(), failed);
    }
}
