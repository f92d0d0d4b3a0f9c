//! The conformance program `asl/unhandled.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/unhandled.asl")
}

profeta_sdk::export_strategy!(strategy);
