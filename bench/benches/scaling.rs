//! How the engine's costs grow: time per event as the plan library grows (distinct triggers,
//! and one functor), time per lookup with a bound first argument as the belief base grows,
//! and memory on a long tail-recursive goal. Each series is printed as a table whose ratio
//! column compares a row with the series' first row, measured in the same run.
//!
//! `cargo bench -p profeta-bench --bench scaling`
//!
//! `scaling --one SERIES SIZE LOOPS` runs one point of a series once and prints its `done`
//! line (SERIES: distinct, functor, same, any): what `bench/instructions.sh --scaling` counts
//! instructions of, at two loop counts, for figures that do not drift with the machine.

use profeta_bench::counting::{self, Counting};
use profeta_bench::run_engine;

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Events (or lookups) each measured loop runs.
const LOOPS: u64 = 200_000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    if let [flag, rest @ ..] = &args[..]
        && flag == "--one"
    {
        return one(rest);
    }
    plan_library("distinct triggers", distinct_triggers);
    plan_library("one functor", one_functor);
    belief_base();
    tail_recursion();
}

/// `--one SERIES SIZE LOOPS`: one point of a series, run once.
fn one(args: &[String]) {
    let usage = "usage: scaling --one distinct|functor|same|any SIZE LOOPS";
    let [series, size, loops] = args else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let (Ok(n), Ok(loops)) = (size.parse::<u64>(), loops.parse::<u64>()) else {
        eprintln!("{usage} (SIZE and LOOPS are numbers)");
        std::process::exit(2);
    };
    let program = match series.as_str() {
        "distinct" if n > LOOP_PLANS => distinct_triggers_looping(n, loops),
        "functor" if n > LOOP_PLANS => one_functor_looping(n, loops),
        "same" => lookups(n, "7", loops),
        "any" => lookups(n, &format!("C mod {n}"), loops),
        "distinct" | "functor" => {
            eprintln!("{usage} (a plan library has more than {LOOP_PLANS} plans)");
            std::process::exit(2);
        }
        other => {
            eprintln!("{usage} (no series `{other}`)");
            std::process::exit(2);
        }
    };
    let run = run_engine(&program, u64::MAX).expect("the program runs");
    println!("{}", run.done().unwrap_or("no done line"));
}

/// Time per event with `n` plans in the library.
fn plan_library(what: &str, program: fn(u64) -> String) {
    println!("\nPlan library, {what}: time per event");
    println!("{:>8} {:>12} {:>10}", "plans", "ns/event", "vs 10");
    let sizes = [10, 100, 1_000, 10_000];
    let times = series(&sizes, program);
    for (n, ns) in sizes.iter().zip(&times) {
        println!("{n:>8} {ns:>12.1} {:>9.2}x", ns / times[0]);
    }
}

/// The loop's own plans.
const LOOP_PLANS: u64 = 3;

/// `n` plans in all: the loop's and plans `+!g_i`, the loop posting `!g_0` (one of them).
fn distinct_triggers(n: u64) -> String {
    distinct_triggers_looping(n, LOOPS)
}

/// [`distinct_triggers`], the loop run `loops` times.
fn distinct_triggers_looping(n: u64, loops: u64) -> String {
    let plans: String = (0..n - LOOP_PLANS).map(|i| format!("+!g_{i} <- true.\n")).collect();
    looping("!g_0", &plans, loops)
}

/// `n` plans in all: the loop's and plans `+!h(i)`, the loop posting the last of them, the
/// worst case for a scan.
fn one_functor(n: u64) -> String {
    one_functor_looping(n, LOOPS)
}

/// [`one_functor`], the loop run `loops` times.
fn one_functor_looping(n: u64, loops: u64) -> String {
    let plans: String = (0..n - LOOP_PLANS).map(|i| format!("+!h({i}) <- true.\n")).collect();
    looping(&format!("!h({})", n - LOOP_PLANS - 1), &plans, loops)
}

/// A program that runs `step` `loops` times and prints `elapsed_ns` for the loop.
fn looping(step: &str, rest: &str, loops: u64) -> String {
    format!(
        "!start.\n+!start <- .nano_time(T0); +t0(T0); !loop(0).\n\
         +!loop(I) : I < {loops} <- {step}; !loop(I+1).\n\
         +!loop(I) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1-T0)); .print(done(I)); .stopMAS.\n\
         {rest}"
    )
}

/// Time per lookup `fact(K, V)` with K bound, as the belief base holds 10 to 100,000 facts:
/// the same fact every time, and a different one every time (`C mod N`, so the lookups walk
/// the whole base and, past the caches' size, each one waits on memory).
fn belief_base() {
    println!("\nBelief base, lookup with a bound first argument: time per loop iteration");
    println!(
        "{:>8} {:>14} {:>8} {:>14} {:>8}",
        "facts", "same fact (ns)", "vs 10", "any fact (ns)", "vs 10"
    );
    let sizes = [10, 100, 1_000, 10_000, 100_000];
    let same = series(&sizes, |n| lookups(n, "7", LOOPS));
    let any = series(&sizes, |n| lookups(n, &format!("C mod {n}"), LOOPS));
    for (i, n) in sizes.iter().enumerate() {
        let (s, a) = (same[i], any[i]);
        println!("{n:>8} {s:>14.1} {:>7.2}x {a:>14.1} {:>7.2}x", s / same[0], a / any[0]);
    }
}

/// A program that makes `n` facts, then looks one up `loops` times by first argument `key`.
fn lookups(n: u64, key: &str, loops: u64) -> String {
    format!(
        "!start.\n+!start <- !mk(0); .nano_time(T0); +t0(T0); !q(0).\n\
         +!mk(K) : K < {n} <- +fact(K, K*3); !mk(K+1).\n+!mk(K).\n\
         +!q(C) : C < {loops} & fact({key}, V) <- !q(C+1).\n\
         +!q(C) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1-T0)); .print(done(C)); .stopMAS.\n"
    )
}

/// Bytes held at the peak of a tail-recursive goal run for 100,000 to 10,000,000 steps.
fn tail_recursion() {
    println!("\nTail-recursive goal: memory");
    println!("{:>11} {:>14} {:>10}", "steps", "peak bytes", "vs 100k");
    let mut first = None;
    for n in [100_000u64, 1_000_000, 10_000_000] {
        let program = format!(
            "!count(0).\n+!count(I) : I < {n} <- !count(I+1).\n+!count(I) <- .print(done(I)).\n"
        );
        let before = counting::reset_peak();
        let run = run_engine(&program, u64::MAX).expect("runs");
        assert_eq!(run.done(), Some(format!("done({n})").as_str()));
        let peak = counting::peak() - before;
        let base = *first.get_or_insert(peak);
        println!("{n:>11} {peak:>14} {:>9.2}x", peak as f64 / base as f64);
    }
}

/// Runs.
const RUNS: usize = 5;

/// For each size, nanoseconds per iteration of the measured loop of `program(size)`: the
/// median of [`RUNS`] runs, the sizes taken in turn within each round so that the machine
/// speeding up or slowing down (it is shared) weighs on every size alike.
fn series(sizes: &[u64], program: impl Fn(u64) -> String) -> Vec<f64> {
    let programs: Vec<String> = sizes.iter().map(|&n| program(n)).collect();
    per_loop(&programs[0]); // warm-up
    let mut runs = vec![Vec::new(); sizes.len()];
    for _ in 0..RUNS {
        for (i, p) in programs.iter().enumerate() {
            runs[i].push(per_loop(p));
        }
    }
    runs.into_iter()
        .map(|mut r| {
            r.sort_by(f64::total_cmp);
            r[RUNS / 2]
        })
        .collect()
}

/// Nanoseconds per iteration of `program`'s measured loop of [`LOOPS`] iterations.
fn per_loop(program: &str) -> f64 {
    let run = run_engine(program, u64::MAX).expect("the program runs");
    assert_eq!(run.done(), Some(format!("done({LOOPS})").as_str()), "{program}");
    run.elapsed_ns.expect("prints elapsed_ns") as f64 / LOOPS as f64
}
