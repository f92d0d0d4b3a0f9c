//! `search.asl` starting with `!deep(1000000)`, for a match or a tournament.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    hostile_search::starting_with("deep(1000000)")
}

profeta_sdk::export_strategy!(strategy);
