//! A probe of the robot's WIT interfaces, for the tests: a Rust action drives the robot with
//! `robot::go_to`, so it lasts until the robot has arrived (the belief added after it in the
//! same plan body comes only then); another Rust action reads `robot::pose()` and
//! `robot::readings()` and logs them. Then a guard tries to move the robot, which faults the
//! strategy: guards must not move the robot.
//!
//! Played as yellow, it checks the rest: a Rust action that issues two commands fails as soon
//! as one fails (`unload` away from a bin), the `-!drive` plan then drives (mirrored: every
//! strategy sees the table as blue), and an action that issues too many commands faults the
//! strategy.
//!
//! Under `profeta run` there is no robot, and the first Rust action faults the strategy.

use profeta_sdk::{host, robot};

profeta_sdk::declare! {
    belief pose(x, y, d);
    belief arrived;
    belief moved_from_guard;
    belief team(t);
    goal drive;
    goal misbehave;
    action drive_to(x: f64, y: f64) => drive_there;
    action drive_and_unload(x: f64, y: f64) => drive_and_unload_there;
    action log_pose => report_pose;
    action flood => flood_commands;
    guard moves_robot(x: i64) => move_from_guard;
}

/// Queues one motion: the action ends when the robot gets there.
fn drive_there(x: f64, y: f64) -> Result<(), String> {
    robot::go_to(x, y);
    Ok(())
}

/// Two commands in two slots: the action waits for both, and fails with the first failure.
fn drive_and_unload_there(x: f64, y: f64) -> Result<(), String> {
    robot::go_to(x, y);
    robot::unload();
    Ok(())
}

/// One command more than a call may issue.
fn flood_commands() -> Result<(), String> {
    for _ in 0..17 {
        robot::stop();
    }
    Ok(())
}

/// Issues nothing, so it ends at once.
fn report_pose() -> Result<(), String> {
    let p = robot::pose();
    let r = robot::readings();
    host::info(&format!(
        "pose {:.0} {:.0} {:.0}, tank {}, {} ms left",
        p.x, p.y, p.heading, r.tank, r.time_left_ms
    ));
    Ok(())
}

/// Wrong on purpose: guards must not move the robot.
fn move_from_guard(_x: i64) -> bool {
    robot::go_to(250.0, 1850.0);
    true
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        !drive.

        +!drive : team(yellow) <- drive_and_unload(400, 1300).
        -!drive : team(yellow) <- drive_to(400, 1300); +arrived; log_pose; flood.
        +!drive : true <- drive_to(400, 1300); +arrived; log_pose; !misbehave.
        +!misbehave : pose(X, Y, D) & moves_robot(X) <- +moved_from_guard.
    }
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    #[test]
    fn the_program_reads_as_written() {
        let source = super::strategy().compile().to_source();
        assert!(
            source.contains("+!drive <- drive_to(400,1300); +arrived; log_pose; !misbehave."),
            "{source}"
        );
    }
}
