//! A strategy that does nothing: no beliefs, no goals, no plans. Its robot stays in its start
//! area for the whole match, so it scores nothing and never gets in the way, and it is the
//! least opponent every other strategy has to beat.

use profeta_sdk::Strategy;

/// The empty strategy.
pub fn strategy() -> Strategy {
    Strategy::new()
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    #[test]
    fn the_program_is_empty() {
        let compiled = super::strategy().compile();
        assert_eq!(compiled.to_source(), "");
        assert!(compiled.program.actions.is_empty());
    }
}
