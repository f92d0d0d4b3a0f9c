//! The conformance program `asl/error_annotations.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/error_annotations.asl")
}

profeta_sdk::export_strategy!(strategy);
