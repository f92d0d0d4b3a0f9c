//! A Eurobot 2010 match: two strategies, each driving one robot on the simulated table.
//!
//! [`play`] runs the whole match, one step at a time; read it top-down. Each step, for blue
//! then yellow ([`think`]):
//!
//! 1. **Completions.** The robot's finished commands end the durative actions waiting for them
//!    ([`Agent::finish_action`]): the intention goes on, or its plan fails and `-!g` runs.
//! 2. **Perception.** The sensor readings become beliefs ([`perception`]), in the strategy's
//!    own frame ([`frame`]).
//! 3. **Reasoning.** A fixed number of reasoning cycles. Actuator actions become robot
//!    commands ([`actuators`]); they start at the next physics step.
//!
//! Then one physics step of the table, and the replay records the step ([`record`]).
//!
//! Nothing here reads a clock or draws an unseeded number: the match time is the step count,
//! the only randomness is the table's sensor noise from the match seed, and both sides are
//! handled in a fixed order, so the same inputs give the same replay, byte for byte.
//!
//! A strategy that faults (a trap, a budget, a quota) stops thinking: its robot is told to
//! stop, so it halts within the next physics step, and the match goes on without it.

pub mod actuators;
pub mod frame;
pub mod linked;
pub mod perception;
pub mod record;

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use profeta_engine::{Agent, Fault, Quotas};
use profeta_replay::{MindEvent, Replay};
use profeta_sim::{
    CommandId, FieldConfig, MATCH_STEPS, Robot, RobotReport, Scores, SensorNoise, Table,
    TableOptions, Team,
};

use crate::sandbox::Guest;
use actuators::Body;
use frame::OwnFrame;

/// A strategy entered in a match: its component and the agent running its program.
pub struct Contender {
    /// The component (Rust guards and actions).
    pub guest: Guest,
    /// The engine running the program.
    pub agent: Agent,
}

impl Contender {
    /// Enters `guest` with an agent within `quotas`. Refused if the program needs an action
    /// that is neither in Rust nor one of the robot's actuators.
    pub fn new(guest: Guest, quotas: Quotas) -> Result<Contender, String> {
        let name = guest.name().to_string();
        let program = guest.program();
        if let Some(a) =
            program.actions.iter().find(|a| !a.rust && !actuators::is_actuator(&a.name, a.arity))
        {
            let known: Vec<String> =
                actuators::ACTUATORS.iter().map(|(n, k)| format!("{n}/{k}")).collect();
            return Err(format!(
                "strategy `{name}`: action `{}/{}` is neither a Rust action nor one of the robot's actuators ({})",
                a.name,
                a.arity,
                known.join(", ")
            ));
        }
        let agent = Agent::with_quotas(&name, program, quotas)
            .map_err(|e| format!("strategy `{name}`: {e}"))?;
        Ok(Contender { guest, agent })
    }
}

/// How to play a match.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The field configuration (which ears are fake).
    pub config: FieldConfig,
    /// Seeds the sensor noise (and is recorded in the replay).
    pub seed: u64,
    /// Standard deviation of reported positions, in mm; `None` for exact sensors.
    pub noise_mm: Option<f64>,
    /// Reasoning cycles each robot runs per 10 ms physics step.
    pub cycles_per_step: u32,
    /// Steps to play (9000 for the full 90 s).
    pub steps: u32,
    /// Whether to record the replay (the table after every step and each robot's mind). A
    /// tournament keeps only scores and faults, and plays without one.
    pub replay: bool,
    /// Set from another thread to end the match early, between two steps (`profeta serve`'s
    /// `stop`); the replay then ends there.
    pub stop: Option<Arc<AtomicBool>>,
}

impl Settings {
    /// A full match on `config`: exact sensors, seed 0, 4 cycles per step, replay recorded.
    pub fn new(config: FieldConfig) -> Settings {
        let steps = MATCH_STEPS;
        let (seed, cycles_per_step) = (0, 4);
        Settings { config, seed, noise_mm: None, cycles_per_step, steps, stop: None, replay: true }
    }

    fn table_options(&self) -> TableOptions {
        let noise = self.noise_mm.map(|sigma| SensorNoise {
            seed: self.seed,
            position_sigma_mm: sigma,
            // A position error of 5 mm comes with about 0.5 degrees of heading error.
            heading_sigma_rad: sigma * 0.0017,
        });
        TableOptions { noise }
    }
}

/// How a match ended.
#[derive(Clone, Debug)]
pub struct Outcomes {
    /// The final scores, in grams.
    pub scores: Scores,
    /// For each team (blue first), the fault that stopped its strategy, with the match time.
    pub faults: [Option<(u32, String)>; 2],
    /// The replay, if [`Settings::replay`] asked for one.
    pub replay: Option<Replay>,
}

impl Outcomes {
    /// The winner, or `None` for a draw.
    pub fn winner(&self) -> Option<Team> {
        let (blue, yellow) = (self.scores.blue, self.scores.yellow);
        (blue != yellow).then_some(if blue > yellow { Team::Blue } else { Team::Yellow })
    }
}

/// One side during the match.
struct Side<'a> {
    contender: &'a mut Contender,
    frame: OwnFrame,
    /// Robot commands under way, with the engine ticket of the action waiting for each.
    pending: BTreeMap<CommandId, u64>,
    fault: Option<(u32, String)>,
    /// What happened in the mind during the current step.
    mind: Vec<MindEvent>,
    /// What the replay may still keep of this mind, in bytes (`record-bytes`); `None` when no
    /// replay is recorded, and the step's mind is dropped after it.
    record_left: Option<u64>,
    /// What the robot perceived last, to bring its beliefs in line with the next reading.
    perception: perception::Perception,
}

/// Charges the mind events from `side.mind[from..]` to the replay's budget for the side; past
/// it, a fault naming the limit (the events of this step are still kept).
fn keep_in_budget(side: &mut Side<'_>, from: usize) -> Result<(), Fault> {
    let Some(left) = side.record_left.as_mut() else { return Ok(()) };
    let used: u64 = side.mind[from..].iter().map(record::weight).sum();
    if used <= *left {
        *left -= used;
        return Ok(());
    }
    let limit = side.contender.guest.limits().record_bytes;
    let name = side.contender.guest.name();
    Err(Fault(format!(
        "strategy `{name}` exceeded its limit of {limit} bytes of replay records (`--limit record-bytes`)"
    )))
}

/// The seed of the WASI randomness for `team`'s strategy in a match with `seed` (see
/// [`crate::sandbox::Runtime::instantiate_seeded`]): the two sides draw different numbers, and
/// the same match draws the same ones.
pub fn strategy_seed(seed: u64, team: Team) -> u64 {
    let side = match team {
        Team::Blue => 0,
        Team::Yellow => 1,
    };
    seed.wrapping_mul(2).wrapping_add(side)
}

/// Plays a match between `blue` and `yellow`.
pub fn play<'c>(
    blue: &'c mut Contender,
    yellow: &'c mut Contender,
    settings: &Settings,
) -> Result<Outcomes, String> {
    let names = [blue.guest.name().to_string(), yellow.guest.name().to_string()];
    let header =
        record::header(&settings.config.to_string(), settings.seed, [&names[0], &names[1]]);
    let mut recorder = match settings.replay {
        true => Some(record::Recorder::new(header)?),
        false => None,
    };
    let mut table = Table::with_options(settings.config, settings.table_options());
    let side = |contender: &'c mut Contender, team| Side {
        record_left: settings.replay.then(|| contender.guest.limits().record_bytes),
        contender,
        frame: OwnFrame::of(team),
        pending: BTreeMap::new(),
        fault: None,
        mind: Vec::new(),
        perception: Default::default(),
    };
    let mut sides = [side(blue, Team::Blue), side(yellow, Team::Yellow)];
    for side in &mut sides {
        // `.random` draws from the match seed too, a stream per side.
        let team = side.frame.team();
        side.contender.agent.seed(strategy_seed(settings.seed, team));
        // How the agent reasons is traced only for the replay's mind log.
        side.contender.agent.set_detailed_trace(settings.replay);
    }
    for _ in 0..settings.steps.min(MATCH_STEPS) {
        if settings.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
            break;
        }
        for side in &mut sides {
            let team = side.frame.team();
            let moment = Moment {
                time_ms: table.time_ms(),
                score: table.score(team),
                signals: perception::ON_THE_TABLE,
            };
            let mut robot = table.robot(team);
            let report = robot.poll();
            think(side, &mut robot, &report, moment, settings.cycles_per_step);
        }
        let report = table.step();
        let [b, y] = &mut sides;
        let minds = [std::mem::take(&mut b.mind), std::mem::take(&mut y.mind)];
        if let Some(recorder) = &mut recorder {
            let agents = [&b.contender.agent, &y.contender.agent];
            recorder.step(agents, minds, &table.snapshot(), &report.scored)?;
        }
    }
    let [b, y] = sides;
    let replay = recorder.map(record::Recorder::finish);
    Ok(Outcomes { scores: table.scores(), faults: [b.fault, y.fault], replay })
}

/// What a side knows of the match at its turn, beside its robot's report.
#[derive(Clone, Copy)]
struct Moment {
    /// Match time.
    time_ms: u32,
    /// Our bin's score, in grams.
    score: u32,
    /// The pull-cord and the emergency stop.
    signals: profeta_link::Signals,
}

/// One side's turn in a step, after its robot's `report`: completions, perception, reasoning.
fn think(
    side: &mut Side<'_>,
    robot: &mut dyn Robot,
    report: &RobotReport,
    moment: Moment,
    cycles: u32,
) {
    let Moment { time_ms, score, signals } = moment;
    if side.fault.is_some() {
        return;
    }
    let Contender { guest, agent } = &mut *side.contender;
    let mut log = Vec::new();
    let mut body = Body {
        guest,
        robot: &mut *robot,
        frame: side.frame,
        pending: &mut side.pending,
        log: &mut log,
    };
    let result = (|| -> Result<(), Fault> {
        // The readings Rust actions see (`perception`), before anything runs this step.
        body.guest.set_readings(actuators::readings(&report.sensors, score, side.frame));
        for done in &report.completions {
            let Some((ticket, result)) = actuators::complete(body.pending, done) else { continue };
            agent.finish_action(ticket, result, &mut body)?;
        }
        let reading = perception::Reading { sensors: &report.sensors, score, signals };
        side.perception.perceive(agent, &reading, side.frame);
        // The engine's clock is the match clock: `.wait`, `.time` and `.nano_time` read it.
        agent.set_clock(profeta_engine::Clock { ms: u64::from(time_ms) });
        for _ in 0..cycles {
            body.guest.start_cycle(u64::from(time_ms), agent.cycles());
            agent.cycle(&mut body)?;
        }
        Ok(())
    })();
    let trace = agent.take_trace();
    let kept = side.mind.len();
    side.mind.extend(trace.into_iter().map(|t| record::mind_event(t, agent)));
    side.mind.extend(log.into_iter().map(record::log_event));
    let result = result.and_then(|()| keep_in_budget(side, kept));
    if let Err(fault) = result {
        side.mind.push(MindEvent::Fault { message: fault.0.clone() });
        side.fault = Some((time_ms, fault.0));
        // Safe stop: the robot brakes from the next physics step on.
        robot.stop();
    }
}
