//! Strategy components in wasmtime: loading, the host side of the WIT world, and guarded calls
//! into a guest.
//!
//! A strategy can reach only what the `profeta:strategy` world `robot-strategy` offers (the
//! `strategy` world plus the robot's interfaces) plus a deny-by-default WASI (no files, no
//! network, no environment, stdout/stderr captured, clocks that tell match time, randomness
//! seeded per match), so that std Rust guests instantiate and run deterministically. Every call into a guest gets
//! a fuel budget and a memory cap; a trap becomes a [`Fault`] that names the strategy and the
//! call, and the instance is never entered again.

mod cache;
mod compile;
mod convert;
mod guest;
mod limiter;
mod match_time;
mod robot;
mod state;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use profeta_engine::{Fault, Quotas};
use wasmtime::component::{Component, HasSelf, Linker};
use wasmtime::{Engine, Store};
use wasmtime_wasi::WasiCtx;
use wasmtime_wasi::p2::pipe::MemoryOutputPipe;

pub use cache::{ComponentCache, Source};
pub use compile::{Compiler, WorkerSettings, worker};
pub use convert::MAX_TERM_DEPTH;
pub use guest::Guest;
pub use robot::{Readings, Sighting};
pub use state::{GuestState, LogLine};

#[allow(missing_docs, clippy::all)]
mod bindings {
    wasmtime::component::bindgen!({
        // The bigger world: the linker then provides the robot's interfaces too, and a
        // component built for `strategy` (which imports less) instantiates as well.
        world: "robot-strategy",
        path: "../wit",
        imports: { default: trappable },
    });
}

/// The WIT package version this host implements.
pub const WORLD_VERSION: &str = "profeta:strategy@0.3.0";

/// What one record of a replay's mind log costs beside its text (see [`Limits::record_bytes`]).
pub const RECORD_OVERHEAD: u64 = 32;

/// Resource budgets for one strategy instance; every one is enforced, and breaking one stops
/// the strategy with a fault that names it.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Fuel (about one unit per wasm instruction) for one call into the guest.
    pub fuel_per_call: u64,
    /// Fuel for all the calls of one reasoning cycle together.
    pub fuel_per_cycle: u64,
    /// Fuel for building the program at load (a large plan library is costly to hand over).
    pub fuel_for_load: u64,
    /// Belief-base operations (beliefs looked at or added) the host does for one call; the
    /// robot's imports count too (one each, plus one per element a reading lists).
    pub host_work_per_call: u64,
    /// Robot commands (`motion`, `manipulators`) one Rust action may issue.
    pub robot_commands_per_call: u32,
    /// Linear memory the guest may grow to, in bytes.
    pub memory_bytes: usize,
    /// The guest's wasm stack, in bytes.
    pub stack_bytes: usize,
    /// Log text (including stdout/stderr) one instance may write, in bytes.
    pub log_bytes: usize,
    /// What a match's replay may keep of the strategy's mind (events, plans, belief changes,
    /// actions with their arguments, prints, logs), in bytes: each record's text plus
    /// [`RECORD_OVERHEAD`].
    pub record_bytes: u64,
    /// Wall-clock time one call may take, in milliseconds: a safety net behind fuel, which is
    /// what normally stops a runaway guest (deterministically).
    pub wall_clock_ms: u64,
    /// Engine quotas: plans, intentions, stack depth, events, beliefs.
    pub quotas: Quotas,
    /// The largest component the host compiles, in bytes: Cranelift's time grows with the
    /// size, and compiling has no fuel.
    pub component_bytes: u64,
    /// Whether fuel is metered at all. Off only to measure what metering costs: without it,
    /// the fuel budgets are not enforced.
    pub metered: bool,
    /// CPU time one compile may take in a [`Compiler::Worker`], in whole seconds.
    pub compile_seconds: u64,
    /// Memory (heap and anonymous mappings) one compile may use in a [`Compiler::Worker`].
    pub compile_memory: u64,
    /// Where components are compiled.
    pub compiler: Compiler,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            fuel_per_call: 100_000_000,
            fuel_per_cycle: 200_000_000,
            fuel_for_load: 1_000_000_000,
            host_work_per_call: 1_000_000,
            robot_commands_per_call: 16,
            memory_bytes: 64 << 20,
            stack_bytes: 512 << 10,
            log_bytes: 1 << 20,
            record_bytes: 256 << 20,
            wall_clock_ms: 5_000,
            component_bytes: 32 << 20,
            quotas: Quotas::default(),
            metered: true,
            compile_seconds: 30,
            compile_memory: 2 << 30,
            compiler: Compiler::InProcess,
        }
    }
}

/// How often the epoch ticker advances, in milliseconds.
const EPOCH_TICK_MS: u64 = 10;

impl Limits {
    fn wall_clock_ticks(&self) -> u64 {
        (self.wall_clock_ms / EPOCH_TICK_MS).max(1)
    }
}

/// Why a strategy could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// Not a regular file, or not readable as one.
    #[error("cannot read {path}: {error}")]
    File {
        /// The path.
        path: String,
        /// Why.
        error: crate::files::FileError,
    },
    /// Not WebAssembly at all.
    #[error("{0} is not a WebAssembly file (no `\\0asm` header)")]
    NotWasm(String),
    /// A core module, not a component.
    #[error(
        "{0} is a core WebAssembly module, not a component: build the strategy for wasm32-wasip2"
    )]
    CoreModule(String),
    /// Bigger than the `component-bytes` limit: compiling it could take the host minutes.
    #[error(
        "{name} is {bytes} bytes, over the limit of {limit} bytes for a component (`--limit component-bytes`)"
    )]
    TooLarge {
        /// The strategy or file.
        name: String,
        /// Its size.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// Compiling ran past `compile-seconds` or `compile-memory`.
    #[error("compiling {name} stopped: it {what}")]
    CompileLimit {
        /// The strategy.
        name: String,
        /// Which limit, and its value.
        what: String,
    },
    /// The compile worker could not do its job.
    #[error("compiling {name} failed: {message}")]
    Worker {
        /// The strategy.
        name: String,
        /// What went wrong.
        message: String,
    },
    /// Compilation failed.
    #[error("{name} is not a valid component: {message}")]
    Invalid {
        /// The strategy.
        name: String,
        /// wasmtime's explanation.
        message: String,
    },
    /// Built against another WIT world or version.
    #[error("{name} targets a different world than {WORLD_VERSION}: {message}")]
    WrongWorld {
        /// The strategy.
        name: String,
        /// What did not match.
        message: String,
    },
    /// The guest trapped or sent a malformed program while loading.
    #[error("{0}")]
    Fault(#[from] Fault),
    /// The engine could not be configured.
    #[error("cannot set up wasmtime: {0}")]
    Engine(String),
}

/// A wasmtime engine and linker set up for strategies; compile once, load many.
pub struct Runtime {
    engine: Engine,
    linker: Linker<GuestState>,
    limits: Limits,
    ticker: Arc<AtomicBool>,
}

impl Drop for Runtime {
    fn drop(&mut self) {
        self.ticker.store(true, Ordering::Relaxed);
    }
}

impl Runtime {
    /// A runtime whose strategies get `limits`.
    pub fn new(limits: Limits) -> Result<Runtime, LoadError> {
        let config = compile::engine_config(&limits);
        let engine = Engine::new(&config).map_err(|e| LoadError::Engine(e.to_string()))?;
        let mut linker = Linker::new(&engine);
        let setup = |e: wasmtime::Error| LoadError::Engine(e.to_string());
        wasmtime_wasi::p2::add_to_linker_sync(&mut linker).map_err(setup)?;
        forbid_sleeping(&mut linker).map_err(setup)?;
        bindings::RobotStrategy::add_to_linker::<_, HasSelf<_>>(&mut linker, |s| s)
            .map_err(setup)?;
        let ticker = start_ticker(&engine);
        Ok(Runtime { engine, linker, limits, ticker })
    }

    /// The limits strategies run under.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Loads the strategy component at `path` (randomness seed 0).
    pub fn load_file(&self, path: &Path) -> Result<Guest, LoadError> {
        let (name, component) = self.compile_file(path)?;
        self.instantiate(&name, &component)
    }

    /// The bytes of the file at `path`, refused unread if it is not a regular file or holds
    /// more than the `component-bytes` limit.
    pub fn read_component(&self, path: &Path) -> Result<Vec<u8>, LoadError> {
        let shown = path.display().to_string();
        let limit = self.limits.component_bytes;
        crate::files::read_capped(path, limit).map_err(|e| match e {
            crate::files::FileError::TooLarge { bytes, limit } => {
                LoadError::TooLarge { name: shown, bytes, limit }
            }
            e => LoadError::File { path: shown, error: e },
        })
    }

    /// Compiles the component at `path`, named after its file stem.
    pub fn compile_file(&self, path: &Path) -> Result<(String, Component), LoadError> {
        let shown = path.display().to_string();
        let bytes = self.read_component(path)?;
        let name: String =
            path.file_stem().map_or("strategy".into(), |s| s.to_string_lossy().into());
        // Name the file, not the strategy, when the file is not a component at all.
        let component = self.compile(&name, &bytes).map_err(|e| match e {
            LoadError::NotWasm(_) => LoadError::NotWasm(shown),
            LoadError::CoreModule(_) => LoadError::CoreModule(shown),
            e => e,
        })?;
        Ok((name, component))
    }

    /// Compiles and loads a strategy component (see [`Runtime::compile`] and
    /// [`Runtime::instantiate`]).
    pub fn load(&self, name: &str, bytes: &[u8]) -> Result<Guest, LoadError> {
        let component = self.compile(name, bytes)?;
        self.instantiate(name, &component)
    }

    /// Like [`Runtime::compile`], but through `cache`: a component this host compiled before
    /// is deserialised instead of compiled again.
    pub fn compile_cached(
        &self,
        cache: &ComponentCache,
        name: &str,
        bytes: &[u8],
    ) -> Result<(Component, Source), LoadError> {
        cache.get_or_compile(&self.engine, bytes, || self.compile(name, bytes))
    }

    /// What can be told of `bytes` without compiling them: within `component-bytes`, and a
    /// component's header (not a core module, not something else).
    pub fn check_component(&self, name: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let (size, limit) = (bytes.len() as u64, self.limits.component_bytes);
        if size > limit {
            return Err(LoadError::TooLarge { name: name.into(), bytes: size, limit });
        }
        match bytes.get(..8) {
            Some([0, b'a', b's', b'm', 1, 0, 0, 0]) => Err(LoadError::CoreModule(name.into())),
            Some([0, b'a', b's', b'm', ..]) => Ok(()),
            _ => Err(LoadError::NotWasm(name.into())),
        }
    }

    /// Compiles a component with Cranelift, refusing files that are not components.
    pub fn compile(&self, name: &str, bytes: &[u8]) -> Result<Component, LoadError> {
        self.check_component(name, bytes)?;
        match &self.limits.compiler {
            Compiler::InProcess => Component::new(&self.engine, bytes)
                .map_err(|e| LoadError::Invalid { name: name.into(), message: format!("{e:#}") }),
            Compiler::Worker(program) => {
                compile::in_worker(program, &self.engine, &self.limits, name, bytes)
            }
        }
    }

    /// A fresh instance of `component` with randomness seed 0 (see [`Runtime::instantiate_seeded`]).
    pub fn instantiate(&self, name: &str, component: &Component) -> Result<Guest, LoadError> {
        self.instantiate_seeded(name, component, 0)
    }

    /// A fresh instance of `component` in a store of its own, whose WASI randomness (random
    /// streams and the seed of std's hash maps) comes from `seed`: the same seed, the same
    /// draws. After this, the strategy's program has crossed to the host and been validated.
    pub fn instantiate_seeded(
        &self,
        name: &str,
        component: &Component,
        seed: u64,
    ) -> Result<Guest, LoadError> {
        let wrong_world = |e: wasmtime::Error| LoadError::WrongWorld {
            name: name.into(),
            message: format!("{e:#}"),
        };
        let pre = self.linker.instantiate_pre(component).map_err(wrong_world)?;
        let pre = bindings::RobotStrategyPre::new(pre).map_err(wrong_world)?;
        let mut store = Store::new(&self.engine, self.state(seed));
        store.limiter(|s| &mut s.limits);
        if self.limits.metered {
            let fuel = self.limits.fuel_for_load;
            store.set_fuel(fuel).map_err(|e| LoadError::Engine(e.to_string()))?;
        }
        store.set_epoch_deadline(self.limits.wall_clock_ticks());
        let bindings = pre
            .instantiate(&mut store)
            .map_err(|e| Fault(format!("strategy `{name}` failed to start: {}", e.root_cause())))?;
        let mut guest = Guest {
            name: name.into(),
            store,
            bindings,
            program: Default::default(),
            limits: self.limits.clone(),
            cycle_fuel: 0,
            fault: None,
        };
        let program = guest.load()?;
        let (plans, limit) = (program.plans.len(), self.limits.quotas.plans);
        if plans > limit {
            let e = profeta_engine::ProgramError::TooManyPlans { plans, limit };
            return Err(Fault(format!("strategy `{name}`: {e}")).into());
        }
        let invalid = |what: &str, e: &dyn std::fmt::Display| {
            Fault(format!("strategy `{name}` sent {what} program at load: {e}"))
        };
        guest.program =
            convert::program_from_wit(&program).map_err(|e| invalid("a malformed", &e))?;
        guest.program.validate().map_err(|e| invalid("an invalid", &e))?;
        Ok(guest)
    }

    fn state(&self, seed: u64) -> GuestState {
        // Deny by default: no preopened directories, no environment, no network, no args;
        // output captured; clocks tell match time; randomness from `seed`.
        let pipes = [
            MemoryOutputPipe::new(self.limits.log_bytes),
            MemoryOutputPipe::new(self.limits.log_bytes),
        ];
        let clock = match_time::MatchClock::default();
        let (secure, insecure, keys) = match_time::random_sources(seed);
        let mut wasi = WasiCtx::builder();
        wasi.stdout(pipes[0].clone())
            .stderr(pipes[1].clone())
            .wall_clock(clock.clone())
            .monotonic_clock(clock.clone())
            .secure_random(secure)
            .insecure_random(insecure)
            .insecure_random_seed(keys)
            // No sockets at all (the defaults let a guest create real ones), and no large
            // random requests (host time fuel does not see).
            .allow_tcp(false)
            .allow_udp(false)
            .allow_ip_name_lookup(false)
            .max_random_size(4096);
        let limits = limiter::StrategyLimiter::new(self.limits.memory_bytes);
        let mut state = GuestState::new(wasi.build(), limits, self.limits.log_bytes, pipes);
        state.set_term_limit(self.limits.quotas.term_nodes, self.limits.quotas.term_bytes);
        state.robot.command_cap = self.limits.robot_commands_per_call;
        state.clock = clock;
        state
    }
}

/// Replaces WASI's timers with ones that trap: a guest that sleeps (`std::thread::sleep`) or
/// waits on a timer would block the host in real time, where neither fuel nor the epoch
/// deadline can reach it. Strategies run in match time and must not block.
fn forbid_sleeping(linker: &mut Linker<GuestState>) -> wasmtime::Result<()> {
    use wasmtime::component::Resource;
    use wasmtime_wasi::p2::DynPollable;
    type Timer = wasmtime::Result<(Resource<DynPollable>,)>;
    let refuse = || -> Timer {
        Err(wasmtime::Error::msg(
            "tried to sleep or wait on a timer (strategies run in match time and must not block)",
        ))
    };
    linker.allow_shadowing(true);
    let mut clock = linker.instance("wasi:clocks/monotonic-clock@0.2.12")?;
    clock.func_wrap("subscribe-duration", move |_, (_,): (u64,)| refuse())?;
    clock.func_wrap("subscribe-instant", move |_, (_,): (u64,)| refuse())?;
    linker.allow_shadowing(false);
    Ok(())
}

/// Advances the engine's epoch every [`EPOCH_TICK_MS`] until the returned flag is set.
fn start_ticker(engine: &Engine) -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let (engine, flag) = (engine.clone(), stop.clone());
    std::thread::spawn(move || {
        while !flag.load(Ordering::Relaxed) {
            std::thread::sleep(std::time::Duration::from_millis(EPOCH_TICK_MS));
            engine.increment_epoch();
        }
    });
    stop
}
