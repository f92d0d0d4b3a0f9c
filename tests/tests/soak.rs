//! `profeta serve` as an organiser runs it: one process loads, plays and unloads a mix of
//! healthy and hostile strategies 200 times over. It must answer every round alike, and its
//! resident memory at the end must be within 10% of what it was after the first round: no
//! instance, compiled component, log or report is kept once its strategy is unloaded.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

use profeta_tests::{component, scenario};

/// The server's resident memory, in KiB (Linux's /proc).
fn resident_kib(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).expect("/proc");
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).expect("VmRSS");
    line.split_whitespace().nth(1).and_then(|n| n.parse().ok()).expect("a number")
}

#[cfg(target_os = "linux")]
#[test]
fn serve_holds_its_memory_over_200_rounds_of_healthy_and_hostile_strategies() {
    let cache = std::env::temp_dir().join(format!("profeta-soak-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cache);
    let mut server = Command::new(env!("CARGO_BIN_EXE_profeta-for-tests"))
        .args(["serve", "--cache", cache.to_str().unwrap()])
        .args(["--limit", "fuel-per-call=30000000", "--limit", "memory=8388608"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the server starts");
    let pid = server.id();
    let mut input = server.stdin.take().unwrap();
    let mut output = BufReader::new(server.stdout.take().unwrap()).lines();
    let mut next = || output.next().expect("a line").expect("UTF-8");
    assert_eq!(next(), "ok profeta serve ready (type `help`)");
    // Each strategy, with the scenario it runs on and how its match must end.
    let nothing = scenario("hostile", "nothing.json");
    let corn_scenario = scenario("figure6", "c0-only-white.json");
    let mix = [
        ("corn", component("figure6"), corn_scenario, ", idle"),
        ("spin", component("hostile-spin"), nothing.clone(), "ran out of fuel"),
        ("hoard", component("hostile-memory"), nothing.clone(), "exceeded its memory limit"),
        ("panic", component("hostile-panic"), nothing.clone(), "trapped"),
        ("flood", component("hostile-log-spam"), nothing, ""),
    ];
    let mut say = |line: String| writeln!(input, "{line}").expect("the server reads");
    let mut after_first = 0;
    for round in 0..200 {
        for (name, wasm, scenario, ending) in &mix {
            say(format!("load {name} {}", wasm.display()));
            let loaded = next();
            assert!(loaded.starts_with(&format!("ok load {name} ")), "round {round}: {loaded}");
            say(format!("start {name} {scenario}"));
            let started = next();
            assert!(
                started.starts_with(&format!("ok start {name} on ")),
                "round {round}: {started}"
            );
            let mut summary = String::new();
            loop {
                let line = next();
                if line == format!("ok match {name} ended") {
                    break;
                }
                if line.starts_with(&format!("| -- {name} on ")) {
                    summary = line;
                }
            }
            assert!(summary.contains(ending), "round {round}, {name}: {summary}");
            say(format!("unload {name}"));
            assert_eq!(next(), format!("ok unload {name}"));
        }
        say("status".into());
        assert_eq!(next(), "ok status: 0 strategy(ies), running: none");
        if round == 0 {
            after_first = resident_kib(pid);
        }
    }
    let at_end = resident_kib(pid);
    say("quit".into());
    assert!(server.wait().expect("the server ends").success());
    let _ = std::fs::remove_dir_all(&cache);
    let growth = at_end as f64 / after_first as f64;
    eprintln!(
        "resident memory: {after_first} KiB after round 1, {at_end} KiB after 200 ({growth:.3}x)"
    );
    assert!(
        growth <= 1.10,
        "resident memory {after_first} KiB after the first round, {at_end} KiB after 200"
    );
}
