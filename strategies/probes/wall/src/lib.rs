//! A probe of the match loop's durative actions, for the tests: the robot drives at the back
//! wall behind its start area. While that `go_to` is under way, a reactive plan notes that the
//! wall is near; when the wall blocks the robot, the `go_to` fails, and the `-!explore` plan
//! backs off.

profeta_sdk::declare! {
    belief pose(x, y, d);
    belief near_wall;
    belief recovered;
    goal explore;
    action go_to(x, y);
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        !explore.

        +!explore : true <- go_to(250, 2400).
        -!explore : true <- +recovered; go_to(250, 1700).

        +pose(X, Y, D) : Y > 1900 & not near_wall <- +near_wall.
    }
}

profeta_sdk::export_strategy!(strategy);
