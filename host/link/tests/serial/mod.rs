//! The serial transport end to end over a pseudo-terminal (Linux; no hardware, no `socat`):
//! the emulator on the controller end, the host's `Transport::serial` on the device end.

mod pty;

use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread;
use std::time::{Duration, Instant};

use profeta_link::protocol::{ToRobot, line};
use profeta_link::{Emulator, LinkOptions, LinkRobot, Transport};
use profeta_sim::{FailReason, Outcome, Robot, Team};

use super::{PATIENT, assert_same_run, over_tcp, scripted_run, table};

/// Runs `test` on a thread of its own; fails if it has not finished within `limit`, so a link
/// that hangs fails the test instead of hanging it.
fn within(limit: Duration, test: impl FnOnce() + Send + 'static) {
    let (finished, done) = mpsc::channel();
    let runner = thread::spawn(move || {
        test();
        let _ = finished.send(());
    });
    match done.recv_timeout(limit) {
        Ok(()) => runner.join().unwrap(),
        Err(RecvTimeoutError::Disconnected) => {
            std::panic::resume_unwind(runner.join().unwrap_err())
        }
        Err(RecvTimeoutError::Timeout) => {
            panic!("the test did not finish within {limit:?}: it hangs")
        }
    }
}

#[test]
fn the_serial_transport_runs_like_tcp_over_a_pseudo_terminal() {
    within(Duration::from_secs(30), || {
        let (controller, device) = pty::open().expect("a pseudo-terminal");
        let (ended, session) = mpsc::channel();
        thread::spawn(move || {
            let mut t = Transport::from_device(controller).unwrap();
            let _ = ended.send(Emulator::new(table(), Team::Blue).serve(&mut t));
        });
        let connect = Box::new(move |_| Transport::serial(&device));
        let mut link = LinkRobot::connect(connect, PATIENT).expect("the handshake");
        let serial = scripted_run(&mut link);
        assert_eq!(link.take_log(), Vec::<String>::new());
        assert!(link.signals().started);
        drop(link);
        // Closing the device is the host hanging up: the controller reads EIO, the end.
        let served = session.recv_timeout(Duration::from_secs(5));
        assert_eq!(served, Ok(Ok(())), "the emulator sees the host close the device");
        let (tcp, _) = over_tcp();
        assert_same_run(&serial, &tcp);
    });
}

#[test]
fn a_serial_device_that_hangs_up_is_a_dropped_link() {
    within(Duration::from_secs(30), || {
        let (controller, device) = pty::open().expect("a pseudo-terminal");
        let (hang_up, told) = mpsc::channel::<()>();
        // The robot answers 50 polls, then hangs up when told: once the host has read the
        // last answer, since a hang-up discards what is unread.
        let robot = thread::spawn(move || {
            let mut t = Transport::from_device(controller).unwrap();
            let mut emulator = Emulator::new(table(), Team::Blue);
            let mut polls = 0;
            while polls < 50 {
                let text = t.recv(Instant::now() + Duration::from_secs(5)).expect("a line");
                let message: ToRobot = serde_json::from_str(&text).unwrap();
                polls += usize::from(message == ToRobot::Poll);
                for answer in emulator.answer(message) {
                    t.send(&line(&answer)).unwrap();
                }
            }
            told.recv_timeout(Duration::from_secs(10)).expect("told to hang up");
        });
        let connect = Box::new(move |_| Transport::serial(&device));
        let mut link = LinkRobot::connect(connect, PATIENT).expect("the handshake");
        let id = link.go_to(400.0, 1378.0);
        for _ in 0..50 {
            assert!(link.poll().completions.is_empty(), "the go_to is under way");
        }
        hang_up.send(()).unwrap();
        robot.join().unwrap();
        let asked = Instant::now();
        let report = link.poll();
        let failed: Vec<_> = report.completions.iter().map(|c| (c.id, c.outcome)).collect();
        assert_eq!(failed, [(id, Outcome::Failed(FailReason::LinkDown))]);
        assert_eq!(
            link.take_log(),
            ["link: the link dropped: the device hung up; safe stop, 1 pending commands fail"]
        );
        assert!(!link.is_up());
        assert!(asked.elapsed() < PATIENT.timeout, "a hang-up, not a stall");
    });
}

#[test]
fn a_stalled_serial_link_reconnects_on_the_same_device() {
    within(Duration::from_secs(30), || {
        let (controller, device) = pty::open().expect("a pseudo-terminal");
        // Held open so the controller never reads EIO while the host is between two opens.
        let _held = pty::open_device(&device).expect("the device end");
        let (next, told) = mpsc::channel::<()>();
        let (ready, reopened) = mpsc::channel::<()>();
        let robot = thread::spawn(move || {
            let mut emulator = Emulator::new(table(), Team::Blue);
            // One session up to a poll, which it answers only if `answer`.
            let mut until_poll = |t: &mut Transport, answer: bool| loop {
                let text = t.recv(Instant::now() + Duration::from_secs(5)).expect("a line");
                let message: ToRobot = serde_json::from_str(&text).unwrap();
                let poll = message == ToRobot::Poll;
                if answer || !poll {
                    for answer in emulator.answer(message) {
                        t.send(&line(&answer)).unwrap();
                    }
                }
                if poll {
                    return;
                }
            };
            let mut first = Transport::from_device(controller.try_clone().unwrap()).unwrap();
            until_poll(&mut first, false); // the stall
            told.recv_timeout(Duration::from_secs(10)).expect("told to start again");
            drop(first);
            let mut second = Transport::from_device(controller).unwrap();
            ready.send(()).unwrap();
            until_poll(&mut second, true);
            second // kept open until the host has read the answer
        });
        let connect = Box::new(move |_| Transport::serial(&device));
        let mut link = LinkRobot::connect(connect, LinkOptions::default()).expect("the handshake");
        link.poll();
        assert_eq!(
            link.take_log(),
            ["link: the link stalled: no message within 500ms; safe stop, 0 pending commands fail"]
        );
        next.send(()).unwrap();
        reopened.recv_timeout(Duration::from_secs(10)).unwrap();
        // The reader of the dropped transport has let go of the device: the robot's hello
        // reaches the new one.
        let report = link.poll();
        assert_eq!(link.take_log(), ["link: reconnected to the robot"]);
        assert!(link.signals().started, "the second session's first reading");
        assert_eq!(report.sensors.time_ms, 0);
        drop(robot.join().unwrap());
    });
}
