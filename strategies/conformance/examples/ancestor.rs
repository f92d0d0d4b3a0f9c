//! The conformance program `asl/ancestor.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/ancestor.asl")
}

profeta_sdk::export_strategy!(strategy);
