//! Runs one fuzz target of `profeta_tests::fuzz` for a while and reports what it found.
//!
//! `profeta-fuzz TARGET [--minutes M] [--seed S] [--out DIR]`, or `profeta-fuzz --list`.
//! Each input is written to DIR/TARGET.current before it is tried, so an input that aborts
//! the process is kept; each failing input is written to DIR/TARGET-SEED-ITERATION.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use profeta_tests::fuzz;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || args.iter().any(|a| a == "--help" || a == "-h") {
        println!("usage: profeta-fuzz TARGET [--minutes M] [--seed S] [--out DIR]");
        println!("       profeta-fuzz --list");
        println!("targets: {}", fuzz::TARGETS.join(", "));
        return;
    }
    if args[0] == "--list" {
        fuzz::TARGETS.iter().for_each(|t| println!("{t}"));
        return;
    }
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1));
    let minutes: f64 = value("--minutes").map_or(Ok(1.0), |m| m.parse()).unwrap_or_else(|_| {
        eprintln!("profeta-fuzz: --minutes takes a number");
        std::process::exit(2)
    });
    let seed: u64 = value("--seed").map_or(Ok(1), |s| s.parse()).unwrap_or_else(|_| {
        eprintln!("profeta-fuzz: --seed takes a whole number");
        std::process::exit(2)
    });
    let out = PathBuf::from(value("--out").map_or("target/fuzz", String::as_str));
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("profeta-fuzz: {}: {e}", out.display());
        std::process::exit(2);
    }
    let name = &args[0];
    let current = out.join(format!("{name}.current"));
    let (started, limit) = (Instant::now(), Duration::from_secs_f64(minutes * 60.0));
    let mut last_report = Instant::now();
    let until = |done: u64| {
        if last_report.elapsed() > Duration::from_secs(30) {
            eprintln!("{name}: {done} inputs, {:.0} s", started.elapsed().as_secs_f64());
            last_report = Instant::now();
        }
        started.elapsed() > limit
    };
    let (done, failures) = match fuzz::run(name, seed, u64::MAX, Some(&current), until) {
        Ok(found) => found,
        Err(e) => {
            eprintln!("profeta-fuzz: {e} (targets: {})", fuzz::TARGETS.join(", "));
            std::process::exit(2);
        }
    };
    let _ = std::fs::remove_file(&current);
    let secs = started.elapsed().as_secs_f64();
    println!("{name}: seed {seed}, {done} inputs in {secs:.0} s, {} failure(s)", failures.len());
    for failure in &failures {
        let path = out.join(format!("{name}-{seed}-{}", failure.iteration));
        let _ = std::fs::write(&path, &failure.input);
        println!("  input {} ({}): {}", failure.iteration, path.display(), failure.message);
    }
    std::process::exit(i32::from(!failures.is_empty()));
}
