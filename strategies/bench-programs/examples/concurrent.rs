//! The reference program `bench/programs/concurrent.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("../../bench/programs/concurrent.asl")
}

profeta_sdk::export_strategy!(strategy);
