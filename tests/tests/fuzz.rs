//! Every fuzz target (`profeta_tests::fuzz`) for a short run from a fixed seed, and every input
//! that once made one fail (`tests/fuzz/regressions/TARGET/*`) fed to it again. The long runs
//! are `profeta-fuzz TARGET --minutes 10` (docs/sandbox.md records them).

use profeta_tests::fuzz::{TARGETS, run, run_one, target};
use profeta_tests::root;

/// Inputs per target in CI: the seeds, then mutations (`serve` starts a runtime each time).
fn iterations(name: &str) -> u64 {
    match name {
        "serve" => 40,
        "cache" => 150,
        _ => 2000,
    }
}

#[test]
fn every_decoder_survives_a_short_fuzz_run() {
    for name in TARGETS {
        let (done, failures) = run(name, 20261222, iterations(name), None, |_| false).unwrap();
        assert_eq!(done, iterations(name));
        let shown: Vec<String> = (failures.iter())
            .map(|f| {
                format!(
                    "{name} input {}: {} ({:?})",
                    f.iteration,
                    f.message,
                    String::from_utf8_lossy(&f.input)
                )
            })
            .collect();
        assert!(failures.is_empty(), "{}", shown.join("\n"));
    }
}

#[test]
fn inputs_that_once_failed_are_handled() {
    let dir = root().join("tests/fuzz/regressions");
    for name in TARGETS {
        let (_, check) = target(name).unwrap();
        let Ok(entries) = std::fs::read_dir(dir.join(name)) else { continue };
        let mut paths: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        paths.sort();
        for path in paths {
            let input = std::fs::read(&path).unwrap();
            assert_eq!(run_one(check, &input), Ok(()), "{}", path.display());
        }
    }
}
