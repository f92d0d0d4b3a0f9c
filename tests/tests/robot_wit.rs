//! The robot's WIT interfaces (`motion`, `manipulators`, `perception`): Rust actions that drive
//! the robot are durative, guards must not drive it, and without a robot (`profeta run`) the
//! imports fault the strategy. The probe is `strategies/probes/rust-drive`.

use profeta_tests::{component, profeta, scenario};
use serde_json::Value;
use std::sync::OnceLock;

/// Plays rust-drive (blue) against the wall probe (yellow), once for all the tests: the
/// command's stdout and exit code, and the replay.
fn play() -> &'static (String, u8, Value) {
    static PLAYED: OnceLock<(String, u8, Value)> = OnceLock::new();
    PLAYED.get_or_init(|| play_once("probe-rust-drive", "probe-wall"))
}

fn play_once(blue: &str, yellow: &str) -> (String, u8, Value) {
    let dir = std::env::temp_dir().join(format!("profeta-robot-wit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let replay = dir.join(format!("{blue}-{yellow}.json"));
    let (blue, yellow) = (component(blue), component(yellow));
    let out = profeta(&[
        "match",
        "--blue",
        blue.to_str().unwrap(),
        "--yellow",
        yellow.to_str().unwrap(),
        "--replay",
        replay.to_str().unwrap(),
    ]);
    let json = std::fs::read_to_string(&replay)
        .unwrap_or_else(|e| panic!("no replay ({e}); stderr: {}", out.stderr));
    (out.stdout, out.code, serde_json::from_str(&json).unwrap())
}

/// Mind events with their steps.
type Mind = Vec<(u64, Value)>;
/// Poses (field frame) with the steps they were recorded at.
type Poses = Vec<(u64, (f64, f64))>;

/// Blue's mind events with their steps, and blue's pose after each recorded step.
fn blue(replay: &Value) -> (Mind, Poses) {
    side(replay, "blue")
}

/// `team`'s mind events with their steps, and its pose (field frame) after each recorded step.
fn side(replay: &Value, team: &str) -> (Mind, Poses) {
    let (mut mind, mut poses) = (Vec::new(), Vec::new());
    for step in replay["steps"].as_array().unwrap() {
        let n = step["step"].as_u64().unwrap();
        for robot in step["robots"].as_array().unwrap().iter().filter(|r| r["team"] == team) {
            let events = robot.get("mind").and_then(Value::as_array).cloned();
            mind.extend(events.unwrap_or_default().into_iter().map(|e| (n, e)));
            if let Some(p) = robot.get("pose").filter(|p| !p.is_null()) {
                poses.push((n, (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap())));
            }
        }
    }
    (mind, poses)
}

/// The first event of `kind` whose `field` is `value`.
fn first<'a>(events: &'a [(u64, Value)], kind: &str, field: &str, value: &str) -> &'a (u64, Value) {
    events
        .iter()
        .find(|(_, e)| e["kind"] == kind && e[field] == value)
        .unwrap_or_else(|| panic!("no {kind} with {field} = {value}"))
}

/// Where the robot was after step `n` (the last pose recorded at or before it).
fn pose_at(poses: &[(u64, (f64, f64))], n: u64) -> (f64, f64) {
    poses.iter().rev().find(|(s, _)| *s <= n).expect("a pose").1
}

#[test]
fn a_rust_action_that_drives_lasts_until_the_robot_arrives() {
    let (_, _, replay) = play();
    let (mind, poses) = blue(replay);
    let (issued, action) = first(&mind, "action_issued", "action", "drive_to(400,1300)");
    let ticket = action["id"].clone();
    let suspended = first(&mind, "intention_suspended", "reason", "drive_to(400,1300)").0;
    assert_eq!(suspended, *issued, "the action suspends its intention at once");
    let (done, _) = mind
        .iter()
        .find(|(_, e)| e["kind"] == "action_done" && e["id"] == ticket)
        .expect("the drive ends");
    assert!(
        done - issued > 100,
        "issued at step {issued}, done at {done}: it waited for the robot"
    );
    // The belief after the action in the same plan body comes only once the robot is there.
    assert_eq!(first(&mind, "belief_added", "belief", "arrived").0, *done);
    let (x0, y0) = pose_at(&poses, *issued);
    let (x, y) = pose_at(&poses, *done);
    assert!((x0 - 250.0).abs() < 1.0 && (y0 - 1850.0).abs() < 1.0, "left from ({x0}, {y0})");
    assert!((x - 400.0).hypot(y - 1300.0) < 10.0, "arrived at ({x}, {y})");

    // A Rust action that issues nothing ends at once; it read the pose through `perception`.
    let (logged, action) = first(&mind, "action_issued", "action", "log_pose");
    let ended = mind.iter().find(|(_, e)| e["kind"] == "action_done" && e["id"] == action["id"]);
    assert_eq!(ended.map(|(n, _)| n), Some(logged));
    let line = mind
        .iter()
        .find_map(|(_, e)| e["message"].as_str().filter(|m| m.starts_with("[info] pose ")))
        .expect("the pose logged");
    let numbers: Vec<f64> = line["[info] pose ".len()..]
        .split([' ', ','])
        .take(3)
        .map(|n| n.parse().unwrap_or_else(|_| panic!("{line}")))
        .collect();
    assert!((numbers[0] - x).abs() < 3.0 && (numbers[1] - y).abs() < 3.0, "{line} vs ({x}, {y})");
    assert!(line.ends_with("ms left"), "{line}");
}

#[test]
fn a_guard_that_drives_faults_the_strategy() {
    let (stdout, code, replay) = play();
    let message = "strategy `probe_rust_drive` in guard moves_robot: motion.go-to moves the \
                   robot, which a guard must not do (only Rust actions may)";
    assert_eq!(*code, 1, "a fault is reported in the exit code:\n{stdout}");
    let reported =
        stdout.lines().any(|l| l.starts_with("  blue stopped at ") && l.ends_with(message));
    assert!(reported, "{stdout}");
    let (mind, _) = blue(replay);
    let (fault, event) = mind.iter().find(|(_, e)| e["kind"] == "fault").expect("a fault");
    assert_eq!(event["message"], message);
    assert!(*fault >= first(&mind, "belief_added", "belief", "arrived").0);
    let added = mind.iter().any(|(_, e)| e["belief"] == "moved_from_guard");
    assert!(!added, "the guarded plan never ran");
}

#[test]
fn without_a_robot_the_first_drive_faults() {
    let wasm = component("probe-rust-drive");
    let no_robot = scenario("probes/rust-drive", "no-robot.json");
    let out = profeta(&["run", wasm.to_str().unwrap(), "--scenario", &no_robot]);
    assert_eq!(out.code, 1, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    assert!(
        out.stdout.contains(
            "stopped: strategy `probe_rust_drive` in action drive_to: motion.go-to needs a \
             robot: only `profeta match` has one"
        ),
        "{}",
        out.stdout
    );
    assert_eq!(out.actions(), ["drive_to(400,1300)"]);
}

#[test]
fn as_yellow_a_failed_command_fails_the_action_and_too_many_commands_fault() {
    let (stdout, code, replay) = play_once("probe-wall", "probe-rust-drive");
    let (mind, poses) = side(&replay, "yellow");
    // Two commands (go_to, unload) in one action: it fails with the first failure, at once,
    // and the go_to it also issued is forgotten.
    let (issued, action) = first(&mind, "action_issued", "action", "drive_and_unload(400,1300)");
    let failed = first(&mind, "action_failed", "action", "drive_and_unload(400,1300)");
    assert_eq!((&failed.1["id"], &failed.1["reason"]), (&action["id"], &Value::from("not_at_bin")));
    assert!(failed.0 - issued <= 2, "failed at step {} of {issued}", failed.0);
    let recovery = first(&mind, "plan_selected", "event", "-!drive").0;
    assert_eq!(recovery, failed.0);
    let ended = |id: &Value| {
        mind.iter().filter(|(_, e)| &e["id"] == id && e["kind"] != "action_issued").count()
    };
    assert_eq!(ended(&action["id"]), 1, "the forgotten go_to's end is ignored");

    // The recovery drives in yellow's own frame: (400, 1300) is (2600, 1300) on the table.
    let (start, drive) = first(&mind, "action_issued", "action", "drive_to(400,1300)");
    let done = mind.iter().find(|(_, e)| e["kind"] == "action_done" && e["id"] == drive["id"]);
    let (done, _) = done.expect("the drive ends");
    assert!(done - start > 100, "issued at {start}, done at {done}");
    let (x, y) = pose_at(&poses, *done);
    assert!((x - 2600.0).hypot(y - 1300.0) < 10.0, "yellow arrived at ({x}, {y})");
    let line = mind.iter().find_map(|(_, e)| e["message"].as_str().filter(|m| m.contains("pose")));
    assert!(line.is_some_and(|l| l.starts_with("[info] pose 400 130")), "{line:?}");

    let message = "strategy `probe_rust_drive` exceeded its limit of 16 robot commands per call in action flood";
    assert_eq!(code, 1);
    assert!(
        stdout.lines().any(|l| l.starts_with("  yellow stopped at ") && l.ends_with(message)),
        "{stdout}"
    );
    let (fault, event) = mind.iter().find(|(_, e)| e["kind"] == "fault").expect("a fault");
    assert_eq!((event["message"].as_str(), *fault), (Some(message), *done));
}
