//! The reference benchmark programs (bench/programs, copies of ../shared/bench) run once each,
//! at a small size, through `profeta run FILE.asl`: each must print the `done(...)` line a
//! correct run prints. Nothing is timed here (that is `cargo bench`, docs/performance.md).

use profeta_bench::ALL;
use profeta_tests::profeta;

#[test]
fn every_benchmark_program_prints_its_done_line_at_a_small_size() {
    let dir = tempdir();
    for bench in ALL {
        let size = bench.small_size;
        let path = dir.join(format!("{}.asl", bench.name));
        std::fs::write(&path, bench.source(size)).unwrap();
        let run = profeta(&["run", "--wall-clock", path.to_str().unwrap()]);
        assert_eq!(run.code, 0, "{}: {}", bench.name, run.stderr);
        let done: Vec<&str> = run.stdout.lines().filter(|l| l.starts_with("done(")).collect();
        assert_eq!(done.first(), Some(&bench.expected_done(size).as_str()), "{}", bench.name);
        assert!(run.stdout.lines().any(|l| l.starts_with("elapsed_ns(")), "{}", bench.name);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_copies_match_the_reference_programs_when_those_are_there() {
    let shared = profeta_tests::root().join("../shared/bench");
    if !shared.is_dir() {
        return; // A machine without ../shared: the copies are all there is.
    }
    for bench in ALL.iter().filter(|b| b.reference) {
        let original = std::fs::read_to_string(shared.join(format!("{}.asl", bench.name)));
        assert_eq!(original.ok().as_deref(), Some(bench.text), "{} differs", bench.name);
    }
}

#[test]
fn an_asl_file_with_a_syntax_error_is_refused_with_its_place() {
    let dir = tempdir();
    let path = dir.join("broken.asl");
    std::fs::write(&path, "!start.\n+!start <- .print(\"hi\")\n+!other.\n").unwrap();
    let run = profeta(&["run", "--wall-clock", path.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    let shown = format!("{}:3:", path.display());
    assert!(run.stderr.contains(&shown), "names file and line: {}", run.stderr);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_asl_program_runs_against_a_scenario_too() {
    let dir = tempdir();
    let path = dir.join("greeter.asl");
    std::fs::write(&path, "+!go <- wave(1); wave(2).\n").unwrap();
    let scenario = dir.join("go.json");
    std::fs::write(&scenario, r#"{"goals": ["go"]}"#).unwrap();
    let run = profeta(&["run", path.to_str().unwrap(), "--scenario", scenario.to_str().unwrap()]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.actions(), ["wave(1)", "wave(2)"], "{}", run.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "profeta-bench-programs-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
