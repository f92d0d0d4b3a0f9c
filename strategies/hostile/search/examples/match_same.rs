//! `search.asl` starting with `!same`, for a match or a tournament.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    hostile_search::starting_with("same")
}

profeta_sdk::export_strategy!(strategy);
