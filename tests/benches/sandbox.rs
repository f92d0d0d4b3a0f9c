//! What loading and swapping strategies cost, and what fuel metering costs, each next to a
//! baseline measured in the same run. `cargo bench -p profeta-tests --bench sandbox`.
//!
//! Timing uses the wall clock: this measures the host, it decides nothing a robot does.

use std::time::{Duration, Instant};

use profeta_engine::Agent;
use profeta_host::run::{self, End, Options};
use profeta_host::sandbox::{Compiler, ComponentCache, Limits, Runtime, Source};
use profeta_host::scenario::ScenarioFile;
use profeta_tests::{component, scenario};

/// The median of `runs` timings of `f`.
fn median(runs: usize, mut f: impl FnMut()) -> Duration {
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    times.sort();
    times[runs / 2]
}

fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

struct Row {
    what: &'static str,
    time: Duration,
    baseline: &'static str,
    base: Duration,
}

fn main() {
    let corn = std::fs::read(component("figure6")).expect("figure6 builds");
    let guards = std::fs::read(component("bench-guards")).expect("bench-guards builds");
    let runtime = Runtime::new(Limits::default()).expect("runtime");
    let dir = std::env::temp_dir().join(format!("profeta-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cache = ComponentCache::open(&dir).expect("cache");

    let compile = median(5, || {
        runtime.compile("figure6", &corn).expect("compiles");
    });
    // What every `profeta` command does: the same compile in a bounded worker process.
    let worker = env!("CARGO_BIN_EXE_profeta-for-tests").into();
    let limits = Limits { compiler: Compiler::Worker(worker), ..Limits::default() };
    let bounded = Runtime::new(limits).expect("runtime");
    let in_worker = median(5, || {
        bounded.compile("figure6", &corn).expect("compiles");
    });
    let (component, source) = runtime.compile_cached(&cache, "figure6", &corn).expect("cached");
    assert_eq!(source, Source::Compiled);
    let from_cache = median(50, || {
        let (_, source) = runtime.compile_cached(&cache, "figure6", &corn).expect("cached");
        assert_eq!(source, Source::Cache);
    });
    let instantiate = median(200, || {
        runtime.instantiate("figure6", &component).expect("instantiates");
    });
    let file = ScenarioFile::read(std::path::Path::new(&scenario("figure6", "c0-only-white.json")))
        .expect("scenario");
    let quotas = runtime.limits().quotas.clone();
    // A swap: the running strategy is dropped, the next one comes from the cache, gets a fresh
    // instance, and its match is ready to start.
    let mut current = Some(runtime.instantiate("figure6", &component).expect("instantiates"));
    let swap = median(200, || {
        drop(current.take());
        let (next, _) = runtime.compile_cached(&cache, "figure6", &corn).expect("cached");
        let guest = runtime.instantiate("figure6", &next).expect("instantiates");
        run::prepare(&guest, &file, "c0", quotas.clone()).expect("prepares");
        current = Some(guest);
    });

    let metered = guard_heavy(&guards, true);
    let unmetered = guard_heavy(&guards, false);

    let rows = [
        Row { what: "first compile (Cranelift)", time: compile, baseline: "-", base: compile },
        Row {
            what: "first compile in a worker process",
            time: in_worker,
            baseline: "first compile",
            base: compile,
        },
        Row {
            what: "load from the disk cache",
            time: from_cache,
            baseline: "first compile",
            base: compile,
        },
        Row {
            what: "instantiate + hand over the program",
            time: instantiate,
            baseline: "first compile",
            base: compile,
        },
        Row {
            what: "swap: drop, cache load, instantiate, prepare",
            time: swap,
            baseline: "first compile",
            base: compile,
        },
        Row {
            what: "guard-heavy run, fuel metered",
            time: metered,
            baseline: "unmetered",
            base: unmetered,
        },
    ];
    println!(
        "component: figure6 ({} bytes); guard-heavy: bench-guards ({} bytes)",
        corn.len(),
        guards.len()
    );
    println!("{:<46} {:>12} {:>16} {:>9}", "operation", "median (us)", "baseline", "ratio");
    for row in rows {
        let ratio = row.time.as_secs_f64() / row.base.as_secs_f64();
        println!(
            "{:<46} {:>12.1} {:>16} {:>8.3}x",
            row.what,
            micros(row.time),
            row.baseline,
            ratio
        );
    }
    println!("{:<46} {:>12.1}", "guard-heavy run, unmetered (baseline)", micros(unmetered));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Median time of a whole `bench-guards` run (20,000 guard calls), with or without fuel.
fn guard_heavy(bytes: &[u8], metered: bool) -> Duration {
    let runtime = Runtime::new(Limits { metered, ..Limits::default() }).expect("runtime");
    let component = runtime.compile("bench-guards", bytes).expect("compiles");
    let file: ScenarioFile = serde_json_free_scenario();
    median(5, || {
        let mut guest = runtime.instantiate("bench-guards", &component).expect("instantiates");
        let quotas = runtime.limits().quotas.clone();
        let (mut agent, scenario): (Agent, _) =
            run::prepare(&guest, &file, "none", quotas).expect("prepares");
        let report = run::run(&mut agent, &mut guest, &scenario, &Options::default());
        assert_eq!(report.end, End::Idle);
        assert_eq!(report.actions(), ["finished(20000)"]);
    })
}

/// An empty scenario: the strategy's own initial goal drives the run.
fn serde_json_free_scenario() -> ScenarioFile {
    ScenarioFile { max_cycles: Some(1_000_000), ..ScenarioFile::default() }
}
