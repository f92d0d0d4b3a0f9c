//! The conformance program `asl/annotations.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/annotations.asl")
}

profeta_sdk::export_strategy!(strategy);
