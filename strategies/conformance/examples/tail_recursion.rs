//! The conformance program `asl/tail_recursion.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/tail_recursion.asl")
}

profeta_sdk::export_strategy!(strategy);
