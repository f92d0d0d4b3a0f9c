//! Perception: the robot's sensor readings turned into beliefs (`docs/robot.md` lists them).
//!
//! As in Jason, perception is a set: before each step's reasoning the host compares what the
//! sensors say with what the belief base holds for each perception functor, removes what is
//! no longer perceived and adds what is new, so an unchanged reading raises no event. Values
//! are rounded to whole millimetres, degrees and seconds, so a robot at rest stays quiet.

use profeta_engine::{Agent, Sym, Symbols, Term};
use profeta_link::Signals;
use profeta_sim::{ElementKind, Sensors};

use super::frame::OwnFrame;

/// The perception functors and their arities, in the order beliefs are updated.
pub const PERCEPTS: [(&str, usize); 11] = [
    ("team", 1),
    ("pose", 3),
    ("seen", 4),
    ("opponent", 2),
    ("contact", 0),
    ("blocked", 0),
    ("tank", 1),
    ("score", 1),
    ("time_left", 1),
    ("started", 0),
    ("emergency_stop", 0),
];

/// The match signals on the simulated table: the match starts at once, no emergency stop.
pub const ON_THE_TABLE: Signals = Signals { started: true, emergency_stop: false };

/// What one robot perceives at one instant.
pub struct Reading<'a> {
    /// The sensors.
    pub sensors: &'a Sensors,
    /// Our score, in grams.
    pub score: u32,
    /// The pull-cord and the emergency stop.
    pub signals: Signals,
}

/// The names perception uses, interned once for an agent: at every step only numbers change.
struct Names {
    /// [`PERCEPTS`]' functors.
    functors: [Sym; PERCEPTS.len()],
    /// The teams' names.
    teams: [Sym; 2],
    /// The element kinds' names, in [`KINDS`] order.
    kinds: [Sym; KINDS.len()],
    /// Each element's name, by element id.
    elements: Vec<Sym>,
}

/// The element kinds.
const KINDS: [ElementKind; 4] =
    [ElementKind::WhiteCorn, ElementKind::BlackCorn, ElementKind::Tomato, ElementKind::Orange];

/// One argument of a perception belief, before it is a term: comparing two readings compares
/// these, and terms are built only for a percept whose reading changed.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Value {
    Atom(Sym),
    Int(i64),
}

/// What one percept reads: how many beliefs, and their arguments one after the other.
#[derive(Clone, Debug, Default, PartialEq)]
struct Percept {
    count: usize,
    args: Vec<Value>,
}

impl Percept {
    fn put(&mut self, args: &[Value]) {
        self.count += 1;
        self.args.extend_from_slice(args);
    }

    /// The beliefs, functor `f`.
    fn terms(&self, f: Sym) -> Vec<Term> {
        let value = |v: &Value| match *v {
            Value::Atom(a) => Term::Atom(a),
            Value::Int(i) => Term::Int(i),
        };
        if self.args.is_empty() {
            return vec![Term::Atom(f); self.count];
        }
        let arity = self.args.len() / self.count;
        let belief = |args: &[Value]| Term::structure(f, args.iter().map(value).collect());
        self.args.chunks(arity).map(belief).collect()
    }
}

/// A whole reading, percept by percept in [`PERCEPTS`] order.
#[derive(Default)]
struct Raw {
    percepts: [Percept; PERCEPTS.len()],
}

impl Names {
    fn new(symbols: &mut Symbols) -> Names {
        let functors = PERCEPTS.map(|(name, _)| symbols.intern(name));
        let teams = profeta_sim::Team::ALL.map(|t| symbols.intern(t.name()));
        let kinds = KINDS.map(|k| symbols.intern(k.name()));
        let elements = (0..profeta_sim::field::ELEMENT_COUNT as u8)
            .map(|i| symbols.intern(profeta_sim::ElementId(i).name()))
            .collect();
        Names { functors, teams, kinds, elements }
    }

    /// Reads `reading` into `raw`, each percept's arguments in the order of [`PERCEPTS`].
    fn read(&self, reading: &Reading<'_>, frame: OwnFrame, raw: &mut Raw) {
        for p in &mut raw.percepts {
            p.count = 0;
            p.args.clear();
        }
        let [team, pose, seen, opponent, contact, blocked, tank, score, time_left, started, stop] =
            &mut raw.percepts;
        let s = reading.sensors;
        let mm = |v: f64| Value::Int(v.round() as i64);
        let (at, degrees) = frame.pose(&s.pose);
        team.put(&[Value::Atom(self.teams[frame.team().index()])]);
        pose.put(&[mm(at.x), mm(at.y), Value::Int(whole_degrees(degrees))]);
        let mut sightings: Vec<_> = s.seen.iter().map(|e| (frame.element(e.element), e)).collect();
        sightings.sort_by_key(|(id, _)| *id);
        for (id, e) in sightings {
            let p = frame.point(e.position);
            let name = self.elements[usize::from(id.0)];
            let kind = self.kinds[KINDS.iter().position(|k| *k == e.kind).expect("a kind")];
            seen.put(&[Value::Atom(kind), Value::Atom(name), mm(p.x), mm(p.y)]);
        }
        if let Some(o) = s.opponent {
            let o = frame.point(o);
            opponent.put(&[mm(o.x), mm(o.y)]);
        }
        let flag = |p: &mut Percept, on: bool| {
            if on {
                p.put(&[]);
            }
        };
        flag(contact, s.contact);
        flag(blocked, s.blocked);
        tank.put(&[Value::Int(s.tank.len() as i64)]);
        score.put(&[Value::Int(i64::from(reading.score))]);
        time_left.put(&[Value::Int(i64::from(s.time_left_ms.div_ceil(1000)))]);
        flag(started, reading.signals.started);
        flag(stop, reading.signals.emergency_stop);
    }
}

/// Degrees rounded into (-180, 180].
fn whole_degrees(degrees: f64) -> i64 {
    let d = degrees.round() as i64;
    if d <= -180 { d + 360 } else { d }
}

/// Perception step after step for one agent. For each perception functor, beliefs not
/// perceived any more go first, then new ones are added (each raising its event). A functor
/// whose reading is what it was last time, and whose beliefs are at the revision the last
/// update left them at, is skipped without building a term: most readings of a robot that
/// moves change its pose alone.
#[derive(Default)]
pub struct Perception {
    /// The names, once the agent is known.
    names: Option<Names>,
    /// This reading.
    now: Raw,
    /// For each of [`PERCEPTS`], the last reading and the revision its beliefs were left at.
    last: Vec<(Percept, u64)>,
}

impl Perception {
    /// Brings `agent`'s perception beliefs in line with `reading`.
    pub fn perceive(&mut self, agent: &mut Agent, reading: &Reading<'_>, frame: OwnFrame) {
        let symbols = &mut agent.knowledge.symbols;
        let names = self.names.get_or_insert_with(|| Names::new(symbols));
        names.read(reading, frame, &mut self.now);
        self.last.resize_with(PERCEPTS.len(), || (Percept::default(), u64::MAX));
        let functors = PERCEPTS.into_iter().zip(names.functors);
        for (((_, arity), f), (now, last)) in
            functors.zip(self.now.percepts.iter().zip(&mut self.last))
        {
            let sig = (f, arity as u32);
            // Beliefs at the revision the last update left them at are what it perceived.
            let untouched = last.1 == agent.knowledge.beliefs.revision(sig);
            if untouched && last.0 == *now {
                continue;
            }
            let perceived = now.terms(f);
            // What is held, in the belief base's order: the order the changes are made in.
            let held: Vec<Term> =
                agent.knowledge.beliefs.beliefs(sig).map(|b| b.term.clone()).collect();
            let (in_held, in_perceived) = (TermSet::of(&held), TermSet::of(&perceived));
            for old in held.iter().filter(|b| !in_perceived.contains(b)) {
                agent.forget(old);
            }
            for new in perceived.iter().filter(|p| !in_held.contains(p)) {
                agent.perceive(new.clone());
            }
            last.0.clone_from(now);
            last.1 = agent.knowledge.beliefs.revision(sig);
        }
    }
}

/// Which terms a reading or the belief base holds, for membership only. A few are compared
/// one by one; more, so that a reading of thousands of sightings is compared in
/// linear-logarithmic time, are sorted by fingerprint and compared whole within one.
enum TermSet<'a> {
    Few(&'a [Term]),
    Many(Vec<(u64, &'a Term)>),
}

impl<'a> TermSet<'a> {
    /// Up to this many, a linear search is the quicker.
    const FEW: usize = 8;

    fn of(terms: &'a [Term]) -> TermSet<'a> {
        if terms.len() <= Self::FEW {
            return TermSet::Few(terms);
        }
        let mut set: Vec<(u64, &Term)> = terms.iter().map(|t| (t.fingerprint(), t)).collect();
        set.sort_unstable_by_key(|(f, _)| *f);
        TermSet::Many(set)
    }

    fn contains(&self, term: &Term) -> bool {
        match self {
            TermSet::Few(terms) => terms.contains(term),
            TermSet::Many(set) => {
                let f = term.fingerprint();
                let from = set.partition_point(|(g, _)| *g < f);
                set[from..].iter().take_while(|(g, _)| *g == f).any(|(_, t)| *t == term)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry2, Point2, Vector2};
    use profeta_sim::{ElementId, ElementKind, Seen, Team};

    fn sensors(x: f64, heading: f64) -> Sensors {
        Sensors {
            time_ms: 1500,
            time_left_ms: 88_500,
            pose: Isometry2::new(Vector2::new(x, 1850.0), heading),
            seen: vec![Seen {
                element: ElementId(3),
                kind: ElementKind::WhiteCorn,
                position: Point2::new(600.0, 128.0),
            }],
            opponent: Some(Point2::new(2750.0, 1850.0)),
            contact: false,
            blocked: true,
            tank: vec![ElementKind::Tomato],
        }
    }

    fn shown(agent: &Agent) -> Vec<String> {
        agent.knowledge.beliefs.to_strings(&agent.knowledge.symbols)
    }

    fn empty_agent() -> Agent {
        Agent::new(&profeta_syntax::Agent::default()).unwrap()
    }

    #[test]
    fn blue_perceives_the_field_as_it_is() {
        let mut agent = empty_agent();
        let s = sensors(250.4, -std::f64::consts::FRAC_PI_2);
        let reading = Reading { sensors: &s, score: 150, signals: Signals::default() };
        Perception::default().perceive(&mut agent, &reading, OwnFrame::of(Team::Blue));
        let mut got = shown(&agent);
        got.sort();
        assert_eq!(
            got,
            [
                "blocked",
                "opponent(2750,1850)",
                "pose(250,1850,-90)",
                "score(150)",
                "seen(white_corn,c3,600,128)",
                "tank(1)",
                "team(blue)",
                "time_left(89)"
            ]
        );
    }

    #[test]
    fn yellow_perceives_the_mirror_image() {
        let mut agent = empty_agent();
        let s = sensors(2750.0, std::f64::consts::PI);
        let frame = OwnFrame::of(Team::Yellow);
        let reading = Reading { sensors: &s, score: 0, signals: Signals::default() };
        Perception::default().perceive(&mut agent, &reading, frame);
        let got = shown(&agent);
        assert!(got.contains(&"pose(250,1850,0)".to_string()), "{got:?}");
        assert!(got.contains(&"opponent(250,1850)".to_string()), "{got:?}");
        let c = profeta_sim::field::mirror_element(ElementId(3)).name();
        assert!(got.contains(&format!("seen(white_corn,{c},2400,128)")), "{got:?}");
    }

    #[test]
    fn only_changes_reach_the_belief_base() {
        let mut agent = empty_agent();
        let frame = OwnFrame::of(Team::Blue);
        let mut perception = Perception::default();
        let first = sensors(250.0, 0.0);
        let reading = Reading { sensors: &first, score: 0, signals: Signals::default() };
        perception.perceive(&mut agent, &reading, frame);
        agent.take_trace();
        let mut moved = sensors(250.3, 0.0); // rounds to the same millimetre
        moved.blocked = false;
        let reading = Reading { sensors: &moved, score: 0, signals: Signals::default() };
        perception.perceive(&mut agent, &reading, frame);
        let trace: Vec<String> = agent.take_trace().iter().map(|t| format!("{t:?}")).collect();
        assert_eq!(trace, [r#"BeliefRemoved("blocked")"#]);
    }

    /// Step after step, [`Perception`] leaves the beliefs a fresh one would, though it skips
    /// the readings nothing changed for: a percept a plan took away comes back, and a belief
    /// of a perception functor that a plan added goes, at the next reading.
    #[test]
    fn skipping_unchanged_readings_changes_nothing() {
        let frame = OwnFrame::of(Team::Blue);
        let (mut once, mut kept) = (empty_agent(), empty_agent());
        let mut perception = Perception::default();
        let readings = [sensors(250.0, 0.0), sensors(250.0, 0.0), sensors(400.0, 0.0)];
        for (i, s) in readings.iter().chain(&readings).enumerate() {
            for (agent, skipping) in [(&mut once, false), (&mut kept, true)] {
                let reading = Reading { sensors: s, score: 0, signals: Signals::default() };
                match skipping {
                    false => Perception::default().perceive(agent, &reading, frame),
                    true => perception.perceive(agent, &reading, frame),
                }
                // What a plan might do between readings.
                let symbols = &mut agent.knowledge.symbols;
                let (tank, stray) = (
                    Term::structure(symbols.intern("tank"), vec![Term::Int(1)]),
                    Term::structure(symbols.intern("score"), vec![Term::Int(7)]),
                );
                match i {
                    1 => agent.forget(&tank),
                    4 => agent.perceive(stray),
                    _ => {}
                }
            }
            let (a, b) = (shown(&once), shown(&kept));
            assert_eq!(a, b, "after reading {i}");
            let (a, b) = (once.take_trace(), kept.take_trace());
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "after reading {i}");
        }
        assert!(shown(&kept).contains(&"tank(1)".to_string()), "the tank is perceived again");
        assert!(!shown(&kept).contains(&"score(7)".to_string()), "not perceived: gone");
    }
}
