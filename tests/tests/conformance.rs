//! The AgentSpeak conformance suite: every program in `strategies/conformance/asl/` runs end
//! to end, built into its own strategy component, through `profeta run` with no scenario. Its
//! stdout must be `NAME.out` exactly; `NAME.err`, where there is one, lists lines stderr must
//! contain (and without one, stderr must be empty).

use std::path::PathBuf;

use profeta_tests::{conformance_component, profeta, root};

fn programs() -> Vec<String> {
    let dir = root().join("strategies/conformance/asl");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("the conformance programs")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".asl").map(str::to_string))
        .collect();
    names.sort();
    names
}

fn expected(name: &str, ext: &str) -> Option<String> {
    let path: PathBuf = root().join(format!("strategies/conformance/asl/{name}.{ext}"));
    std::fs::read_to_string(path).ok()
}

#[test]
fn every_program_has_its_component_and_its_expected_output() {
    let manifest =
        std::fs::read_to_string(root().join("strategies/conformance/Cargo.toml")).unwrap();
    for name in programs() {
        assert!(manifest.contains(&format!("name = \"{name}\"")), "{name}.asl has no [[example]]");
        assert!(expected(&name, "out").is_some(), "{name}.asl has no {name}.out");
    }
    assert!(programs().len() >= 19, "{:?}", programs());
}

#[test]
fn every_program_prints_what_jason_semantics_say() {
    let mut failures = Vec::new();
    for name in programs() {
        let wasm = conformance_component(&name);
        let out = profeta(&["run", wasm.to_str().unwrap()]);
        let want = expected(&name, "out").unwrap_or_default();
        if out.code != 0 || out.stdout != want {
            failures.push(format!(
                "{name}: exit {}\n--- expected\n{want}--- got\n{}--- stderr\n{}",
                out.code, out.stdout, out.stderr
            ));
            continue;
        }
        match expected(&name, "err") {
            Some(lines) => {
                for line in lines.lines() {
                    if !out.stderr.contains(line) {
                        failures.push(format!("{name}: stderr lacks `{line}`:\n{}", out.stderr));
                    }
                }
            }
            None if !out.stderr.is_empty() => {
                failures.push(format!("{name}: unexpected stderr:\n{}", out.stderr));
            }
            None => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_run_stops_at_the_cycle_limit() {
    let wasm = conformance_component("tail_recursion");
    let out = profeta(&["run", wasm.to_str().unwrap(), "--max-cycles", "1000"]);
    assert_eq!((out.code, out.stdout.as_str()), (0, ""), "{}", out.stderr);
    assert!(out.stderr.contains("stopped at the cycle limit (1000 cycles)"), "{}", out.stderr);
}

#[test]
fn check_and_plans_show_the_rules() {
    let wasm = conformance_component("ancestor");
    let check = profeta(&["check", wasm.to_str().unwrap()]);
    assert!(check.stdout.contains("1 plan(s), 2 rule(s), 3 initial belief(s)"), "{}", check.stdout);
    assert!(
        check.stdout.contains("  rule: ancestor(X,Y) :- parent(X,Z) & ancestor(Z,Y).\n"),
        "{}",
        check.stdout
    );
    let plans = profeta(&["plans", wasm.to_str().unwrap()]);
    let source =
        std::fs::read_to_string(root().join("strategies/conformance/asl/ancestor.asl")).unwrap();
    let printed = profeta_syntax::parse_agent(&plans.stdout).expect("plans prints AgentSpeak");
    assert_eq!(printed, profeta_syntax::parse_agent(&source).unwrap(), "the program, back");
}
