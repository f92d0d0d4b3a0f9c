//! The match as a replay: the table after every step and what went on in each robot's mind,
//! handed to a [`ReplayWriter`] (the format is `docs/replay.md`).

use profeta_engine::{Agent, IntentionStatus, Trace};
use profeta_replay as replay;
use profeta_replay::{
    ElementInput, MindEvent, PlaceInput, Replay, ReplayWriter, RobotInput, StepInput,
};
use profeta_sim::field::{self, Rect};
use profeta_sim::{ElementKind, Place, Scored, Snapshot, Team};

use crate::sandbox::LogLine;

/// The replay's header for a match on `config` between `names` (blue's strategy, yellow's).
pub fn header(config: &str, seed: u64, names: [&str; 2]) -> replay::Header {
    let area = |team: Team, r: Rect| replay::Area {
        team: team.name().to_string(),
        x: r.x_min,
        y: r.y_min,
        width: r.x_max - r.x_min,
        height: r.y_max - r.y_min,
    };
    let diameter = 2.0 * profeta_sim::model::ROBOT_RADIUS;
    let team = |team: Team, colour: &str| replay::Team {
        id: team.name().to_string(),
        colour: colour.to_string(),
        strategy: names[team.index()].to_string(),
        robot: replay::RobotShape { width: diameter, length: diameter },
    };
    let elements = field::elements(config.parse().expect("a checked configuration"))
        .into_iter()
        .map(|e| replay::ElementInfo {
            id: e.id.name().to_string(),
            kind: kind(e.kind),
            radius: e.kind.radius(),
        })
        .collect();
    replay::Header {
        table: replay::Table {
            width: field::TABLE_LENGTH,
            height: field::TABLE_WIDTH,
            start_areas: Team::ALL.map(|t| area(t, field::start_area(t))).to_vec(),
            bins: Team::ALL.map(|t| area(t, field::bin(t))).to_vec(),
        },
        config: config.to_string(),
        seed,
        step_ms: field::STEP_MS,
        keyframe_every: 100,
        teams: vec![team(Team::Blue, "#1f5fbf"), team(Team::Yellow, "#e0b000")],
        elements,
    }
}

/// The replay's header for a drive over the link: `name` plays `team`'s robot; the other
/// side is the opponent the beacon sees. No elements and no configuration: the link tells the
/// host only what the robot's camera sees.
pub fn link_header(name: &str, team: Team) -> replay::Header {
    let mut names = ["opponent (beacon)"; 2];
    names[team.index()] = name;
    let mut header = header("1:1", 0, names);
    header.config = "unknown (a robot over the link)".into();
    header.elements.clear();
    header
}

fn kind(kind: ElementKind) -> replay::ElementKind {
    match kind {
        ElementKind::WhiteCorn => replay::ElementKind::CornWhite,
        ElementKind::BlackCorn => replay::ElementKind::CornBlack,
        ElementKind::Tomato => replay::ElementKind::Tomato,
        ElementKind::Orange => replay::ElementKind::Orange,
    }
}

/// A mind event for each engine trace entry worth replaying.
pub fn mind_event(entry: Trace, agent: &Agent) -> MindEvent {
    match entry {
        Trace::Event(event) => MindEvent::Event { event },
        Trace::BeliefAdded(belief) => MindEvent::BeliefAdded { belief },
        Trace::BeliefRemoved(belief) => MindEvent::BeliefRemoved { belief },
        Trace::PlanSelected { event, plan, intention } => {
            let source = agent.program().plans[plan].source.clone();
            MindEvent::PlanSelected { event, plan: plan as u32, source, intention }
        }
        Trace::IntentionStarted(intention) => MindEvent::IntentionStarted { intention },
        Trace::IntentionSuspended { intention, reason } => {
            MindEvent::IntentionSuspended { intention, reason }
        }
        Trace::IntentionResumed(intention) => MindEvent::IntentionResumed { intention },
        Trace::IntentionEnded(intention) => MindEvent::IntentionEnded { intention },
        Trace::IntentionDropped { intention, reason } => {
            MindEvent::IntentionDropped { intention, reason }
        }
        Trace::Action { intention, ticket, action } => {
            MindEvent::ActionIssued { id: ticket, intention, action }
        }
        Trace::ActionDone { ticket, action } => MindEvent::ActionDone { id: ticket, action },
        Trace::ActionFailed { ticket, action, reason } => {
            MindEvent::ActionFailed { id: ticket, action, reason }
        }
        Trace::GoalFailed { goal, reason } => MindEvent::GoalFailed { goal, reason },
        Trace::Warning(message) => MindEvent::Warning { message },
        Trace::Print(text) => MindEvent::Log { message: format!("[print] {text}") },
        Trace::Stopped => {
            MindEvent::Warning { message: "the strategy stopped reasoning (.stopMAS)".into() }
        }
    }
}

/// What keeping `event` in a replay costs the strategy's `record-bytes` budget: its text, and
/// [`crate::sandbox::RECORD_OVERHEAD`].
pub fn weight(event: &MindEvent) -> u64 {
    let text = match event {
        MindEvent::Event { event } => event.len(),
        MindEvent::BeliefAdded { belief } | MindEvent::BeliefRemoved { belief } => belief.len(),
        MindEvent::PlanSelected { event, source, .. } => event.len() + source.len(),
        MindEvent::IntentionSuspended { reason, .. }
        | MindEvent::IntentionDropped { reason, .. } => reason.len(),
        MindEvent::ActionIssued { action, .. } | MindEvent::ActionDone { action, .. } => {
            action.len()
        }
        MindEvent::ActionFailed { action, reason, .. } => action.len() + reason.len(),
        MindEvent::GoalFailed { goal, reason } => goal.len() + reason.len(),
        MindEvent::Warning { message }
        | MindEvent::Log { message }
        | MindEvent::Fault { message } => message.len(),
        _ => 0,
    };
    text as u64 + crate::sandbox::RECORD_OVERHEAD
}

/// A strategy's log line as a mind event.
pub fn log_event(line: LogLine) -> MindEvent {
    MindEvent::Log { message: format!("[{}] {}", line.level, line.message) }
}

/// The replay being written, and when it last listed each robot's intentions.
pub struct Recorder {
    writer: ReplayWriter,
    /// Per team, the [`Agent::changes`] at which its intentions were last listed: until the
    /// count moves they are the same, and are not built again.
    listed: [Option<u64>; 2],
}

impl Recorder {
    /// A recorder for a match described by `header`.
    pub fn new(header: replay::Header) -> Result<Recorder, String> {
        let writer = ReplayWriter::new(header).map_err(|e| e.to_string())?;
        Ok(Recorder { writer, listed: [None; 2] })
    }

    /// Records one step: `minds` holds each team's mind events of the step, blue's first.
    pub fn step(
        &mut self,
        agents: [&Agent; 2],
        minds: [Vec<MindEvent>; 2],
        snapshot: &Snapshot,
        scored: &[Scored],
    ) -> Result<(), String> {
        let keyframe = self.writer.is_keyframe();
        let mut robots = Vec::with_capacity(2);
        for (team, mind) in Team::ALL.into_iter().zip(minds) {
            let agent = agents[team.index()];
            let pose = &snapshot.robots[team.index()].pose;
            let at = pose.translation.vector;
            let pose = replay::Pose { x: at.x, y: at.y, theta: pose.rotation.angle() };
            let mut input = robot(agent, team, pose, keyframe);
            let listed = &mut self.listed[team.index()];
            if *listed != Some(agent.changes()) {
                input.intentions = Some(intentions(agent));
                *listed = Some(agent.changes());
            }
            input.mind = mind;
            input.scored = scored.iter().filter(|s| s.team == team).map(score_change).collect();
            robots.push(input);
        }
        let input = StepInput { robots, elements: elements(snapshot) };
        self.writer.record(input).map_err(|e| e.to_string())
    }

    /// Records one step of a drive over the link: `agent` drives `team`'s robot, whose
    /// reading is `sensors` (field frame); the opponent stands where the beacon last saw it.
    pub fn step_link(
        &mut self,
        (agent, team): (&Agent, Team),
        mind: Vec<MindEvent>,
        sensors: &profeta_sim::Sensors,
        opponent: nalgebra::Point2<f64>,
    ) -> Result<(), String> {
        let keyframe = self.writer.is_keyframe();
        let at = sensors.pose.translation.vector;
        let pose = replay::Pose { x: at.x, y: at.y, theta: sensors.pose.rotation.angle() };
        let mut ours = robot(agent, team, pose, keyframe);
        let listed = &mut self.listed[team.index()];
        if *listed != Some(agent.changes()) {
            ours.intentions = Some(intentions(agent));
            *listed = Some(agent.changes());
        }
        ours.mind = mind;
        let seen = replay::Pose { x: opponent.x, y: opponent.y, theta: 0.0 };
        let mut theirs = RobotInput::new(team.other().name(), seen);
        theirs.intentions = None;
        theirs.beliefs = keyframe.then(Vec::new);
        let mut robots = vec![ours, theirs];
        if team == Team::Yellow {
            robots.reverse();
        }
        self.writer.record(StepInput { robots, elements: Vec::new() }).map_err(|e| e.to_string())
    }

    /// The replay of the steps recorded.
    pub fn finish(self) -> Replay {
        self.writer.finish()
    }
}

/// One robot's part of a step at `pose`, its intentions left out (the same as the last
/// step's).
fn robot(agent: &Agent, team: Team, pose: replay::Pose, keyframe: bool) -> RobotInput {
    let mut input = RobotInput::new(team.name(), pose);
    input.intentions = None;
    if keyframe {
        let mut beliefs = agent.knowledge.beliefs.to_strings(&agent.knowledge.symbols);
        beliefs.sort();
        input.beliefs = Some(beliefs);
    }
    input
}

fn intentions(agent: &Agent) -> Vec<replay::Intention> {
    let plans = &agent.program().plans;
    agent
        .intentions()
        .into_iter()
        .map(|i| replay::Intention {
            id: i.id,
            state: match i.state {
                IntentionStatus::Runnable => replay::IntentionState::Runnable,
                IntentionStatus::AwaitingPlan => replay::IntentionState::AwaitingPlan,
                IntentionStatus::AwaitingAction => replay::IntentionState::AwaitingAction,
                IntentionStatus::AwaitingTime => replay::IntentionState::AwaitingTime,
            },
            stack: i
                .stack
                .into_iter()
                .map(|f| replay::PlanInstance {
                    plan: f.plan as u32,
                    source: plans[f.plan].source.clone(),
                    event: f.event,
                    step: f.step as u32,
                })
                .collect(),
        })
        .collect()
}

/// Every element's state after a step, in the header's order (that of the snapshot).
fn elements(snapshot: &Snapshot) -> Vec<ElementInput> {
    let robot_at = |team: Team| snapshot.robots[team.index()].pose.translation.vector;
    let element = |e: &profeta_sim::ElementSnapshot| {
        let (x, y, place) = match e.place {
            Place::Table { position } => (position.x, position.y, PlaceInput::Table),
            Place::Tank { team } => {
                let at = robot_at(team);
                (at.x, at.y, PlaceInput::CarriedBy(team.index()))
            }
            Place::Bin { team } => {
                let c = field::bin(team).centre();
                (c.x, c.y, PlaceInput::InBin(team.index()))
            }
        };
        ElementInput { x, y, place }
    };
    snapshot.elements.iter().map(element).collect()
}

/// A score change for the team whose bin `s` went into.
pub fn score_change(s: &Scored) -> replay::ScoreChange {
    let what = s.kind.name();
    replay::ScoreChange {
        points: i64::from(s.grams),
        reason: format!("{what} {} in the bin", s.element),
    }
}
