//! The conformance program `asl/wait.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/wait.asl")
}

profeta_sdk::export_strategy!(strategy);
