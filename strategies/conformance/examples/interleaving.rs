//! The conformance program `asl/interleaving.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/interleaving.asl")
}

profeta_sdk::export_strategy!(strategy);
