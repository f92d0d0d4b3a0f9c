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
//!   `term-bytes` when the nodes allowed are many.
//!
//! The scenario picks the goal (`strategies/hostile/scenarios/search-*.json`); in a match, the
//! first perception of the robot's pose starts `same`. The host must stop each with a fault
//! naming the quota and the plan, at the same cycle in every run.

/// The program of `search.asl`.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("search.asl")
}

profeta_sdk::export_strategy!(strategy);
