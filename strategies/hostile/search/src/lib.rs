//! Plans that make the engine do unbounded work inside one reasoning cycle, with no wasm code
//! running, so that fuel never sees it (`search.asl`):
//!
//! - `shared`: a term of 2^30 nodes built by unification, its parts shared, then printed:
//!   stopped when a term built to be compared grows past 16 times `term-nodes`;
//! - `same`: two terms of 2^60 nodes, their parts shared, unified: stopped by `work-per-cycle`;
//! - `cross`: a context tried over 10^10 combinations of beliefs: stopped by
//!   `matches-per-cycle`;
//! - `descend`: a rule calling itself forever: stopped by `rule-depth`;
//! - `nest`: a goal whose argument grows a level each time: stopped by `term-depth`;
//! - `double`: a list and a string doubled at each step: stopped by `term-nodes`, or
//!   `term-bytes` when the nodes allowed are many;
//!
//! - `deep(N)`: a rule of 12 literals calling itself N deep: it runs at 999, and a million
//!   goes past `rule-depth`.
//!
//! Each is a component of its own, an example of this crate: `search` runs the goal a
//! scenario posts (`strategies/hostile/scenarios/search-*.json`); `match_same`, `match_deep`,
//! `match_nest` and `match_double` start with one, for a match or a tournament, which post no
//! goal. The host must stop each with a fault naming the quota and the plan, at the same
//! cycle in every run, and go on.

use profeta_sdk::Strategy;

/// The program of `search.asl`, whose goals come from outside.
pub fn strategy() -> Strategy {
    profeta_sdk::include_asl!("search.asl")
}

/// The program of `search.asl` with `!goal.` as its initial goal.
pub fn starting_with(goal: &str) -> Strategy {
    let source = format!("{}\n!{goal}.\n", include_str!("../search.asl"));
    let agent = profeta_sdk::syntax::parse_agent(&source).expect("search.asl parses");
    Strategy::from_agent(agent)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_starting_goal_is_the_program_and_one_goal_more() {
        let plain = super::strategy().compile().program;
        let started = super::starting_with("deep(1000000)").compile().program;
        assert_eq!((plain.plans.len(), plain.goals.len()), (started.plans.len(), 0));
        assert_eq!(started.goals.len(), 1);
    }
}
