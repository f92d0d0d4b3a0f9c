//! The table: per strategy, matches, wins, draws, losses, mean score, faults and a rating.
//!
//! The rating is Weng-Lin's (the Bayesian rating behind OpenSkill, from the `skillratings`
//! crate): every strategy starts at 25 ± 8.33, and each match updates both players' rating
//! (mu) and its uncertainty (sigma). Matches are applied one by one in schedule-index order,
//! so the same results always give the same ratings, however they were played.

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

/// The table of `matches` (in index order), best rating first (ties by name).
pub fn standings(tournament: &Tournament, matches: &[MatchResult]) -> Vec<Standing> {
    let mut rows: Vec<Standing> = tournament
        .strategies
        .iter()
        .map(|e| Standing {
            name: e.name.clone(),
            matches: 0,
            wins: 0,
            draws: 0,
            losses: 0,
            mean_score: 0.0,
            faults: 0,
            rating: 0.0,
            uncertainty: 0.0,
        })
        .collect();
    let mut ratings = vec![WengLinRating::new(); rows.len()];
    let mut grams = vec![0u64; rows.len()];
    let config = WengLinConfig::new();
    let position = |name: &str| rows.iter().position(|r| r.name == name);
    let sides: Vec<(usize, usize)> = matches
        .iter()
        .map(|m| {
            (position(&m.blue).expect("blue entered"), position(&m.yellow).expect("yellow entered"))
        })
        .collect();
    for (m, &(b, y)) in matches.iter().zip(&sides) {
        let (blue, yellow) = (m.score.blue, m.score.yellow);
        let outcome = match blue.cmp(&yellow) {
            std::cmp::Ordering::Greater => Outcomes::WIN,
            std::cmp::Ordering::Less => Outcomes::LOSS,
            std::cmp::Ordering::Equal => Outcomes::DRAW,
        };
        (ratings[b], ratings[y]) = weng_lin(&ratings[b], &ratings[y], &outcome, &config);
        for (i, mine, theirs, fault) in
            [(b, blue, yellow, &m.faults.blue), (y, yellow, blue, &m.faults.yellow)]
        {
            let row = &mut rows[i];
            row.matches += 1;
            grams[i] += u64::from(mine);
            match mine.cmp(&theirs) {
                std::cmp::Ordering::Greater => row.wins += 1,
                std::cmp::Ordering::Less => row.losses += 1,
                std::cmp::Ordering::Equal => row.draws += 1,
            }
            row.faults += u32::from(fault.is_some());
        }
    }
    for (i, row) in rows.iter_mut().enumerate() {
        row.mean_score =
            if row.matches == 0 { 0.0 } else { grams[i] as f64 / f64::from(row.matches) };
        (row.rating, row.uncertainty) = (ratings[i].rating, ratings[i].uncertainty);
    }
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
