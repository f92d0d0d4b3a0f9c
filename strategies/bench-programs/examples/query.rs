//! The reference program `bench/programs/query.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("../../bench/programs/query.asl")
}

profeta_sdk::export_strategy!(strategy);
