//! The robot's actuators as AgentSpeak actions (`docs/robot.md`): a plan body's `go_to(X, Y)`
//! becomes a durative [`Command`] to the [`Robot`], and the intention waits for its
//! completion. Rust actions and guards go to the strategy's component.

use std::collections::BTreeMap;

use nalgebra::Point2;
use profeta_engine::{ActionRequest, Environment, Fault, Knowledge, Outcome, Term};
use profeta_sim::{Command, CommandId, Robot};

use super::frame::OwnFrame;
use crate::sandbox::{Guest, LogLine};

/// The actuator actions: name and arity.
pub const ACTUATORS: [(&str, u32); 6] = [
    ("go_to", 2),
    ("rotate_to", 1),
    ("stop", 0),
    ("pick_corn", 0),
    ("pick_tomato", 0),
    ("unload", 0),
];

/// Whether an environment action `name/arity` is one of the robot's.
pub fn is_actuator(name: &str, arity: u32) -> bool {
    ACTUATORS.contains(&(name, arity))
}

/// The command an actuator action asks for, its arguments turned from the strategy's frame
/// into the field's; `Err` names what is wrong with them.
pub fn command(name: &str, args: &[Term], frame: OwnFrame) -> Result<Command, String> {
    let number = |i: usize| match args.get(i) {
        Some(Term::Int(n)) => Ok(*n as f64),
        Some(Term::Float(x)) if x.is_finite() => Ok(*x),
        _ => Err("invalid_argument".to_string()),
    };
    Ok(match name {
        "go_to" => Command::GoTo { target: frame.point(Point2::new(number(0)?, number(1)?)) },
        "rotate_to" => Command::RotateTo { heading: frame.heading(number(0)?.to_radians()) },
        "stop" => Command::Stop,
        "pick_corn" => Command::PickCorn,
        "pick_tomato" => Command::PickTomato,
        "unload" => Command::Unload,
        _ => return Err(format!("the robot has no actuator `{name}`")),
    })
}

/// One robot's side of the engine's [`Environment`] during a step.
pub struct Body<'a> {
    /// The strategy's component.
    pub guest: &'a mut Guest,
    /// The robot.
    pub robot: &'a mut dyn Robot,
    /// The strategy's view.
    pub frame: OwnFrame,
    /// Commands under way, with the engine ticket of the action waiting for each.
    pub pending: &'a mut BTreeMap<CommandId, u64>,
    /// Lines the strategy logged, in order.
    pub log: &'a mut Vec<LogLine>,
}

impl Environment for Body<'_> {
    fn act(&mut self, kb: &mut Knowledge, request: ActionRequest<'_>) -> Result<Outcome, Fault> {
        if request.decl.rust {
            let result = self.guest.act(kb, request.id, request.args);
            self.log.extend(self.guest.take_log());
            return Ok(match result? {
                Ok(()) => Outcome::Done,
                Err(reason) => Outcome::Failed(reason),
            });
        }
        match command(&request.decl.name, request.args, self.frame) {
            Ok(command) => {
                let id = self.robot.command(command);
                self.pending.insert(id, request.ticket);
                Ok(Outcome::Pending)
            }
            Err(reason) => Ok(Outcome::Failed(reason)),
        }
    }

    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault> {
        let result = self.guest.guard(kb, id, args);
        self.log.extend(self.guest.take_log());
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use profeta_sim::Team;

    #[test]
    fn arguments_are_numbers_in_the_strategys_frame() {
        let args = [Term::Int(600), Term::Float(378.5)];
        let blue = command("go_to", &args, OwnFrame::of(Team::Blue));
        assert_eq!(blue, Ok(Command::GoTo { target: Point2::new(600.0, 378.5) }));
        let yellow = command("go_to", &args, OwnFrame::of(Team::Yellow));
        assert_eq!(yellow, Ok(Command::GoTo { target: Point2::new(2400.0, 378.5) }));
        let Ok(Command::RotateTo { heading }) =
            command("rotate_to", &[Term::Int(0)], OwnFrame::of(Team::Yellow))
        else {
            panic!("rotate_to");
        };
        assert!((heading - std::f64::consts::PI).abs() < 1e-12);
        let bad =
            command("go_to", &[Term::Int(1), Term::Float(f64::NAN)], OwnFrame::of(Team::Blue));
        assert_eq!(bad, Err("invalid_argument".to_string()));
    }
}
