//! The results file: a whole tournament (with its table) or one shard of it, and the merge
//! of shards into the file an unsharded run writes.

use std::path::PathBuf;

use profeta_sim::{FieldConfig, Scores};
use serde::{Deserialize, Serialize};

use super::standings::{self, Standing};
use super::{Pairing, Shard, Tournament};

/// The `format` every results file carries; a file with another is refused.
pub const FORMAT: &str = "profeta-tournament/1";

/// The fault that stopped a strategy in a match.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FaultRecord {
    /// Match time of the fault, in ms.
    pub at_ms: u32,
    /// The fault, on one line.
    pub message: String,
}

/// Each side's fault, if any.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Faults {
    /// Blue's fault.
    pub blue: Option<FaultRecord>,
    /// Yellow's fault.
    pub yellow: Option<FaultRecord>,
}

/// One match played.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MatchResult {
    /// The match's index in the schedule.
    pub index: usize,
    /// The blue strategy's name.
    pub blue: String,
    /// The yellow strategy's name.
    pub yellow: String,
    /// The field configuration.
    pub config: FieldConfig,
    /// The match seed.
    pub seed: u64,
    /// Grams in each bin at the end.
    pub score: Scores,
    /// Faults that stopped a strategy during the match.
    pub faults: Faults,
}

impl MatchResult {
    /// Whether this is the result of `pairing` in `tournament`.
    fn fits(&self, pairing: &Pairing, tournament: &Tournament) -> bool {
        let name = |i: usize| tournament.strategies[i].name.as_str();
        self.index == pairing.index
            && self.blue == name(pairing.blue)
            && self.yellow == name(pairing.yellow)
            && self.config == pairing.config
            && self.seed == pairing.seed
    }
}

/// What `profeta tournament --json` writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// Always [`FORMAT`].
    pub format: String,
    /// What was played.
    pub tournament: Tournament,
    /// The slice played, for a shard; absent for a whole tournament.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// The matches played, in index order.
    pub matches: Vec<MatchResult>,
    /// The table, for a whole tournament; absent for a shard.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<Vec<Standing>>,
}

impl Results {
    /// The results of `matches` (in index order) of `tournament`, or of one shard of it.
    pub fn new(tournament: Tournament, shard: Option<Shard>, matches: Vec<MatchResult>) -> Results {
        let table = shard.is_none().then(|| standings::standings(&tournament, &matches));
        Results { format: FORMAT.into(), tournament, shard, matches, table }
    }

    /// The JSON text, pretty-printed, with a final newline; the same results, the same bytes.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("results serialise");
        text.push('\n');
        text
    }

    /// Reads a results file.
    pub fn read(path: &std::path::Path) -> Result<Results, String> {
        let shown = path.display();
        let text = crate::files::read_capped(path, crate::files::TEXT_LIMIT)
            .map_err(|e| format!("cannot read {shown}: {e}"))?;
        let value: serde_json::Value = serde_json::from_slice(&text)
            .map_err(|e| format!("{shown} is not a tournament results file: {e}"))?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(format!("{shown} is not a tournament results file (no format `{FORMAT}`)"));
        }
        serde_json::from_value(value).map_err(|e| format!("{shown}: {e}"))
    }
}

/// Merges shard files (or any results files of one tournament) into the results of the whole
/// tournament, refusing files of different tournaments and reporting missing or duplicate
/// matches.
pub fn merge(paths: &[PathBuf]) -> Result<Results, String> {
    let mut files = Vec::new();
    for path in paths {
        files.push((path, Results::read(path)?));
    }
    let Some(((first_path, first), rest)) = files.split_first() else {
        return Err("merge needs at least one shard file".into());
    };
    for (path, results) in rest {
        if let Some(what) = first.tournament.difference(&results.tournament) {
            return Err(format!(
                "{} and {} are shards of different tournaments: {what}",
                first_path.display(),
                path.display()
            ));
        }
    }
    let tournament = first.tournament.clone();
    let schedule = tournament.schedule();
    let mut slots: Vec<Option<(&PathBuf, &MatchResult)>> = vec![None; schedule.len()];
    for (path, results) in &files {
        for m in &results.matches {
            let Some(pairing) = schedule.get(m.index).filter(|p| m.fits(p, &tournament)) else {
                return Err(format!(
                    "{}: match {} is not in the tournament's schedule",
                    path.display(),
                    m.index
                ));
            };
            if let Some((earlier, _)) = slots[pairing.index] {
                let (a, b) = (earlier.display(), path.display());
                return Err(format!(
                    "match {} is in both {a} and {b}: merge each shard once",
                    m.index
                ));
            }
            slots[pairing.index] = Some((path, m));
        }
    }
    let missing: Vec<usize> = (0..slots.len()).filter(|&i| slots[i].is_none()).collect();
    if !missing.is_empty() {
        let (n, total, which) = (missing.len(), schedule.len(), abridged(&missing));
        let hint = left_out(&files, &missing).unwrap_or("is a shard left out?".into());
        return Err(format!("{n} of {total} matches are missing ({which}): {hint}"));
    }
    let matches = slots.into_iter().flatten().map(|(_, m)| m.clone()).collect();
    Ok(Results::new(tournament, None, matches))
}

/// Which shards are missing, when every file is a shard of the same count: `shard 2/3 is
/// not given`.
fn left_out(files: &[(&PathBuf, Results)], missing: &[usize]) -> Option<String> {
    let count = files.first()?.1.shard?.count();
    if files.iter().any(|(_, r)| r.shard.is_none_or(|s| s.count() != count)) {
        return None;
    }
    let mut shards: Vec<String> = Vec::new();
    for &m in missing {
        let shard = Shard::of(m, count).to_string();
        if !shards.contains(&shard) {
            shards.push(shard);
        }
    }
    Some(format!("shard {} not given", shards.join(", ")))
}

/// The first few numbers of a list, for an error message.
fn abridged(numbers: &[usize]) -> String {
    let shown: Vec<String> = numbers.iter().take(8).map(usize::to_string).collect();
    let more = if numbers.len() > 8 { ", ..." } else { "" };
    format!("{}{more}", shown.join(", "))
}
