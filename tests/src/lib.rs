//! Helpers for the end-to-end tests: build the strategy components once per test run and run
//! the real `profeta` command line in-process.

pub mod browser;
pub mod fuzz;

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
    // target/<profile>/deps/<test binary>, or target/<profile>/<binary of this package>.
    let in_deps = exe.parent().is_some_and(|dir| dir.ends_with("deps"));
    let target = exe.ancestors().nth(if in_deps { 3 } else { 2 });
    target.expect("a binary inside a target dir").join("guests")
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

/// The `profeta` executable built with the tests (`src/bin/profeta-for-tests.rs`), which
/// in-process runs compile their components with, as the real binary does with itself.
pub fn compile_worker() -> profeta_host::sandbox::Compiler {
    let exe = std::env::current_exe().expect("test executable path");
    // Beside a binary of this package in target/<profile>, or above a test binary in
    // target/<profile>/deps.
    let name = format!("profeta-for-tests{}", std::env::consts::EXE_SUFFIX);
    let beside = |n: usize| exe.ancestors().nth(n).map(|dir| dir.join(&name));
    let worker = [beside(1), beside(2)].into_iter().flatten().find(|p| p.exists());
    let worker = worker.unwrap_or_else(|| panic!("{name} was not built beside {}", exe.display()));
    profeta_host::sandbox::Compiler::Worker(worker)
}

/// Runs `profeta ARGS...` in-process (compiling in [`compile_worker`] processes).
pub fn profeta(args: &[&str]) -> Outcome {
    static WORKER: OnceLock<profeta_host::sandbox::Compiler> = OnceLock::new();
    let worker = WORKER.get_or_init(compile_worker);
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let argv = std::iter::once("profeta").chain(args.iter().copied()).map(Into::into);
    let code = profeta_host::cli::main_with(argv, &mut out, &mut err, worker);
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

/// A component that is small but slow and hungry to compile: one function with `locals` i64
/// locals, all live across `levels` nested blocks, each block holding a `br_table` to every
/// block around it (a shape Cranelift's register allocator pays for per edge and per live
/// value). 100 locals and 100 levels make 147 KB that take about 4 s and 330 MB to compile
/// here, 200 and 200 about 43 s and 2.4 GB.
pub fn compile_bomb(locals: u32, levels: u32) -> Vec<u8> {
    fn leb(mut n: u64, out: &mut Vec<u8>) {
        loop {
            let byte = (n & 0x7f) as u8;
            n >>= 7;
            if n == 0 {
                out.push(byte);
                return;
            }
            out.push(byte | 0x80);
        }
    }
    fn section(id: u8, body: &[u8], out: &mut Vec<u8>) {
        out.push(id);
        leb(body.len() as u64, out);
        out.extend_from_slice(body);
    }
    let mut code = Vec::new();
    // local[j] += local[j + 1], for every local: all of them stay live.
    let touch_all = |code: &mut Vec<u8>| {
        for j in 0..locals {
            code.push(0x20);
            leb(u64::from(j), code);
            code.push(0x20);
            leb(u64::from((j + 1) % locals), code);
            code.extend([0x7c, 0x21]); // i64.add, local.set
            leb(u64::from(j), code);
        }
    };
    for level in 0..levels {
        code.extend([0x02, 0x40]); // block
        touch_all(&mut code);
        // if (param) { br_table to every enclosing block }
        code.extend([0x20, 0x00, 0xa7, 0x04, 0x40, 0x20, 0x00, 0xa7, 0x0e]);
        leb(u64::from(level + 1), &mut code);
        (1..=level + 1).for_each(|target| leb(u64::from(target), &mut code));
        leb(1, &mut code);
        code.push(0x0b);
    }
    for _ in 0..levels {
        code.push(0x0b); // end
        touch_all(&mut code);
    }
    // Return the sum of every local, so that nothing can be optimised away.
    code.extend([0x20, 0x00]);
    for j in 1..locals {
        code.push(0x20);
        leb(u64::from(j), &mut code);
        code.push(0x7c);
    }
    code.push(0x0b);
    let mut body = Vec::new();
    leb(1, &mut body);
    leb(u64::from(locals), &mut body);
    body.push(0x7e);
    body.extend(code);
    let mut function = Vec::new();
    leb(body.len() as u64, &mut function);
    function.extend(body);
    let mut module = b"\0asm\x01\0\0\0".to_vec();
    section(1, b"\x01\x60\x01\x7e\x01\x7e", &mut module); // (i64) -> i64
    section(3, b"\x01\x00", &mut module);
    section(7, b"\x01\x01f\x00\x00", &mut module); // export "f"
    let mut functions = vec![1];
    functions.extend(function);
    section(10, &functions, &mut module);
    let mut component = b"\0asm\x0d\0\x01\0".to_vec();
    section(1, &module, &mut component);
    section(2, b"\x01\x00\x00\x00", &mut component); // instantiate it
    component
}
