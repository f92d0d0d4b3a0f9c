//! The reference program `bench/programs/plans.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("../../bench/programs/plans.asl")
}

profeta_sdk::export_strategy!(strategy);
