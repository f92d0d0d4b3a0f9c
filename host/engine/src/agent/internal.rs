//! Jason's standard library of internal actions (`.print`, `.findall`, `.member`, ...): the
//! ones that answer a question (usable in contexts and bodies) and the ones that act on the
//! agent (bodies only).

use super::solve::{Search, formula};
use super::{Agent, Environment, Fault};
use crate::program::Literal;
use crate::term::Term;
use crate::unify::{Bindings, instantiate, order};

/// One solution of a query: pairs of terms to unify.
pub(super) type Solution = Vec<(Term, Term)>;

/// Internal actions that only make sense in a plan body: they act on the agent.
pub const ACTING: &[(&str, &[usize])] = &[
    ("print", &[]),
    ("println", &[]),
    ("stopMAS", &[0]),
    ("wait", &[1, 2, 3]),
    ("fail", &[0]),
    ("drop_intention", &[0, 1]),
    ("succeed_goal", &[1]),
    ("fail_goal", &[1]),
    ("abolish", &[1]),
];

/// Internal actions that answer a question, with the numbers of arguments each takes.
pub const QUERIES: &[(&str, &[usize])] = &[
    ("member", &[2]),
    ("length", &[2]),
    ("concat", &[]),
    ("nth", &[3]),
    ("min", &[2]),
    ("max", &[2]),
    ("sort", &[2]),
    ("count", &[2]),
    ("findall", &[3]),
    ("my_name", &[1]),
    ("random", &[1]),
    ("time", &[3, 4]),
    ("nano_time", &[1]),
    ("intend", &[1]),
    ("desire", &[1]),
];

/// Whether `.name` with `arity` arguments is in the library (an empty list of arities means
/// any number; `print` and `concat` take any).
pub fn known(name: &str, arity: usize, in_body: bool) -> bool {
    let table = QUERIES.iter().chain(if in_body { ACTING } else { &[] });
    table.clone().any(|(n, arities)| *n == name && (arities.is_empty() || arities.contains(&arity)))
}

impl Agent {
    /// Runs a query internal action on instantiated `args`: its solutions, or why it could not
    /// run (wrong arguments).
    pub(super) fn query_internal(
        &mut self,
        name: &str,
        args: &[Term],
        env: &mut Bindings,
        world: &mut dyn Environment,
        search: &mut Search<'_>,
    ) -> Result<Result<Vec<Solution>, String>, Fault> {
        let one = |a: &Term, b: Term| Ok(vec![vec![(a.clone(), b)]]);
        Ok(match (name, args) {
            ("member", [x, list]) => match list {
                Term::List(items) => {
                    Ok(items.iter().map(|i| vec![(x.clone(), i.clone())]).collect())
                }
                _ => Err(format!("{} is not a list", self.show(list))),
            },
            ("length", [list, n]) => match list {
                Term::List(items) => one(n, Term::Int(items.len() as i64)),
                Term::Str(s) => one(n, Term::Int(s.chars().count() as i64)),
                _ => Err(format!("{} is not a list or a string", self.show(list))),
            },
            ("concat", [parts @ .., result]) if !parts.is_empty() => match concat(parts) {
                Some(joined) => one(result, joined),
                None => Err("concat takes lists, or strings".into()),
            },
            ("nth", [i, list, x]) => match (i, list) {
                (Term::Int(i), Term::List(items)) => {
                    match usize::try_from(*i).ok().and_then(|i| items.get(i)) {
                        Some(item) => one(x, item.clone()),
                        None => Ok(Vec::new()),
                    }
                }
                _ => Err("nth takes an index and a list".into()),
            },
            ("min" | "max", [list, x]) => match list {
                Term::List(items) => {
                    let symbols = &self.knowledge.symbols;
                    let pick = items.iter().reduce(|a, b| {
                        let less = order(b, a, symbols).is_lt();
                        if less == (name == "min") { b } else { a }
                    });
                    Ok(pick.map(|p| vec![(x.clone(), p.clone())]).into_iter().collect())
                }
                _ => Err(format!("{} is not a list", self.show(list))),
            },
            ("sort", [list, sorted]) => match list {
                Term::List(items) => {
                    let mut items = items.to_vec();
                    items.sort_by(|a, b| order(a, b, &self.knowledge.symbols));
                    one(sorted, Term::List(items.into()))
                }
                _ => Err(format!("{} is not a list", self.show(list))),
            },
            ("count", [query, n]) => {
                let found = self.all_answers(&Term::Int(0), query, env, world, search)?;
                one(n, Term::Int(found.len() as i64))
            }
            ("findall", [template, query, list]) => {
                let found = self.all_answers(template, query, env, world, search)?;
                one(list, Term::List(found.into()))
            }
            ("my_name", [n]) => {
                let me = Term::Atom(self.knowledge.symbols.intern(&self.name));
                one(n, me)
            }
            ("random", [r]) => {
                let value = self.next_random();
                one(r, Term::Float(value))
            }
            ("time", [h, m, s, rest @ ..]) => {
                let ms = self.clock.ms as i64;
                let mut pairs = vec![
                    (h.clone(), Term::Int(ms / 3_600_000)),
                    (m.clone(), Term::Int(ms / 60_000 % 60)),
                    (s.clone(), Term::Int(ms / 1_000 % 60)),
                ];
                pairs.extend(rest.first().map(|x| (x.clone(), Term::Int(ms % 1_000))));
                Ok(vec![pairs])
            }
            ("nano_time", [t]) => one(t, Term::Int(world.nano_time().unwrap_or(self.clock.nanos))),
            ("intend", [goal]) => Ok(self.intended(goal, false)),
            ("desire", [goal]) => Ok(self.intended(goal, true)),
            _ => Err(format!("no internal action .{name} with {} argument(s)", args.len())),
        })
    }

    /// `template` instantiated by every solution of `query`, in order.
    fn all_answers(
        &mut self,
        template: &Term,
        query: &Term,
        env: &mut Bindings,
        world: &mut dyn Environment,
        search: &mut Search<'_>,
    ) -> Result<Vec<Term>, Fault> {
        let literals = formula(query, &self.knowledge.symbols)
            .unwrap_or_else(|| vec![Literal::Belief(query.clone())]);
        let mut answers = Vec::new();
        let mut trail = Vec::new();
        let size = env.len();
        let goals = super::solve::Goals::of(&literals);
        let mut found = |_: &mut Agent, env: &mut Bindings| {
            answers.push(instantiate(template, env));
            Ok(false)
        };
        let mut query =
            super::solve::Query { env, trail: &mut trail, world, search, found: &mut found };
        self.solve(goals, &mut query)?;
        crate::unify::undo(query.env, query.trail, 0);
        query.env.truncate(size);
        Ok(answers)
    }

    /// Solutions binding `goal` to each goal an intention pursues (and, for `desire`, each
    /// achievement goal still waiting in the event queue).
    fn intended(&self, goal: &Term, desire: bool) -> Vec<Solution> {
        use profeta_syntax::{TriggerKind, TriggerOp};
        let mut goals = Vec::new();
        for intention in self.intentions.values() {
            for frame in &intention.frames {
                let plan = &self.program.plans[frame.plan as usize];
                if (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve) {
                    goals.push(instantiate(&plan.trigger, &frame.env));
                }
            }
            if let Some(kept) = &intention.deferred {
                let plan = &self.program.plans[kept.plan as usize];
                if (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve) {
                    goals.push(kept.trigger(&self.events));
                }
            }
        }
        if desire {
            let waiting = self
                .events
                .iter()
                .filter(|e| (e.op, e.kind) == (TriggerOp::Add, TriggerKind::Achieve));
            goals.extend(waiting.map(|e| e.atom.to_term()));
        }
        goals.into_iter().map(|g| vec![(goal.clone(), g)]).collect()
    }

    /// The next number of the agent's own seeded generator, in [0, 1).
    pub(super) fn next_random(&mut self) -> f64 {
        // SplitMix64: small, fast, and the same everywhere for the same seed.
        self.random = self.random.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.random;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A term as AgentSpeak text.
    pub(super) fn show(&self, term: &Term) -> String {
        term.show(&self.knowledge.symbols).to_string()
    }

    /// What `.print` writes for `args`: Jason's way, the arguments one after the other,
    /// strings without their quotes (quoted inside terms), whole numbers without a fraction
    /// (Jason's numbers are all doubles, shown as integers when they are whole).
    pub(super) fn print_text(&self, args: &[Term]) -> String {
        args.iter()
            .map(|a| match whole_numbers(a) {
                Term::Str(s) => s.to_string(),
                other => self.show(&other),
            })
            .collect()
    }
}

/// `.concat` of lists (one list) or of strings and other terms (one string).
fn concat(parts: &[Term]) -> Option<Term> {
    if parts.iter().all(|p| matches!(p, Term::List(_))) {
        let items: Vec<Term> = parts.iter().flat_map(|p| p.list_items().to_vec()).collect();
        return Some(Term::List(items.into()));
    }
    let text: Option<String> = parts
        .iter()
        .map(|p| match p {
            Term::Str(s) => Some(s.to_string()),
            Term::Var(_) => None,
            _ => None,
        })
        .collect();
    text.map(Term::string)
}

/// `term` with every whole float as an integer.
fn whole_numbers(term: &Term) -> Term {
    match term {
        Term::Float(x) if x.fract() == 0.0 && x.abs() < 1e15 => Term::Int(*x as i64),
        Term::Struct(s) => Term::structure(s.functor, s.args.iter().map(whole_numbers).collect()),
        Term::List(items) => Term::list(items.iter().map(whole_numbers).collect()),
        other => other.clone(),
    }
}
