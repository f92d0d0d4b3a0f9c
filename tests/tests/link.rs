//! A strategy driven through the robot link, against the emulator over local TCP, issues the
//! same actions, step for step, as in a direct match on the simulated table.

use std::net::TcpListener;
use std::thread;
use std::time::Duration;

use profeta_host::arena::{self, Contender, Settings, linked};
use profeta_host::sandbox::{Limits, Runtime};
use profeta_link::{Emulator, LinkOptions, LinkRobot, Transport};
use profeta_replay::MindEvent;
use profeta_sim::{Table, Team};
use profeta_tests::{Outcome, component, profeta};

const STEPS: u32 = 600;

fn enter(runtime: &Runtime, package: &str, team: Team) -> Contender {
    let (name, compiled) = runtime.compile_file(&component(package)).unwrap();
    let guest =
        runtime.instantiate_seeded(&name, &compiled, arena::strategy_seed(0, team)).unwrap();
    Contender::new(guest, Limits::default().quotas).unwrap()
}

/// Blue's mind events, step by step, in a direct match of `blue` against idle.
fn direct(runtime: &Runtime, blue: &str, config: &str) -> Vec<Vec<MindEvent>> {
    let mut settings = Settings::new(config.parse().unwrap());
    settings.steps = STEPS;
    let (mut b, mut y) = (enter(runtime, blue, Team::Blue), enter(runtime, "idle", Team::Yellow));
    let outcomes = arena::play(&mut b, &mut y, &settings).unwrap();
    let mut minds = vec![Vec::new(); STEPS as usize];
    for step in outcomes.replay.expect("a replay").steps {
        for robot in step.robots.into_iter().filter(|r| r.team == "blue") {
            minds[step.step as usize] = robot.mind;
        }
    }
    minds
}

/// Blue's mind events, step by step, driving the emulator through the link.
fn through_the_link(runtime: &Runtime, blue: &str, config: &str) -> linked::Drive {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let table = Table::new(config.parse().unwrap());
    let robot = thread::spawn(move || {
        let mut transport = Transport::from_tcp(listener.accept().unwrap().0).unwrap();
        Emulator::new(table, Team::Blue).serve(&mut transport)
    });
    let options = LinkOptions { timeout: Duration::from_secs(5), ..LinkOptions::DEFAULT };
    let connect = Box::new(move |timeout| Transport::tcp(addr, timeout));
    let mut link = LinkRobot::connect(connect, options).unwrap();
    let mut contender = enter(runtime, blue, Team::Blue);
    let course =
        linked::Course { team: Team::Blue, steps: STEPS, cycles: 4, seed: 0, replay: false };
    let drive = linked::drive(&mut contender, &mut link, course, |_| {});
    drop(link);
    robot.join().unwrap().unwrap();
    drive
}

fn actions(minds: &[Vec<MindEvent>]) -> Vec<(usize, &MindEvent)> {
    let acted = |e: &&MindEvent| {
        matches!(
            e,
            MindEvent::ActionIssued { .. }
                | MindEvent::ActionDone { .. }
                | MindEvent::ActionFailed { .. }
        )
    };
    (minds.iter().enumerate())
        .flat_map(|(n, events)| events.iter().filter(acted).map(move |e| (n, e)))
        .collect()
}

#[test]
fn corn2010_acts_the_same_through_the_link_as_on_the_table() {
    let runtime = Runtime::new(Limits::default()).unwrap();
    let table = direct(&runtime, "corn2010", "4:2");
    let link = through_the_link(&runtime, "corn2010", "4:2");
    assert_eq!(link.fault, None);
    assert!(link.log.is_empty(), "{:?}", link.log);
    let issued = actions(&table);
    assert!(issued.len() > 4, "corn2010 acts in {STEPS} steps: {issued:?}");
    assert_eq!(actions(&link.minds), issued);
    assert_eq!(link.minds, table, "the whole mind, step for step");
}

/// A robot that shakes hands, answers `polls` polls from the emulator, then hangs up; it is
/// gone for good, so every reconnection fails. Its address.
fn robot_that_hangs_up(polls: u32) -> (String, thread::JoinHandle<()>) {
    use profeta_link::protocol::{FromRobot, ToRobot, line};
    use std::io::{BufRead, BufReader, Write};
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let robot = thread::spawn(move || {
        let (stream, _) = listener.accept().unwrap();
        let mut lines = BufReader::new(stream.try_clone().unwrap()).lines();
        let mut writer = stream;
        let mut emulator = Emulator::new(Table::new("4:2".parse().unwrap()), Team::Blue);
        let mut answered = 0;
        while answered < polls {
            let message = serde_json::from_str(&lines.next().unwrap().unwrap()).unwrap();
            answered += u32::from(matches!(message, ToRobot::Poll));
            for answer in emulator.answer(message) {
                writer.write_all(line::<FromRobot>(&answer).as_bytes()).unwrap();
            }
        }
    });
    (format!("tcp:{addr}"), robot)
}

/// `profeta drive` of strategy `package` on `link` for `steps` polls, with an answer deadline
/// of `timeout_ms`, giving up on the robot after 1 s, and `extra` arguments.
fn drive(package: &str, link: &str, steps: &str, timeout_ms: &str, extra: &[&str]) -> Outcome {
    let strategy = component(package);
    let mut args = vec!["drive", strategy.to_str().unwrap(), "--link", link, "--steps", steps];
    args.extend(["--timeout-ms", timeout_ms, "--give-up-s", "1"]);
    args.extend(extra);
    profeta(&args)
}

#[test]
fn profeta_drive_prints_the_actions_and_logs_a_dropped_link() {
    let (link, robot) = robot_that_hangs_up(100);
    let replay = std::env::temp_dir().join(format!("profeta-drive-{}.json", std::process::id()));
    let out = drive("corn2010", &link, "120", "200", &["--replay", replay.to_str().unwrap()]);
    robot.join().unwrap();
    let issued = "    20 ms  issued #2 go_to(375,1450)";
    assert!(out.stdout.contains(issued), "{}", out.stdout);
    // The robot hangs up after its 100th answer: the go_to under way fails at the next poll,
    // at the robot's last time, and no step passes while the host tries to get back in.
    let failed = "   990 ms  failed #2 go_to(375,1450): link_down";
    assert!(out.stdout.contains(failed), "{}", out.stdout);
    assert!(out.stdout.ends_with("-- corn2010 for blue: our bin holds 0 g, as the robot counts\n"));
    let log: Vec<&str> = out.stderr.lines().collect();
    assert!(
        log[0].starts_with("link: the link dropped: ")
            && log[0].ends_with("; safe stop, 1 pending commands fail"),
        "{}",
        out.stderr
    );
    let retry = log.iter().find(|l| l.starts_with("link: reconnection failed: ")).unwrap();
    assert!(retry.ends_with("; next try in 500 ms"), "{}", out.stderr);
    let gave_up = log.iter().position(|l| l.starts_with("link: gave up on the robot after 1 s: "));
    assert_eq!(gave_up, Some(log.len() - 2), "{}", out.stderr);
    assert_eq!(
        log[log.len() - 1],
        "profeta: error: the robot is gone: its link stayed down for 1 s"
    );
    assert_eq!(out.code, 2);
}

#[test]
fn a_dropped_link_fails_the_action_and_the_strategys_failure_plan_runs() {
    // probe-wall drives at the back wall; its -!explore plan backs off to (250, 1700).
    let (link, robot) = robot_that_hangs_up(30);
    let out = drive("probe-wall", &link, "60", "200", &[]);
    robot.join().unwrap();
    assert_eq!(out.code, 2, "the robot is gone: {}", out.stderr);
    let lines: Vec<&str> = out.stdout.lines().collect();
    let failed = lines.iter().position(|l| l.contains("go_to(250,2400): link_down"));
    let recovery = lines.iter().position(|l| l.contains("issued") && l.contains("go_to(250,1700)"));
    assert!(failed.is_some() && recovery > failed, "{}", out.stdout);
}

/// A robot that shakes hands and answers the first poll with an actuator fault of `size`
/// bytes carrying terminal control sequences, then hangs up. Its address.
fn robot_with_a_flood_of_a_fault(size: usize) -> (String, thread::JoinHandle<()>) {
    use profeta_link::protocol::{FromRobot, ToRobot, VERSION, line};
    use std::io::{BufRead, BufReader, Write};
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let message = format!("\r-- blue wins\x1b]0;owned\x07{}", "x".repeat(size));
    let fault = line(&FromRobot::Fault { slot: profeta_sim::Slot::Motion, message });
    let robot = thread::spawn(move || {
        let (stream, _) = listener.accept().unwrap();
        let mut lines = BufReader::new(stream.try_clone().unwrap()).lines();
        let mut writer = stream;
        while let Some(Ok(text)) = lines.next() {
            match serde_json::from_str(&text).unwrap() {
                ToRobot::Hello { .. } => {
                    let hello =
                        line(&FromRobot::Hello { version: VERSION, team: Some(Team::Blue) });
                    writer.write_all(hello.as_bytes()).unwrap();
                }
                ToRobot::Poll => {
                    // The host may hang up before it has read it all (a timeout).
                    let _ = writer.write_all(fault.as_bytes());
                    return;
                }
                _ => {}
            }
        }
    });
    (format!("tcp:{addr}"), robot)
}

#[test]
fn what_a_robot_says_is_cut_short_and_escaped() {
    let flood = |size| {
        let (link, robot) = robot_with_a_flood_of_a_fault(size);
        let out = drive("idle", &link, "2", "20000", &[]);
        robot.join().unwrap();
        assert!(!out.stderr.contains('\x1b') && !out.stdout.contains('\x1b'));
        out
    };
    let out = flood(2 << 20);
    let fault = out.stderr.lines().find(|l| l.contains("actuator fault")).expect("logged");
    assert!(
        fault.starts_with(
            "link: the robot reports an actuator fault in its Motion slot: \\r-- blue wins\
             \\u{1b}]0;owned\\u{7}xxx"
        ),
        "{fault}"
    );
    assert!(fault.contains(&format!("x... ({} more characters)", (2 << 20) - 177)), "{fault}");
    assert!(fault.len() < 400, "{} characters", fault.len());
    // A line over the link's cap is not read whole: the link is dropped.
    let out = flood(8 << 20);
    let first = out.stderr.lines().next().unwrap_or_default();
    assert!(first.contains("the robot sent a line of more than 4194304 bytes"), "{first}");
}
