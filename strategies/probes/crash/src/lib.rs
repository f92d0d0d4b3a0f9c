//! A probe of faults in a match, for the tests: the robot drives towards the front of the
//! table, and once it has left its start area a Rust action panics. The host must stop the
//! strategy and the robot, and play on.

profeta_sdk::declare! {
    belief pose(x, y, d);
    goal go;
    action go_to(x, y);
    action explode => blow_up;
}

fn blow_up() -> Result<(), String> {
    panic!("the strategy's code fell over");
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        !go.
        +!go : true <- go_to(250, 600).
        +pose(X, Y, D) : Y < 1500 <- explode.
    }
}

profeta_sdk::export_strategy!(strategy);
