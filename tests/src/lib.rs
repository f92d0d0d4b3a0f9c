//! Helpers for the end-to-end tests: build the strategy components once per test run and run
//! the real `profeta` command line in-process.

pub mod browser;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The strategy packages the tests use, built together in one cargo invocation.
const GUESTS: &[&str] = &[
    "arms",
    "asl-hello",
    "bench-guards",
    "bench-reflex",
    "corn2010",
    "figure6",
    "hostile-action-loop",
    "hostile-bad-action",
    "hostile-bad-term",
    "hostile-bad-variable",
    "hostile-belief-flood",
    "hostile-cycle-fuel",
    "hostile-dangling-node",
    "hostile-event-flood",
    "hostile-huge-reason",
    "hostile-intention-flood",
    "hostile-load-loop",
    "hostile-load-panic",
    "hostile-log-spam",
    "hostile-many-plans",
    "hostile-memory",
    "hostile-panic",
    "hostile-print-spam",
    "hostile-recursion",
    "hostile-recursive-goal",
    "hostile-sleep",
    "hostile-spin",
    "hostile-wrong-version",
    "idle",
    "jason-dsl",
    "probe-clock",
    "probe-crash",
    "probe-rust-drive",
    "probe-wall",
    "tomato2010",
];

/// The workspace root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ is inside the workspace")
}

/// Where guest components are built: a target dir of their own beside the test's, so the
/// nested cargo never waits on the lock of the cargo running the tests.
fn guest_target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    // target/<profile>/deps/<test binary>
    let target = exe.ancestors().nth(3).expect("test binary inside a target dir");
    target.join("guests")
}

/// The path of strategy `package`'s component, building every guest on first use (debug
/// Release profile: small components compile in wasmtime far faster than debug ones).
pub fn component(package: &str) -> PathBuf {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let dir = BUILT.get_or_init(build_guests).as_ref().unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join(format!("{}.wasm", package.replace('-', "_")));
    assert!(path.exists(), "{} was not built", path.display());
    path
}

/// The component of conformance program `name` (`strategies/conformance/asl/NAME.asl`),
/// building them all on first use.
pub fn conformance_component(name: &str) -> PathBuf {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    example_component(&BUILT, "conformance", name)
}

/// The component of reference benchmark program `name` (`bench/programs/NAME.asl`), building
/// them all on first use.
pub fn bench_component(name: &str) -> PathBuf {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    example_component(&BUILT, "bench-programs", name)
}

/// The component of `strategies/hostile/search` example `name` (`search`, `match_same`, ...),
/// building them all on first use.
pub fn search_component(name: &str) -> PathBuf {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    example_component(&BUILT, "hostile-search", name)
}

/// Example `name` of crate `package` (one component per example), building all of them once
/// (`built` remembers where, or why not).
fn example_component(
    built: &OnceLock<Result<PathBuf, String>>,
    package: &str,
    name: &str,
) -> PathBuf {
    let dir = built
        .get_or_init(|| cargo_build(&["-p", package, "--examples"]))
        .as_ref()
        .unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join("examples").join(format!("{name}.wasm"));
    assert!(path.exists(), "{} was not built", path.display());
    path
}

fn build_guests() -> Result<PathBuf, String> {
    let packages: Vec<&str> = GUESTS.iter().flat_map(|p| ["-p", p]).collect();
    cargo_build(&packages)
}

/// Builds guests for wasm32-wasip2 (release) with `args` selecting what.
fn cargo_build(args: &[&str]) -> Result<PathBuf, String> {
    let target_dir = guest_target_dir();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(root()).args([
        "build",
        "--quiet",
        "--release",
        "--target",
        "wasm32-wasip2",
    ]);
    command.arg("--target-dir").arg(&target_dir);
    command.args(args);
    let output = command.output().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let hint = if stderr.contains("wasm32-wasip2") && stderr.contains("target") {
            "\nhint: the wasm32-wasip2 target may be missing: `rustup target add wasm32-wasip2` \
             (scripts/test.sh does this)"
        } else {
            ""
        };
        return Err(format!("building the guest components failed:\n{stderr}{hint}"));
    }
    Ok(target_dir.join("wasm32-wasip2").join("release"))
}

/// What one in-process `profeta` invocation printed, and its exit code.
pub struct Outcome {
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
    /// Exit code.
    pub code: u8,
}

impl Outcome {
    /// The executed actions: stdout lines that are not log, warning, trace or summary lines.
    pub fn actions(&self) -> Vec<&str> {
        let is_action = |l: &&str| !l.starts_with('[') && !l.starts_with("--");
        self.stdout.lines().filter(is_action).collect()
    }
}

/// Runs `profeta ARGS...` in-process.
pub fn profeta(args: &[&str]) -> Outcome {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let argv = std::iter::once("profeta").chain(args.iter().copied()).map(Into::into);
    let code = profeta_host::cli::main(argv, &mut out, &mut err);
    let text = |b: Vec<u8>| String::from_utf8(b).expect("utf-8 output");
    Outcome { stdout: text(out), stderr: text(err), code }
}

/// A bundled scenario of strategy `package`.
pub fn scenario(package: &str, file: &str) -> String {
    root().join("strategies").join(package).join("scenarios").join(file).display().to_string()
}

/// What figure6 (the paper's Figure 6) does on its bundled `c0-only-white.json`, action by action.
pub const CORN_C0_ONLY_WHITE: [&str; 13] = [
    "detect_configuration",
    "reach_corn(\"c0\")",
    "pick_corn",
    // One ear in the tank: not worth a trip, so c11..c13 first (c13 is black).
    "reach_corn(\"c11\")",
    "pick_corn",
    "reach_corn(\"c12\")",
    "pick_corn",
    "reach_deposit_zone",
    "open_tank",
    // The second part: the white ears left on our half.
    "reach_corn(\"c4\")",
    "pick_corn",
    "reach_deposit_zone",
    "open_tank",
];
