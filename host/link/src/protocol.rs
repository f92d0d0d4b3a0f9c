//! The link's messages, one JSON object per line (`docs/link.md` is the reference).
//!
//! Every message is an object whose `"type"` names it in snake case. Positions are field
//! millimetres as `[x, y]`, headings radians, times match milliseconds.

use nalgebra::{Complex, Isometry2, Point2, Translation2, UnitComplex};
use profeta_sim::{
    Command, CommandId, ElementKind, FailReason, MATCH_MS, Seen, Sensors, Slot, TABLE_LENGTH,
    TABLE_WIDTH, Team,
};
use serde::{Deserialize, Serialize};

/// The protocol version this crate speaks; both sides send it in `hello`. Version 2 added
/// the team to both greetings.
pub const VERSION: u32 = 2;

/// How far outside the table (field millimetres, on every side) a position the robot reports
/// may lie: elements in a bin lie 300 mm beyond the table's edge, and a robot may be lifted
/// off it; anything further is a broken reading, not a place.
pub const MARGIN_MM: f64 = 1000.0;

/// A message from the host to the robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ToRobot {
    /// The first line on a connection: the host's protocol version and the team it drives.
    Hello {
        /// The protocol version.
        version: u32,
        /// The side the host plays this robot for.
        team: Team,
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
    /// The answer to the host's `hello`: the robot's protocol version and its team.
    Hello {
        /// The protocol version.
        version: u32,
        /// The side the robot is set up for (absent from version 1, so that a version 1
        /// robot is told about the version, not about a missing field).
        #[serde(default)]
        team: Option<Team>,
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

/// Whether `p` is a place the robot could report: finite, and on the table or within
/// [`MARGIN_MM`] of it.
fn plausible(p: &Point2<f64>) -> bool {
    let (x, y) = (-MARGIN_MM..=TABLE_LENGTH + MARGIN_MM, -MARGIN_MM..=TABLE_WIDTH + MARGIN_MM);
    x.contains(&p.x) && y.contains(&p.y)
}

/// Whether `time_ms` is a time within a match.
pub fn within_match(time_ms: u32) -> bool {
    time_ms <= MATCH_MS
}

impl Reading {
    /// Why the reading cannot be believed, if it cannot: a time past the match's end, a
    /// position that is not finite or lies off the table, a heading that is not a unit vector.
    pub fn implausible(&self) -> Option<String> {
        if !within_match(self.time_ms) || !within_match(self.time_left_ms) {
            let (t, left) = (self.time_ms, self.time_left_ms);
            return Some(format!(
                "time_ms {t} or time_left_ms {left} is past a match of {MATCH_MS} ms"
            ));
        }
        if !plausible(&self.position) {
            return Some(format!(
                "position {:?} is off the table",
                [self.position.x, self.position.y]
            ));
        }
        let [re, im] = self.heading;
        if !(re.is_finite() && im.is_finite() && ((re * re + im * im) - 1.0).abs() < 1e-6) {
            return Some(format!("heading {:?} is not a unit vector", self.heading));
        }
        let count = profeta_sim::field::ELEMENT_COUNT;
        if let Some(seen) = self.seen.iter().find(|s| usize::from(s.element.0) >= count) {
            return Some(format!("element {} is seen, and there are {count}", seen.element.0));
        }
        if let Some(seen) = self.seen.iter().find(|s| !plausible(&s.position)) {
            let at = [seen.position.x, seen.position.y];
            return Some(format!("element {} is seen at {at:?}, off the table", seen.element.0));
        }
        match self.opponent {
            Some(p) if !plausible(&p) => {
                Some(format!("the opponent is at {:?}, off the table", [p.x, p.y]))
            }
            _ => None,
        }
    }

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
