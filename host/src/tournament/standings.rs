//! The table: per strategy, matches, wins, draws, losses, mean score, faults and a rating.
//!
//! The rating is Weng-Lin's (the Bayesian rating behind OpenSkill, from the `skillratings`
//! crate): every strategy starts at 25 ± 8.33, and each match updates both players' rating
//! (mu) and its uncertainty (sigma). Matches are applied one by one in schedule-index order,
//! so the same results always give the same ratings, however they were played.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};
use skillratings::Outcomes;
use skillratings::weng_lin::{WengLinConfig, WengLinRating, weng_lin};

use super::Tournament;
use super::results::MatchResult;

/// One strategy's line in the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Standing {
    /// The strategy.
    pub name: String,
    /// Matches played.
    pub matches: u32,
    /// Matches won (more grams in its bin than the opponent's).
    pub wins: u32,
    /// Matches drawn.
    pub draws: u32,
    /// Matches lost.
    pub losses: u32,
    /// Mean grams scored per match.
    pub mean_score: f64,
    /// Matches in which the strategy faulted.
    pub faults: u32,
    /// Weng-Lin rating (mu).
    pub rating: f64,
    /// The rating's uncertainty (sigma): one standard deviation.
    pub uncertainty: f64,
}

/// One strategy's counts while the matches are gone through.
#[derive(Default)]
struct Tally {
    matches: u32,
    wins: u32,
    draws: u32,
    losses: u32,
    grams: u64,
    faults: u32,
    rating: WengLinRating,
}

impl Tally {
    /// Counts one match in which the strategy scored `mine` against `theirs`.
    fn count(&mut self, mine: u32, theirs: u32, faulted: bool) {
        self.matches += 1;
        self.grams += u64::from(mine);
        match mine.cmp(&theirs) {
            Ordering::Greater => self.wins += 1,
            Ordering::Less => self.losses += 1,
            Ordering::Equal => self.draws += 1,
        }
        self.faults += u32::from(faulted);
    }

    fn standing(&self, name: &str) -> Standing {
        let mean_score =
            if self.matches == 0 { 0.0 } else { self.grams as f64 / f64::from(self.matches) };
        Standing {
            name: name.into(),
            matches: self.matches,
            wins: self.wins,
            draws: self.draws,
            losses: self.losses,
            mean_score,
            faults: self.faults,
            rating: self.rating.rating,
            uncertainty: self.rating.uncertainty,
        }
    }
}

/// The table of `matches` (in index order), best rating first (ties by name).
pub fn standings(tournament: &Tournament, matches: &[MatchResult]) -> Vec<Standing> {
    let names: Vec<&str> = tournament.strategies.iter().map(|e| e.name.as_str()).collect();
    let position = |name: &str| names.iter().position(|n| *n == name).expect("an entrant");
    let mut tallies: Vec<Tally> = names.iter().map(|_| Tally::default()).collect();
    let config = WengLinConfig::new();
    for m in matches {
        let (b, y) = (position(&m.blue), position(&m.yellow));
        let (blue, yellow) = (m.score.blue, m.score.yellow);
        let outcome = match blue.cmp(&yellow) {
            Ordering::Greater => Outcomes::WIN,
            Ordering::Less => Outcomes::LOSS,
            Ordering::Equal => Outcomes::DRAW,
        };
        let (rb, ry) = weng_lin(&tallies[b].rating, &tallies[y].rating, &outcome, &config);
        (tallies[b].rating, tallies[y].rating) = (rb, ry);
        tallies[b].count(blue, yellow, m.faults.blue.is_some());
        tallies[y].count(yellow, blue, m.faults.yellow.is_some());
    }
    let mut rows: Vec<Standing> = names.iter().zip(&tallies).map(|(n, t)| t.standing(n)).collect();
    rows.sort_by(|a, b| b.rating.total_cmp(&a.rating).then_with(|| a.name.cmp(&b.name)));
    rows
}

/// The table as `profeta tournament` prints it.
pub fn render(tournament: &Tournament, table: &[Standing]) -> String {
    let seeds: Vec<String> = tournament.seeds.iter().map(u64::to_string).collect();
    let mut text = format!(
        "tournament: {} strategies, {} configuration(s), seed(s) {}, {} steps: {} matches\n",
        tournament.strategies.len(),
        tournament.configs.len(),
        seeds.join(","),
        tournament.rules.steps,
        tournament.schedule().len()
    );
    let width = table.iter().map(|r| r.name.len()).max().unwrap_or(0).max("strategy".len());
    text.push_str(&format!(
        "  {:<width$}  matches  wins  draws  losses  mean g  faults  rating\n",
        "strategy"
    ));
    for r in table {
        text.push_str(&format!(
            "  {:<width$}  {:>7}  {:>4}  {:>5}  {:>6}  {:>6.1}  {:>6}  {:.1} ± {:.1}\n",
            r.name,
            r.matches,
            r.wins,
            r.draws,
            r.losses,
            r.mean_score,
            r.faults,
            r.rating,
            r.uncertainty
        ));
    }
    text.push_str(
        "rating: Weng-Lin mu ± sigma (start 25.0 ± 8.3), matches applied in schedule order\n",
    );
    text
}
