fn main() {
    let _ = profeta_sdk::include_asl!("include_asl_error.asl");
}
