//! A probe of the sandbox's clocks, for the tests: three seconds into the match a Rust action
//! reads the standard library's clocks and randomness (WASI's) and logs what they give. They must tell match
//! time, the same in every run, and the randomness behind a hash map must follow the match seed.

use std::time::{SystemTime, UNIX_EPOCH};

profeta_sdk::declare! {
    belief time_left(s);
    belief told;
    action tell_time => tell;
}

fn tell() -> Result<(), String> {
    let wall = SystemTime::now().duration_since(UNIX_EPOCH).map_err(|e| e.to_string())?;
    profeta_sdk::host::info(&format!("match time {} ms", wall.as_millis()));
    // A hash map's keys come from WASI's randomness: seeded by the match.
    let keys = std::hash::BuildHasher::hash_one(&std::collections::hash_map::RandomState::new(), 0);
    profeta_sdk::host::info(&format!("hash keys {keys:016x}"));
    Ok(())
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        +time_left(S) : S < 88 & not told <- +told; tell_time.
    }
}

profeta_sdk::export_strategy!(strategy);
