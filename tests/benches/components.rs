//! The six reference programs through the sandbox: each built into a strategy component
//! (`strategies/bench-programs`), loaded by the host and run with no world, as `profeta run
//! PROGRAM.wasm` does; next to the same program on the engine alone (`profeta-bench`), measured
//! in the same run. The programs have no Rust code, so nothing crosses the wasm boundary while
//! they reason: the ratio shows what the host around the engine costs.
//!
//! `cargo bench -p profeta-tests --bench components`
//!
//! Timing uses the wall clock: this measures the host, it decides nothing a robot does.

use profeta_bench::{ALL, Run, run_engine};
use profeta_host::run::{self, Line, Options};
use profeta_host::sandbox::{Limits, Runtime};
use profeta_host::scenario::ScenarioFile;
use profeta_tests::bench_component;

/// Runs per program and engine; the median is shown.
const RUNS: usize = 3;

fn main() {
    let runtime = Runtime::new(Limits::default()).expect("runtime");
    let alone = ScenarioFile {
        max_cycles: Some(u64::MAX / 2),
        ms_per_cycle: Some(0),
        ..ScenarioFile::default()
    };
    println!(
        "{:<11} {:>10} {:>16} {:>18} {:>16} {:>7}",
        "program", "work", "unit", "component ops/s", "engine ops/s", "ratio"
    );
    // The reference programs: the ones `strategies/bench-programs` builds into components.
    for bench in ALL.iter().filter(|b| b.reference) {
        let size = bench.default_size;
        let (name, compiled) =
            runtime.compile_file(&bench_component(bench.name)).expect("compiles");
        let through = median(|| {
            let mut guest = runtime.instantiate(&name, &compiled).expect("instantiates");
            let quotas = runtime.limits().quotas.clone();
            let (mut agent, scenario) =
                run::prepare(&guest, &alone, "none", quotas).expect("prepares");
            let options = Options { wall_clock: true, ..Options::default() };
            let report = run::run(&mut agent, &mut guest, &scenario, &options);
            let printed = (report.lines.into_iter())
                .filter_map(|l| if let Line::Print(p) = l { Some(p) } else { None })
                .collect();
            let run = Run::from_printed(printed, report.cycles);
            assert_eq!(run.done(), Some(bench.expected_done(size).as_str()), "{}", bench.name);
            run.elapsed_ns.expect("prints elapsed_ns")
        });
        let engine = median(|| {
            let run = run_engine(&bench.source(size), u64::MAX).expect("runs");
            assert_eq!(run.done(), Some(bench.expected_done(size).as_str()), "{}", bench.name);
            run.elapsed_ns.expect("prints elapsed_ns")
        });
        let work = bench.work(size) as f64;
        let (rate, base) = (work / (through as f64 / 1e9), work / (engine as f64 / 1e9));
        println!(
            "{:<11} {work:>10} {:>16} {rate:>18.0} {base:>16.0} {:>6.2}x",
            bench.name,
            bench.unit,
            rate / base
        );
    }
}

/// The median of [`RUNS`] measurements.
fn median(mut measure: impl FnMut() -> u64) -> u64 {
    let mut runs: Vec<u64> = (0..RUNS).map(|_| measure()).collect();
    runs.sort_unstable();
    runs[RUNS / 2]
}
