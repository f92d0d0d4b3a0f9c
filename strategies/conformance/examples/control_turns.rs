//! The conformance program `asl/control_turns.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/control_turns.asl")
}

profeta_sdk::export_strategy!(strategy);
