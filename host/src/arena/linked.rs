//! One strategy driving a robot over a link ([`profeta_link::LinkRobot`]): the host's half of
//! a match on a real robot, or on the emulator.
//!
//! Each step is one poll: the robot's answer (its completions, signals and reading) goes
//! through the same turn as on the simulated table ([`super::think`]): completions end
//! durative actions, perception updates beliefs, then a fixed number of reasoning cycles. The
//! robot sets the pace: it answers a poll at its next control tick, and the emulator at its
//! next simulated step, so a strategy on the emulator thinks exactly as in a direct match.

use std::collections::BTreeMap;

use profeta_link::LinkRobot;
use profeta_replay::MindEvent;
use profeta_sim::{MATCH_STEPS, Robot, Team};

use super::frame::OwnFrame;
use super::{Contender, Moment, Side, strategy_seed};

/// What a strategy did on a link.
#[derive(Debug)]
pub struct Drive {
    /// The mind's events, one list per step.
    pub minds: Vec<Vec<MindEvent>>,
    /// The fault that stopped the strategy, with its match time.
    pub fault: Option<(u32, String)>,
    /// The link's log: every fault it met and every reconnection, in order.
    pub log: Vec<String>,
    /// Our bin's score at the end, as the robot counts it.
    pub score: u32,
    /// The host gave up on the robot: the link stayed down too long.
    pub gone: bool,
    /// The replay, when one was asked for: our robot's pose and mind, step by step, and the
    /// opponent where the beacon saw it.
    pub replay: Option<profeta_replay::Replay>,
}

/// One poll's worth of a drive, handed out as it happens.
pub struct Polled<'a> {
    /// The robot's match time at the poll.
    pub time_ms: u32,
    /// What the strategy's mind did.
    pub mind: &'a [MindEvent],
    /// What the link logged.
    pub log: &'a [String],
}

/// How to drive.
#[derive(Clone, Copy, Debug)]
pub struct Course {
    /// The side the robot plays.
    pub team: Team,
    /// Polls, at most a match's.
    pub steps: u32,
    /// Reasoning cycles per poll.
    pub cycles: u32,
    /// The strategy's randomness.
    pub seed: u64,
    /// Record a replay.
    pub replay: bool,
}

/// Drives `robot` with `contender` as `course` says. Each poll is handed to `polled` as it
/// ends. Ends early when the robot says no match time is left, or when the host gives up on
/// a robot whose link stays down.
pub fn drive(
    contender: &mut Contender,
    robot: &mut LinkRobot,
    course: Course,
    mut polled: impl FnMut(Polled<'_>),
) -> Drive {
    let Course { team, steps, cycles, seed, replay } = course;
    contender.agent.seed(strategy_seed(seed, team));
    let header = || super::record::link_header(contender.guest.name(), team);
    let mut recorder = replay.then(|| super::record::Recorder::new(header())).transpose();
    let mut opponent = profeta_sim::field::start_area(team.other()).centre();
    // Every step's mind is kept for the report: within the strategy's `record-bytes`.
    let record_left = Some(contender.guest.limits().record_bytes);
    let mut side = Side {
        record_left,
        contender,
        frame: OwnFrame::of(team),
        pending: BTreeMap::new(),
        fault: None,
        mind: Vec::new(),
        perception: Default::default(),
    };
    let (mut minds, mut log) = (Vec::new(), Vec::new());
    for _ in 0..steps.min(MATCH_STEPS) {
        let report = robot.poll();
        let mut logged = robot.take_log();
        if robot.is_gone() {
            polled(Polled { time_ms: report.sensors.time_ms, mind: &[], log: &logged });
            log.extend(logged);
            break;
        }
        let moment = Moment {
            time_ms: report.sensors.time_ms,
            score: robot.score(),
            signals: robot.signals(),
        };
        super::think(&mut side, robot, &report, moment, cycles);
        logged.extend(robot.take_log());
        let mind = std::mem::take(&mut side.mind);
        polled(Polled { time_ms: report.sensors.time_ms, mind: &mind, log: &logged });
        opponent = report.sensors.opponent.unwrap_or(opponent);
        if let Ok(Some(r)) = &mut recorder {
            let agent = (&side.contender.agent, team);
            let recorded = r.step_link(agent, mind.clone(), &report.sensors, opponent);
            if let Err(e) = recorded {
                recorder = Err(e);
            }
        }
        minds.push(mind);
        log.extend(logged);
        if report.sensors.time_left_ms == 0 {
            break;
        }
    }
    let replay = match recorder {
        Ok(recorder) => recorder.map(super::record::Recorder::finish),
        Err(e) => {
            log.push(format!("replay: not recorded past the step that failed: {e}"));
            None
        }
    };
    let (score, gone) = (robot.score(), robot.is_gone());
    Drive { minds, fault: side.fault, log, score, gone, replay }
}
