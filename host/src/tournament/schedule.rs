//! The matches of a tournament, numbered, and shards: slices of them for other machines.

use std::fmt;
use std::str::FromStr;

use profeta_sim::FieldConfig;
use serde::{Deserialize, Serialize};

use super::Tournament;

/// One match of a tournament: who plays which side, where, with which seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pairing {
    /// The match's place in the schedule, from 0.
    pub index: usize,
    /// The blue strategy, as an index into [`Tournament::strategies`].
    pub blue: usize,
    /// The yellow strategy.
    pub yellow: usize,
    /// The field configuration.
    pub config: FieldConfig,
    /// The match seed.
    pub seed: u64,
}

impl Tournament {
    /// Every match, in index order: for each seed, for each configuration, every ordered pair
    /// of different strategies (blue first, in the order given), so each pair meets on both
    /// sides of every configuration.
    pub fn schedule(&self) -> Vec<Pairing> {
        let n = self.strategies.len();
        let mut matches = Vec::new();
        for &seed in &self.seeds {
            for &config in &self.configs {
                for blue in 0..n {
                    for yellow in (0..n).filter(|&y| y != blue) {
                        let index = matches.len();
                        matches.push(Pairing { index, blue, yellow, config, seed });
                    }
                }
            }
        }
        matches
    }
}

/// Shard `index` of `count` (`--shard I/N`, I from 1): the matches whose index leaves
/// remainder I-1 when divided by N. Striding rather than cutting contiguous blocks gives every
/// shard a similar mix of pairings, configurations and seeds, so shards take similar times.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` (1 to `count`) of `count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 {
            return Err(format!("shard `{index}/{count}`: there must be at least one shard"));
        }
        if !(1..=count).contains(&index) {
            return Err(format!("shard `{index}/{count}`: I must be 1 to {count}"));
        }
        Ok(Shard { index, count })
    }

    /// The shard of `count` that match `match_index` belongs to.
    pub fn of(match_index: usize, count: usize) -> Shard {
        Shard { index: match_index % count + 1, count }
    }

    /// The number of shards the tournament is cut into.
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether the match with schedule index `match_index` belongs to this shard.
    pub fn contains(self, match_index: usize) -> bool {
        match_index % self.count == self.index - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Shard, String> {
        let bad = || format!("shard `{text}` is not I/N (for example 2/8: the second of 8 shards)");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (i, n) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        Shard::new(i, n)
    }
}

impl TryFrom<String> for Shard {
    type Error = String;

    fn try_from(text: String) -> Result<Shard, String> {
        text.parse()
    }
}

impl From<Shard> for String {
    fn from(shard: Shard) -> String {
        shard.to_string()
    }
}

/// The most seeds one tournament plays.
pub const MAX_SEEDS: u64 = 100_000;

/// Parses `--seeds`: a count `N` (seeds 0 to N-1), or a comma-separated list of seeds and
/// inclusive ranges `A-B` (`7-7` is seed 7 alone), at most [`MAX_SEEDS`] of them. The seeds
/// come back ascending; one listed twice is refused.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, String> {
    let number = |t: &str| {
        t.trim().parse::<u64>().map_err(|_| format!("seeds `{text}`: `{t}` is not a whole number"))
    };
    let too_many = || {
        format!(
            "seeds `{text}`: at most {MAX_SEEDS} seeds in one tournament (each plays every match again)"
        )
    };
    if !text.contains([',', '-']) {
        let count = number(text)?;
        if count == 0 {
            return Err("--seeds 0 plays nothing: give a count of 1 or more, or a list".into());
        }
        if count > MAX_SEEDS {
            return Err(too_many());
        }
        return Ok((0..count).collect());
    }
    let mut seeds = Vec::new();
    for item in text.split(',').filter(|t| !t.trim().is_empty()) {
        let (from, to) = match item.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => (number(item)?, number(item)?),
        };
        if from > to {
            return Err(format!("seeds `{text}`: the range `{item}` is empty"));
        }
        // Counted before anything is listed: a range may hold every u64.
        if (to - from).saturating_add(1).saturating_add(seeds.len() as u64) > MAX_SEEDS {
            return Err(too_many());
        }
        seeds.extend(from..=to);
    }
    seeds.sort_unstable();
    if let Some(w) = seeds.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("seeds `{text}`: seed {} is listed twice", w[0]));
    }
    Ok(seeds)
}

/// Parses `--configs`: `all`, or a comma-separated list of SIDE:CENTRE configurations, kept in
/// the order of [`FieldConfig::all`]; one listed twice is refused.
pub fn parse_configs(text: &str) -> Result<Vec<FieldConfig>, String> {
    if text.trim() == "all" {
        return Ok(FieldConfig::all().collect());
    }
    let mut configs = Vec::new();
    for item in text.split(',') {
        let config: FieldConfig =
            item.parse().map_err(|e: profeta_sim::FieldConfigError| e.to_string())?;
        if configs.contains(&config) {
            return Err(format!("configuration {config} is listed twice"));
        }
        configs.push(config);
    }
    configs.sort_unstable();
    Ok(configs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_matches_without_overlap() {
        let shards: Vec<Shard> = (1..=3).map(|i| Shard::new(i, 3).unwrap()).collect();
        for m in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.contains(m)).count(), 1, "match {m}");
        }
        assert!(shards[0].contains(0) && shards[1].contains(1) && shards[0].contains(3));
    }

    #[test]
    fn shard_specs_out_of_range_are_refused() {
        assert_eq!("2/4".parse::<Shard>().unwrap().to_string(), "2/4");
        assert!("0/2".parse::<Shard>().unwrap_err().contains("I must be 1 to 2"));
        assert!("3/2".parse::<Shard>().unwrap_err().contains("I must be 1 to 2"));
        assert!("1/0".parse::<Shard>().unwrap_err().contains("at least one shard"));
        assert!("two".parse::<Shard>().unwrap_err().contains("is not I/N"));
    }

    #[test]
    fn seeds_are_a_count_or_a_list() {
        assert_eq!(parse_seeds("3").unwrap(), [0, 1, 2]);
        assert_eq!(parse_seeds("9,2-4").unwrap(), [2, 3, 4, 9]);
        assert_eq!(parse_seeds("7-7").unwrap(), [7]);
        assert!(parse_seeds("1,1").unwrap_err().contains("seed 1 is listed twice"));
        assert!(parse_seeds("0").is_err());
        assert!(parse_seeds("x").unwrap_err().contains("`x` is not a whole number"));
    }

    /// Issue 19, finding 7: `--seeds 18446744073709551615` tried to list every seed.
    #[test]
    fn too_many_seeds_are_refused_before_they_are_listed() {
        let limit = format!("at most {MAX_SEEDS} seeds in one tournament");
        for text in ["18446744073709551615", "0-18446744073709551615", "5,0-99999", "100001"] {
            assert!(parse_seeds(text).unwrap_err().contains(&limit), "{text}");
        }
        assert_eq!(parse_seeds("100000").unwrap().len(), 100_000);
        assert_eq!(parse_seeds("0-99999").unwrap().len(), 100_000);
    }

    #[test]
    fn configs_are_all_or_a_list_in_card_order() {
        assert_eq!(parse_configs("all").unwrap().len(), 36);
        let two = parse_configs("4:2,1:3").unwrap();
        assert_eq!(two.iter().map(|c| c.to_string()).collect::<Vec<_>>(), ["1:3", "4:2"]);
        assert!(parse_configs("1:1,1:1").unwrap_err().contains("listed twice"));
        assert!(parse_configs("0:1").is_err());
    }
}
