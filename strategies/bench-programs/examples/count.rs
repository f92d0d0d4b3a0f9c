//! The reference program `bench/programs/count.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("../../bench/programs/count.asl")
}

profeta_sdk::export_strategy!(strategy);
