//! A reflex for measuring how long a perception takes to become an actuator command: an
//! obstacle seen close by makes the robot brake. In `+obstacle(D)` a Rust guard decides
//! (one call into the component); in `+seen(D)` the same test is AgentSpeak, the baseline.

profeta_sdk::declare! {
    belief obstacle(d);
    belief seen(d);
    action brake(d);
    guard close(d: i64) => is_close;
}

/// Closer than this (mm), the robot brakes.
pub const CLOSE_MM: i64 = 300;

fn is_close(d: i64) -> bool {
    d < CLOSE_MM
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        +obstacle(D) : close(D) <- brake(D).
        +seen(D) : D < 300 <- brake(D).
    }
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    #[test]
    fn close_means_under_the_threshold() {
        assert!(super::is_close(super::CLOSE_MM - 1));
        assert!(!super::is_close(super::CLOSE_MM));
    }
}
