//! [`LinkRobot`]: the [`Robot`] trait over a link, with the host's handling of every fault.

use std::collections::BTreeMap;
use std::io;
use std::time::{Duration, Instant};

use nalgebra::Isometry2;
use profeta_sim::{Command, CommandId, Completion, MATCH_MS, Outcome, Robot, RobotReport, Sensors};

use crate::fault::{LinkFault, shortened};
use crate::protocol::{FromRobot, ToRobot, VERSION, line};
use crate::transport::{self, Transport, Wait};

/// Opens a new connection to the robot (TCP connect, open the serial device).
pub type Connector = Box<dyn FnMut() -> io::Result<Transport> + Send>;

/// How the host treats its link.
#[derive(Clone, Copy, Debug)]
pub struct LinkOptions {
    /// How long the host waits for the robot's answer (the handshake, or a poll's reading)
    /// before it calls the link stalled. Wall-clock time: the host's own deadline.
    pub timeout: Duration,
}

impl Default for LinkOptions {
    fn default() -> LinkOptions {
        LinkOptions { timeout: Duration::from_millis(500) }
    }
}

/// The match signals a link carries besides the sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Signals {
    /// The pull-cord was pulled: the match has started.
    pub started: bool,
    /// The emergency stop was pressed.
    pub emergency_stop: bool,
}

/// A robot at the other end of a link. Command ids are the host's (1, 2, 3, ..); every
/// command gets exactly one completion, from the robot or, after a fault, from the host.
pub struct LinkRobot {
    connect: Connector,
    options: LinkOptions,
    transport: Option<Transport>,
    issued: u32,
    /// Commands sent and not yet ended, in id order.
    pending: BTreeMap<CommandId, Command>,
    /// Completions for the next poll, oldest first.
    completions: Vec<Completion>,
    sensors: Sensors,
    score: u32,
    signals: Signals,
    log: Vec<String>,
    /// Polls to let pass before the next reconnection attempt, and the wait after the last
    /// failed one (doubled at each failure, up to [`MAX_BACKOFF_POLLS`]): a robot that is
    /// gone is not knocked on, and the log not written to, a hundred times a second.
    retry_in: u32,
    backoff: u32,
}

/// The longest wait between two reconnection attempts, in polls (about 0.6 s at one poll per
/// 10 ms step).
pub const MAX_BACKOFF_POLLS: u32 = 64;

impl LinkRobot {
    /// Connects through `connect` and shakes hands; `Err` is the one-line reason.
    pub fn connect(mut connect: Connector, options: LinkOptions) -> Result<LinkRobot, String> {
        let transport = connect().map_err(|e| format!("cannot reach the robot: {e}"))?;
        let transport = handshake(transport, options.timeout).map_err(|e| e.to_string())?;
        Ok(LinkRobot {
            connect,
            options,
            transport: Some(transport),
            issued: 0,
            pending: BTreeMap::new(),
            completions: Vec::new(),
            sensors: unknown_sensors(),
            score: 0,
            signals: Signals::default(),
            log: Vec::new(),
            retry_in: 0,
            backoff: 0,
        })
    }

    /// Our bin's score, as the robot last said it (0 if it never did).
    pub fn score(&self) -> u32 {
        self.score
    }

    /// The match signals so far.
    pub fn signals(&self) -> Signals {
        self.signals
    }

    /// Whether the link is up.
    pub fn is_up(&self) -> bool {
        self.transport.is_some()
    }

    /// The log lines since the last call, oldest first: each fault, each reconnection.
    pub fn take_log(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    /// Logs `fault`, stops the robot, fails every pending command, and drops the connection
    /// if the fault calls for it.
    fn fault(&mut self, fault: LinkFault) {
        let count = self.pending.len();
        let line = format!("link: {fault}; safe stop, {count} pending commands fail");
        self.log.push(line);
        if let Some(t) = &mut self.transport {
            let _ = t.send(&crate::protocol::line(&ToRobot::Stop));
        }
        let reason = fault.reason();
        let time_ms = self.sensors.time_ms;
        for (id, command) in std::mem::take(&mut self.pending) {
            let outcome = Outcome::Failed(reason);
            self.completions.push(Completion { id, command, outcome, time_ms });
        }
        if fault.drops_connection() {
            self.transport = None;
        }
    }

    /// Reopens the link after a drop, unless a failed attempt asked to wait; logs how it
    /// went. Counted in polls, not time: the same robot behaviour gives the same attempts.
    fn reconnect(&mut self) {
        if self.retry_in > 0 {
            self.retry_in -= 1;
            return;
        }
        let opened = (self.connect)().map_err(|e| LinkFault::Closed(e.to_string()));
        match opened.and_then(|t| handshake(t, self.options.timeout)) {
            Ok(t) => {
                self.log.push("link: reconnected to the robot".into());
                self.transport = Some(t);
                self.backoff = 0;
            }
            Err(e) => {
                self.backoff = (self.backoff * 2).clamp(1, MAX_BACKOFF_POLLS);
                self.retry_in = self.backoff;
                let wait = self.backoff;
                self.log.push(format!("link: reconnection failed: {e}; next try in {wait} polls"));
            }
        }
    }

    /// Reads the answer to a poll up to its `sensors` line.
    fn read_answer(&mut self) -> Result<(), LinkFault> {
        let deadline = Instant::now() + self.options.timeout;
        loop {
            let transport = self.transport.as_mut().expect("read_answer runs with a link");
            let text = transport.recv(deadline).map_err(|w| self.waited(w))?;
            match parse(&text)? {
                FromRobot::Sensors(reading) => {
                    self.sensors = reading.sensors();
                    self.score = reading.score.unwrap_or(0);
                    return Ok(());
                }
                message => self.take(message)?,
            }
        }
    }

    /// Books one message of a poll's answer.
    fn take(&mut self, message: FromRobot) -> Result<(), LinkFault> {
        let (id, outcome, time_ms) = match message {
            FromRobot::Done { id, time_ms } => (id, Outcome::Done, time_ms),
            FromRobot::Failed { id, reason, time_ms } => (id, Outcome::Failed(reason), time_ms),
            FromRobot::Start => {
                self.signals.started = true;
                return Ok(());
            }
            FromRobot::EmergencyStop => {
                self.signals.emergency_stop = true;
                return Err(LinkFault::EmergencyStop);
            }
            FromRobot::Fault { slot, message } => {
                return Err(LinkFault::Actuator { slot, message: shortened(&message) });
            }
            FromRobot::Hello { .. } => {
                return Err(LinkFault::Malformed {
                    line: "hello".into(),
                    error: "hello again".into(),
                });
            }
            FromRobot::Sensors(_) => unreachable!("read_answer ends at sensors"),
        };
        let command = self.pending.remove(&id).ok_or(LinkFault::UnknownCompletion(id))?;
        self.completions.push(Completion { id, command, outcome, time_ms });
        Ok(())
    }

    fn waited(&self, wait: Wait) -> LinkFault {
        match wait {
            Wait::Stalled => LinkFault::Stalled(self.options.timeout),
            Wait::Closed(why) => LinkFault::Closed(why),
        }
    }
}

impl Robot for LinkRobot {
    fn command(&mut self, command: Command) -> CommandId {
        self.issued += 1;
        let id = CommandId(self.issued);
        self.pending.insert(id, command);
        let Some(transport) = &mut self.transport else {
            self.fault(LinkFault::Down);
            return id;
        };
        if let Err(e) = transport.send(&line(&ToRobot::Command { id, command })) {
            self.fault(write_fault(e));
        }
        id
    }

    fn poll(&mut self) -> RobotReport {
        if self.transport.is_none() {
            self.reconnect();
        }
        if let Some(transport) = &mut self.transport {
            let asked = transport.send(&line(&ToRobot::Poll));
            let answered = asked.map_err(write_fault);
            if let Err(fault) = answered.and_then(|()| self.read_answer()) {
                self.fault(fault);
            }
        }
        let completions = std::mem::take(&mut self.completions);
        RobotReport { completions, sensors: self.sensors.clone() }
    }
}

/// Sends `hello` and waits for the robot's.
fn handshake(mut transport: Transport, timeout: Duration) -> Result<Transport, LinkFault> {
    let hello = line(&ToRobot::Hello { version: VERSION });
    transport.send(&hello).map_err(write_fault)?;
    let answer = transport.recv(Instant::now() + timeout).map_err(|w| match w {
        Wait::Stalled => LinkFault::Stalled(timeout),
        Wait::Closed(why) => LinkFault::Closed(why),
    })?;
    match parse(&answer)? {
        FromRobot::Hello { version } if version == VERSION => Ok(transport),
        FromRobot::Hello { version } => Err(LinkFault::Version { ours: VERSION, theirs: version }),
        _ => Err(LinkFault::NoHello(shortened(&answer))),
    }
}

/// A failed write as a fault. A device that hung up is a dropped link, whichever of the
/// write or the read notices first.
fn write_fault(e: io::Error) -> LinkFault {
    if transport::hung_up(&e) {
        return LinkFault::Closed(transport::HUNG_UP.into());
    }
    LinkFault::Write(e.to_string())
}

/// One line as a message.
fn parse(text: &str) -> Result<FromRobot, LinkFault> {
    serde_json::from_str(text).map_err(|e| LinkFault::Malformed {
        line: shortened(text),
        error: shortened(&e.to_string()),
    })
}

/// What the host perceives before the robot's first reading: the origin, nothing seen.
fn unknown_sensors() -> Sensors {
    Sensors {
        time_ms: 0,
        time_left_ms: MATCH_MS,
        pose: Isometry2::identity(),
        seen: Vec::new(),
        opponent: None,
        contact: false,
        blocked: false,
        tank: Vec::new(),
    }
}
