//! `profeta check`: the bundled strategies' warnings, exactly, and a load failure's exit code.

use profeta_tests::{Outcome, component, profeta};

/// Runs `profeta check` on strategy `package`, asserting it succeeds.
fn check(package: &str) -> Outcome {
    let wasm = component(package);
    let out = profeta(&["check", wasm.to_str().unwrap()]);
    assert_eq!(out.code, 0, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    assert_eq!(out.stderr, "");
    out
}

/// The `warning[...]` lines, after checking the count line that ends the report agrees.
fn warnings(out: &Outcome) -> Vec<&str> {
    let lines: Vec<&str> = out.stdout.lines().filter(|l| l.starts_with("warning[")).collect();
    let count = format!("{} warning(s)", lines.len());
    assert_eq!(out.stdout.lines().last(), Some(count.as_str()), "{}", out.stdout);
    lines
}

/// `warning[environment-action]` for `action`.
fn environment(action: &str) -> String {
    format!(
        "warning[environment-action]: `{action}` is neither a Rust action nor one of the robot's \
         actuators (docs/robot.md), so `profeta match` refuses the strategy; in `profeta run` \
         only the scenario's script provides it"
    )
}

#[test]
fn figure6_perceives_the_ear_colours() {
    let out = check("figure6");
    let lines: Vec<&str> = out.stdout.lines().collect();
    assert_eq!(lines[0], "figure6: world profeta:strategy@0.3.0");
    assert_eq!(
        lines[1],
        "10 plan(s), 1 initial belief(s), 1 initial goal(s), 5 action(s) (0 in Rust), 1 guard(s)"
    );
    // Plans are listed with the numbers the warnings use.
    assert!(lines[2].starts_with("  0: +!go <- detect_configuration;"), "{}", lines[2]);
    assert!(lines[11].starts_with("  9: +!sweep <- true."), "{}", lines[11]);
    let never_added = |belief: &str, plan: &str| {
        format!(
            "warning[belief-never-added]: belief `{belief}` is neither an initial belief nor \
             added by a plan, so only perception or the strategy's Rust code \
             (`host::add_belief`) can provide it; used by {plan}"
        )
    };
    let mut expected = vec![
        never_added(
            "white_corn/1",
            "plan 1: `+!grab_corn(X) : white_corn(X) & not picked(X) <- reach_corn(X); pick_corn; \
             +picked(X).`",
        ),
        never_added("white_corn/1", "plan 2: `+!grab_corn(X) : white_corn(X) <- true.`"),
        never_added("black_corn/1", "plan 3: `+!grab_corn(X) : black_corn(X) <- true.`"),
        never_added(
            "white_corn/1",
            "plan 7: `+!sweep : white_corn(C) & not picked(C) & ours(C) <- !grab_corn(C); \
             !sweep.`",
        ),
    ];
    // `pick_corn` is one of the robot's actuators; the others only a scenario provides.
    let actions = ["detect_configuration/0", "reach_corn/1"];
    expected.extend(
        actions.iter().chain(&["reach_deposit_zone/0", "open_tank/0"]).map(|a| environment(a)),
    );
    assert_eq!(warnings(&out), expected);
}

#[test]
fn arms_reacts_to_a_belief_only_vision_adds() {
    let out = check("arms");
    assert_eq!(out.stdout.lines().next(), Some("arms: world profeta:strategy@0.3.0"));
    let mut expected = vec![
        "warning[trigger-never-produced]: belief `object_seen/3` is never added by a plan, so \
         only perception can trigger plan 0: `+object_seen(Type,X,Y) <- !prepare_arm(Type); \
         !reach_object(X,Y); !pick_object(Type).`"
            .to_string(),
    ];
    // `go_to` is one of the robot's actuators; the other actions only a scenario provides.
    let actions = ["retract_arm/1", "deploy_arm/1", "orientate_towards/2"];
    expected.extend(actions.iter().chain(&["activate_arm/1"]).map(|a| environment(a)));
    assert_eq!(warnings(&out), expected);
}

#[test]
fn the_table_strategies_are_clean() {
    for package in ["corn2010", "tomato2010", "idle"] {
        let out = check(package);
        assert_eq!(warnings(&out), Vec::<&str>::new(), "{package}:\n{}", out.stdout);
    }
}

#[test]
fn a_missing_strategy_file() {
    let out = profeta(&["check", "no/such/strategy.wasm"]);
    assert_eq!(out.code, 2, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    assert_eq!(out.stdout, "");
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", out.stderr);
    assert!(lines[0].starts_with("profeta: error: "), "{}", lines[0]);
    assert!(lines[0].contains("cannot read no/such/strategy.wasm"), "{}", lines[0]);
}
