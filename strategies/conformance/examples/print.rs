//! The conformance program `asl/print.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/print.asl")
}

profeta_sdk::export_strategy!(strategy);
