//! The paper's Figure 6 (`strategies/figure6`), built to a component and run in the host on its
//! scripted scenarios.

use profeta_tests::{component, profeta, scenario};

fn run(file: &str) -> profeta_tests::Outcome {
    let wasm = component("figure6");
    let out = profeta(&["run", wasm.to_str().unwrap(), "--scenario", &scenario("figure6", file)]);
    assert_eq!(out.code, 0, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    out
}

#[test]
fn c0_the_only_white_ear_near_the_start() {
    let out = run("c0-only-white.json");
    assert_eq!(out.actions(), profeta_tests::CORN_C0_ONLY_WHITE);
    assert!(out.stdout.contains("13 action(s)"), "{}", out.stdout);
    assert!(out.stdout.contains("corns_in_robot(0)"), "{}", out.stdout);
}

#[test]
fn c3_and_c6_white_deposit_at_once() {
    let out = run("c3-c6-white.json");
    let expected = [
        "detect_configuration",
        "reach_corn(\"c3\")",
        "pick_corn",
        "reach_corn(\"c6\")",
        "pick_corn",
        // Two ears: deposit, then the tank is empty and the robot goes for c11..c13.
        "reach_deposit_zone",
        "open_tank",
        "reach_corn(\"c12\")",
        "pick_corn",
        "reach_corn(\"c13\")",
        "pick_corn",
        "reach_deposit_zone",
        "open_tank",
    ];
    assert_eq!(out.actions(), expected);
}

#[test]
fn the_program_crosses_intact() {
    let wasm = component("figure6");
    let out = profeta(&["plans", wasm.to_str().unwrap()]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let lines: Vec<&str> = out.stdout.lines().collect();
    assert_eq!(lines[0], "corns_in_robot(0).");
    assert_eq!(lines[1], "!go.");
    assert_eq!(lines[4], "+!grab_corn(X) : white_corn(X) <- true.");
    assert!(
        lines.contains(
            &"+!sweep : white_corn(C) & not picked(C) & ours(C) <- !grab_corn(C); !sweep."
        )
    );
    assert_eq!(lines.len(), 12);
}
