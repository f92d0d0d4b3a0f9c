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

/// The perception beliefs for `reading`, seen in `frame`, in [`PERCEPTS`] order.
pub fn beliefs(reading: &Reading<'_>, frame: OwnFrame, symbols: &mut Symbols) -> Vec<Term> {
    Names::new(symbols).beliefs(reading, frame)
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

    fn beliefs(&self, reading: &Reading<'_>, frame: OwnFrame) -> Vec<Term> {
        let s = reading.sensors;
        let mm = |v: f64| Term::Int(v.round() as i64);
        let (at, degrees) = frame.pose(&s.pose);
        let mut out = Vec::with_capacity(8 + s.seen.len());
        let mut put = |percept: usize, args: Vec<Term>| {
            let f = self.functors[percept];
            out.push(if args.is_empty() { Term::Atom(f) } else { Term::structure(f, args) });
        };
        put(0, vec![Term::Atom(self.teams[frame.team().index()])]);
        put(1, vec![mm(at.x), mm(at.y), Term::Int(whole_degrees(degrees))]);
        let mut seen: Vec<_> = s.seen.iter().map(|e| (frame.element(e.element), e)).collect();
        seen.sort_by_key(|(id, _)| *id);
        for (id, e) in seen {
            let p = frame.point(e.position);
            let name = self.elements[usize::from(id.0)];
            let kind = self.kinds[KINDS.iter().position(|k| *k == e.kind).expect("a kind")];
            put(2, vec![Term::Atom(kind), Term::Atom(name), mm(p.x), mm(p.y)]);
        }
        if let Some(o) = s.opponent {
            let o = frame.point(o);
            put(3, vec![mm(o.x), mm(o.y)]);
        }
        if s.contact {
            put(4, vec![]);
        }
        if s.blocked {
            put(5, vec![]);
        }
        put(6, vec![Term::Int(s.tank.len() as i64)]);
        put(7, vec![Term::Int(i64::from(reading.score))]);
        put(8, vec![Term::Int(i64::from(s.time_left_ms.div_ceil(1000)))]);
        if reading.signals.started {
            put(9, vec![]);
        }
        if reading.signals.emergency_stop {
            put(10, vec![]);
        }
        out
    }
}

/// Degrees rounded into (-180, 180].
fn whole_degrees(degrees: f64) -> i64 {
    let d = degrees.round() as i64;
    if d <= -180 { d + 360 } else { d }
}

/// Brings `agent`'s perception beliefs in line with `now`: for each perception functor,
/// beliefs not perceived any more go first, then new ones are added (each raising its event).
pub fn update(agent: &mut Agent, now: &[Term]) {
    Perception::default().update(agent, now);
}

/// [`update`] step after step for one agent, skipping the perception functors nothing has
/// changed for: what the sensors say of them is what they said last time, and their beliefs
/// are as the last update left them (the belief base's revision of the signature says so).
/// Most readings of a robot that moves change its pose alone.
#[derive(Default)]
pub struct Perception {
    /// The names, once the agent is known.
    names: Option<Names>,
    /// For each of [`PERCEPTS`], what was perceived and the revision its beliefs were left at.
    last: Vec<(Vec<Term>, u64)>,
}

impl Perception {
    /// The perception beliefs for `reading`, as [`beliefs`] gives them.
    pub fn beliefs(
        &mut self,
        agent: &mut Agent,
        reading: &Reading<'_>,
        frame: OwnFrame,
    ) -> Vec<Term> {
        let symbols = &mut agent.knowledge.symbols;
        self.names.get_or_insert_with(|| Names::new(symbols)).beliefs(reading, frame)
    }

    /// Brings `agent`'s perception beliefs in line with `now` (in [`PERCEPTS`] order, as
    /// [`beliefs`] gives them), as [`update`] does.
    pub fn update(&mut self, agent: &mut Agent, now: &[Term]) {
        let symbols = &mut agent.knowledge.symbols;
        let functors = self.names.get_or_insert_with(|| Names::new(symbols)).functors;
        self.last.resize_with(PERCEPTS.len(), || (Vec::new(), u64::MAX));
        let mut rest = now;
        for (((_, arity), f), last) in PERCEPTS.into_iter().zip(functors).zip(&mut self.last) {
            let sig = (f, arity as u32);
            let run = rest.iter().take_while(|t| is(t, f, arity)).count();
            let (perceived, after) = rest.split_at(run);
            rest = after;
            if last.1 == agent.knowledge.beliefs.revision(sig) && last.0 == perceived {
                continue;
            }
            let held = agent.knowledge.query_all(&pattern(f, arity));
            let (in_held, in_perceived) = (TermSet::of(&held), TermSet::of(perceived));
            for old in held.iter().filter(|b| !in_perceived.contains(b)) {
                agent.forget(old);
            }
            for new in perceived.iter().filter(|p| !in_held.contains(p)) {
                agent.perceive(new.clone());
            }
            *last = (perceived.to_vec(), agent.knowledge.beliefs.revision(sig));
        }
        debug_assert!(rest.is_empty(), "perception beliefs in PERCEPTS order");
    }
}

/// Which terms a reading or the belief base holds, for membership only (nothing iterates it),
/// so that a reading of thousands of sightings is compared in linear time.
struct TermSet<'a>(std::collections::HashMap<u64, Vec<&'a Term>>);

impl<'a> TermSet<'a> {
    fn of(terms: &'a [Term]) -> TermSet<'a> {
        let mut set = std::collections::HashMap::<u64, Vec<&Term>>::with_capacity(terms.len());
        for t in terms {
            set.entry(t.fingerprint()).or_default().push(t);
        }
        TermSet(set)
    }

    fn contains(&self, term: &Term) -> bool {
        self.0.get(&term.fingerprint()).is_some_and(|ts| ts.contains(&term))
    }
}

fn pattern(f: Sym, arity: usize) -> Term {
    if arity == 0 {
        return Term::Atom(f);
    }
    Term::structure(f, (0..arity as u32).map(Term::Var).collect())
}

fn is(term: &Term, f: Sym, arity: usize) -> bool {
    match term {
        Term::Atom(a) => arity == 0 && *a == f,
        _ => term.signature() == Some((f, arity)),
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
        let now = beliefs(
            &Reading { sensors: &s, score: 150, signals: Signals::default() },
            OwnFrame::of(Team::Blue),
            &mut agent.knowledge.symbols,
        );
        update(&mut agent, &now);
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
        let now = beliefs(
            &Reading { sensors: &s, score: 0, signals: Signals::default() },
            frame,
            &mut agent.knowledge.symbols,
        );
        update(&mut agent, &now);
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
        let first = sensors(250.0, 0.0);
        let now =
            beliefs(&Reading { sensors: &first, score: 0, signals: Signals::default() }, frame, {
                &mut agent.knowledge.symbols
            });
        update(&mut agent, &now);
        agent.take_trace();
        let mut moved = sensors(250.3, 0.0); // rounds to the same millimetre
        moved.blocked = false;
        let now =
            beliefs(&Reading { sensors: &moved, score: 0, signals: Signals::default() }, frame, {
                &mut agent.knowledge.symbols
            });
        update(&mut agent, &now);
        let trace: Vec<String> = agent.take_trace().iter().map(|t| format!("{t:?}")).collect();
        assert_eq!(trace, [r#"BeliefRemoved("blocked")"#]);
    }

    /// Step after step, [`Perception`] leaves the beliefs [`update`] would, though it skips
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
                let now = beliefs(&reading, frame, &mut agent.knowledge.symbols);
                match skipping {
                    false => update(agent, &now),
                    true => perception.update(agent, &now),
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
