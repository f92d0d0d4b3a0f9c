//! The conformance program `asl/expressions.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/expressions.asl")
}

profeta_sdk::export_strategy!(strategy);
