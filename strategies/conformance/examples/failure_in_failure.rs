//! The conformance program `asl/failure_in_failure.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/failure_in_failure.asl")
}

profeta_sdk::export_strategy!(strategy);
