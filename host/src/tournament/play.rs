//! Playing a tournament: every file read and checked first, then each component compiled on
//! a thread of its own (in a bounded worker process) while the matches of the strategies
//! already compiled are played, each with fresh instances of both strategies.
//!
//! Workers take the first match in schedule order whose two strategies are compiled, so a
//! slow compile holds up only its own strategy's matches; which thread plays a match and when
//! it finishes vary from run to run, but the results are put back by schedule position, so the
//! outcome does not. A strategy that does not compile or cannot play stops the tournament
//! with one line naming the first such file in the order given, and no result is written.

use std::path::PathBuf;
use std::sync::{Condvar, Mutex};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use profeta_sim::Team;
use wasmtime::component::Component;

use super::results::{FaultRecord, Faults, MatchResult};
use super::{Entrant, Pairing, Rules};
use crate::arena::{self, Contender};
use crate::sandbox::{Limits, Runtime};
use crate::terminal::one_line;

/// A strategy's file, read and checked, not yet compiled.
struct Source {
    path: PathBuf,
    name: String,
    bytes: Vec<u8>,
}

/// Everything the workers share: the strategies, read, and the runtime that compiles them.
pub struct Entrants {
    /// The runtime the components are compiled by.
    pub runtime: Runtime,
    sources: Vec<Source>,
    entrants: Vec<Entrant>,
}

impl Entrants {
    /// The entrants' names and hashes, in the order given.
    pub fn entrants(&self) -> Vec<Entrant> {
        self.entrants.clone()
    }
}

/// Reads every strategy's file and checks what can be checked without compiling (a regular
/// file, its size, a component's header, distinct names): the first that fails is a one-line
/// error naming its file, before anything is compiled or played.
pub fn load(paths: &[PathBuf], limits: &Limits) -> Result<Entrants, String> {
    if paths.len() < 2 {
        return Err("a tournament needs at least two strategies".into());
    }
    let runtime = Runtime::new(limits.clone()).map_err(|e| e.to_string())?;
    let mut sources: Vec<Source> = Vec::new();
    for path in paths {
        let failed = |e: String| format!("{}: {}", path.display(), one_line(&e));
        let bytes = runtime.read_component(path).map_err(|e| failed(e.to_string()))?;
        let shown = path.display().to_string();
        runtime.check_component(&shown, &bytes).map_err(|e| failed(e.to_string()))?;
        let name: String =
            path.file_stem().map_or("strategy".into(), |s| s.to_string_lossy().into());
        if let Some(i) = sources.iter().position(|s| s.name == name) {
            let (first, second) = (paths[i].display(), path.display());
            return Err(format!("{first} and {second} are both named `{name}`: rename one"));
        }
        sources.push(Source { path: path.clone(), name, bytes });
    }
    let entrants = (sources.iter())
        .map(|s| Entrant {
            name: s.name.clone(),
            blake3: blake3::hash(&s.bytes).to_hex().to_string(),
        })
        .collect();
    Ok(Entrants { runtime, sources, entrants })
}

/// Where each strategy's compile stands.
enum Compile {
    Waiting,
    Running,
    Ready(Component),
    Failed(String),
}

/// The shared state of a tournament being played.
struct Board {
    compiles: Vec<Compile>,
    /// Whether each pairing has been taken by a worker.
    taken: Vec<bool>,
}

impl Board {
    /// The first strategy, in the order given, that failed.
    fn failure(&self) -> Option<&str> {
        self.compiles
            .iter()
            .find_map(|c| if let Compile::Failed(e) = c { Some(e.as_str()) } else { None })
    }

    /// The next strategy to compile: none once one has failed (the tournament stops).
    fn next_compile(&mut self) -> Option<usize> {
        if self.failure().is_some() {
            return None;
        }
        let next = self.compiles.iter().position(|c| matches!(c, Compile::Waiting))?;
        self.compiles[next] = Compile::Running;
        Some(next)
    }

    /// The first pairing not taken whose strategies are both compiled, with their components;
    /// `Err(true)` to wait for a compile, `Err(false)` when no match is left to play.
    fn next_match(&mut self, pairings: &[Pairing]) -> Result<(usize, [Component; 2]), bool> {
        if self.failure().is_some() {
            return Err(false);
        }
        let ready = |i: usize| match &self.compiles[i] {
            Compile::Ready(c) => Some(c.clone()),
            _ => None,
        };
        let mut left = false;
        for (position, pairing) in pairings.iter().enumerate() {
            if self.taken[position] {
                continue;
            }
            left = true;
            if let (Some(blue), Some(yellow)) = (ready(pairing.blue), ready(pairing.yellow)) {
                self.taken[position] = true;
                return Ok((position, [blue, yellow]));
            }
        }
        Err(left)
    }
}

/// Compiles `source` and checks that it starts and can play.
fn compile_one(runtime: &Runtime, source: &Source) -> Result<Component, String> {
    let failed = |e: String| format!("{}: {}", source.path.display(), one_line(&e));
    let component =
        runtime.compile(&source.name, &source.bytes).map_err(|e| failed(e.to_string()))?;
    let guest = runtime.instantiate(&source.name, &component).map_err(|e| failed(e.to_string()))?;
    Contender::new(guest, runtime.limits().quotas.clone()).map_err(failed)?;
    Ok(component)
}

/// Compiles the strategies and plays `pairings` on `jobs` threads; returns their results in
/// the order given.
pub fn play_all(
    entrants: &Entrants,
    rules: &Rules,
    pairings: &[Pairing],
    jobs: usize,
) -> Result<Vec<MatchResult>, String> {
    let progress = progress_bar(pairings.len());
    let compiles = entrants.sources.iter().map(|_| Compile::Waiting).collect();
    let board = Mutex::new(Board { compiles, taken: vec![false; pairings.len()] });
    let changed = Condvar::new();
    let lock = || board.lock().expect("the board lock");
    let compiler = || {
        loop {
            // Not `while let`: its guard would be held through the compile.
            let next = lock().next_compile();
            let Some(i) = next else { break };
            let compiled = compile_one(&entrants.runtime, &entrants.sources[i]);
            lock().compiles[i] = match compiled {
                Ok(component) => Compile::Ready(component),
                Err(e) => Compile::Failed(e),
            };
            changed.notify_all();
        }
    };
    let player = || {
        let mut done = Vec::new();
        loop {
            let mut state = lock();
            let (position, components) = loop {
                match state.next_match(pairings) {
                    Ok(next) => break next,
                    Err(true) => state = changed.wait(state).expect("the board lock"),
                    Err(false) => return done,
                }
            };
            drop(state);
            let result = play_one(entrants, components, rules, &pairings[position]);
            done.push((position, result));
            progress.inc(1);
        }
    };
    let mut slots: Vec<Option<Result<MatchResult, String>>> = vec![None; pairings.len()];
    std::thread::scope(|scope| -> Result<(), String> {
        let mut handles = Vec::new();
        for _ in 0..jobs.clamp(1, entrants.sources.len()) {
            scope.spawn(compiler);
        }
        for _ in 0..jobs.clamp(1, pairings.len().max(1)) {
            // A big stack: the engine walks terms recursively (their depth is bounded by quota).
            let thread = std::thread::Builder::new().stack_size(64 << 20);
            handles.push(
                thread
                    .spawn_scoped(scope, player)
                    .map_err(|e| format!("cannot start a thread: {e}"))?,
            );
        }
        for handle in handles {
            let done = handle
                .join()
                .map_err(|_| "the host failed in a match (a bug; please report it)")?;
            done.into_iter().for_each(|(position, result)| slots[position] = Some(result));
        }
        Ok(())
    })?;
    progress.finish_and_clear();
    if let Some(failure) = board.into_inner().expect("the board lock").failure() {
        return Err(failure.to_string());
    }
    // The first error in schedule order, so even a failure reads the same every run.
    slots
        .into_iter()
        .map(|slot| slot.unwrap_or_else(|| Err("a match was not played".into())))
        .collect()
}

/// A progress bar on stderr, hidden when stderr is not a terminal.
fn progress_bar(matches: usize) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(matches as u64), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("{bar:40} {pos}/{len} matches, {elapsed} (eta {eta})")
        .expect("a valid template");
    bar.set_style(style);
    bar
}

/// Plays one match with fresh instances of both strategies, from `components` (blue's, then
/// yellow's).
fn play_one(
    entrants: &Entrants,
    components: [Component; 2],
    rules: &Rules,
    pairing: &Pairing,
) -> Result<MatchResult, String> {
    let settings = rules.settings(pairing.config, pairing.seed);
    let names = [pairing.blue, pairing.yellow].map(|i| entrants.entrants[i].name.clone());
    let enter = |team: Team| -> Result<Contender, String> {
        let seed = arena::strategy_seed(pairing.seed, team);
        let (name, component) = (&names[team.index()], &components[team.index()]);
        let guest = entrants
            .runtime
            .instantiate_seeded(name, component, seed)
            .map_err(|e| e.to_string())?;
        Contender::new(guest, entrants.runtime.limits().quotas.clone())
    };
    let mut result = MatchResult {
        index: pairing.index,
        blue: names[0].clone(),
        yellow: names[1].clone(),
        config: pairing.config,
        seed: pairing.seed,
        score: Default::default(),
        faults: Faults::default(),
    };
    // A strategy that fails to start with this match's seed (it started with seed 0 in
    // `load`) faults at time 0; the match is not played and scores nothing.
    let not_started = |e: String| FaultRecord { at_ms: 0, message: one_line(&e) };
    let (mut blue, mut yellow) = match (enter(Team::Blue), enter(Team::Yellow)) {
        (Ok(blue), Ok(yellow)) => (blue, yellow),
        (blue, yellow) => {
            result.faults.blue = blue.err().map(not_started);
            result.faults.yellow = yellow.err().map(not_started);
            return Ok(result);
        }
    };
    let outcomes = arena::play(&mut blue, &mut yellow, &settings)
        .map_err(|e| format!("match {}: {e}", pairing.index))?;
    let [b, y] = outcomes
        .faults
        .map(|f| f.map(|(at_ms, message)| FaultRecord { at_ms, message: one_line(&message) }));
    (result.score, result.faults) = (outcomes.scores, Faults { blue: b, yellow: y });
    Ok(result)
}

/// The default number of worker threads: one per available core.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
