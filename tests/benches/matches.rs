//! How many times faster than real time a full 90 s match runs, next to the simulated table
//! alone (the same 9000 physics steps, no strategies) measured in the same run.
//! `cargo bench -p profeta-tests --bench matches`; set `PROFETA_BENCH_PAIR=blue,yellow` to
//! pick the strategy packages (default `corn2010,tomato2010`).
//!
//! Timing uses the wall clock: this measures the host, it decides nothing a robot does.

use std::time::{Duration, Instant};

use profeta_host::arena::{self, Contender, Settings};
use profeta_host::sandbox::{Limits, Runtime};
use profeta_sim::{FieldConfig, MATCH_MS, MATCH_STEPS, Table};
use profeta_tests::component;

/// The best of `runs` timings of `f` (the least disturbed by the other work on the machine).
fn best(runs: usize, mut f: impl FnMut()) -> Duration {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .min()
        .expect("at least one run")
}

fn main() {
    let pair = std::env::var("PROFETA_BENCH_PAIR").unwrap_or("corn2010,tomato2010".into());
    let (blue, yellow) = pair.split_once(',').expect("PROFETA_BENCH_PAIR=blue,yellow");
    let runtime = Runtime::new(Limits::default()).expect("runtime");
    let load = |package: &str| {
        let guest = runtime.load_file(&component(package)).expect("the strategy loads");
        Contender::new(guest, Limits::default().quotas).expect("a robot strategy")
    };
    let config: FieldConfig = "4:2".parse().unwrap();

    let table = best(3, || {
        let mut table = Table::new(config);
        for _ in 0..MATCH_STEPS {
            table.step();
        }
    });
    // Loading (compiling the components) is not part of a match: it happens once per host.
    let mut pairs: Vec<_> = (0..3).map(|_| (load(blue), load(yellow))).collect();
    let mut score = Default::default();
    let full = best(3, || {
        let (b, y) = pairs.last_mut().expect("a fresh pair");
        let outcomes = arena::play(b, y, &Settings::new(config)).expect("plays");
        score = outcomes.scores;
        pairs.pop();
    });
    let mut pairs: Vec<_> = (0..3).map(|_| (load(blue), load(yellow))).collect();
    let bare = best(3, || {
        let (b, y) = pairs.last_mut().expect("a fresh pair");
        let settings = Settings { replay: false, ..Settings::new(config) };
        let outcomes = arena::play(b, y, &settings).expect("plays");
        assert_eq!(outcomes.scores, score, "the same match, with or without its replay");
        pairs.pop();
    });
    let real = Duration::from_millis(u64::from(MATCH_MS));
    let faster = |d: Duration| real.as_secs_f64() / d.as_secs_f64();

    println!(
        "full 90 s match, config {config}, {blue} (blue) vs {yellow} (yellow), best of 3 (loading not included)"
    );
    println!("score: blue {} g, yellow {} g\n", score.blue, score.yellow);
    println!("| what | time | x real time | vs table alone |");
    println!("|---|---:|---:|---:|");
    let row = |what: &str, d: Duration| {
        let ms = d.as_secs_f64() * 1e3;
        let ratio = d.as_secs_f64() / table.as_secs_f64();
        println!("| {what} | {ms:.1} ms | {:.1} | {ratio:.2} |", faster(d));
    };
    row("table alone (physics, no strategies)", table);
    row("match: two strategies, replay recorded", full);
    row("match: two strategies, no replay (as a tournament plays)", bare);
}
