//! Replays of profeta matches: what happened on the table and in each robot's mind, step by
//! step, as versioned JSON, and a self-contained HTML page that plays it.
//!
//! A match loop creates a [`ReplayWriter`] with the match's [`Header`] and hands it the whole
//! state after every step ([`StepInput`]); the writer keeps only what changed, plus a keyframe
//! every [`Header::keyframe_every`] steps, so a viewer can show any time without replaying
//! from the start. [`ReplayWriter::finish`] gives the [`Replay`], which
//! [`to_json`](Replay::to_json) writes, [`from_json`](Replay::from_json) reads back, and
//! [`to_html`](Replay::to_html) turns into the viewer.
//!
//! The JSON is deterministic: fields in declaration order, lists in recording order, maps
//! sorted, floats written exactly (shortest round-trip form). The same match gives the same
//! bytes. `docs/replay.md` documents every field and the versioning rule.
//!
//! ```
//! use profeta_replay::*;
//!
//! let area = |team: &str, x: f64, y: f64| Area {
//!     team: team.into(), x, y, width: 500.0, height: 500.0,
//! };
//! let team = |id: &str, colour: &str, strategy: &str| Team {
//!     id: id.into(),
//!     colour: colour.into(),
//!     strategy: strategy.into(),
//!     robot: RobotShape { width: 300.0, length: 300.0 },
//! };
//! let header = Header {
//!     table: Table {
//!         width: 3000.0,
//!         height: 2100.0,
//!         start_areas: vec![area("blue", 0.0, 1600.0), area("yellow", 2500.0, 1600.0)],
//!         bins: vec![area("blue", 0.0, 0.0), area("yellow", 2500.0, 0.0)],
//!     },
//!     config: "3:2".into(),
//!     seed: 7,
//!     step_ms: 10,
//!     keyframe_every: 100,
//!     teams: vec![team("blue", "#1f5fbf", "corn2010"), team("yellow", "#e0b000", "idle")],
//!     elements: vec![ElementInfo { id: "t0".into(), kind: ElementKind::Tomato, radius: 50.0 }],
//! };
//!
//! let mut writer = ReplayWriter::new(header)?;
//! for step in 0..3 {
//!     let x = 250.0 + f64::from(step);
//!     let mut blue = RobotInput::new("blue", Pose { x, y: 1850.0, theta: 0.0 });
//!     let west = std::f64::consts::PI;
//!     let mut yellow = RobotInput::new("yellow", Pose { x: 2750.0, y: 1850.0, theta: west });
//!     if step == 1 {
//!         blue.mind.push(MindEvent::BeliefAdded { belief: "moving".into() });
//!     }
//!     if writer.is_keyframe() {
//!         blue.beliefs = Some(vec![]);
//!         yellow.beliefs = Some(vec![]);
//!     }
//!     let tomato = ElementInput { x: 1500.0, y: 1000.0, place: PlaceInput::Table };
//!     writer.record(StepInput { robots: vec![blue, yellow], elements: vec![tomato] })?;
//! }
//! let replay = writer.finish();
//! assert_eq!(replay.end.steps, 3);
//! assert_eq!(replay.steps.len(), 3); // the keyframe, then blue moves in steps 1 and 2
//! assert_eq!(replay.steps[2].robots.len(), 1); // yellow did not change
//!
//! let json = replay.to_json();
//! assert!(json.starts_with(r#"{"format":"profeta-replay","version":1,"#));
//! assert_eq!(Replay::from_json(&json).unwrap(), replay);
//! let page = replay.to_html();
//! assert!(page.starts_with("<!DOCTYPE html>"));
//! # Ok::<(), RecordError>(())
//! ```

mod format;
mod html;
mod writer;

use std::fmt;

use serde::{Deserialize, Serialize};

pub use format::{
    Area, ElementInfo, ElementKind, ElementState, End, Header, Intention, IntentionState,
    MindEvent, Place, PlanInstance, Pose, RobotShape, RobotStep, ScoreChange, Step, Table, Team,
};
pub use writer::{ElementInput, PlaceInput, RecordError, ReplayWriter, RobotInput, StepInput};

/// The value of a replay's `format` field.
pub const FORMAT: &str = "profeta-replay";

/// The format version this crate writes and reads. Any change to the format increments it.
pub const VERSION: u32 = 1;

/// A recorded match. Made by [`ReplayWriter::finish`] or [`Replay::from_json`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replay {
    /// Always [`FORMAT`].
    format: String,
    /// Always [`VERSION`].
    version: u32,
    /// The table, the field configuration and the teams.
    pub header: Header,
    /// The recorded steps, in increasing order: the first is a keyframe at step 0.
    pub steps: Vec<Step>,
    /// How the match ended.
    pub end: End,
}

impl Replay {
    /// The format version (always [`VERSION`]).
    pub fn version(&self) -> u32 {
        self.version
    }

    /// The replay as compact JSON, the same bytes for the same replay.
    ///
    /// A float that is not finite (which [`ReplayWriter`] refuses, but the public fields
    /// allow) is written as `null`, which [`Replay::from_json`] then refuses.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a replay has only string keys")
    }

    /// Reads a replay written by [`Replay::to_json`]. A document that is not a profeta replay,
    /// or one of another version, is refused by saying so before any other field is looked at.
    pub fn from_json(json: &str) -> Result<Replay, ReadError> {
        /// Just the fields that say what the document is.
        #[derive(Deserialize)]
        struct Probe {
            format: Option<serde_json::Value>,
            version: Option<serde_json::Value>,
        }
        // serde reads a struct from an array too; a replay is an object.
        if !json.trim_start().starts_with('{') {
            return Err(match serde_json::from_str::<serde::de::IgnoredAny>(json) {
                Ok(_) => ReadError::WrongFormat { found: None },
                Err(e) => ReadError::Invalid(e),
            });
        }
        let probe: Probe = serde_json::from_str(json).map_err(ReadError::Invalid)?;
        match probe.format {
            Some(serde_json::Value::String(f)) if f == FORMAT => {}
            Some(other) => return Err(ReadError::WrongFormat { found: Some(other.to_string()) }),
            None => return Err(ReadError::WrongFormat { found: None }),
        }
        match probe.version {
            Some(v) if v.as_u64() == Some(u64::from(VERSION)) => {}
            Some(other) => return Err(ReadError::WrongVersion { found: Some(other.to_string()) }),
            None => return Err(ReadError::WrongVersion { found: None }),
        }
        serde_json::from_str(json).map_err(ReadError::Invalid)
    }

    /// One self-contained HTML page that plays the replay: the viewer's script and style
    /// inline, the replay's JSON embedded, nothing fetched from anywhere.
    pub fn to_html(&self) -> String {
        html::page(&self.to_json())
    }
}

/// Why [`Replay::from_json`] refused a document.
#[derive(Debug)]
pub enum ReadError {
    /// Its `format` is not [`FORMAT`].
    WrongFormat {
        /// The `format` field as JSON, if there is one.
        found: Option<String>,
    },
    /// Its `version` is not [`VERSION`].
    WrongVersion {
        /// The `version` field as JSON, if there is one.
        found: Option<String>,
    },
    /// It is a profeta replay of this version, but not valid JSON or not a valid replay.
    Invalid(serde_json::Error),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::WrongFormat { found: Some(found) } => {
                write!(f, "not a profeta replay: its \"format\" is {found}, expected \"{FORMAT}\"")
            }
            ReadError::WrongFormat { found: None } => {
                write!(f, "not a profeta replay: no \"format\": \"{FORMAT}\" field")
            }
            ReadError::WrongVersion { found: Some(found) } => write!(
                f,
                "profeta replay version {found} is not supported: this build reads version \
                 {VERSION} only"
            ),
            ReadError::WrongVersion { found: None } => {
                write!(
                    f,
                    "profeta replay without a \"version\": this build reads version {VERSION}"
                )
            }
            ReadError::Invalid(e) => write!(f, "invalid profeta replay: {e}"),
        }
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReadError::Invalid(e) => Some(e),
            _ => None,
        }
    }
}
