//! The hostile corpus: one misbehaving strategy per way a component can try to hurt the host
//! (`strategies/hostile/`), each run through the real CLI with small limits. Every test pins
//! the exact outcome: the exit code, the fault (strategy, limit and value, where it happened),
//! and the report up to the fault. Outcomes that depend on fuel are run twice: fuel is
//! deterministic, so the output must be identical.
//!
//! Each limit's fault names the strategy, the limit and its value, and where it was broken.

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use profeta_engine::{Agent, Quotas};
use profeta_host::run::{self, End, Options};
use profeta_host::sandbox::{Limits, Runtime};
use profeta_host::scenario::ScenarioFile;
use profeta_tests::{Outcome, component, profeta, root, scenario, search_component};

/// A scenario of the hostile corpus (`strategies/hostile/scenarios/`).
fn hostile_scenario(file: &str) -> String {
    scenario("hostile", file)
}

/// A fresh scratch directory for one test's files.
fn scratch(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("profeta-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `profeta run` of hostile strategy `package` on `scenario_file` with `--limit` `limits`.
fn run_with(package: &str, scenario_file: &str, limits: &[&str]) -> Outcome {
    let wasm = component(package);
    let scenario = hostile_scenario(scenario_file);
    let mut args = vec!["run", wasm.to_str().unwrap(), "--scenario", &scenario];
    limits.iter().for_each(|l| args.extend(["--limit", l]));
    profeta(&args)
}

/// [`run_with`] on the empty scenario.
fn run(package: &str, limits: &[&str]) -> Outcome {
    run_with(package, "nothing.json", limits)
}

/// [`run`] twice: a fuel-bound outcome must not change between runs.
fn run_twice(package: &str, limits: &[&str]) -> Outcome {
    let first = run(package, limits);
    let second = run(package, limits);
    assert_eq!(first.stdout, second.stdout, "fuel is deterministic: the same run twice");
    assert_eq!(first.stderr, second.stderr);
    assert_eq!(first.code, second.code);
    first
}

/// Asserts a fault during the run on the empty scenario (exit code 1, nothing on stderr) and
/// returns the text after `stopped: ` in the summary, checking the summary's counts.
fn fault<'a>(out: &'a Outcome, strategy: &str, actions: usize, cycles: u64) -> &'a str {
    fault_on(out, strategy, "nothing scripted", actions, cycles)
}

/// [`fault`] on the scenario named `scenario`.
fn fault_on<'a>(
    out: &'a Outcome,
    strategy: &str,
    scenario: &str,
    actions: usize,
    cycles: u64,
) -> &'a str {
    assert_eq!(out.code, 1, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    assert_eq!(out.stderr, "");
    let head =
        format!("-- {strategy} on {scenario}: {actions} action(s) in {cycles} cycle(s), stopped: ");
    let summary = out.stdout.lines().find_map(|l| l.strip_prefix(&head));
    summary.unwrap_or_else(|| panic!("no line starting {head:?} in:\n{}", out.stdout))
}

/// Everything the run printed before its summary: actions, log lines, warnings.
fn report(out: &Outcome) -> Vec<&str> {
    out.stdout.lines().take_while(|l| !l.starts_with("-- ")).collect()
}

/// The `-- beliefs:` line.
fn beliefs(out: &Outcome) -> &str {
    out.stdout.lines().find_map(|l| l.strip_prefix("-- beliefs: ")).unwrap_or("")
}

/// `name(0)` .. `name(n - 1)`, sorted as the summary prints them.
fn numbered(name: &str, n: i64) -> String {
    let mut all: Vec<String> = (0..n).map(|k| format!("{name}({k})")).collect();
    all.sort();
    all.join(" ")
}

/// Asserts a component refused at load (exit code 2, nothing on stdout, one line on stderr)
/// and returns that line without the `profeta: error: ` prefix.
fn refused(out: &Outcome) -> &str {
    assert_eq!(out.code, 2, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    assert_eq!(out.stdout, "");
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", out.stderr);
    lines[0].strip_prefix("profeta: error: ").unwrap_or_else(|| panic!("{}", lines[0]))
}

// 1. An infinite loop in a guard.

#[test]
fn an_endless_guard_runs_out_of_fuel_per_call() {
    let out = run_twice("hostile-spin", &["fuel-per-call=5000000"]);
    assert_eq!(
        fault(&out, "hostile_spin", 0, 1),
        "strategy `hostile_spin` ran out of fuel: its budget of 5000000 per call in guard forever"
    );
    assert!(report(&out).is_empty(), "{}", out.stdout);
    assert_eq!(beliefs(&out), "n(1)");
}

#[test]
fn the_wall_clock_net_stops_an_endless_guard_that_fuel_would_not() {
    let huge = ["fuel-per-call=100000000000", "fuel-per-cycle=100000000000", "wall-clock-ms=100"];
    let started = Instant::now();
    let out = run("hostile-spin", &huge);
    assert_eq!(
        fault(&out, "hostile_spin", 0, 1),
        "strategy `hostile_spin` overran the wall-clock safety net of 100 ms in guard forever"
    );
    assert!(started.elapsed() < Duration::from_secs(5), "{:?}", started.elapsed());
}

// 2. An infinite loop in a Rust action.

#[test]
fn an_endless_rust_action_runs_out_of_fuel() {
    let out = run_twice("hostile-action-loop", &["fuel-per-call=5000000"]);
    assert_eq!(
        fault(&out, "hostile_action_loop", 2, 2),
        "strategy `hostile_action_loop` ran out of fuel: its budget of 5000000 per call \
         in action churn"
    );
    assert_eq!(report(&out), ["warm_up", "churn(1)"]);
}

// 3. An infinite loop while building the program.

#[test]
fn an_endless_load_is_refused_as_bad_input() {
    let out = run_twice("hostile-load-loop", &["fuel-for-load=5000000"]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_load_loop` ran out of fuel: its budget of 5000000 for loading in load"
    );
}

#[test]
fn a_panic_at_load_is_refused_with_its_message() {
    let out = run("hostile-load-panic", &[]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_load_panic` trapped (a panic or abort) in load: strategy panicked \
         at strategies/hostile/load-panic/src/lib.rs:15: no starting corner configured"
    );
}

// 4. Unbounded memory growth in a Rust action.

#[test]
fn unbounded_memory_growth_hits_the_memory_limit() {
    let out = run_twice("hostile-memory", &["memory=8388608"]);
    assert_eq!(
        fault(&out, "hostile_memory", 2, 2),
        "strategy `hostile_memory` exceeded its memory limit of 8388608 bytes in action hoard"
    );
    assert_eq!(report(&out), ["warm_up", "hoard"]);
}

// 5. Deep recursion in a guard.

#[test]
fn bottomless_recursion_overflows_the_stack() {
    let out = run_twice("hostile-recursion", &["stack=65536"]);
    assert_eq!(
        fault(&out, "hostile_recursion", 0, 1),
        "strategy `hostile_recursion` overflowed its stack of 65536 bytes in guard deep"
    );
    assert!(report(&out).is_empty(), "{}", out.stdout);
    assert_eq!(beliefs(&out), "depth(9223372036854775807)");
}

// 6. A panic in a Rust action.

#[test]
fn a_panic_in_a_rust_action_is_a_fault_with_its_message() {
    let out = run("hostile-panic", &[]);
    let panic = "strategy panicked at strategies/hostile/panic/src/lib.rs:11: the tank is on fire";
    assert_eq!(
        fault(&out, "hostile_panic", 2, 2),
        format!("strategy `hostile_panic` trapped (a panic or abort) in action explode: {panic}")
    );
    assert_eq!(report(&out), ["warm_up", "explode", &format!("[error] {panic}")]);
}

// 7. A huge plan library.

/// Enough fuel to hand over 20,000 plans (it takes between 100 and 200 million).
const FUEL_FOR_20K_PLANS: [&str; 2] = ["fuel-per-call=400000000", "fuel-per-cycle=400000000"];

#[test]
fn a_huge_plan_library_is_refused_by_the_plans_quota() {
    let out = run("hostile-many-plans", &FUEL_FOR_20K_PLANS);
    assert_eq!(
        refused(&out),
        "strategy `hostile_many_plans`: the program has 20000 plans, over the limit of 10000"
    );
}

#[test]
fn a_plan_library_over_a_lowered_plans_quota_is_refused() {
    let mut limits = FUEL_FOR_20K_PLANS.to_vec();
    limits.push("plans=100");
    let out = run("hostile-many-plans", &limits);
    assert_eq!(
        refused(&out),
        "strategy `hostile_many_plans`: the program has 20000 plans, over the limit of 100"
    );
}

#[test]
fn a_huge_plan_library_is_refused_by_the_plans_quota_under_default_limits() {
    let out = run_twice("hostile-many-plans", &[]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_many_plans`: the program has 20000 plans, over the limit of 10000"
    );
}

// 8-10. Malformed plan data (raw bindings).

#[test]
fn a_variable_past_the_plan_table_is_refused_at_load() {
    let out = run("hostile-bad-variable", &[]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_bad_variable` sent an invalid program at load: plan 0: variable #5 \
         but the plan has 1 variable(s)"
    );
}

#[test]
fn an_unknown_action_id_is_refused_at_load() {
    let out = run("hostile-bad-action", &[]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_bad_action` sent an invalid program at load: plan 0: unknown action \
         id 7 (the agent declares 1)"
    );
}

#[test]
fn a_dangling_node_is_refused_at_load() {
    let out = run("hostile-dangling-node", &[]);
    assert_eq!(
        refused(&out),
        "strategy `hostile_dangling_node` sent a malformed program at load: plan 0, trigger: term \
         ends early: a compound or list node announces more children than follow"
    );
}

#[test]
fn a_dangling_node_at_load_names_the_plan() {
    let out = run("hostile-dangling-node", &[]);
    assert!(refused(&out).contains("plan 0"), "{}", out.stderr);
}

// 11. A goal that posts itself forever.

#[test]
fn a_self_posting_goal_hits_the_stack_depth_quota() {
    let out = run("hostile-recursive-goal", &["stack-depth=50"]);
    assert_eq!(
        fault(&out, "hostile_recursive_goal", 0, 51),
        "strategy `hostile_recursive_goal` exceeded its limit of 50 plans on an intention's \
         stack (51 in intention 1, at `+!g <- !g; a.`)"
    );
    assert!(report(&out).is_empty(), "{}", out.stdout);
}

// 12. An event flood.

#[test]
fn an_event_flood_hits_the_events_quota() {
    let out = run("hostile-event-flood", &["events=200"]);
    // 50 events per `flood`, one handled per cycle; each handled event starts an intention
    // that shares turns with the flooding one, so the fifth flood comes at cycle 11.
    let stopped = fault(&out, "hostile_event_flood", 5, 11);
    let expected = "strategy `hostile_event_flood` exceeded its limit of 200 pending events (240";
    assert!(stopped.starts_with(expected), "{stopped}");
    assert_eq!(report(&out), ["flood"; 5]);
    assert_eq!(beliefs(&out), numbered("noise", 250));
}

#[test]
fn an_event_flood_names_the_action_that_raised_it() {
    let out = run("hostile-event-flood", &["events=200"]);
    let stopped = fault(&out, "hostile_event_flood", 5, 11);
    assert!(stopped.contains("in action flood"), "{stopped}");
}

// 13. A belief flood in one call.

#[test]
fn a_belief_flood_hits_the_beliefs_per_cycle_quota() {
    let out = run("hostile-belief-flood", &["beliefs-per-cycle=100"]);
    // Refused at the 101st add, inside the call.
    let stopped = fault(&out, "hostile_belief_flood", 2, 2);
    let expected = "strategy `hostile_belief_flood` exceeded its limit of 100 beliefs added in one \
                    cycle in action spill";
    assert_eq!(stopped, expected);
    assert_eq!(report(&out), ["warm_up", "spill"]);
    assert_eq!(beliefs(&out), numbered("grain", 100));
}

#[test]
fn a_belief_flood_names_the_action_that_added_them() {
    let out = run("hostile-belief-flood", &["beliefs-per-cycle=100"]);
    let stopped = fault(&out, "hostile_belief_flood", 2, 2);
    assert!(stopped.contains("in action spill"), "{stopped}");
}

// 14. Log spam, through the log import and on stdout.

#[test]
fn log_spam_hits_the_log_budget_and_keeps_what_fits() {
    let out = run("hostile-log-spam", &["log=4096"]);
    assert_eq!(
        fault(&out, "hostile_log_spam", 2, 2),
        "strategy `hostile_log_spam` exceeded its log budget of 4096 bytes in action chatter"
    );
    // 40 lines of 100 bytes fit in 4096; the 41st does not.
    let mut expected = vec!["warm_up".to_string(), "chatter".to_string()];
    expected.extend((0..40).map(|i| format!("[info] {i:04} {}", ".".repeat(95))));
    assert_eq!(report(&out), expected);
}

#[test]
fn printing_within_the_log_budget_is_kept_as_stdout_lines() {
    let out = run("hostile-print-spam", &[]);
    assert_eq!(out.code, 0, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    let printed: Vec<String> = (out.stdout.lines())
        .filter_map(|l| l.strip_prefix("[stdout] ").map(String::from))
        .collect();
    let expected: Vec<String> = (0..1000).map(|i| format!("{i:04} {}", ".".repeat(95))).collect();
    assert_eq!(printed, expected);
    assert!(out.stdout.contains("2 action(s) in 2 cycle(s), idle"), "{}", out.stdout);
}

#[test]
fn print_spam_hits_the_log_budget_like_log_spam() {
    let out = run("hostile-print-spam", &["log=4096"]);
    assert_eq!(
        fault(&out, "hostile_print_spam", 2, 2),
        "strategy `hostile_print_spam` exceeded its log budget of 4096 bytes in action shout"
    );
    let mut expected = vec!["warm_up".to_string(), "shout".to_string()];
    expected.extend((0..40).map(|i| format!("[stdout] {i:04} {}", ".".repeat(95))));
    assert_eq!(report(&out), expected);
}

// 15. A Rust action that returns garbage: malformed terms through an import (raw bindings),
// failure reasons of megabytes.

#[test]
fn a_malformed_term_from_an_action_is_a_fault() {
    let out = run_with("hostile-bad-term", "malformed-term.json", &[]);
    assert_eq!(
        fault_on(&out, "hostile_bad_term", "malformed term", 2, 2),
        "strategy `hostile_bad_term` sent a malformed term: term ends early: a compound or list \
         node announces more children than follow in action send_malformed"
    );
    assert_eq!(report(&out), ["warm_up", "send_malformed"]);
    assert_eq!(beliefs(&out), "");
}

#[test]
fn a_non_ground_belief_from_an_action_is_a_fault() {
    let out = run_with("hostile-bad-term", "unground-term.json", &[]);
    assert_eq!(
        fault_on(&out, "hostile_bad_term", "unground term", 2, 2),
        "strategy `hostile_bad_term` tried to add `p(_0)`, which is not a ground atomic formula \
         in action send_unground"
    );
    assert_eq!(report(&out), ["warm_up", "send_unground"]);
    assert_eq!(beliefs(&out), "");
}

#[test]
fn huge_failure_reasons_do_not_escape_the_log_budget() {
    let out = run("hostile-huge-reason", &["log=65536"]);
    assert!(out.stdout.len() < 1 << 20, "{} bytes of report", out.stdout.len());
    assert_eq!(out.actions().first(), Some(&"spawn"));
}

#[test]
fn patterns_from_a_guest_cannot_size_or_grow_the_host() {
    // A variable numbered 4294967295 would make the bindings 100 GB; 10,000 fresh names
    // would grow the name table. Both are answered with nothing, and the run ends normally.
    let out = run_with("hostile-bad-term", "huge-var.json", &[]);
    assert_eq!(out.code, 0, "{}{}", out.stdout, out.stderr);
    assert_eq!(out.actions(), ["warm_up", "query_huge_var"]);
}

#[test]
fn host_side_work_counts_against_a_budget() {
    // 10,001 lookups in one call: over a budget of 5,000 units of host work.
    let out = run_with("hostile-bad-term", "huge-var.json", &["host-work-per-call=5000"]);
    assert_eq!(
        fault_on(&out, "hostile_bad_term", "huge variable numbers and unknown names", 2, 2),
        "strategy `hostile_bad_term` exceeded its budget of 5000 units of host work per call \
         (belief-base operations, and a unit for each 64 bytes of the terms it sends) in action \
         query_huge_var"
    );
}

#[test]
fn a_term_over_the_byte_limit_is_refused_in_the_import_at_the_same_place_every_time() {
    // A 16 MiB atom sent 1,000 times: refused at the first, in each of five runs.
    let out = run_with("hostile-bad-term", "big-atom.json", &[]);
    for _ in 1..5 {
        let again = run_with("hostile-bad-term", "big-atom.json", &[]);
        assert_eq!((again.code, &again.stdout), (out.code, &out.stdout));
    }
    assert_eq!(
        fault_on(&out, "hostile_bad_term", "an atom over the byte limit", 2, 2),
        "strategy `hostile_bad_term` sent a term of 16777249 bytes, over the limit of 1048576 \
         in action send_big_atom"
    );
}

#[test]
fn large_terms_sent_again_and_again_cost_host_work() {
    // 200 queries of 512 KiB each: 8,192 units apiece, over the 1,000,000 of a call at the
    // 123rd, in every run.
    let out = run_with("hostile-bad-term", "many-atoms.json", &[]);
    let again = run_with("hostile-bad-term", "many-atoms.json", &[]);
    assert_eq!(out.stdout, again.stdout);
    assert_eq!(
        fault_on(&out, "hostile_bad_term", "many atoms within the byte limit", 2, 2),
        "strategy `hostile_bad_term` exceeded its budget of 1000000 units of host work per call \
         (belief-base operations, and a unit for each 64 bytes of the terms it sends) in action \
         query_many_atoms"
    );
}

// 16-17. Components the host cannot run at all.

#[test]
fn a_component_for_another_wit_version_is_refused() {
    let out = run("hostile-wrong-version", &[]);
    assert_eq!(
        refused(&out),
        "hostile_wrong_version targets a different world than profeta:strategy@0.3.0: component \
         imports instance `profeta:strategy/log@0.1.0`, but a matching implementation was not \
         found in the linker: instance export `write` has the wrong type: function \
         implementation is missing"
    );
}

#[test]
fn a_core_module_is_refused() {
    let dir = std::env::temp_dir().join(format!("profeta-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let module = dir.join("core.wasm");
    std::fs::write(&module, b"\0asm\x01\0\0\0").unwrap(); // an empty, valid core module
    let nothing = hostile_scenario("nothing.json");
    let out = profeta(&["run", module.to_str().unwrap(), "--scenario", &nothing]);
    assert_eq!(
        refused(&out),
        format!(
            "{} is a core WebAssembly module, not a component: build the strategy for \
             wasm32-wasip2",
            module.display()
        )
    );
}

// 18. Many cheap calls in one cycle.

#[test]
fn many_cheap_guard_calls_exhaust_the_fuel_per_cycle() {
    let out =
        run_twice("hostile-cycle-fuel", &["fuel-per-call=10000000", "fuel-per-cycle=15000000"]);
    assert_eq!(
        fault(&out, "hostile_cycle_fuel", 0, 1),
        "strategy `hostile_cycle_fuel` ran out of fuel: its budget of 15000000 per reasoning \
         cycle in guard picky"
    );
    assert!(report(&out).is_empty(), "{}", out.stdout);
    assert_eq!(beliefs(&out), numbered("n", 2000));
}

// 19. An intention flood.

#[test]
fn an_intention_flood_hits_the_intentions_quota() {
    let out = run("hostile-intention-flood", &["intentions=20"]);
    // Refused when the 21st would start, in cycle 25.
    let stopped = fault(&out, "hostile_intention_flood", 24, 25);
    let expected =
        "strategy `hostile_intention_flood` exceeded its limit of 20 live intentions (21";
    assert!(stopped.starts_with(expected), "{stopped}");
    // One new intention per cycle, one step per cycle, round robin: they pile up.
    let work = [0, 0, 1, 0, 2, 1, 3, 4, 2, 5, 1, 6, 3, 7, 4, 8, 2, 9, 5, 10, 11, 6, 12];
    let mut expected = vec!["spawn".to_string()];
    expected.extend(work.iter().map(|k| format!("work({k})")));
    assert_eq!(report(&out), expected);
    assert_eq!(beliefs(&out), numbered("job", 100));
}

#[test]
fn an_intention_flood_names_the_plan_that_starts_them() {
    let out = run("hostile-intention-flood", &["intentions=20"]);
    let stopped = fault(&out, "hostile_intention_flood", 24, 25);
    assert!(stopped.contains("started by `+job(K) <- work(K); work(K); work(K).`"), "{stopped}");
}

// 20. Blocking in a host call: no wasm runs, so neither fuel nor the epoch deadline could
// reach it; the host refuses timers outright.

#[test]
fn a_sleeping_action_is_refused_at_once() {
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = sender.send(run("hostile-sleep", &["wall-clock-ms=200"]));
    });
    let out = receiver
        .recv_timeout(Duration::from_secs(5))
        .expect("a 30 s sleep in a Rust action still blocks the run after 5 s");
    assert_eq!(
        fault(&out, "hostile_sleep", 2, 2),
        "strategy `hostile_sleep` tried to sleep or wait on a timer (strategies run in match time \
         and must not block) in action nap"
    );
    assert_eq!(report(&out), ["warm_up", "nap"]);
}

// The host survives: one runtime, several faulting guests, then a healthy one.

/// Loads `package` in `runtime` and runs it on `scenario_path` to its end.
fn run_in(runtime: &Runtime, package: &str, scenario_path: &Path) -> run::Report {
    run_file_in(runtime, &component(package), scenario_path)
}

/// [`run_in`] for the component at `wasm`.
fn run_file_in(runtime: &Runtime, wasm: &Path, scenario_path: &Path) -> run::Report {
    let mut guest = runtime.load_file(wasm).expect("loads");
    let quotas = runtime.limits().quotas.clone();
    let mut agent = Agent::with_quotas(guest.name(), guest.program(), quotas).expect("valid");
    let file = ScenarioFile::read(scenario_path).expect("scenario reads");
    let shown = scenario_path.display().to_string();
    let scenario = file.compile(&shown, &mut agent.knowledge).expect("scenario compiles");
    run::run(&mut agent, &mut guest, &scenario, &Options::default())
}

#[test]
fn one_runtime_survives_faulting_guests_and_runs_the_next_strategy() {
    let limits = Limits {
        fuel_per_call: 50_000_000,
        fuel_per_cycle: 100_000_000,
        memory_bytes: 8 << 20,
        stack_bytes: 64 << 10,
        quotas: Quotas { work_per_cycle: 1_000_000, ..Quotas::default() },
        ..Limits::default()
    };
    let runtime = Runtime::new(limits).expect("runtime");
    let nothing = root().join("strategies/hostile/scenarios/nothing.json");
    let faults = [
        ("hostile-spin", "ran out of fuel: its budget of 50000000 per call in guard forever"),
        ("hostile-memory", "exceeded its memory limit of 8388608 bytes in action hoard"),
        ("hostile-recursion", "overflowed its stack of 65536 bytes in guard deep"),
        ("hostile-panic", "trapped (a panic or abort) in action explode"),
    ];
    for (package, cause) in faults {
        let report = run_in(&runtime, package, &nothing);
        let End::Fault(fault) = &report.end else {
            panic!("{package} ended {:?}", report.end);
        };
        let name = package.replace('-', "_");
        assert!(fault.starts_with(&format!("strategy `{name}` {cause}")), "{fault}");
    }
    let same = root().join("strategies/hostile/scenarios/search-same.json");
    let report = run_file_in(&runtime, &search_component("search"), &same);
    let End::Fault(fault) = &report.end else { panic!("search ended {:?}", report.end) };
    let cause = "exceeded its limit of 1000000 units of work in one cycle";
    assert!(fault.starts_with(&format!("strategy `search` {cause}")), "{fault}");
    let corn = root().join("strategies/figure6/scenarios/c0-only-white.json");
    let report = run_in(&runtime, "figure6", &corn);
    assert_eq!(report.end, End::Idle);
    assert_eq!(report.actions(), profeta_tests::CORN_C0_ONLY_WHITE);
}

// 21. Work inside the engine: searches and terms that grow without bound in one reasoning
// cycle, with no wasm code running (`strategies/hostile/search`). Each is run twice: the
// engine's quotas count work, not time, so the fault comes at the same place in every run.

/// `profeta run` of the hostile search component on scenario `search-SCENARIO.json`.
fn run_search(scenario: &str, limits: &[&str]) -> Outcome {
    let wasm = search_component("search");
    let scenario = hostile_scenario(&format!("search-{scenario}.json"));
    let mut args = vec!["run", wasm.to_str().unwrap(), "--scenario", &scenario];
    limits.iter().for_each(|l| args.extend(["--limit", l]));
    profeta(&args)
}

/// [`run_search`] twice, on the scenario that posts `goal`; the fault.
fn search(goal: &str, limits: &[&str], cycles: u64) -> String {
    let out = run_search(goal, limits);
    let again = run_search(goal, limits);
    assert_eq!(out.stdout, again.stdout, "the same run twice");
    fault_on(&out, "search", &format!("search: {goal}"), 0, cycles).to_string()
}

#[test]
fn a_term_of_shared_parts_is_refused_as_it_is_built() {
    // `X18 = f(X17, X17)` builds the first term of more than 160,000 nodes (16 times
    // `term-nodes`): 2^18 - 1.
    let stopped = search("shared", &[], 17);
    let expected = "strategy `search` exceeded its limit of 160000 nodes in a term \
                    built to print, compare or match (262143 in a step of `+!shared <- X1 = \
                    f(X0,X0); X2 = f(X1,X1);";
    assert!(stopped.starts_with(expected), "{stopped}");
}

#[test]
fn unifying_terms_of_shared_parts_runs_out_of_work() {
    assert_eq!(
        search("same", &["work-per-cycle=1000000"], 1),
        "strategy `search` exceeded its limit of 1000000 units of work in one cycle \
         (1000003 in the context of `+!same : d(60,X) & d(60,Y) & same(X,Y) <- .print(same).`)"
    );
}

#[test]
fn a_search_over_every_combination_runs_out_of_matches() {
    let stopped = search("cross", &["matches-per-cycle=100000"], 1);
    let expected = "strategy `search` exceeded its limit of 100000 beliefs tried in \
                    contexts in one cycle (100001 in the context of `+!cross : b(A) & b(B)";
    assert!(stopped.starts_with(expected), "{stopped}");
}

#[test]
fn a_rule_that_calls_itself_forever_hits_the_rule_depth() {
    assert_eq!(
        search("descend", &["rule-depth=1000"], 1),
        "strategy `search` exceeded its limit of 1000 rule calls nested (1001 in the \
         context of `+!descend : down(0) <- .print(never).`)"
    );
}

#[test]
fn a_rule_of_twelve_literals_runs_999_deep_and_faults_a_million_deep() {
    let out = run_search("deep-999", &[]);
    assert_eq!(out.code, 0, "{}", out.stdout);
    assert_eq!(out.stdout.lines().next(), Some("deep(999)"));
    assert_eq!(
        search("deep", &[], 1),
        "strategy `search` exceeded its limit of 10000 rule calls nested (10001 in the context \
         of `+!deep(N) : r(N) <- .print(deep(N)).`)"
    );
}

#[test]
fn a_goal_that_wraps_its_argument_hits_the_term_depth() {
    assert_eq!(
        search("nest", &["term-depth=20"], 19),
        "strategy `search` exceeded its limit of 20 levels of nesting in one term (21 \
         in `+!nest(T) <- !nest(s(T)).`)"
    );
}

#[test]
fn doubling_a_list_and_a_string_hits_the_term_size() {
    let place = "in an internal action of `+!double(L,S) <- .concat(L,L,L2); .concat(S,S,S2); \
                 !double(L2,S2).`";
    assert_eq!(
        search("double", &[], 40),
        format!(
            "strategy `search` exceeded its limit of 10000 nodes in one term (16385 \
             {place})"
        )
    );
    assert_eq!(
        search("double", &["term-nodes=1000000"], 46),
        format!(
            "strategy `search` exceeded its limit of 1048576 bytes in one term (1048592 \
             {place})"
        )
    );
}

/// `.nano_time` answers run time in every command, never the host's clock (a strategy could
/// branch on it); only `profeta run --wall-clock` reads the real clock.
#[test]
fn the_wall_clock_never_reaches_a_strategy() {
    let dir = scratch("clock");
    let program = dir.join("clock.asl");
    std::fs::write(
        &program,
        "!t.\n+!t <- .nano_time(A); .wait(250); .nano_time(B); .print(A, \" \", B).\n",
    )
    .unwrap();
    let program = program.to_str().unwrap();
    // Alone, time passes only in the wait; with a scenario, 10 ms a cycle as well.
    let alone = profeta(&["run", program]);
    assert_eq!((alone.code, alone.stdout.as_str()), (0, "0 250000000\n"), "{}", alone.stderr);
    let nothing = hostile_scenario("nothing.json");
    let scripted = profeta(&["run", program, "--scenario", &nothing]);
    assert_eq!(scripted.code, 0, "{}", scripted.stderr);
    let printed = scripted.stdout.lines().next().unwrap_or_default();
    let [a, b] = [0, 1].map(|i| printed.split(' ').nth(i).and_then(|n| n.parse::<i64>().ok()));
    let (a, b) = (a.expect("A"), b.expect("B"));
    assert!(a % 10_000_000 == 0 && b % 10_000_000 == 0 && b - a >= 250_000_000, "{printed}");
    assert_eq!(profeta(&["run", program, "--scenario", &nothing]).stdout, scripted.stdout);
    // Asked for, the wall clock: the wait is skipped at once, so far less than 250 ms passes.
    let timed = profeta(&["run", "--wall-clock", program]);
    assert_eq!(timed.code, 0, "{}", timed.stderr);
    assert_ne!(timed.stdout, alone.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Control characters, line separators and bidi overrides that a strategy or a scenario puts
/// in an action, a belief, a print or a name are shown escaped: a report cannot be spoofed
/// with a fake line, and nothing reaches the terminal that moves the cursor or retitles it.
#[test]
fn text_from_a_strategy_cannot_spoof_the_report() {
    let dir = scratch("spoof");
    let program = dir.join("spoof.asl");
    let text = "!go.\n+!go <- +note(\"a\rb\x1b[2J\"); .print(\"p\u{2028}-- fake\u{202e}\"); \
                act(\"q\x1b]0;title\x07\", 'z\u{85}').\n";
    std::fs::write(&program, text).unwrap();
    let scenario = dir.join("s.json");
    std::fs::write(&scenario, "{\"name\": \"s\\r-- idle\\u001b[31m\"}").unwrap();
    let (program, scenario) = (program.to_str().unwrap(), scenario.to_str().unwrap());
    let out = profeta(&["run", program, "--scenario", scenario]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(
        out.stdout,
        "p\\u{2028}-- fake\\u{202e}\n\
         act(\"q\\u{1b}]0;title\\u{7}\",'z\\u{85}')\n\
         -- spoof on s\\r-- idle\\u{1b}[31m: 1 action(s) in 3 cycle(s), idle\n\
         -- beliefs: note(\"a\\rb\\u{1b}[2J\")\n"
    );
    for args in [vec!["run", program], vec!["plans", program], vec!["check", program]] {
        let out = profeta(&args);
        let raw = |s: &str| s.chars().any(|c| c != '\n' && profeta_host::terminal::is_unsafe(c));
        assert!(!raw(&out.stdout) && !raw(&out.stderr), "{args:?}: {:?}", out.stdout);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Cycles in which nothing can happen are skipped, not run one by one: a scenario whose
/// next perception is 10^15 cycles away, with no cycle limit, ends at once, and reports the
/// cycles it went through as if each had run.
#[test]
fn a_far_off_perception_is_reached_at_once() {
    let dir = scratch("far");
    let far = dir.join("far.json");
    let json = r#"{"name": "far", "max_cycles": 18446744073709551615, "perceptions": [
        {"cycle": 3, "add": ["object_seen(ball, 1, 1)"]},
        {"cycle": 1000000000000000, "add": ["object_seen(cylinder, 2, 2)"]}]}"#;
    std::fs::write(&far, json).unwrap();
    let arms = component("arms");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", arms.to_str().unwrap(), "--scenario", far.to_str().unwrap()];
        args.extend(extra);
        profeta(&args)
    };
    let out = run(&[]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let summary = out.stdout.lines().rev().nth(1).unwrap_or_default().to_string();
    // As many cycles as stepping through them gives (1,007 with the second sighting at 1,000).
    assert_eq!(summary, "-- arms on far: 8 action(s) in 1000000000000007 cycle(s), idle");
    assert_eq!(
        out.actions()[5..],
        ["orientate_towards(2,2)", "go_to(2,2)", "activate_arm(cylinder)"]
    );
    // A cycle limit between the two: reached, and counted whole.
    let out = run(&["--max-cycles", "5000000"]);
    assert!(out.stdout.contains(" in 5000000 cycle(s), cycle limit reached"), "{}", out.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run's report keeps at most `record-bytes` of lines: a strategy that prints or acts past
/// it faults there, and the report up to it is kept (`profeta run`, and `serve` alike).
#[test]
fn a_report_over_its_byte_budget_faults() {
    let dir = scratch("report");
    let program = dir.join("chatty.asl");
    let text = "!talk(0).\n+!talk(N) <- .print(N, \" is a line of text\"); act(N); !talk(N + 1).\n";
    std::fs::write(&program, text).unwrap();
    let program = program.to_str().unwrap();
    let nothing = hostile_scenario("nothing.json");
    let out = profeta(&["run", program, "--scenario", &nothing, "--limit", "record-bytes=1000"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    let lines: Vec<&str> = out.stdout.lines().collect();
    // Each print costs 32 + 18 or 19 bytes, each action 32 + 6 or 7: 11 rounds fit in 1,000.
    assert_eq!(lines[..4], ["0 is a line of text", "act(0)", "1 is a line of text", "act(1)"]);
    assert_eq!(lines[lines.len() - 4..lines.len() - 2], ["10 is a line of text", "act(10)"]);
    assert!(
        lines[lines.len() - 2].ends_with(
            "stopped: strategy `chatty` exceeded its limit of 1000 bytes of report (`--limit \
             record-bytes`)"
        ),
        "{}",
        out.stdout
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A compile bomb (small, but slow and hungry to compile) is compiled in a worker process
/// under CPU-time and memory limits: past one, a clear error naming the component and the
/// limit, and the host goes on (exit code 2, as for any component that does not load).
#[test]
fn a_compile_bomb_stops_at_its_limits() {
    let dir = scratch("bomb");
    let bomb = dir.join("bomb.wasm");
    std::fs::write(&bomb, profeta_tests::compile_bomb(100, 100)).unwrap();
    let (bomb, nothing) = (bomb.to_str().unwrap(), hostile_scenario("nothing.json"));
    let cases = [
        ("compile-seconds=1", "it used more than its 1 s of CPU time (`--limit compile-seconds`)"),
        (
            "compile-memory=150000000",
            "it needed more than its 150000000 bytes of memory (`--limit compile-memory`)",
        ),
    ];
    for (limit, what) in cases {
        let out = profeta(&["run", bomb, "--scenario", &nothing, "--limit", limit]);
        assert_eq!(
            (out.code, out.stderr.as_str()),
            (2, format!("profeta: error: compiling bomb stopped: {what}\n").as_str())
        );
    }
    // The same host process goes on to compile and run a strategy.
    let out = run("idle", &[]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let _ = std::fs::remove_dir_all(&dir);
}
