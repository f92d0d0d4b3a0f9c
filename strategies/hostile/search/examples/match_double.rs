//! `search.asl` starting with `!double([a], "ab")`, for a match or a tournament.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    hostile_search::starting_with("double([a], \"ab\")")
}

profeta_sdk::export_strategy!(strategy);
