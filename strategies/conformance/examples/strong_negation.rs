//! The conformance program `asl/strong_negation.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/strong_negation.asl")
}

profeta_sdk::export_strategy!(strategy);
