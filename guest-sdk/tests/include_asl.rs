//! `include_asl!`: the compiled program is exactly what `parse_agent` reads from the file, and
//! Rust actions and builder plans go on top of it.

use profeta_sdk::syntax::{Term, parse_agent};
use profeta_sdk::{Strategy, include_asl};

profeta_sdk::declare! {
    goal extra;
    action wave(n);
}

#[test]
fn the_compiled_program_is_the_parsed_file() {
    let compiled = include_asl!("syntax/tests/asl/constructs.asl").compile();
    let parsed = parse_agent(include_str!("../syntax/tests/asl/constructs.asl")).unwrap();
    assert_eq!(compiled.program, parsed);
    let bench = include_asl!("../bench/programs/concurrent.asl").compile();
    let parsed = parse_agent(include_str!("../../bench/programs/concurrent.asl")).unwrap();
    assert_eq!(bench.program, parsed);
}

fn hello() -> Strategy {
    include_asl!("tests/asl/hello.asl")
}

#[test]
fn rust_actions_replace_environment_actions() {
    let compiled = hello()
        .rust_action("log", 1, |args| match args {
            [Term::Int(n)] if *n > 0 => Ok(()),
            _ => Err("not a positive count".into()),
        })
        .compile();
    let actions: Vec<(&str, u32, bool)> =
        compiled.program.actions.iter().map(|a| (a.name.as_str(), a.arity, a.rust)).collect();
    assert_eq!(actions, [("log", 1, true), ("wave", 1, false)]);
    assert_eq!(compiled.act(0, &[Term::Int(2)]), Ok(()));
    assert_eq!(compiled.act(0, &[Term::Int(0)]), Err("not a positive count".into()));
    assert!(compiled.act(1, &[Term::Int(2)]).is_err(), "wave is the environment's");
}

#[test]
fn builder_plans_come_after_the_file_and_share_its_actions() {
    let compiled = hello().plan(!extra() >> (wave(3),)).compile();
    assert_eq!(compiled.program.plans.len(), 3);
    assert_eq!(compiled.program.actions.len(), 2, "wave/1 is the file's action");
    assert_eq!(
        compiled.to_source(),
        "\
count(0).
!start.
+!start : count(N) <- .print(\"hello\",N); log(N + 1); wave(N).
-!start <- true.
+!extra <- wave(3).
"
    );
}

#[test]
#[should_panic(expected = "rust_action: no plan calls the action `wave` with 2 argument(s)")]
fn a_rust_action_the_program_does_not_call_is_refused() {
    let _ = hello().rust_action("wave", 2, |_| Ok(())).compile();
}
