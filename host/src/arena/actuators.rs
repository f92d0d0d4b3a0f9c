//! The robot's actuators as AgentSpeak actions (`docs/robot.md`): a plan body's `go_to(X, Y)`
//! becomes a durative [`Command`] to the [`Robot`], and the intention waits for its
//! completion. Rust actions and guards go to the strategy's component; a Rust action may
//! issue commands too (the WIT `motion` and `manipulators` interfaces), and then waits for
//! all of them.

use std::collections::BTreeMap;

use nalgebra::Point2;
use profeta_engine::{ActionRequest, Environment, Fault, Knowledge, Outcome, Term};
use profeta_sim::{Command, CommandId, Completion, Robot, Sensors};

use super::frame::OwnFrame;
use crate::sandbox::{Guest, LogLine, Readings, Sighting};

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
    let own = match name {
        "go_to" => Command::GoTo { target: Point2::new(number(0)?, number(1)?) },
        "rotate_to" => Command::RotateTo { heading: number(0)?.to_radians() },
        "stop" => Command::Stop,
        "pick_corn" => Command::PickCorn,
        "pick_tomato" => Command::PickTomato,
        "unload" => Command::Unload,
        _ => return Err(format!("the robot has no actuator `{name}`")),
    };
    Ok(to_field(own, frame))
}

/// A command given in the strategy's `frame` (heading in radians), in field terms.
pub fn to_field(command: Command, frame: OwnFrame) -> Command {
    match command {
        Command::GoTo { target } => Command::GoTo { target: frame.point(target) },
        Command::RotateTo { heading } => Command::RotateTo { heading: frame.heading(heading) },
        other => other,
    }
}

/// The sensor readings a Rust action gets (`perception.read-sensors`), in the strategy's
/// `frame`; `score` is our bin's, in grams. Unlike the perception beliefs, nothing is rounded.
pub fn readings(sensors: &Sensors, score: u32, frame: OwnFrame) -> Readings {
    let (position, degrees) = frame.pose(&sensors.pose);
    let heading = if degrees <= -180.0 { degrees + 360.0 } else { degrees };
    let mut seen: Vec<_> = sensors.seen.iter().map(|e| (frame.element(e.element), e)).collect();
    seen.sort_by_key(|(id, _)| *id);
    Readings {
        time_left_ms: sensors.time_left_ms,
        position,
        heading,
        seen: (seen.into_iter())
            .map(|(id, e)| Sighting { kind: e.kind, name: id.name(), at: frame.point(e.position) })
            .collect(),
        opponent: sensors.opponent.map(|o| frame.point(o)),
        contact: sensors.contact,
        blocked: sensors.blocked,
        tank: sensors.tank.len() as u32,
        score,
    }
}

/// Books `done` against the commands under way: the ticket to finish and how, if this
/// completion ends its action. An action waits for every command it issued (a ticket may have
/// several entries); it ends with the last of them, or with the first failure, which also
/// forgets the ticket's other commands (their completions are then ignored). Unknown commands
/// (forgotten ones) give `None`.
pub fn complete(
    pending: &mut BTreeMap<CommandId, u64>,
    done: &Completion,
) -> Option<(u64, Result<(), String>)> {
    let ticket = pending.remove(&done.id)?;
    match done.outcome {
        profeta_sim::Outcome::Done => {
            let waiting = pending.values().any(|t| *t == ticket);
            (!waiting).then_some((ticket, Ok(())))
        }
        profeta_sim::Outcome::Failed(reason) => {
            pending.retain(|_, t| *t != ticket);
            Some((ticket, Err(reason.name().to_string())))
        }
    }
}

/// One robot's side of the engine's [`Environment`] during a step.
pub struct Body<'a> {
    /// The strategy's component.
    pub guest: &'a mut Guest,
    /// The robot.
    pub robot: &'a mut dyn Robot,
    /// The strategy's view.
    pub frame: OwnFrame,
    /// Commands under way, with the engine ticket of the action waiting for each (a Rust
    /// action's ticket may wait for several).
    pub pending: &'a mut BTreeMap<CommandId, u64>,
    /// Lines the strategy logged, in order.
    pub log: &'a mut Vec<LogLine>,
}

impl Environment for Body<'_> {
    fn act(&mut self, kb: &mut Knowledge, request: ActionRequest<'_>) -> Result<Outcome, Fault> {
        if request.decl.rust {
            let result = self.guest.act(kb, request.id, request.args);
            self.log.extend(self.guest.take_log());
            let commands = self.guest.take_commands();
            return Ok(match result? {
                Ok(()) if commands.is_empty() => Outcome::Done,
                Ok(()) => {
                    for command in commands {
                        let id = self.robot.command(to_field(command, self.frame));
                        self.pending.insert(id, request.ticket);
                    }
                    Outcome::Pending
                }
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

    fn ended(id: u32, outcome: profeta_sim::Outcome) -> Completion {
        Completion { id: CommandId(id), command: Command::Stop, outcome, time_ms: 0 }
    }

    #[test]
    fn an_action_waits_for_all_its_commands_or_fails_with_the_first_failure() {
        use profeta_sim::{FailReason, Outcome::*};
        let mut pending = BTreeMap::from([
            (CommandId(1), 7),
            (CommandId(2), 7),
            (CommandId(3), 9),
            (CommandId(4), 7),
        ]);
        assert_eq!(complete(&mut pending, &ended(2, Done)), None, "7 still waits for 1 and 4");
        assert_eq!(complete(&mut pending, &ended(3, Done)), Some((9, Ok(()))));
        let failed = complete(&mut pending, &ended(4, Failed(FailReason::Blocked)));
        assert_eq!(failed, Some((7, Err("blocked".to_string()))));
        assert!(pending.is_empty(), "7's other command is forgotten: {pending:?}");
        assert_eq!(complete(&mut pending, &ended(1, Done)), None, "and its end ignored");
    }

    #[test]
    fn readings_are_in_the_strategys_frame() {
        use nalgebra::{Isometry2, Vector2};
        use profeta_sim::{ElementId, ElementKind, Seen, Team};
        let sensors = Sensors {
            time_ms: 1500,
            time_left_ms: 88_500,
            pose: Isometry2::new(Vector2::new(2750.0, 1850.0), std::f64::consts::PI),
            seen: vec![Seen {
                element: ElementId(3),
                kind: ElementKind::WhiteCorn,
                position: Point2::new(600.0, 128.0),
            }],
            opponent: Some(Point2::new(250.0, 1850.0)),
            contact: true,
            blocked: false,
            tank: vec![ElementKind::Tomato, ElementKind::WhiteCorn],
        };
        let r = readings(&sensors, 400, OwnFrame::of(Team::Yellow));
        assert_eq!(r.position, Point2::new(250.0, 1850.0));
        assert!(r.heading.abs() < 1e-9, "{}", r.heading);
        assert_eq!(r.opponent, Some(Point2::new(2750.0, 1850.0)));
        let mirrored = profeta_sim::field::mirror_element(ElementId(3)).name();
        assert_eq!(r.seen.len(), 1);
        assert_eq!((r.seen[0].name, r.seen[0].at), (mirrored, Point2::new(2400.0, 128.0)));
        assert_eq!((r.tank, r.score, r.time_left_ms, r.contact), (2, 400, 88_500, true));
        let blue = readings(&sensors, 0, OwnFrame::of(Team::Blue));
        assert!((blue.heading - 180.0).abs() < 1e-9, "heading in (-180, 180]: {}", blue.heading);
    }

    #[test]
    fn rust_commands_turn_into_the_field_frame_like_actuator_actions() {
        use profeta_sim::Team;
        let yellow = OwnFrame::of(Team::Yellow);
        let own = Command::GoTo { target: Point2::new(600.0, 378.5) };
        let args = [Term::Int(600), Term::Float(378.5)];
        assert_eq!(Ok(to_field(own, yellow)), command("go_to", &args, yellow));
        assert_eq!(to_field(Command::Unload, yellow), Command::Unload);
    }
}
