//! The link end to end over local TCP: the emulator, the handshake, and every fault; and over
//! a pseudo-terminal, the serial transport: the same run as over TCP, and a hang-up.

#[cfg(target_os = "linux")]
mod serial;

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::thread;
use std::time::Duration;

use profeta_link::protocol::{FromRobot, ToRobot, line};
use profeta_link::{Emulator, LinkOptions, LinkRobot, Signals, Transport};
use profeta_sim::{Command, CommandId, FailReason, Outcome, Robot, RobotReport, Table, Team};

/// Short waits, so that the reconnection tests take milliseconds, not seconds.
const OPTIONS: LinkOptions = LinkOptions {
    timeout: Duration::from_millis(200),
    retry_first: Duration::from_millis(1),
    retry_max: Duration::from_millis(8),
    give_up: Duration::from_millis(100),
    ..LinkOptions::DEFAULT
};

/// The protocol version this host speaks.
const VERSION: u32 = profeta_link::protocol::VERSION;

/// The robot's greeting: `version`, blue.
fn hello(version: u32) -> FromRobot {
    FromRobot::Hello { version, team: Some(Team::Blue) }
}

/// A robot the test scripts line by line: it sees what the host sends.
struct Scripted {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl Scripted {
    fn expect(&mut self) -> ToRobot {
        let mut text = String::new();
        self.reader.read_line(&mut text).unwrap();
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text:?}"))
    }

    fn say(&mut self, text: &str) {
        self.writer.write_all(text.as_bytes()).unwrap();
    }

    fn send(&mut self, message: &FromRobot) {
        self.say(&line(message));
    }

    /// Answers a poll with `reading`'s sensors line.
    fn sensors(&mut self, time_ms: u32) {
        let table = Table::new("1:1".parse().unwrap());
        let mut s = table.sensors(Team::Blue).clone();
        s.time_ms = time_ms;
        self.send(&FromRobot::Sensors(profeta_link::protocol::Reading::new(&s, None)));
    }
}

/// A connector to `addr` over TCP.
fn tcp(addr: std::net::SocketAddr) -> profeta_link::Connector {
    Box::new(move |timeout| Transport::tcp(addr, timeout))
}

/// A host link to a scripted robot that has shaken hands; `greeting` is what the robot says.
fn scripted(greeting: FromRobot) -> (Result<LinkRobot, String>, Scripted, TcpListener) {
    scripted_with(greeting, OPTIONS)
}

/// [`scripted`], the host's link under `options`.
fn scripted_with(
    greeting: FromRobot,
    options: LinkOptions,
) -> (Result<LinkRobot, String>, Scripted, TcpListener) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let robot = thread::spawn(move || LinkRobot::connect(tcp(addr), options));
    let (stream, _) = listener.accept().unwrap();
    let mut script =
        Scripted { reader: BufReader::new(stream.try_clone().unwrap()), writer: stream };
    assert_eq!(script.expect(), ToRobot::Hello { version: VERSION, team: Team::Blue });
    script.send(&greeting);
    (robot.join().unwrap(), script, listener)
}

/// The robot's side of the next connection to `listener`, after the handshake.
fn shake_hands(listener: &TcpListener) -> Scripted {
    let (stream, _) = listener.accept().unwrap();
    let mut script =
        Scripted { reader: BufReader::new(stream.try_clone().unwrap()), writer: stream };
    assert_eq!(script.expect(), ToRobot::Hello { version: VERSION, team: Team::Blue });
    script.send(&hello(VERSION));
    script
}

/// A connected link with one `go_to` under way, the robot having seen it and the first poll.
fn going() -> (LinkRobot, Scripted, TcpListener) {
    going_with(OPTIONS)
}

/// [`going`], the host's link under `options`.
fn going_with(options: LinkOptions) -> (LinkRobot, Scripted, TcpListener) {
    let (link, mut script, listener) = scripted_with(hello(VERSION), options);
    let mut link = link.unwrap();
    let id = link.go_to(400.0, 1378.0);
    assert!(matches!(script.expect(), ToRobot::Command { id: i, .. } if i == id));
    (link, script, listener)
}

/// The completions of `link`'s next poll, after `script` has answered it.
fn failed_reasons(link: &mut LinkRobot) -> Vec<(u32, Outcome)> {
    link.poll().completions.iter().map(|c| (c.id.0, c.outcome)).collect()
}

#[test]
fn a_version_mismatch_names_both_versions() {
    let (link, _script, _l) = scripted(FromRobot::Hello { version: 1, team: None });
    let err = link.err().expect("refused");
    assert_eq!(err, "the robot speaks link protocol version 1, this host speaks version 2");
}

#[test]
fn a_robot_of_the_other_team_is_refused_at_the_handshake() {
    let (link, _script, _l) =
        scripted(FromRobot::Hello { version: VERSION, team: Some(Team::Yellow) });
    let err = link.err().expect("refused");
    assert_eq!(err, "the robot says it plays yellow, this host drives blue");
    let (link, _script, _l) = scripted(FromRobot::Hello { version: VERSION, team: None });
    assert!(link.err().expect("refused").contains("says it plays no side"));
}

/// Blue on the table itself, stepped before every poll but the first, as the emulator does.
struct Direct {
    table: Table,
    polled: bool,
}

impl Robot for Direct {
    fn command(&mut self, command: Command) -> CommandId {
        self.table.command(Team::Blue, command)
    }

    fn poll(&mut self) -> RobotReport {
        if self.polled {
            self.table.step();
        }
        self.polled = true;
        self.table.poll(Team::Blue)
    }
}

/// The table of the scripted run.
fn table() -> Table {
    Table::new("4:2".parse().unwrap())
}

/// The scripted run: 400 polls and a `go_to` after the second; every report.
fn scripted_run(robot: &mut impl Robot) -> Vec<RobotReport> {
    let mut reports = Vec::new();
    for step in 0..400 {
        reports.push(robot.poll());
        if step == 1 {
            robot.go_to(400.0, 1378.0);
        }
    }
    reports
}

/// Asserts that two scripted runs read and completed the same, step for step.
fn assert_same_run(a: &[RobotReport], b: &[RobotReport]) {
    assert_eq!(a.len(), b.len());
    for (step, (a, b)) in a.iter().zip(b).enumerate() {
        assert_eq!(a, b, "step {step}");
    }
}

/// The host's deadline in the scripted runs: long, so that a busy machine makes no stall (a
/// hang-up missed would still show as one).
const PATIENT: LinkOptions = LinkOptions { timeout: Duration::from_secs(2), ..OPTIONS };

/// The scripted run through the link to the emulator over local TCP, and the signals seen.
fn over_tcp() -> (Vec<RobotReport>, Signals) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let server = thread::spawn(move || {
        let mut t = Transport::from_tcp(listener.accept().unwrap().0).unwrap();
        Emulator::new(table(), Team::Blue).serve(&mut t)
    });
    let mut link = LinkRobot::connect(tcp(addr), PATIENT).unwrap();
    let reports = scripted_run(&mut link);
    assert_eq!(link.take_log(), Vec::<String>::new());
    let signals = link.signals();
    drop(link);
    server.join().unwrap().unwrap();
    (reports, signals)
}

#[test]
fn the_emulator_drives_the_table_like_the_simulation() {
    let (linked, signals) = over_tcp();
    assert_same_run(&linked, &scripted_run(&mut Direct { table: table(), polled: false }));
    let ended: Vec<_> = linked.iter().flat_map(|r| &r.completions).collect();
    assert_eq!(ended.len(), 1, "the go_to ended");
    assert_eq!(ended[0].outcome, Outcome::Done);
    assert!(signals.started, "the pull-cord is pulled before the first reading");
}

#[test]
fn a_dropped_link_stops_fails_the_pending_command_and_reconnects() {
    let (mut link, script, listener) = going();
    drop(script);
    assert_eq!(failed_reasons(&mut link), [(1, Outcome::Failed(FailReason::LinkDown))]);
    let log = link.take_log();
    // Closed, or reset if the poll reached the robot's side after it hung up.
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(log[0].starts_with("link: the link dropped: "), "{log:?}");
    assert!(log[0].ends_with("; safe stop, 1 pending commands fail"), "{log:?}");
    assert!(!link.is_up());
    // The next poll reconnects, shakes hands and asks for a reading.
    let mut again = thread::scope(|s| {
        let polled = s.spawn(|| link.poll());
        let mut again = shake_hands(&listener);
        assert_eq!(again.expect(), ToRobot::Poll);
        again.sensors(20);
        assert_eq!(polled.join().unwrap().sensors.time_ms, 20);
        again
    });
    assert_eq!(link.take_log(), ["link: reconnected to the robot"]);
    link.pick_corn();
    assert!(
        matches!(again.expect(), ToRobot::Command { id, command: Command::PickCorn } if id.0 == 2)
    );
}

#[test]
fn a_robot_gone_for_good_is_retried_less_and_less_often_then_given_up() {
    let (mut link, script, listener) = going();
    drop((script, listener));
    failed_reasons(&mut link);
    link.take_log();
    // The next poll waits, in wall time, through every attempt: no step passes meanwhile.
    link.poll();
    let lines = link.take_log();
    let waits: Vec<&str> = lines.iter().filter_map(|l| l.rsplit("next try in ").next()).collect();
    assert!(lines.len() >= 6, "{lines:?}");
    assert_eq!(waits[..5], ["1 ms", "2 ms", "4 ms", "8 ms", "8 ms"], "{lines:?}");
    assert!(lines[0].starts_with("link: reconnection failed: "), "{lines:?}");
    let last = lines.last().unwrap();
    assert!(last.starts_with("link: gave up on the robot after 0.1 s: "), "{last}");
    assert!(link.is_gone());
    // Gone: a poll returns at once, logging nothing more.
    link.poll();
    assert_eq!(link.take_log(), Vec::<String>::new());
}

/// A robot that hangs up and comes back 300 ms later, on the same port: the host, waiting in
/// wall time, gets back in and the match goes on from the robot's time.
#[test]
fn a_robot_that_reboots_is_reconnected_to() {
    let retry_max = Duration::from_millis(50);
    let patient = LinkOptions { give_up: Duration::from_secs(20), retry_max, ..OPTIONS };
    let (mut link, script, listener) = going_with(patient);
    let addr = listener.local_addr().unwrap();
    drop((script, listener));
    failed_reasons(&mut link);
    link.take_log();
    let robot = thread::spawn(move || {
        thread::sleep(Duration::from_millis(300));
        let mut again = shake_hands(&TcpListener::bind(addr).unwrap());
        assert_eq!(again.expect(), ToRobot::Poll);
        again.sensors(2_500);
    });
    assert_eq!(link.poll().sensors.time_ms, 2_500);
    robot.join().unwrap();
    let log = link.take_log();
    assert_eq!(log.last().map(String::as_str), Some("link: reconnected to the robot"), "{log:?}");
    assert!(log[..log.len() - 1].iter().all(|l| l.starts_with("link: reconnection failed: ")));
}

/// Readings no robot can make are protocol errors, not beliefs.
#[test]
fn numbers_off_the_table_or_past_the_match_are_refused() {
    let table = Table::new("1:1".parse().unwrap());
    let good = profeta_link::protocol::Reading::new(table.sensors(Team::Blue), None);
    let mut far = good.clone();
    far.position.x = 1e308;
    let mut late = good.clone();
    late.time_ms = u32::MAX;
    let mut nan = good.clone();
    nan.heading = [2.0, 0.0];
    for (reading, why) in
        [(far, "off the table"), (late, "past a match"), (nan, "not a unit vector")]
    {
        let text = line(&FromRobot::Sensors(reading));
        let (link, failed, log, _s) = answered_with_only(&text);
        assert_eq!(failed, [(1, Outcome::Failed(FailReason::LinkDown))]);
        assert!(log[0].starts_with("link: the robot sent a malformed line ("), "{log:?}");
        assert!(log[0].contains(why), "{log:?}");
        assert!(!link.is_up());
    }
}

#[test]
fn a_stalled_link_times_out_sends_stop_and_fails_the_pending_command() {
    let (mut link, mut script, _l) = going();
    let report = link.poll();
    assert_eq!(script.expect(), ToRobot::Poll);
    assert_eq!(script.expect(), ToRobot::Stop, "the safe stop");
    let failed: Vec<_> = report.completions.iter().map(|c| (c.id.0, c.outcome)).collect();
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::LinkDown))]);
    let log = link.take_log();
    assert_eq!(
        log,
        ["link: the link stalled: no message within 200ms; safe stop, 1 pending commands fail"]
    );
    assert!(!link.is_up());
}

/// The robot answers the poll with `text`, then a reading: the host's link, the completions
/// it hands out, its log, and the robot (which has seen the safe stop).
fn answered_with(text: &str) -> (LinkRobot, Vec<(u32, Outcome)>, Vec<String>, Scripted) {
    answered(text, true)
}

/// [`answered_with`], without the reading after `text`.
fn answered_with_only(text: &str) -> (LinkRobot, Vec<(u32, Outcome)>, Vec<String>, Scripted) {
    answered(text, false)
}

fn answered(text: &str, reading: bool) -> (LinkRobot, Vec<(u32, Outcome)>, Vec<String>, Scripted) {
    let (mut link, mut script, _l) = going();
    let failed = thread::scope(|s| {
        let polled = s.spawn(|| failed_reasons(&mut link));
        assert_eq!(script.expect(), ToRobot::Poll);
        script.say(text);
        if reading {
            script.sensors(10);
        }
        polled.join().unwrap()
    });
    assert_eq!(script.expect(), ToRobot::Stop, "the safe stop");
    let log = link.take_log();
    (link, failed, log, script)
}

#[test]
fn a_malformed_line_stops_fails_and_drops_the_connection() {
    let (link, failed, log, _s) = answered_with("{\"type\":\"done\",\"id\":\n");
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::LinkDown))]);
    assert!(log[0].starts_with("link: the robot sent a malformed line ("), "{log:?}");
    assert!(
        log[0].ends_with("): {\"type\":\"done\",\"id\":; safe stop, 1 pending commands fail"),
        "{log:?}"
    );
    assert!(!link.is_up(), "the stream is out of step: reconnect");
}

#[test]
fn an_unknown_completion_stops_and_fails_but_keeps_the_link() {
    let (mut link, failed, log, mut script) =
        answered_with("{\"type\":\"done\",\"id\":7,\"time_ms\":10}\n");
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::LinkDown))]);
    assert_eq!(
        log,
        [
            "link: the robot completed command #7, which is not under way; safe stop, 1 pending commands fail"
        ]
    );
    assert!(link.is_up());
    link.stop();
    assert!(matches!(script.expect(), ToRobot::Command { command: Command::Stop, .. }));
}

#[test]
fn a_completion_sent_twice_is_out_of_order_and_stops_the_robot() {
    let done = "{\"type\":\"done\",\"id\":1,\"time_ms\":10}\n";
    let (link, completed, log, _s) = answered_with(&format!("{done}{done}"));
    assert_eq!(completed, [(1, Outcome::Done)], "the first one counts");
    assert_eq!(
        log,
        [
            "link: the robot completed command #1, which is not under way; safe stop, 0 pending commands fail"
        ]
    );
    assert!(link.is_up());
}

#[test]
fn a_hello_in_the_middle_of_a_session_is_out_of_order_and_drops_the_link() {
    let (link, failed, log, _s) = answered_with(&line(&hello(VERSION)));
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::LinkDown))]);
    assert_eq!(
        log,
        [
            "link: the robot sent a malformed line (hello again): hello; safe stop, 1 pending commands fail"
        ]
    );
    assert!(!link.is_up(), "the robot restarted its side: reconnect");
}

#[test]
fn an_actuator_fault_stops_and_fails_with_actuator_fault() {
    let fault = line(&FromRobot::Fault {
        slot: profeta_sim::Slot::Motion,
        message: "left motor overcurrent".into(),
    });
    let (link, failed, log, _s) = answered_with(&fault);
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::ActuatorFault))]);
    assert_eq!(
        log,
        [
            "link: the robot reports an actuator fault in its Motion slot: left motor overcurrent; safe stop, 1 pending commands fail"
        ]
    );
    assert!(link.is_up());
}

#[test]
fn an_emergency_stop_is_a_signal_and_fails_what_runs() {
    let (link, failed, _log, _s) = answered_with(&line(&FromRobot::EmergencyStop));
    assert_eq!(failed, [(1, Outcome::Failed(FailReason::EmergencyStop))]);
    assert!(link.signals().emergency_stop);
}

/// A robot whose accept queue is full never completes a connection: the host gives up after
/// its timeout instead of waiting in SYN-SENT for minutes.
#[cfg(target_os = "linux")]
#[test]
fn a_connection_that_never_completes_times_out() {
    use std::os::fd::FromRawFd;
    // A listening socket with a backlog of 0 that never accepts, filled with one connection.
    // SAFETY: plain socket calls on a descriptor this test owns; `sockaddr_in` is zeroed
    // then filled in.
    let listener = unsafe {
        let fd = libc::socket(libc::AF_INET, libc::SOCK_STREAM, 0);
        assert!(fd >= 0);
        let mut addr: libc::sockaddr_in = std::mem::zeroed();
        addr.sin_family = libc::AF_INET as libc::sa_family_t;
        addr.sin_addr.s_addr = u32::from_ne_bytes([127, 0, 0, 1]);
        let size = std::mem::size_of::<libc::sockaddr_in>() as libc::socklen_t;
        assert_eq!(libc::bind(fd, (&raw const addr).cast(), size), 0);
        assert_eq!(libc::listen(fd, 0), 0);
        TcpListener::from_raw_fd(fd)
    };
    let addr = listener.local_addr().unwrap();
    let _queued: Vec<TcpStream> = (0..4)
        .filter_map(|_| TcpStream::connect_timeout(&addr, Duration::from_millis(100)).ok())
        .collect();
    let options = LinkOptions { timeout: Duration::from_millis(300), ..OPTIONS };
    let started = std::time::Instant::now();
    let refused = LinkRobot::connect(tcp(addr), options).err().expect("no robot");
    assert!(started.elapsed() < Duration::from_secs(5), "gave up in time");
    assert!(
        refused.starts_with("cannot reach the robot: ") || refused.starts_with("the link stalled"),
        "{refused}"
    );
    drop(listener);
}
