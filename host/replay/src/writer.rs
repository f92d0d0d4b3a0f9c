//! [`ReplayWriter`]: a match loop hands it the whole state after every step; it keeps what
//! changed and a keyframe every [`Header::keyframe_every`] steps.

use std::collections::BTreeMap;
use std::fmt;

use crate::format::{
    ElementState, End, Header, Intention, MindEvent, Place, Pose, RobotStep, ScoreChange, Step,
};
use crate::{FORMAT, Replay, VERSION};

/// One element after one step: where it is, given by position, with no names to build or
/// compare (the writer names it, from the header, when it records a change).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementInput {
    /// Its centre, in mm (for a carried element, where it is in or under the robot).
    pub x: f64,
    /// Its centre, in mm.
    pub y: f64,
    /// Whether it lies on the table, is carried, or has been unloaded in a bin.
    pub place: PlaceInput,
}

/// Where an element is; a team is its index in [`Header::teams`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlaceInput {
    /// On the table.
    Table,
    /// Carried by this team's robot.
    CarriedBy(usize),
    /// In this team's bin.
    InBin(usize),
}

/// The state of the match after one step, and what happened during it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepInput {
    /// Every robot, one per team, in any order.
    pub robots: Vec<RobotInput>,
    /// Every element of [`Header::elements`], in that order.
    pub elements: Vec<ElementInput>,
}

/// One robot after one step.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotInput {
    /// Its team's id.
    pub team: String,
    /// Its pose now.
    pub pose: Pose,
    /// What happened in its mind during the step, in order (the engine's trace).
    pub mind: Vec<MindEvent>,
    /// Its team's score changes during the step, in order.
    pub scored: Vec<ScoreChange>,
    /// Its intentions now, or `None` when they are those of the last step given (a match
    /// loop that knows nothing ran need not list them again; at the first step, none).
    pub intentions: Option<Vec<Intention>>,
    /// Its whole belief base now. Needed when the step is a keyframe (see
    /// [`ReplayWriter::is_keyframe`]), ignored otherwise, so a match loop only prints its
    /// beliefs when they are used.
    pub beliefs: Option<Vec<String>>,
}

impl RobotInput {
    /// A robot of `team` at `pose` with nothing else to say.
    pub fn new(team: impl Into<String>, pose: Pose) -> RobotInput {
        RobotInput {
            team: team.into(),
            pose,
            mind: Vec::new(),
            scored: Vec::new(),
            intentions: Some(Vec::new()),
            beliefs: None,
        }
    }
}

/// Why the writer refused a header or a step: a bug in the match loop feeding it.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordError {
    /// The header is inconsistent.
    Header(String),
    /// A step's input is inconsistent with the header or not a state.
    Step {
        /// The step's index.
        step: u64,
        /// What is wrong.
        problem: String,
    },
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RecordError::Header(problem) => write!(f, "replay header: {problem}"),
            RecordError::Step { step, problem } => write!(f, "replay step {step}: {problem}"),
        }
    }
}

impl std::error::Error for RecordError {}

/// Records a match step by step into a [`Replay`].
///
/// Call [`record`](ReplayWriter::record) once after every simulated step, from step 0, with
/// the whole state; the writer stores only what changed, plus a keyframe every
/// [`Header::keyframe_every`] steps. A step in which nothing changed is not stored at all.
///
/// The crate's documentation has an example.
#[derive(Debug, Clone)]
pub struct ReplayWriter {
    header: Header,
    steps: Vec<Step>,
    next: u64,
    /// Per team, in header order: the last recorded pose and intentions, and the score.
    robots: Vec<Last>,
    /// Per element, in header order: the last recorded state.
    elements: Vec<Option<ElementInput>>,
}

#[derive(Debug, Clone, Default)]
struct Last {
    pose: Option<Pose>,
    intentions: Option<Vec<Intention>>,
    score: i64,
}

impl ReplayWriter {
    /// A writer for a match described by `header`, which is checked: ids unique and known,
    /// sizes positive and finite, `step_ms` and `keyframe_every` at least 1.
    pub fn new(header: Header) -> Result<ReplayWriter, RecordError> {
        check_header(&header).map_err(RecordError::Header)?;
        Ok(ReplayWriter {
            robots: vec![Last::default(); header.teams.len()],
            elements: vec![None; header.elements.len()],
            header,
            steps: Vec::new(),
            next: 0,
        })
    }

    /// The header the replay will carry.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The index of the step the next [`record`](ReplayWriter::record) describes.
    pub fn step(&self) -> u64 {
        self.next
    }

    /// Whether the next step is a keyframe, so its input needs every robot's beliefs.
    pub fn is_keyframe(&self) -> bool {
        self.next.is_multiple_of(u64::from(self.header.keyframe_every))
    }

    /// Records the state after step [`step`](ReplayWriter::step) and what happened during it.
    ///
    /// Every team and every element must be there exactly once, numbers must be finite, places
    /// must name known teams, and on a keyframe every robot must bring its beliefs. On an
    /// error nothing is recorded and the step can be given again.
    pub fn record(&mut self, input: StepInput) -> Result<(), RecordError> {
        let step = self.next;
        let keyframe = self.is_keyframe();
        let problem = |problem: String| RecordError::Step { step, problem };

        let robots = self.order_robots(input.robots, keyframe).map_err(problem)?;
        self.check_elements(&input.elements).map_err(problem)?;

        let mut recorded = Step { step, keyframe, robots: Vec::new(), elements: Vec::new() };
        for (last, robot) in self.robots.iter_mut().zip(robots) {
            let pose_changed = last.pose != Some(robot.pose);
            let intentions_changed = match robot.intentions {
                Some(now) if last.intentions.as_ref() != Some(&now) => {
                    last.intentions = Some(now);
                    true
                }
                _ => false,
            };
            last.pose = Some(robot.pose);
            last.score += robot.scored.iter().map(|s| s.points).sum::<i64>();
            if !(keyframe
                || pose_changed
                || intentions_changed
                || !robot.mind.is_empty()
                || !robot.scored.is_empty())
            {
                continue;
            }
            recorded.robots.push(RobotStep {
                team: robot.team,
                pose: (keyframe || pose_changed).then_some(robot.pose),
                mind: robot.mind,
                scored: robot.scored,
                score: keyframe.then_some(last.score),
                beliefs: if keyframe { robot.beliefs } else { None },
                intentions: (keyframe || intentions_changed)
                    .then(|| last.intentions.clone().unwrap_or_default()),
            });
        }
        let (infos, teams) = (&self.header.elements, &self.header.teams);
        for ((last, element), info) in self.elements.iter_mut().zip(input.elements).zip(infos) {
            if keyframe || *last != Some(element) {
                *last = Some(element);
                let team = |t: usize| teams[t].id.clone();
                let place = match element.place {
                    PlaceInput::Table => Place::Table,
                    PlaceInput::CarriedBy(t) => Place::CarriedBy(team(t)),
                    PlaceInput::InBin(t) => Place::InBin(team(t)),
                };
                let (id, x, y) = (info.id.clone(), element.x, element.y);
                recorded.elements.push(ElementState { id, x, y, place });
            }
        }

        if keyframe || !recorded.robots.is_empty() || !recorded.elements.is_empty() {
            self.steps.push(recorded);
        }
        self.next += 1;
        Ok(())
    }

    /// The replay of the steps recorded so far.
    pub fn finish(self) -> Replay {
        let score =
            self.header.teams.iter().zip(&self.robots).map(|(t, r)| (t.id.clone(), r.score));
        Replay {
            format: FORMAT.to_string(),
            version: VERSION,
            end: End { steps: self.next, score: score.collect::<BTreeMap<_, _>>() },
            header: self.header,
            steps: self.steps,
        }
    }

    /// The robots in header order, checked.
    fn order_robots(
        &self,
        robots: Vec<RobotInput>,
        keyframe: bool,
    ) -> Result<Vec<RobotInput>, String> {
        let teams = &self.header.teams;
        let mut slots: Vec<Option<RobotInput>> = vec![None; teams.len()];
        for robot in robots {
            let Some(i) = teams.iter().position(|t| t.id == robot.team) else {
                return Err(format!("unknown team {:?}", robot.team));
            };
            if slots[i].is_some() {
                return Err(format!("team {:?} given twice", robot.team));
            }
            let Pose { x, y, theta } = robot.pose;
            if !(x.is_finite() && y.is_finite() && theta.is_finite()) {
                return Err(format!(
                    "the pose of {:?} is not finite: {:?}",
                    robot.team, robot.pose
                ));
            }
            if keyframe && robot.beliefs.is_none() {
                return Err(format!(
                    "a keyframe needs every robot's beliefs; {:?} gave none",
                    robot.team
                ));
            }
            slots[i] = Some(robot);
        }
        slots
            .into_iter()
            .zip(teams)
            .map(|(slot, team)| slot.ok_or_else(|| format!("team {:?} is missing", team.id)))
            .collect()
    }

    /// Checks that `elements` are the header's, in its order.
    fn check_elements(&self, elements: &[ElementInput]) -> Result<(), String> {
        let infos = &self.header.elements;
        if elements.len() != infos.len() {
            let (n, m) = (elements.len(), infos.len());
            return Err(format!("{n} elements given, the header declares {m}"));
        }
        for (element, info) in elements.iter().zip(infos) {
            if !(element.x.is_finite() && element.y.is_finite()) {
                return Err(format!(
                    "the position of {:?} is not finite: ({}, {})",
                    info.id, element.x, element.y
                ));
            }
            if let PlaceInput::CarriedBy(t) | PlaceInput::InBin(t) = element.place
                && t >= self.header.teams.len()
            {
                return Err(format!(
                    "element {:?} is with team #{t}, which is not declared",
                    info.id
                ));
            }
        }
        Ok(())
    }
}

fn check_header(header: &Header) -> Result<(), String> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{what} must be > 0, not {v}")) }
    };
    let finite = |what: &str, v: f64| {
        if v.is_finite() { Ok(()) } else { Err(format!("{what} must be finite, not {v}")) }
    };
    if header.step_ms == 0 {
        return Err("step_ms must be at least 1".into());
    }
    if header.keyframe_every == 0 {
        return Err("keyframe_every must be at least 1".into());
    }
    positive("the table's width", header.table.width)?;
    positive("the table's height", header.table.height)?;
    if header.teams.is_empty() {
        return Err("no teams".into());
    }
    for (i, team) in header.teams.iter().enumerate() {
        if team.id.is_empty() {
            return Err(format!("team {i} has an empty id"));
        }
        if header.teams[..i].iter().any(|t| t.id == team.id) {
            return Err(format!("team {:?} is declared twice", team.id));
        }
        positive(&format!("the width of {:?}'s robot", team.id), team.robot.width)?;
        positive(&format!("the length of {:?}'s robot", team.id), team.robot.length)?;
    }
    let areas = header.table.start_areas.iter().map(|a| ("start area", a));
    for (what, area) in areas.chain(header.table.bins.iter().map(|a| ("bin", a))) {
        if !header.teams.iter().any(|t| t.id == area.team) {
            return Err(format!("a {what} belongs to unknown team {:?}", area.team));
        }
        finite(&format!("{:?}'s {what} x", area.team), area.x)?;
        finite(&format!("{:?}'s {what} y", area.team), area.y)?;
        positive(&format!("{:?}'s {what} width", area.team), area.width)?;
        positive(&format!("{:?}'s {what} height", area.team), area.height)?;
    }
    for (i, element) in header.elements.iter().enumerate() {
        if header.elements[..i].iter().any(|e| e.id == element.id) {
            return Err(format!("element {:?} is declared twice", element.id));
        }
        positive(&format!("the radius of {:?}", element.id), element.radius)?;
    }
    Ok(())
}
