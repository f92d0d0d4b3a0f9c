//! The conformance program `asl/goals.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/goals.asl")
}

profeta_sdk::export_strategy!(strategy);
