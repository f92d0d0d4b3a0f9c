//! The engine alone on the benchmark programs: operations per second at the programs' own
//! sizes, each program timed by its own `.nano_time` as in `../shared/bench`. The baseline,
//! measured in the same run, is the same program at a tenth of the size: the ratio shows how
//! flat the cost per operation stays as a run grows. `trace x` is the cost of the detailed
//! trace (what a match records), the same program's time with it on over its time with it off.
//!
//! `cargo bench -p profeta-bench --bench engine [-- NAME... ] [--size N] [--no-trace]`
//!
//! `--no-trace` leaves the traced run out (`bench/instructions.sh` counts the untraced runs).

use profeta_bench::counting::{self, Counting};
use profeta_bench::{ALL, Bench, run_engine_traced};

/// Counts allocations, to show how many a unit of work costs.
#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn main() {
    let (names, size) = profeta_bench::bench_args();
    let with_trace = !std::env::args().any(|a| a == "--no-trace");
    let chosen: Vec<Bench> = ALL
        .iter()
        .copied()
        .filter(|b| names.is_empty() || names.contains(&b.name.to_string()))
        .collect();
    println!(
        "{:<14} {:>11} {:>16} {:>14} {:>16} {:>7} {:>10} {:>8}",
        "program", "work", "unit", "ops/s", "ops/s at 1/10", "ratio", "allocs/op", "trace x"
    );
    for bench in chosen {
        let size = size.unwrap_or(bench.default_size);
        let small = (size / 10).max(1);
        let (base, _) = measure(&bench, small, false);
        let (rate, allocs) = measure(&bench, size, false);
        let trace_cost = if with_trace {
            format!("{:.2}x", rate / measure(&bench, size, true).0)
        } else {
            "-".to_string()
        };
        let work = bench.work(size);
        println!(
            "{:<14} {work:>11} {:>16} {rate:>14.0} {base:>16.0} {:>6.2}x {allocs:>10.1} {trace_cost:>8}",
            bench.name,
            bench.unit,
            rate / base,
        );
    }
}

/// Runs `bench` at `size` (with the detailed trace if `traced`) and returns its operations per
/// second and allocations per operation (the whole run's, setup included), after checking its
/// answer.
fn measure(bench: &Bench, size: u64, traced: bool) -> (f64, f64) {
    let before = counting::allocations();
    let source = bench.source(size);
    let run = run_engine_traced(&source, u64::MAX, traced).expect("the program runs");
    let allocs = (counting::allocations() - before) as f64 / bench.work(size) as f64;
    assert_eq!(run.done(), Some(bench.expected_done(size).as_str()), "{} at {size}", bench.name);
    let ns = run.elapsed_ns.expect("the program prints elapsed_ns") as f64;
    (bench.work(size) as f64 / (ns / 1e9), allocs)
}
