//! The conformance program `asl/arithmetic_limits.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/arithmetic_limits.asl")
}

profeta_sdk::export_strategy!(strategy);
