//! What can go wrong on a link, each with a one-line message and what the host does about it.

use std::time::Duration;

use profeta_sim::{CommandId, FailReason, Slot, Team};

/// A fault on the link or reported by the robot.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinkFault {
    /// The stream ended.
    #[error("the link dropped: {0}")]
    Closed(String),
    /// A command was issued while the link is down (it fails at once).
    #[error("a command was issued while the link is down")]
    Down,
    /// No line came within the host's deadline.
    #[error("the link stalled: no message within {0:?}")]
    Stalled(Duration),
    /// A line that is not a message of the protocol.
    #[error("the robot sent a malformed line ({error}): {line}")]
    Malformed {
        /// The line, [shortened](shortened).
        line: String,
        /// What the parser said, shortened (it may quote the line).
        error: String,
    },
    /// A completion for a command that is not under way (never issued, or already ended).
    #[error("the robot completed command {0}, which is not under way")]
    UnknownCompletion(CommandId),
    /// The robot speaks another version of the protocol.
    #[error("the robot speaks link protocol version {theirs}, this host speaks version {ours}")]
    Version {
        /// The host's version.
        ours: u32,
        /// The robot's.
        theirs: u32,
    },
    /// The robot plays another side than the host drives, or does not say which.
    #[error("the robot says it plays {}, this host drives {}", side(*theirs), side(Some(*ours)))]
    Team {
        /// The host's side.
        ours: Team,
        /// The robot's, if it said.
        theirs: Option<Team>,
    },
    /// A line other than `hello` came first (the line, shortened).
    #[error("the robot did not start with hello: {0}")]
    NoHello(String),
    /// Writing to the stream failed.
    #[error("the link failed on write: {0}")]
    Write(String),
    /// The robot reported an actuator fault.
    #[error("the robot reports an actuator fault in its {slot:?} slot: {message}")]
    Actuator {
        /// The actuators that failed.
        slot: Slot,
        /// The robot's words, [shortened](shortened).
        message: String,
    },
    /// The emergency stop was pressed.
    #[error("the robot's emergency stop was pressed")]
    EmergencyStop,
}

/// The most characters of a robot's text that a fault keeps.
pub const SHOWN: usize = 200;

/// `text` from the robot cut to [`SHOWN`] characters, saying how many were left out: the
/// host shows what a robot says, but a robot may say megabytes.
pub fn shortened(text: &str) -> String {
    match text.char_indices().nth(SHOWN) {
        None => text.to_string(),
        Some((end, _)) => {
            format!("{}... ({} more characters)", &text[..end], text[end..].chars().count())
        }
    }
}

/// A side as the protocol names it.
fn side(team: Option<Team>) -> &'static str {
    match team {
        Some(Team::Blue) => "blue",
        Some(Team::Yellow) => "yellow",
        None => "no side (a version 1 greeting?)",
    }
}

impl LinkFault {
    /// The reason the commands it fails end with.
    pub fn reason(&self) -> FailReason {
        match self {
            LinkFault::Actuator { .. } => FailReason::ActuatorFault,
            LinkFault::EmergencyStop => FailReason::EmergencyStop,
            _ => FailReason::LinkDown,
        }
    }

    /// Whether the connection is dropped (and reopened at the next poll): the stream is gone
    /// or can no longer be trusted to be in step. After an unknown completion, an actuator
    /// fault or an emergency stop the link itself works, so it stays up.
    pub fn drops_connection(&self) -> bool {
        !matches!(
            self,
            LinkFault::UnknownCompletion(_) | LinkFault::Actuator { .. } | LinkFault::EmergencyStop
        )
    }
}
