//! `profeta drive`: one strategy driving a robot over the link (`docs/link.md`).

use std::io::Write;
use std::path::Path;
use std::time::Duration;

use profeta_link::{Connector, LinkOptions, LinkRobot, Transport};
use profeta_replay::MindEvent;
use profeta_sim::Team;

use crate::arena::{Contender, linked};
use crate::cli::{FAULT, OK};
use crate::sandbox::{Limits, Runtime};

/// How to drive.
#[derive(Clone, Copy, Debug)]
pub struct How {
    /// The side the robot plays.
    pub team: Team,
    /// Polls to drive.
    pub steps: u32,
    /// Reasoning cycles per poll.
    pub cycles: u32,
    /// The host's deadline for a connection and for the robot's answers.
    pub timeout: Duration,
    /// How long the link may stay down before the host gives up on the robot.
    pub give_up: Duration,
}

/// The connector for `link`: `tcp:HOST:PORT` or `serial:DEVICE`.
pub fn connector(link: &str) -> Result<Connector, String> {
    if let Some(addr) = link.strip_prefix("tcp:") {
        let addr = addr.to_string();
        return Ok(Box::new(move |timeout| Transport::tcp(addr.as_str(), timeout)));
    }
    if let Some(path) = link.strip_prefix("serial:") {
        let path = std::path::PathBuf::from(path);
        return Ok(Box::new(move |_| Transport::serial(&path)));
    }
    Err(format!("`{link}` is not a link: tcp:HOST:PORT or serial:DEVICE"))
}

/// Loads `strategy`, drives the robot at `link`, prints each action's issue and end to `out`
/// and the link's log to `err`.
pub fn drive_command(
    strategy: &Path,
    link: &str,
    how: How,
    limits: Limits,
    replay: Option<&Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<u8, String> {
    let connect = connector(link)?;
    let runtime = Runtime::new(limits.clone()).map_err(|e| e.to_string())?;
    let (name, component) = runtime.compile_file(strategy).map_err(|e| e.to_string())?;
    let seed = crate::arena::strategy_seed(0, how.team);
    let guest = runtime.instantiate_seeded(&name, &component, seed).map_err(|e| e.to_string())?;
    let mut contender = Contender::new(guest, limits.quotas)?;
    let options = LinkOptions {
        timeout: how.timeout,
        team: how.team,
        give_up: how.give_up,
        ..LinkOptions::DEFAULT
    };
    let mut robot = LinkRobot::connect(connect, options)?;
    // Printed as it happens: a real robot's match takes 90 s.
    let mut written: std::io::Result<()> = Ok(());
    let print = |step: linked::Polled<'_>| {
        for line in step.log {
            if written.is_ok() {
                written = writeln!(err, "{line}");
            }
        }
        for text in step.mind.iter().filter_map(action_line) {
            if written.is_ok() {
                written = writeln!(out, "{:>6} ms  {text}", step.time_ms);
            }
        }
    };
    let course = linked::Course {
        team: how.team,
        steps: how.steps,
        cycles: how.cycles,
        seed: 0,
        replay: replay.is_some(),
    };
    let drive = linked::drive(&mut contender, &mut robot, course, print);
    let io = |e: std::io::Error| e.to_string();
    written.map_err(io)?;
    let team = how.team.name();
    writeln!(out, "-- {name} for {team}: our bin holds {} g, as the robot counts", drive.score)
        .map_err(io)?;
    if let (Some(path), Some(recorded)) = (replay, &drive.replay) {
        crate::matches::write(path, &recorded.to_json())?;
    }
    if let Some((time_ms, fault)) = &drive.fault {
        writeln!(err, "strategy `{name}` faulted at {time_ms} ms: {fault}").map_err(io)?;
        return Ok(FAULT);
    }
    if drive.gone {
        let secs = how.give_up.as_secs_f64();
        return Err(format!("the robot is gone: its link stayed down for {secs} s"));
    }
    Ok(OK)
}

/// An action event as one line, or `None` for the mind's other events.
fn action_line(event: &MindEvent) -> Option<String> {
    match event {
        MindEvent::ActionIssued { id, action, .. } => Some(format!("issued #{id} {action}")),
        MindEvent::ActionDone { id, action } => Some(format!("done   #{id} {action}")),
        MindEvent::ActionFailed { id, action, reason } => {
            Some(format!("failed #{id} {action}: {reason}"))
        }
        _ => None,
    }
}
