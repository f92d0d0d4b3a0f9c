//! `search.asl` starting with `!nest(z)`, for a match or a tournament.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    hostile_search::starting_with("nest(z)")
}

profeta_sdk::export_strategy!(strategy);
