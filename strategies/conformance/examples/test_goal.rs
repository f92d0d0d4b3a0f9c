//! The conformance program `asl/test_goal.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/test_goal.asl")
}

profeta_sdk::export_strategy!(strategy);
