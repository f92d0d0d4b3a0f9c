//! profeta's AgentSpeak conformance suite: small Jason programs, one per feature, in `asl/`.
//! Each is built into a strategy component of its own (the crate's examples); the expected
//! output of `profeta run PROGRAM.wasm` is in `asl/PROGRAM.out` (stdout) and, where the
//! program warns, `asl/PROGRAM.err` (lines stderr must contain). `tests/tests/conformance.rs`
//! runs them all.
