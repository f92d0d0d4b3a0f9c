//! The robot emulator: one robot of the simulated table behind the link protocol, so the link
//! is tested end to end and a host can be tried without a robot (`profeta emulate`).
//!
//! It runs in lockstep with the host: each `poll` after the first advances the table by one
//! 10 ms step, so a strategy driven through it sees exactly what it sees in a direct match
//! (commands issued between two polls start at the next step, as on the table). The pull-cord
//! is pulled before the first reading. The other robot stays in its start area.

use std::collections::BTreeMap;
use std::io;
use std::time::{Duration, Instant};

use profeta_sim::{CommandId, Outcome, Table, Team};

use crate::protocol::{FromRobot, Reading, ToRobot, VERSION, line};
use crate::transport::{Transport, Wait};

/// How long the emulator waits for the host's next line before it gives up on the session.
const IDLE: Duration = Duration::from_secs(600);

/// The emulated robot: `team`'s robot on `table`.
pub struct Emulator {
    table: Table,
    team: Team,
    /// Table command ids and the host's ids for them; a command the host no longer waits
    /// for (after a safe stop) has none.
    ids: BTreeMap<CommandId, CommandId>,
    polled: bool,
}

impl Emulator {
    /// Emulates `team`'s robot on `table`.
    pub fn new(table: Table, team: Team) -> Emulator {
        Emulator { table, team, ids: BTreeMap::new(), polled: false }
    }

    /// The table, as it stands.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Serves one session on `transport` until the host closes it; `Err` names a protocol
    /// violation by the host.
    pub fn serve(&mut self, transport: &mut Transport) -> Result<(), String> {
        loop {
            let text = match transport.recv(Instant::now() + IDLE) {
                Ok(text) => text,
                Err(Wait::Closed(_)) => return Ok(()),
                Err(Wait::Stalled) => return Err("the host sent nothing for 600 s".into()),
            };
            let message: ToRobot =
                serde_json::from_str(&text).map_err(|e| format!("malformed line ({e}): {text}"))?;
            for answer in self.answer(message) {
                transport.send(&line(&answer)).map_err(|e| e.to_string())?;
            }
        }
    }

    /// What the robot does and says for one `message` from the host.
    pub fn answer(&mut self, message: ToRobot) -> Vec<FromRobot> {
        match message {
            ToRobot::Hello { .. } => {
                vec![FromRobot::Hello { version: VERSION, team: Some(self.team) }]
            }
            ToRobot::Command { id, command } => {
                let ours = self.table.command(self.team, command);
                self.ids.insert(ours, id);
                Vec::new()
            }
            ToRobot::Stop => {
                self.ids.clear();
                self.table.command(self.team, profeta_sim::Command::Stop);
                Vec::new()
            }
            ToRobot::Poll => self.reading(),
        }
    }

    /// The answer to a poll: one step (but before the first reading), the completions the
    /// host waits for, the reading.
    fn reading(&mut self) -> Vec<FromRobot> {
        let mut out = Vec::new();
        if self.polled {
            self.table.step();
        } else {
            self.polled = true;
            out.push(FromRobot::Start);
        }
        let report = self.table.poll(self.team);
        for c in report.completions {
            let Some(id) = self.ids.remove(&c.id) else { continue };
            out.push(match c.outcome {
                Outcome::Done => FromRobot::Done { id, time_ms: c.time_ms },
                Outcome::Failed(reason) => FromRobot::Failed { id, reason, time_ms: c.time_ms },
            });
        }
        let score = Some(self.table.score(self.team));
        out.push(FromRobot::Sensors(Reading::new(&report.sensors, score)));
        out
    }
}

/// Listens on `addr` and serves each connection in turn with a fresh emulator from `table`
/// (a new match per connection), logging sessions to stderr. Runs until the listener fails.
pub fn listen(addr: &str, table: impl Fn() -> Table, team: Team) -> io::Result<()> {
    let listener = std::net::TcpListener::bind(addr)?;
    eprintln!("emulate: listening on {}", listener.local_addr()?);
    for stream in listener.incoming() {
        let mut transport = Transport::from_tcp(stream?)?;
        let mut emulator = Emulator::new(table(), team);
        match emulator.serve(&mut transport) {
            Ok(()) => eprintln!("emulate: session ended at {} ms", emulator.table.time_ms()),
            Err(e) => eprintln!("emulate: session ended: {e}"),
        }
    }
    Ok(())
}
