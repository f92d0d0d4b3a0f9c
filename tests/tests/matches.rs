//! `profeta match`: whole matches on the simulated table, read back from their replays.

use profeta_tests::{Outcome, component, profeta, search_component};
use serde_json::Value;

/// A scratch directory for one test's files.
fn scratch(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("profeta-match-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Plays `blue` against `yellow` and returns the command's outcome and the replay's text.
fn play(test: &str, blue: &str, yellow: &str, extra: &[&str]) -> (Outcome, String) {
    let replay = scratch(test).join(format!("{blue}-{yellow}.json"));
    let (b, y) = (component(blue), component(yellow));
    let mut args = vec!["match", "--blue", b.to_str().unwrap(), "--yellow", y.to_str().unwrap()];
    args.extend(["--replay", replay.to_str().unwrap()]);
    args.extend(extra);
    let out = profeta(&args);
    let json = std::fs::read_to_string(&replay)
        .unwrap_or_else(|e| panic!("no replay ({e}); stderr: {}", out.stderr));
    (out, json)
}

/// Every mind event of `team`, with its step.
fn mind(replay: &Value, team: &str) -> Vec<(u64, Value)> {
    let mut out = Vec::new();
    for step in replay["steps"].as_array().unwrap() {
        let n = step["step"].as_u64().unwrap();
        for robot in step["robots"].as_array().unwrap() {
            if robot["team"] == team {
                let events = robot.get("mind").and_then(Value::as_array).cloned();
                out.extend(events.unwrap_or_default().into_iter().map(|e| (n, e)));
            }
        }
    }
    out
}

/// The first step at which `team`'s mind shows an event of `kind` with `field` = `value`.
fn first(events: &[(u64, Value)], kind: &str, field: &str, value: &str) -> u64 {
    events
        .iter()
        .find(|(_, e)| e["kind"] == kind && e[field] == value)
        .unwrap_or_else(|| panic!("no {kind} with {field} = {value}"))
        .0
}

/// Each team's pose (x, y, theta) after every step, blue first.
fn poses(replay: &Value) -> Vec<[(f64, f64, f64); 2]> {
    let steps = replay["end"]["steps"].as_u64().unwrap() as usize;
    let mut now = [(f64::NAN, f64::NAN, f64::NAN); 2];
    let mut recorded = replay["steps"].as_array().unwrap().iter().peekable();
    let mut out = Vec::new();
    for n in 0..steps as u64 {
        while let Some(step) = recorded.next_if(|s| s["step"].as_u64() == Some(n)) {
            for robot in step["robots"].as_array().unwrap() {
                let i = if robot["team"] == "blue" { 0 } else { 1 };
                if let Some(p) = robot.get("pose").filter(|p| !p.is_null()) {
                    let f = |k: &str| p[k].as_f64().unwrap();
                    now[i] = (f("x"), f("y"), f("theta"));
                }
            }
        }
        out.push(now);
    }
    out
}

#[test]
fn the_same_match_gives_the_same_replay_bytes() {
    let (first, a) = play("same-1", "probe-wall", "probe-crash", &["--config", "4:2"]);
    let (second, b) = play("same-2", "probe-wall", "probe-crash", &["--config", "4:2"]);
    assert_eq!(first.stdout, second.stdout);
    assert!(a == b, "two runs of the same match wrote different replays");
    let replay: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(replay["header"]["config"], "4:2");
    assert_eq!(replay["end"]["steps"], 9000, "a match lasts 90 s of 10 ms steps");
}

#[test]
fn swapped_sides_give_the_mirror_image() {
    let (_, a) = play("mirror-1", "probe-wall", "probe-crash", &[]);
    let (_, b) = play("mirror-2", "probe-crash", "probe-wall", &[]);
    let (a, b): (Value, Value) =
        (serde_json::from_str(&a).unwrap(), serde_json::from_str(&b).unwrap());
    assert_eq!(a["end"]["score"]["blue"], b["end"]["score"]["yellow"]);
    assert_eq!(a["end"]["score"]["yellow"], b["end"]["score"]["blue"]);
    for (step, (pa, pb)) in poses(&a).iter().zip(poses(&b)).enumerate() {
        for (team, other) in [(0, 1), (1, 0)] {
            let (x, y, _) = pa[team];
            let (mx, my, _) = pb[other];
            assert!(
                (x - (3000.0 - mx)).abs() < 0.5 && (y - my).abs() < 0.5,
                "step {step}: team {team} at ({x}, {y}), its mirror at ({mx}, {my})"
            );
        }
    }
}

#[test]
fn a_blocked_go_to_fails_and_the_failure_plan_runs() {
    let (out, json) = play("blocked", "probe-wall", "probe-wall", &[]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let replay: Value = serde_json::from_str(&json).unwrap();
    let blue = mind(&replay, "blue");
    let failed = first(&blue, "action_failed", "action", "go_to(250,2400)");
    let failure = blue.iter().find(|(_, e)| e["kind"] == "action_failed").unwrap();
    assert_eq!(failure.1["reason"], "blocked");
    let recovery = first(&blue, "plan_selected", "event", "-!explore");
    assert_eq!(recovery, failed, "the -!explore plan takes over in the step the go_to failed");
    let backed_off = first(&blue, "action_done", "action", "go_to(250,1700)");
    assert!(backed_off > failed);
    assert!(first(&blue, "belief_added", "belief", "recovered") == failed);
}

#[test]
fn an_intention_waiting_on_a_go_to_does_not_block_a_reactive_plan() {
    let (_, json) = play("reactive", "probe-wall", "probe-wall", &[]);
    let replay: Value = serde_json::from_str(&json).unwrap();
    let blue = mind(&replay, "blue");
    let issued = first(&blue, "action_issued", "action", "go_to(250,2400)");
    let suspended = first(&blue, "intention_suspended", "reason", "go_to(250,2400)");
    let reacted = first(&blue, "belief_added", "belief", "near_wall");
    let failed = first(&blue, "action_failed", "action", "go_to(250,2400)");
    assert_eq!(issued, suspended);
    assert!(
        issued < reacted && reacted < failed,
        "issued at {issued}, reacted at {reacted}, go_to ended at {failed}"
    );
    // Robots really move: the wall stops blue at y = 2100 - 150.
    let at_reaction = poses(&replay)[reacted as usize][0];
    assert!(at_reaction.1 > 1900.0 && at_reaction.1 < 1951.0, "{at_reaction:?}");
}

#[test]
fn a_faulting_strategy_stops_its_robot_and_the_match_goes_on() {
    let (out, json) = play("fault", "probe-crash", "probe-wall", &[]);
    assert_eq!(out.code, 1, "a fault is reported in the exit code:\n{}", out.stdout);
    assert!(out.stdout.contains("blue stopped at"), "{}", out.stdout);
    assert!(out.stdout.contains("the strategy's code fell over"), "{}", out.stdout);
    let replay: Value = serde_json::from_str(&json).unwrap();
    let blue = mind(&replay, "blue");
    let (fault, _) = blue.iter().find(|(_, e)| e["kind"] == "fault").expect("a fault event");
    assert_eq!(blue.last().unwrap().1["kind"], "fault", "a faulted strategy thinks no more");
    let poses = poses(&replay);
    let (x0, y0, _) = poses[*fault as usize][0];
    let (x1, y1, _) = poses[poses.len() - 1][0];
    let braking = (x1 - x0).hypot(y1 - y0);
    assert!(braking < 150.0, "the robot went on for {braking} mm after the fault");
    assert!(y0 < 1500.0 && y0 > 1300.0, "it faulted as it crossed y = 1500: {y0}");
    let yellow = mind(&replay, "yellow");
    assert!(first(&yellow, "belief_added", "belief", "recovered") > *fault);
}

/// The faults of the hostile search components (`strategies/hostile/search`), each starting
/// with its goal, under `--limit`: the component, its limit, the start of its fault.
const RUNAWAYS: [(&str, &str, &str); 4] = [
    (
        "match_same",
        "work-per-cycle=1000000",
        "exceeded its limit of 1000000 units of work in one cycle (1000003 in the context of \
         `+!same :",
    ),
    ("match_deep", "rule-depth=1000", "exceeded its limit of 1000 rule calls nested (1001"),
    ("match_nest", "term-depth=20", "exceeded its limit of 20 levels of nesting in one term"),
    ("match_double", "term-nodes=1000", "exceeded its limit of 1000 nodes in one term"),
];

#[test]
fn a_runaway_search_stops_its_robot_at_once_and_the_match_goes_on() {
    for (name, limit, fault) in RUNAWAYS {
        let blue = search_component(name);
        let replay = scratch("runaway").join(format!("{name}.json"));
        let yellow = component("probe-wall");
        let out = profeta(&[
            "match",
            "--blue",
            blue.to_str().unwrap(),
            "--yellow",
            yellow.to_str().unwrap(),
            "--limit",
            limit,
            "--replay",
            replay.to_str().unwrap(),
        ]);
        assert_eq!(out.code, 1, "a fault is reported in the exit code:\n{}", out.stdout);
        // Within the first tenth of a second: a few cycles' work, whatever the quota.
        let stopped = format!(" s: strategy `{name}` {fault}");
        let line = out.stdout.lines().find(|l| l.contains(&stopped));
        let at = line.and_then(|l| l.trim().strip_prefix("blue stopped at "));
        let seconds: f64 = at.and_then(|a| a.split(' ').next()?.parse().ok()).unwrap_or(99.0);
        assert!(seconds < 0.1, "{stopped}\n{}", out.stdout);
        let replay: Value =
            serde_json::from_str(&std::fs::read_to_string(&replay).unwrap()).unwrap();
        let blue = mind(&replay, "blue");
        assert_eq!(blue.last().unwrap().1["kind"], "fault", "a faulted strategy thinks no more");
        let yellow = mind(&replay, "yellow");
        assert!(first(&yellow, "belief_added", "belief", "near_wall") > blue.last().unwrap().0);
    }
}

#[test]
fn profeta_replay_writes_the_page_match_html_writes() {
    let dir = scratch("page");
    let html = dir.join("match.html");
    let (_, json) = play("page", "probe-wall", "probe-wall", &["--html", html.to_str().unwrap()]);
    let replay = dir.join("replay.json");
    std::fs::write(&replay, json).unwrap();
    let again = dir.join("again.html");
    let out = profeta(&["replay", replay.to_str().unwrap(), "-o", again.to_str().unwrap()]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let (a, b) = (std::fs::read(&html).unwrap(), std::fs::read(&again).unwrap());
    assert!(a == b && a.starts_with(b"<!DOCTYPE html>"));
}

fn one_error_line(out: Outcome) -> String {
    assert_eq!(out.code, 2, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", out.stderr);
    lines[0].to_string()
}

/// A bad argument clap caught: exit code 2, the reason on the first line, then the usage.
fn argument_error(out: Outcome) -> String {
    assert_eq!(out.code, 2, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    let first = out.stderr.lines().next().unwrap_or_default().to_string();
    assert!(first.starts_with("error: invalid value"), "{}", out.stderr);
    first
}

#[test]
fn bad_arguments_get_one_clear_line() {
    let wall = component("probe-wall");
    let wall = wall.to_str().unwrap();
    let base = ["match", "--blue", wall, "--yellow", wall];
    let with = |extra: &[&str]| profeta(&[&base[..], extra].concat());
    let line = argument_error(with(&["--config", "10:1"]));
    assert!(line.contains("side card `10` is out of range"), "{line}");
    let line = argument_error(with(&["--config", "x"]));
    assert!(line.contains("is not SIDE:CENTRE"), "{line}");
    let line = argument_error(with(&["--noise=-3"]));
    assert!(line.contains("not a distance in mm"), "{line}");
    let line = argument_error(with(&["--cycles-per-step", "0"]));
    assert!(line.contains("--cycles-per-step"), "{line}");
    let line = one_error_line(with(&["--replay", "/no/such/dir/r.json"]));
    assert!(line.contains("cannot write /no/such/dir/r.json: no directory /no/such/dir"), "{line}");

    let out = profeta(&["match", "--blue", "missing.wasm", "--yellow", wall]);
    assert!(one_error_line(out).contains("blue strategy: cannot read missing.wasm"));
    let arms = component("arms");
    let out = profeta(&["match", "--blue", wall, "--yellow", arms.to_str().unwrap()]);
    let line = one_error_line(out);
    assert!(
        line.contains(
            "action `retract_arm/1` is neither a Rust action nor one of the robot's actuators"
        ),
        "{line}"
    );

    let not_a_replay = profeta_tests::root().join("Cargo.toml");
    let out = profeta(&["replay", not_a_replay.to_str().unwrap(), "-o", "/tmp/x.html"]);
    assert!(one_error_line(out).contains("Cargo.toml"));
}

#[test]
fn sensor_noise_follows_the_seed() {
    let noisy = |test: &str, seed: &str| {
        let (out, json) = play(test, "probe-wall", "probe-wall", &["--noise", "5", "--seed", seed]);
        assert_eq!(out.code, 0, "{}", out.stderr);
        json
    };
    let (a, b, c) = (noisy("noise-1", "3"), noisy("noise-2", "3"), noisy("noise-3", "4"));
    assert!(a == b, "the same seed gave different matches");
    assert!(a != c, "another seed gave the same noise");
    let replay: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(replay["header"]["seed"], 3);
    // Noise on the pose makes the belief change even while the robot stands still.
    let (_, exact) = play("noise-0", "probe-wall", "probe-wall", &[]);
    let exact: Value = serde_json::from_str(&exact).unwrap();
    let poses = |r: &Value| mind(r, "blue").iter().filter(|(_, e)| e["kind"] == "event").count();
    assert!(poses(&replay) > poses(&exact), "noise adds pose events");
}

/// What `probe-clock` logged in a match with `seed`, with the step.
fn clock_probe_logs(test: &str, seed: &str) -> Vec<(u64, String)> {
    let (out, json) = play(test, "probe-clock", "idle", &["--seed", seed]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let replay: Value = serde_json::from_str(&json).unwrap();
    mind(&replay, "blue")
        .into_iter()
        .filter(|(_, e)| e["kind"] == "log")
        .map(|(step, e)| (step, e["message"].as_str().unwrap().to_string()))
        .collect()
}

#[test]
fn the_standard_librarys_clocks_and_randomness_follow_the_match() {
    let one = clock_probe_logs("clock-1", "1");
    assert_eq!(one.len(), 2, "{one:?}");
    assert_eq!(one[0], (300, "[info] match time 3000 ms".to_string()));
    assert!(one[1].1.starts_with("[info] hash keys "), "{one:?}");
    assert_eq!(clock_probe_logs("clock-1-again", "1"), one, "the same seed, other draws");
    let two = clock_probe_logs("clock-2", "2");
    assert_eq!(two[0], one[0], "the clock does not depend on the seed");
    assert_ne!(two[1], one[1], "another seed gave the same hash keys");
}

/// Issue 19, finding 4: what a replay keeps of a mind is bounded. With `record-bytes` lowered,
/// blue faults at the limit, its robot stops, the match goes on, and the replay ends blue's
/// mind with the fault.
#[test]
fn a_mind_over_its_record_budget_faults_and_the_match_goes_on() {
    let (out, json) = play("records", "corn2010", "tomato2010", &["--limit", "record-bytes=20000"]);
    assert_eq!(out.code, 1, "a fault is reported in the exit code:\n{}", out.stdout);
    let fault = "exceeded its limit of 20000 bytes of replay records (`--limit record-bytes`)";
    assert!(out.stdout.contains(fault), "{}", out.stdout);
    let replay: Value = serde_json::from_str(&json).unwrap();
    for team in ["blue", "yellow"] {
        let events = mind(&replay, team);
        let last = &events.last().expect("a mind").1;
        assert_eq!(last["kind"], "fault", "{team} stops thinking at its budget");
        assert!(last["message"].as_str().unwrap().contains(fault), "{last}");
        // Within one step's worth of the budget: what was recorded before the fault.
        let text: usize = events.iter().map(|(_, e)| e.to_string().len()).sum();
        assert!(text < 200_000, "{team} kept {text} bytes of mind");
    }
}

/// Without a replay, a match keeps no mind at all: a record budget of 100 bytes, which the
/// first step of either strategy would pass, changes nothing in a match or a tournament.
#[test]
fn a_match_or_tournament_without_a_replay_keeps_no_mind() {
    let (b, y) = (component("corn2010"), component("tomato2010"));
    let (b, y) = (b.to_str().unwrap(), y.to_str().unwrap());
    let tiny = ["--limit", "record-bytes=100"];
    let plain = profeta(&["match", "--blue", b, "--yellow", y, "--config", "4:2"]);
    let mut args = vec!["match", "--blue", b, "--yellow", y, "--config", "4:2"];
    args.extend(tiny);
    let bounded = profeta(&args);
    assert_eq!((bounded.code, &bounded.stdout), (0, &plain.stdout), "{}", bounded.stderr);
    let mut args = vec!["tournament", b, y, "--configs", "4:2", "--steps", "2000"];
    args.extend(tiny);
    let out = profeta(&args);
    assert_eq!(out.code, 0, "no fault: {}\n{}", out.stdout, out.stderr);
}
