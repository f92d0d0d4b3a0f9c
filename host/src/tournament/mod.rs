//! `profeta tournament`: every pair of strategies, both sides, over field configurations and
//! seeds; a table of results with ratings, and the results as JSON.
//!
//! A [`Tournament`] is everything that decides its results: the strategies (by name and the
//! blake3 hash of their components), the configurations, the seeds and the match [`Rules`].
//! Its [`schedule`](Tournament::schedule) numbers the matches; everything downstream is keyed
//! by that index, so results depend neither on how many threads play them nor on the order in
//! which they finish, nor on how the tournament was cut into shards:
//!
//! - [`schedule`]: the matches in index order, and [`Shard`], one slice of them.
//! - [`play`]: loads the strategies once and plays matches in parallel, fresh instances each.
//! - [`standings`]: the table, ratings applied in match-index order.
//! - [`results`]: the JSON file (a whole tournament or a shard) and the merge of shards.

pub mod play;
pub mod results;
pub mod schedule;
pub mod standings;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use profeta_sim::FieldConfig;
use serde::{Deserialize, Serialize};

use crate::arena::Settings;
use crate::cli::{FAULT, OK};
use crate::sandbox::Limits;
use results::Results;
pub use schedule::{Pairing, Shard};

/// One strategy in a tournament, as its results record it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Entrant {
    /// The strategy's name (its file stem), as in the table.
    pub name: String,
    /// The blake3 hash of its component file, in hex.
    pub blake3: String,
}

/// How every match of a tournament is played, apart from configuration and seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rules {
    /// Physics steps per match (9000 for the full 90 s).
    pub steps: u32,
    /// Reasoning cycles per robot per step.
    pub cycles_per_step: u32,
    /// Sensor noise: standard deviation of positions in mm, `None` for exact sensors.
    pub noise_mm: Option<f64>,
    /// The `--limit` changes from the default limits, by name.
    pub limits: BTreeMap<String, u64>,
}

impl Rules {
    /// The settings of one match under these rules.
    pub fn settings(&self, config: FieldConfig, seed: u64) -> Settings {
        let mut settings = Settings::new(config);
        settings.seed = seed;
        settings.noise_mm = self.noise_mm;
        settings.cycles_per_step = self.cycles_per_step;
        settings.steps = self.steps;
        settings.replay = false;
        settings
    }
}

/// Everything that decides a tournament's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tournament {
    /// The strategies, in the order given.
    pub strategies: Vec<Entrant>,
    /// The field configurations played.
    pub configs: Vec<FieldConfig>,
    /// The seeds played (sensor noise and the strategies' randomness), ascending.
    pub seeds: Vec<u64>,
    /// How each match is played.
    pub rules: Rules,
}

impl Tournament {
    /// What differs between two tournaments, in words, or `None` if they are the same.
    pub fn difference(&self, other: &Tournament) -> Option<String> {
        if self.strategies != other.strategies {
            let list = |t: &Tournament| {
                let names: Vec<String> = t
                    .strategies
                    .iter()
                    .map(|e| format!("{} {}", e.name, &e.blake3[..e.blake3.len().min(12)]))
                    .collect();
                names.join(", ")
            };
            return Some(format!("strategies [{}] vs [{}]", list(self), list(other)));
        }
        if self.configs != other.configs {
            let list = |t: &Tournament| t.configs.len().to_string();
            return Some(format!("configurations ({} vs {})", list(self), list(other)));
        }
        if self.seeds != other.seeds {
            return Some(format!("seeds {:?} vs {:?}", self.seeds, other.seeds));
        }
        let rules = |t: &Tournament| serde_json::to_string(&t.rules).expect("rules serialise");
        (self.rules != other.rules)
            .then(|| format!("match settings {} vs {}", rules(self), rules(other)))
    }
}

/// What `profeta tournament` was asked to do.
pub struct Request {
    /// The strategy components.
    pub strategies: Vec<PathBuf>,
    /// The field configurations (all 36 by default).
    pub configs: Vec<FieldConfig>,
    /// The seeds, ascending.
    pub seeds: Vec<u64>,
    /// How each match is played.
    pub rules: Rules,
    /// The limits the `--limit` changes give.
    pub limits: Limits,
    /// Play only this slice of the matches.
    pub shard: Option<Shard>,
    /// Where to write the results.
    pub json: Option<PathBuf>,
    /// Worker threads.
    pub jobs: usize,
}

/// Plays the tournament (or one shard of it), prints the table and writes the JSON; `Err` is
/// a one-line message about bad input.
pub fn tournament_command(request: &Request, out: &mut dyn Write) -> Result<u8, String> {
    if request.shard.is_some() && request.json.is_none() {
        return Err(
            "--shard needs --json FILE: the shard's results, for `profeta tournament merge`".into(),
        );
    }
    if let Some(path) = &request.json {
        crate::matches::writable(path)?;
    }
    let entrants = play::load(&request.strategies, &request.limits)?;
    let tournament = Tournament {
        strategies: entrants.entrants(),
        configs: request.configs.clone(),
        seeds: request.seeds.clone(),
        rules: request.rules.clone(),
    };
    let pairings: Vec<Pairing> = tournament
        .schedule()
        .into_iter()
        .filter(|p| request.shard.is_none_or(|s| s.contains(p.index)))
        .collect();
    let played = play::play_all(&entrants, &tournament.rules, &pairings, request.jobs)?;
    let results = Results::new(tournament, request.shard, played);
    report(&results, request.json.as_deref(), out)
}

/// `profeta tournament merge`: combines shards into the results of the whole tournament.
pub fn merge_command(
    shards: &[PathBuf],
    json: Option<&Path>,
    out: &mut dyn Write,
) -> Result<u8, String> {
    if let Some(path) = json {
        crate::matches::writable(path)?;
    }
    let results = results::merge(shards)?;
    report(&results, json, out)
}

/// Prints the table (or a shard's summary), writes the JSON, and gives the exit code.
fn report(results: &Results, json: Option<&Path>, out: &mut dyn Write) -> Result<u8, String> {
    let text = match (&results.shard, &results.table) {
        (Some(shard), _) => format!(
            "shard {shard}: played {} of {} matches\n",
            results.matches.len(),
            results.tournament.schedule().len()
        ),
        (None, Some(table)) => standings::render(&results.tournament, table),
        (None, None) => String::new(),
    };
    write!(out, "{text}").map_err(|e| e.to_string())?;
    if let Some(path) = json {
        crate::matches::write(path, &results.to_json())?;
    }
    let faulted =
        results.matches.iter().any(|m| m.faults.blue.is_some() || m.faults.yellow.is_some());
    Ok(if faulted { FAULT } else { OK })
}
