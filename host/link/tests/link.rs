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

const OPTIONS: LinkOptions = LinkOptions { timeout: Duration::from_millis(200) };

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

/// A host link to a scripted robot that has shaken hands; `version` is what the robot says.
fn scripted(version: u32) -> (Result<LinkRobot, String>, Scripted, TcpListener) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let robot =
        thread::spawn(move || LinkRobot::connect(Box::new(move || Transport::tcp(addr)), OPTIONS));
    let (stream, _) = listener.accept().unwrap();
    let mut script =
        Scripted { reader: BufReader::new(stream.try_clone().unwrap()), writer: stream };
    assert_eq!(script.expect(), ToRobot::Hello { version: 1 });
    script.send(&FromRobot::Hello { version });
    (robot.join().unwrap(), script, listener)
}

/// A connected link with one `go_to` under way, the robot having seen it and the first poll.
fn going() -> (LinkRobot, Scripted, TcpListener) {
    let (link, mut script, listener) = scripted(1);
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
    let (link, _script, _l) = scripted(2);
    let err = link.err().expect("refused");
    assert_eq!(err, "the robot speaks link protocol version 2, this host speaks version 1");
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
const PATIENT: LinkOptions = LinkOptions { timeout: Duration::from_secs(2) };

/// The scripted run through the link to the emulator over local TCP, and the signals seen.
fn over_tcp() -> (Vec<RobotReport>, Signals) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let server = thread::spawn(move || {
        let mut t = Transport::from_tcp(listener.accept().unwrap().0).unwrap();
        Emulator::new(table(), Team::Blue).serve(&mut t)
    });
    let mut link = LinkRobot::connect(Box::new(move || Transport::tcp(addr)), PATIENT).unwrap();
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
        let (stream, _) = listener.accept().unwrap();
        let mut again =
            Scripted { reader: BufReader::new(stream.try_clone().unwrap()), writer: stream };
        assert_eq!(again.expect(), ToRobot::Hello { version: 1 });
        again.send(&FromRobot::Hello { version: 1 });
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
fn a_robot_gone_for_good_is_retried_less_and_less_often() {
    let (mut link, script, listener) = going();
    drop((script, listener));
    failed_reasons(&mut link);
    link.take_log();
    // Attempts at polls 0, 2, 5, 10, 19, 36, 69, then every 65th: 9 in 200 polls.
    let mut lines = Vec::new();
    let attempts: Vec<usize> = (0..200)
        .filter(|_| {
            link.poll();
            let log = link.take_log();
            assert!(log.len() <= 1, "{log:?}");
            lines.extend(log.clone());
            !log.is_empty()
        })
        .collect();
    assert_eq!(attempts.len(), 9, "{attempts:?}");
    let gaps: Vec<usize> = attempts.windows(2).map(|w| w[1] - w[0] - 1).collect();
    assert_eq!(gaps, [1, 2, 4, 8, 16, 32, 64, 64], "polls waited between two attempts");
    assert!(lines[0].starts_with("link: reconnection failed: "), "{lines:?}");
    assert!(lines[0].ends_with("; next try in 1 polls"), "{lines:?}");
    assert!(lines[8].ends_with("; next try in 64 polls"), "{lines:?}");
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
    let (mut link, mut script, _l) = going();
    let failed = thread::scope(|s| {
        let polled = s.spawn(|| failed_reasons(&mut link));
        assert_eq!(script.expect(), ToRobot::Poll);
        script.say(text);
        script.sensors(10);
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
    let hello = line(&FromRobot::Hello { version: profeta_link::protocol::VERSION });
    let (link, failed, log, _s) = answered_with(&hello);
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
