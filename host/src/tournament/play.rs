//! Playing a tournament: each component compiled once, checked before any match, then the
//! matches shared out to worker threads, each with fresh instances of both strategies.
//!
//! Workers take the next match from a shared counter, so which thread plays a match and when
//! it finishes vary from run to run; the results are put back by schedule position, so the
//! outcome does not.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use profeta_sim::Team;
use wasmtime::component::Component;

use super::results::{FaultRecord, Faults, MatchResult};
use super::{Entrant, Pairing, Rules};
use crate::arena::{self, Contender};
use crate::sandbox::{Limits, Runtime};
use crate::terminal::one_line;

/// A strategy ready to play: compiled once, instantiated afresh for every match.
pub struct Loaded {
    /// Its name and hash.
    pub entrant: Entrant,
    /// The compiled component.
    pub component: Component,
}

/// Everything the workers share.
pub struct Entrants {
    /// The runtime the components were compiled by.
    pub runtime: Runtime,
    /// The strategies, in the order given.
    pub loaded: Vec<Loaded>,
}

impl Entrants {
    /// The entrants' names and hashes.
    pub fn entrants(&self) -> Vec<Entrant> {
        self.loaded.iter().map(|l| l.entrant.clone()).collect()
    }
}

/// Compiles every strategy (on up to `jobs` threads, each compile in its own bounded worker
/// process) and checks that it starts and can play, before any match: the first one, in the
/// order given, that does not is a one-line error naming its file.
pub fn load(paths: &[PathBuf], limits: &Limits, jobs: usize) -> Result<Entrants, String> {
    if paths.len() < 2 {
        return Err("a tournament needs at least two strategies".into());
    }
    let runtime = Runtime::new(limits.clone()).map_err(|e| e.to_string())?;
    let next = AtomicUsize::new(0);
    let compile_next = || {
        let mut done = Vec::new();
        while let Some(path) = paths.get(next.fetch_add(1, Ordering::Relaxed)) {
            done.push((path, compile_one(&runtime, limits, path)));
        }
        done
    };
    let mut compiled: Vec<(&PathBuf, Result<Loaded, String>)> = std::thread::scope(|scope| {
        let threads: Vec<_> =
            (0..jobs.clamp(1, paths.len())).map(|_| scope.spawn(compile_next)).collect();
        threads.into_iter().flat_map(|t| t.join().expect("a compile thread panicked")).collect()
    });
    compiled.sort_by_key(|(path, _)| paths.iter().position(|p| p == *path));
    let mut loaded: Vec<Loaded> = Vec::new();
    for (path, result) in compiled {
        let one = result?;
        if let Some(first) = loaded.iter().position(|l| l.entrant.name == one.entrant.name) {
            let (first, second, name) = (paths[first].display(), path.display(), &one.entrant.name);
            return Err(format!("{first} and {second} are both named `{name}`: rename one"));
        }
        loaded.push(one);
    }
    Ok(Entrants { runtime, loaded })
}

/// Reads, compiles and tries the strategy at `path` once.
fn compile_one(runtime: &Runtime, limits: &Limits, path: &Path) -> Result<Loaded, String> {
    let failed = |e: String| format!("{}: {}", path.display(), one_line(&e));
    let read = runtime.read_and_compile(path).map_err(|e| failed(e.to_string()))?;
    let (name, bytes, component) = read;
    let guest = runtime.instantiate(&name, &component).map_err(|e| failed(e.to_string()))?;
    Contender::new(guest, limits.quotas.clone()).map_err(failed)?;
    let blake3 = blake3::hash(&bytes).to_hex().to_string();
    Ok(Loaded { entrant: Entrant { name, blake3 }, component })
}

/// Plays `pairings` on `jobs` threads and returns their results in the order given.
pub fn play_all(
    entrants: &Entrants,
    rules: &Rules,
    pairings: &[Pairing],
    jobs: usize,
) -> Result<Vec<MatchResult>, String> {
    let progress = progress_bar(pairings.len());
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let worker = || {
        let mut done = Vec::new();
        while !failed.load(Ordering::Relaxed) {
            let position = next.fetch_add(1, Ordering::Relaxed);
            let Some(pairing) = pairings.get(position) else { break };
            let result = play_one(entrants, rules, pairing);
            failed.fetch_or(result.is_err(), Ordering::Relaxed);
            done.push((position, result));
            progress.inc(1);
        }
        done
    };
    let mut slots: Vec<Option<Result<MatchResult, String>>> = vec![None; pairings.len()];
    std::thread::scope(|scope| -> Result<(), String> {
        let mut handles = Vec::new();
        for _ in 0..jobs.clamp(1, pairings.len().max(1)) {
            // A big stack: the engine walks terms recursively (their depth is bounded by quota).
            let thread = std::thread::Builder::new().stack_size(64 << 20);
            handles.push(
                thread
                    .spawn_scoped(scope, worker)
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

/// Plays one match with fresh instances of both strategies.
fn play_one(entrants: &Entrants, rules: &Rules, pairing: &Pairing) -> Result<MatchResult, String> {
    let settings = rules.settings(pairing.config, pairing.seed);
    let enter = |strategy: usize, team: Team| -> Result<Contender, String> {
        let Loaded { entrant, component } = &entrants.loaded[strategy];
        let seed = arena::strategy_seed(pairing.seed, team);
        let guest = entrants
            .runtime
            .instantiate_seeded(&entrant.name, component, seed)
            .map_err(|e| e.to_string())?;
        Contender::new(guest, entrants.runtime.limits().quotas.clone())
    };
    let names = [pairing.blue, pairing.yellow].map(|i| entrants.loaded[i].entrant.name.clone());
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
    let (mut blue, mut yellow) =
        match (enter(pairing.blue, Team::Blue), enter(pairing.yellow, Team::Yellow)) {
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
