//! The six reference benchmark programs of `bench/programs` (copies of `../shared/bench`), each
//! built at its own size into a strategy component of its own (the crate's examples), so that
//! `cargo bench -p profeta-tests --bench components` can run them through the sandbox next to
//! the engine alone.
