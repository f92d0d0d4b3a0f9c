//! The conformance program `asl/findall_order.asl` as a strategy component.

/// The program.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::include_asl!("asl/findall_order.asl")
}

profeta_sdk::export_strategy!(strategy);
