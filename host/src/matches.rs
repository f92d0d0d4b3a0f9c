//! `profeta match` and `profeta replay`: load two strategies, play, report, write the replay.

use std::io::Write;
use std::path::{Path, PathBuf};

use profeta_replay::Replay;
use profeta_sim::Team;

use crate::arena::{self, Contender, Outcomes, Settings};
use crate::cli::{FAULT, OK};
use crate::sandbox::{Limits, LoadError, Runtime};

/// The files a match reads and writes.
pub struct Files {
    /// Blue's component.
    pub blue: PathBuf,
    /// Yellow's component.
    pub yellow: PathBuf,
    /// Where to write the replay JSON.
    pub replay: Option<PathBuf>,
    /// Where to write the HTML viewer.
    pub html: Option<PathBuf>,
}

/// Plays the match and prints the result; `Err` is a one-line message about bad input.
pub fn match_command(
    files: &Files,
    settings: &Settings,
    limits: &Limits,
    out: &mut dyn Write,
) -> Result<u8, String> {
    // Outputs are checked first: a typo should not cost a whole match.
    for path in files.replay.iter().chain(&files.html) {
        writable(path)?;
    }
    let runtime = Runtime::new(limits.clone()).map_err(|e| e.to_string())?;
    let enter = |path: &Path, team: Team| -> Result<Contender, String> {
        let failed = |e: LoadError| format!("{} strategy: {e}", team.name());
        let (name, component) = runtime.compile_file(path).map_err(failed)?;
        let seed = arena::strategy_seed(settings.seed, team);
        let guest = runtime.instantiate_seeded(&name, &component, seed).map_err(failed)?;
        Contender::new(guest, limits.quotas.clone())
    };
    let mut blue = enter(&files.blue, Team::Blue)?;
    let mut yellow = enter(&files.yellow, Team::Yellow)?;
    let outcomes = arena::play(&mut blue, &mut yellow, settings)?;
    let names = [blue.guest.name(), yellow.guest.name()];
    let text = summary(&outcomes, names, settings);
    write!(out, "{text}").map_err(|e| e.to_string())?;
    let replay = outcomes.replay.as_ref();
    if let (Some(path), Some(replay)) = (&files.replay, replay) {
        write(path, &replay.to_json())?;
    }
    if let (Some(path), Some(replay)) = (&files.html, replay) {
        write(path, &replay.to_html())?;
    }
    Ok(if outcomes.faults.iter().any(Option::is_some) { FAULT } else { OK })
}

/// What `profeta match` prints: both scores, faults, the winner.
pub fn summary(outcomes: &Outcomes, names: [&str; 2], settings: &Settings) -> String {
    let mut text = format!("match on {} (seed {}):\n", settings.config, settings.seed);
    for team in Team::ALL {
        let name = names[team.index()];
        let grams = outcomes.scores.get(team);
        text.push_str(&format!("  {:<6} {name:<20} {grams:>5} g\n", team.name()));
    }
    for team in Team::ALL {
        if let Some((ms, fault)) = &outcomes.faults[team.index()] {
            let at = f64::from(*ms) / 1000.0;
            let fault = crate::terminal::one_line(fault);
            text.push_str(&format!("  {} stopped at {at:.2} s: {fault}\n", team.name()));
        }
    }
    match outcomes.winner() {
        Some(team) => {
            let (w, l) = (outcomes.scores.get(team), outcomes.scores.get(team.other()));
            let name = names[team.index()];
            text.push_str(&format!("{} ({name}) wins, {w} g to {l} g\n", team.name()));
        }
        None => text.push_str(&format!("draw, {} g each\n", outcomes.scores.blue)),
    }
    text
}

/// `profeta replay FILE -o PAGE`.
pub fn replay_command(replay: &Path, output: &Path, out: &mut dyn Write) -> Result<u8, String> {
    writable(output)?;
    let json = crate::files::read_text(replay)
        .map_err(|e| format!("cannot read replay {}: {e}", replay.display()))?;
    let replay = Replay::from_json(&json).map_err(|e| format!("{}: {e}", replay.display()))?;
    write(output, &replay.to_html())?;
    writeln!(out, "wrote {}", output.display()).map_err(|e| e.to_string())?;
    Ok(OK)
}

/// Refuses a path whose directory does not exist, or that is a directory.
pub(crate) fn writable(path: &Path) -> Result<(), String> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(format!("cannot write {}: no directory {}", path.display(), dir.display()));
    }
    if path.is_dir() {
        return Err(format!("cannot write {}: it is a directory", path.display()));
    }
    Ok(())
}

pub(crate) fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
