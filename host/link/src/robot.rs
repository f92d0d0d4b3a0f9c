//! [`LinkRobot`]: the [`Robot`] trait over a link, with the host's handling of every fault.

use std::collections::BTreeMap;
use std::io;
use std::time::{Duration, Instant};

use nalgebra::Isometry2;
use profeta_sim::{
    Command, CommandId, Completion, MATCH_MS, Outcome, Robot, RobotReport, Sensors, Team,
};

use crate::fault::{LinkFault, shortened};
use crate::protocol::{FromRobot, ToRobot, VERSION, line};
use crate::transport::{self, Transport, Wait};

/// Opens a new connection to the robot (TCP connect, open the serial device), giving up
/// after the timeout it is handed.
pub type Connector = Box<dyn FnMut(Duration) -> io::Result<Transport> + Send>;

/// How the host treats its link. All durations are wall-clock time: while the link is down,
/// match time is the robot's, and the host waits for it.
#[derive(Clone, Copy, Debug)]
pub struct LinkOptions {
    /// How long the host waits for a connection, and for the robot's answer (the handshake,
    /// or a poll's reading), before it calls the link stalled.
    pub timeout: Duration,
    /// The side the host drives: a robot that says it plays the other is refused.
    pub team: Team,
    /// The wait after the first failed reconnection; it doubles after each, up to `retry_max`.
    pub retry_first: Duration,
    /// The longest wait between two reconnection attempts.
    pub retry_max: Duration,
    /// How long the link may stay down before the host gives up on the robot.
    pub give_up: Duration,
}

impl LinkOptions {
    /// Half a second to answer, blue, reconnection tried after 0.5, 1, 2, 4, 8, 8 ... s, given
    /// up after 60 s.
    pub const DEFAULT: LinkOptions = LinkOptions {
        timeout: Duration::from_millis(500),
        team: Team::Blue,
        retry_first: Duration::from_millis(500),
        retry_max: Duration::from_secs(8),
        give_up: Duration::from_secs(60),
    };
}

impl Default for LinkOptions {
    fn default() -> LinkOptions {
        LinkOptions::DEFAULT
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
    /// The host gave up reconnecting: the robot is gone.
    gone: bool,
}

impl LinkRobot {
    /// Connects through `connect` and shakes hands; `Err` is the one-line reason.
    pub fn connect(mut connect: Connector, options: LinkOptions) -> Result<LinkRobot, String> {
        let transport =
            connect(options.timeout).map_err(|e| format!("cannot reach the robot: {e}"))?;
        let transport = handshake(transport, &options).map_err(|e| e.to_string())?;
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
            gone: false,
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

    /// Whether the host gave up on the robot: the link stayed down for
    /// [`LinkOptions::give_up`]. Every later poll returns at once with the last reading.
    pub fn is_gone(&self) -> bool {
        self.gone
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

    /// Reopens the link after a drop, waiting in wall time between attempts (the match is
    /// the robot's, and no step passes meanwhile): at once, then after waits that double from
    /// [`LinkOptions::retry_first`] to [`LinkOptions::retry_max`], one log line per attempt,
    /// until it is back or [`LinkOptions::give_up`] has passed.
    fn reconnect(&mut self) {
        let since = Instant::now();
        let mut wait = self.options.retry_first;
        loop {
            let opened = (self.connect)(self.options.timeout);
            let opened = opened.map_err(|e| LinkFault::Closed(e.to_string()));
            let error = match opened.and_then(|t| handshake(t, &self.options)) {
                Ok(t) => {
                    self.log.push("link: reconnected to the robot".into());
                    self.transport = Some(t);
                    return;
                }
                Err(e) => e,
            };
            if since.elapsed() + wait > self.options.give_up {
                let down = self.options.give_up.as_secs_f64();
                self.log.push(format!("link: gave up on the robot after {down} s: {error}"));
                self.gone = true;
                return;
            }
            let ms = wait.as_millis();
            self.log.push(format!("link: reconnection failed: {error}; next try in {ms} ms"));
            std::thread::sleep(wait);
            wait = (wait * 2).min(self.options.retry_max);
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
                    if let Some(why) = reading.implausible() {
                        let line = shortened(&text);
                        return Err(LinkFault::Malformed { line, error: why });
                    }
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
            FromRobot::Done { time_ms, .. } | FromRobot::Failed { time_ms, .. }
                if !crate::protocol::within_match(time_ms) =>
            {
                let error = format!("time_ms {time_ms} is past a match of {MATCH_MS} ms");
                return Err(LinkFault::Malformed { line: "a completion".into(), error });
            }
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
        if self.transport.is_none() && !self.gone {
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

/// Sends `hello` and waits for the robot's: the same protocol version, and the same team.
fn handshake(mut transport: Transport, options: &LinkOptions) -> Result<Transport, LinkFault> {
    let hello = line(&ToRobot::Hello { version: VERSION, team: options.team });
    transport.send(&hello).map_err(write_fault)?;
    let answer = transport.recv(Instant::now() + options.timeout).map_err(|w| match w {
        Wait::Stalled => LinkFault::Stalled(options.timeout),
        Wait::Closed(why) => LinkFault::Closed(why),
    })?;
    match parse(&answer)? {
        FromRobot::Hello { version, .. } if version != VERSION => {
            Err(LinkFault::Version { ours: VERSION, theirs: version })
        }
        FromRobot::Hello { team: Some(team), .. } if team == options.team => Ok(transport),
        FromRobot::Hello { team, .. } => Err(LinkFault::Team { ours: options.team, theirs: team }),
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
