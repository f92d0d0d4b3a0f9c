//! WASI's clocks and randomness, made deterministic: the clocks tell match time, and the
//! random sources are seeded when the instance is made, from the match seed. A std Rust guest that calls `Instant::now()`,
//! `SystemTime::now()` or a hash map's `RandomState` gets the same answers in every replay of
//! a match.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Match time in milliseconds, shared between a guest's store and its WASI clocks.
#[derive(Clone, Debug, Default)]
pub struct MatchClock(Arc<AtomicU64>);

impl MatchClock {
    /// Sets the time the clocks tell from now on.
    pub fn set(&self, ms: u64) {
        self.0.store(ms, Ordering::Relaxed);
    }

    fn ms(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }
}

/// The wall clock reads the Unix epoch plus match time: strategies never see the date.
impl wasmtime_wasi::HostWallClock for MatchClock {
    fn resolution(&self) -> Duration {
        Duration::from_millis(1)
    }
    fn now(&self) -> Duration {
        Duration::from_millis(self.ms())
    }
}

impl wasmtime_wasi::HostMonotonicClock for MatchClock {
    fn resolution(&self) -> u64 {
        1_000_000
    }
    fn now(&self) -> u64 {
        self.ms().saturating_mul(1_000_000)
    }
}

/// WASI's three random sources for an instance whose match seed is `seed`: secure, insecure,
/// and the insecure seed (what std's hash maps take their keys from). Each differs from the
/// others and from the same source under another seed.
pub fn random_sources(seed: u64) -> (StdRng, StdRng, u128) {
    let mut root = StdRng::seed_from_u64(seed);
    let secure = StdRng::seed_from_u64(root.next_u64());
    let insecure = StdRng::seed_from_u64(root.next_u64());
    let keys = (u128::from(root.next_u64()) << 64) | u128::from(root.next_u64());
    (secure, insecure, keys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasmtime_wasi::{HostMonotonicClock, HostWallClock};

    #[test]
    fn the_clocks_tell_match_time() {
        let clock = MatchClock::default();
        clock.set(1_500);
        assert_eq!(HostWallClock::now(&clock), Duration::from_millis(1_500));
        assert_eq!(HostMonotonicClock::now(&clock), 1_500_000_000);
    }

    #[test]
    fn a_seed_fixes_every_source() {
        let draw = |seed| {
            let (mut secure, mut insecure, keys) = random_sources(seed);
            (secure.next_u64(), insecure.next_u64(), keys)
        };
        let seven = draw(7);
        assert_eq!(draw(7), seven);
        let eight = draw(8);
        assert!(eight.0 != seven.0 && eight.1 != seven.1 && eight.2 != seven.2);
        assert_ne!(seven.0, seven.1, "secure and insecure streams differ");
    }
}
