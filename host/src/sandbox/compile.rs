//! Compiling a component in a worker process whose CPU time and memory are capped.
//!
//! Cranelift's time and memory are not bounded by the size of what it compiles: a 213 KB
//! component of nested `br_table` blocks with a thousand live locals took 82 s and 4.3 GB.
//! Compiling has no fuel, and a thread cannot be stopped or capped, so the host compiles in a
//! child process (the `profeta` executable itself, run as `profeta compile-worker`) under
//! `RLIMIT_CPU` and `RLIMIT_DATA`, with a wall-clock deadline behind them. The child reads the
//! component on stdin and writes wasmtime's serialised code on stdout; the host deserialises
//! it with the same engine settings. A compile past a limit costs the host only the wait, up
//! to the limit, and gives an error naming the component and the limit.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use wasmtime::component::Component;
use wasmtime::{Config, Engine};

use super::{Limits, LoadError};

/// Where components are compiled.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Compiler {
    /// In this process, bounded only by the `component-bytes` size cap: for embedders that
    /// compile components they trust (the benchmarks, unit tests).
    #[default]
    InProcess,
    /// In a child process running this program with the `compile-worker` subcommand, under
    /// the `compile-seconds` and `compile-memory` limits. Every `profeta` command compiles so.
    Worker(PathBuf),
}

/// Exit code of a worker whose compile failed on a component that is not valid.
const INVALID: u8 = 3;
/// Exit code of a worker that could not read its input or write its output.
const BROKEN: u8 = 4;
/// The most of a worker's stderr kept for an error message.
const MAX_MESSAGE: u64 = 16 << 10;

/// The engine settings components are compiled with. The worker and the host must agree on
/// them, or the host refuses the compiled code (wasmtime checks).
pub(crate) fn engine_config(limits: &Limits) -> Config {
    let mut config = Config::new();
    // Determinism: deterministic relaxed SIMD, canonical NaNs; wasm threads are not even
    // compiled in (wasmtime's `threads` feature is off). Fuel is the budget; epochs are only
    // the wall-clock safety net.
    config
        .relaxed_simd_deterministic(true)
        .cranelift_nan_canonicalization(true)
        .consume_fuel(limits.metered)
        .epoch_interruption(true)
        .max_wasm_stack(limits.stack_bytes);
    config
}

/// The worker's arguments after `compile-worker`: what the engine settings depend on, and
/// the limits it puts on itself.
fn worker_args(limits: &Limits) -> Vec<String> {
    vec![
        format!("--metered={}", limits.metered),
        format!("--stack-bytes={}", limits.stack_bytes),
        format!("--cpu-seconds={}", limits.compile_seconds),
        format!("--memory-bytes={}", limits.compile_memory),
    ]
}

/// Compiles `bytes` (strategy `name`) in a worker process running `program`.
pub(crate) fn in_worker(
    program: &Path,
    engine: &Engine,
    limits: &Limits,
    name: &str,
    bytes: &[u8],
) -> Result<Component, LoadError> {
    let failed = |why: String| LoadError::Worker { name: name.into(), message: why };
    let mut child = Command::new(program)
        .arg("compile-worker")
        .args(worker_args(limits))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| failed(format!("cannot start {}: {e}", program.display())))?;
    let (mut stdin, stdout, stderr) = (
        child.stdin.take().expect("piped"),
        child.stdout.take().expect("piped"),
        child.stderr.take().expect("piped"),
    );
    let code_cap = limits.compile_memory;
    std::thread::scope(|scope| {
        // Feeding, reading and waiting on threads of their own: a worker that stops reading
        // or writing cannot block the host, and the deadline below still applies.
        scope.spawn(move || {
            let _ = stdin.write_all(bytes);
        });
        let code = scope.spawn(move || read_capped(stdout, code_cap));
        let message = scope.spawn(move || read_capped(stderr, MAX_MESSAGE));
        let status = wait_until(&mut child, deadline(limits.compile_seconds));
        let code = code.join().expect("reader does not panic");
        let message = message.join().expect("reader does not panic");
        let message = String::from_utf8_lossy(&message).trim().to_string();
        match status {
            None => Err(LoadError::CompileLimit {
                name: name.into(),
                what: format!(
                    "did not finish within {} s of wall time",
                    deadline(limits.compile_seconds).as_secs()
                ),
            }),
            Some(status) => judge(status, code, message, engine, limits, name),
        }
    })
}

/// What a worker's end means.
fn judge(
    status: ExitStatus,
    code: Vec<u8>,
    message: String,
    engine: &Engine,
    limits: &Limits,
    name: &str,
) -> Result<Component, LoadError> {
    if status.success() {
        // SAFETY: these bytes come over a pipe this host opened from a worker it started:
        // the host's own program, serialising what it compiled with `engine_config(limits)`,
        // the settings of `engine` (wasmtime refuses code compiled with other settings).
        return unsafe { Component::deserialize(engine, &code) }.map_err(|e| LoadError::Worker {
            name: name.into(),
            message: format!("its compiled code was refused: {e:#}"),
        });
    }
    let cpu = || LoadError::CompileLimit {
        name: name.into(),
        what: format!(
            "used more than its {} s of CPU time (`--limit compile-seconds`)",
            limits.compile_seconds
        ),
    };
    let memory = || LoadError::CompileLimit {
        name: name.into(),
        what: format!(
            "needed more than its {} bytes of memory (`--limit compile-memory`)",
            limits.compile_memory
        ),
    };
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if matches!(status.signal(), Some(libc::SIGXCPU | libc::SIGKILL)) {
            return Err(cpu());
        }
    }
    if message.contains("memory allocation of") || message.contains("Cannot allocate memory") {
        return Err(memory());
    }
    match status.code() {
        Some(code) if code == i32::from(INVALID) => {
            Err(LoadError::Invalid { name: name.into(), message })
        }
        _ => Err(LoadError::Worker {
            name: name.into(),
            message: format!("the compile worker ended with {status}: {message}"),
        }),
    }
}

/// How long the host waits for a worker in wall time: its CPU limit, with room for a loaded
/// machine, then it is killed.
fn deadline(cpu_seconds: u64) -> Duration {
    Duration::from_secs(cpu_seconds.saturating_mul(3).saturating_add(10))
}

/// Waits for `child` at most `limit`; kills it after that (`None`).
fn wait_until(child: &mut std::process::Child, limit: Duration) -> Option<ExitStatus> {
    let (done, ended) = mpsc::channel();
    let pid = child.id();
    std::thread::scope(|scope| {
        scope.spawn(|| {
            let _ = done.send(child.wait());
        });
        match ended.recv_timeout(limit) {
            Ok(status) => status.ok(),
            Err(_) => {
                // The waiter holds the child; kill it by pid (it has not been reaped, so the
                // pid is still its own).
                #[cfg(unix)]
                // SAFETY: kill has no memory-safety preconditions.
                unsafe {
                    libc::kill(pid as libc::pid_t, libc::SIGKILL);
                }
                let _ = ended.recv();
                None
            }
        }
    })
}

/// Reads `from` to its end, keeping at most `cap` bytes (the rest is drained and dropped).
fn read_capped(from: impl Read, cap: u64) -> Vec<u8> {
    let mut kept = Vec::new();
    let mut from = from;
    let _ = from.by_ref().take(cap).read_to_end(&mut kept);
    let _ = std::io::copy(&mut from, &mut std::io::sink());
    kept
}

/// The worker's settings, as `compile-worker` takes them.
#[derive(Clone, Debug)]
pub struct WorkerSettings {
    /// Fuel metering on (changes the compiled code).
    pub metered: bool,
    /// The wasm stack limit (part of the engine settings).
    pub stack_bytes: usize,
    /// CPU time the worker may use, in seconds (all its threads together).
    pub cpu_seconds: u64,
    /// Heap the worker may use.
    pub memory_bytes: u64,
}

/// The worker itself (`profeta compile-worker`): caps its own CPU time and memory, reads a
/// component on stdin, compiles it and writes the serialised code on stdout. Returns the exit
/// code: 0, [`INVALID`] with wasmtime's message on stderr, or [`BROKEN`].
pub fn worker(settings: &WorkerSettings) -> u8 {
    limit_self(settings);
    let mut bytes = Vec::new();
    if let Err(e) = std::io::stdin().lock().read_to_end(&mut bytes) {
        eprintln!("cannot read the component: {e}");
        return BROKEN;
    }
    let limits = Limits {
        metered: settings.metered,
        stack_bytes: settings.stack_bytes,
        ..Limits::default()
    };
    let engine = match Engine::new(&engine_config(&limits)) {
        Ok(engine) => engine,
        Err(e) => {
            eprintln!("cannot set up wasmtime: {e:#}");
            return BROKEN;
        }
    };
    let code = match Component::new(&engine, &bytes).and_then(|c| c.serialize()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("{e:#}");
            return INVALID;
        }
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(&code).and_then(|()| out.flush()) {
        Ok(()) => 0,
        Err(_) => BROKEN,
    }
}

/// Puts the worker's limits on this process: CPU seconds (a signal past them), data
/// segment and anonymous memory, and no core file when a limit kills it.
fn limit_self(settings: &WorkerSettings) {
    #[cfg(unix)]
    {
        let set = |resource, soft: u64, hard: u64| {
            let limit =
                libc::rlimit { rlim_cur: soft as libc::rlim_t, rlim_max: hard as libc::rlim_t };
            // SAFETY: setrlimit reads the struct it is given and nothing else.
            unsafe { libc::setrlimit(resource, &limit) };
        };
        set(libc::RLIMIT_CORE, 0, 0);
        // The soft limit sends SIGXCPU; the hard one, a second later, SIGKILL.
        let seconds = settings.cpu_seconds.max(1);
        set(libc::RLIMIT_CPU, seconds, seconds + 1);
        set(libc::RLIMIT_DATA, settings.memory_bytes, settings.memory_bytes);
    }
    #[cfg(not(unix))]
    let _ = settings;
}
