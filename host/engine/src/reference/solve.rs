//! The reference's solver: a recursive search over literals, with continuations, and the
//! library's questions.

use super::program::{Conjunction, Literal};
use super::{Agent, concat};
use crate::agent::{Environment, Fault};
use crate::belief_base::signature;
use crate::symbol::{Symbols, op};
use crate::term::Term;
use crate::unify::{Bindings, deref, instantiate, order, relation, undo, unify};

/// Where a search runs, for messages.
#[derive(Clone, Copy, Debug)]
pub(super) enum Where {
    Context(u32),
    Body(u32, &'static str),
    TestGoal(u32),
}

#[derive(Clone, Copy)]
struct Goals<'a> {
    literals: &'a [Literal],
    then: Option<&'a Goals<'a>>,
}

type Found<'f> = dyn FnMut(&mut Agent, &mut Bindings) -> Result<bool, Fault> + 'f;

struct Query<'q> {
    env: &'q mut Bindings,
    trail: &'q mut Vec<u32>,
    world: &'q mut dyn Environment,
    at: Where,
    depth: usize,
    found: &'q mut Found<'q>,
}

/// One solution of a question: pairs to unify.
type Solution = Vec<(Term, Term)>;

impl Agent {
    pub(super) fn solve_first(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where,
    ) -> Result<bool, Fault> {
        let mut trail = Vec::new();
        let mut q =
            Query { env, trail: &mut trail, world, at, depth: 0, found: &mut |_, _| Ok(true) };
        self.solve(Goals { literals, then: None }, &mut q)
    }

    pub(super) fn solve_all(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where,
    ) -> Result<Vec<Bindings>, Fault> {
        let mut solutions = Vec::new();
        let mut trail = Vec::new();
        let size = env.len();
        let mut found = |_: &mut Agent, env: &mut Bindings| {
            solutions.push(env.clone());
            Ok(false)
        };
        let mut q = Query { env, trail: &mut trail, world, at, depth: 0, found: &mut found };
        self.solve(Goals { literals, then: None }, &mut q)?;
        undo(q.env, q.trail, 0);
        q.env.truncate(size);
        Ok(solutions)
    }

    fn holds(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where,
        depth: usize,
    ) -> Result<bool, Fault> {
        let (size, mut trail) = (env.len(), Vec::new());
        let mut q = Query { env, trail: &mut trail, world, at, depth, found: &mut |_, _| Ok(true) };
        let found = self.solve(Goals { literals, then: None }, &mut q);
        undo(q.env, q.trail, 0);
        q.env.truncate(size);
        found
    }

    fn solve(&mut self, goals: Goals<'_>, q: &mut Query<'_>) -> Result<bool, Fault> {
        let Some((literal, rest)) = goals.literals.split_first() else {
            return match goals.then {
                Some(then) => self.solve(*then, q),
                None => (q.found)(self, q.env),
            };
        };
        let next = Goals { literals: rest, then: goals.then };
        let mark = q.trail.len();
        match literal {
            Literal::Belief(pattern) => self.solve_belief(pattern, next, q),
            Literal::NotBelief(pattern) => {
                let held = Literal::Belief(pattern.clone());
                if self.holds(std::slice::from_ref(&held), q.env, q.world, q.at, q.depth)? {
                    return Ok(false);
                }
                self.solve(next, q)
            }
            Literal::Not(literals) => {
                if self.holds(literals, q.env, q.world, q.at, q.depth)? {
                    return Ok(false);
                }
                self.solve(next, q)
            }
            Literal::Or(alternatives) => {
                for alternative in alternatives.iter() {
                    let goals = Goals { literals: alternative, then: Some(&next) };
                    if self.solve(goals, q)? {
                        return Ok(true);
                    }
                    undo(q.env, q.trail, mark);
                }
                Ok(false)
            }
            Literal::Relation(expr) => {
                if relation(expr, q.env, q.trail, &self.knowledge.symbols) == Some(true)
                    && self.solve(next, q)?
                {
                    return Ok(true);
                }
                undo(q.env, q.trail, mark);
                Ok(false)
            }
            Literal::Guard { id, args } => {
                let values: Vec<Term> =
                    args.iter().map(|v| instantiate(&Term::Var(*v), q.env)).collect();
                let holds = q.world.guard(&mut self.knowledge, *id, &values)?;
                self.raise_belief_events(None);
                let name = self
                    .program
                    .guards
                    .get(*id as usize)
                    .map_or("?", |g| g.name.as_str())
                    .to_string();
                self.check_quotas(&format!(" in guard {name}"))?;
                Ok(holds && self.solve(next, q)?)
            }
            Literal::Internal { name, args } => {
                let args: Vec<Term> = args.iter().map(|a| instantiate(a, q.env)).collect();
                let solutions = match self.query_internal(name, &args, q.env, q.world, q.at)? {
                    Ok(solutions) => solutions,
                    Err(_) => return Ok(false),
                };
                for pairs in solutions {
                    if pairs.iter().all(|(a, b)| unify(a, b, q.env, q.trail))
                        && self.solve(next, q)?
                    {
                        return Ok(true);
                    }
                    undo(q.env, q.trail, mark);
                }
                Ok(false)
            }
        }
    }

    fn solve_belief(
        &mut self,
        pattern: &Term,
        next: Goals<'_>,
        q: &mut Query<'_>,
    ) -> Result<bool, Fault> {
        let pattern = match pattern {
            Term::Var(_) => deref(pattern, q.env).clone(),
            _ => pattern.clone(),
        };
        let expression = |a: &Term| matches!(a, Term::Struct(s) if s.args().len() <= 2 && op::is_arithmetic(s.functor));
        let (formula_of, _) = pattern.split_annots();
        let pattern = if formula_of.args().iter().any(expression) {
            instantiate(&pattern, q.env)
        } else {
            pattern
        };
        if let Some(formula) = formula(&pattern, &self.knowledge.symbols) {
            let goals = Goals { literals: &formula, then: Some(&next) };
            return self.solve(goals, q);
        }
        let Some(sig) = signature(&pattern) else { return Ok(false) };
        let mark = q.trail.len();
        let mut after = None;
        while let Some((place, matched)) =
            self.knowledge.beliefs.next_match(&pattern, q.env, q.trail, after)
        {
            after = Some(place);
            self.count_match(q.at)?;
            if matched && self.solve(next, q)? {
                return Ok(true);
            }
            undo(q.env, q.trail, mark);
        }
        let rules = self.program.rules(sig).to_vec();
        if rules.is_empty() {
            return Ok(false);
        }
        if q.depth >= self.quotas.rule_depth {
            let place = format!(" in {}", self.describe(q.at));
            return Err(self.over(
                "rule calls nested",
                q.depth + 1,
                self.quotas.rule_depth,
                &place,
            ));
        }
        for rule in rules {
            self.count_match(q.at)?;
            let base = q.env.len() as u32;
            q.env.resize(q.env.len() + rule.vars as usize, None);
            let rename = |t: &Term| t.map_vars(&mut |v| Term::Var(base + v));
            let head = rename(&rule.head);
            if unify(pattern.split_annots().0, &head, q.env, q.trail) {
                let body: Vec<Literal> =
                    rule.body.iter().map(|l| rename_literal(l, base)).collect();
                q.depth += 1;
                let goals = Goals { literals: &body, then: Some(&next) };
                let stop = self.solve(goals, q);
                q.depth -= 1;
                if stop? {
                    return Ok(true);
                }
            }
            undo(q.env, q.trail, mark);
            q.env.truncate(base as usize);
        }
        Ok(false)
    }

    pub(super) fn describe(&self, at: Where) -> String {
        let source = |plan: u32| &self.program.plans[plan as usize].source;
        match at {
            Where::Context(plan) => format!("the context of `{}`", source(plan)),
            Where::Body(plan, what) => format!("{what} of `{}`", source(plan)),
            Where::TestGoal(plan) => format!("a test goal of `{}`", source(plan)),
        }
    }

    fn count_match(&mut self, at: Where) -> Result<(), Fault> {
        self.matches += 1;
        if self.matches > self.quotas.matches_per_cycle {
            let place = format!(" in {}", self.describe(at));
            return Err(self.over(
                "beliefs tried in contexts in one cycle",
                self.matches,
                self.quotas.matches_per_cycle,
                &place,
            ));
        }
        Ok(())
    }

    pub(super) fn query_internal(
        &mut self,
        name: &str,
        args: &[Term],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where,
    ) -> Result<Result<Vec<Solution>, String>, Fault> {
        let one = |a: &Term, b: Term| Ok(vec![vec![(a.clone(), b)]]);
        let built = |me: &Agent, term: &Term| -> Result<(), Fault> {
            let q = &me.quotas;
            let meta = term.meta();
            let place = format!(" in {}", me.describe(at));
            if meta.nodes as usize > q.term_nodes {
                return Err(me.over(
                    "nodes in one term",
                    meta.nodes as usize,
                    q.term_nodes,
                    &place,
                ));
            }
            if meta.depth as usize > q.term_depth {
                return Err(me.over(
                    "levels of nesting in one term",
                    meta.depth as usize,
                    q.term_depth,
                    &place,
                ));
            }
            if meta.bytes as usize > q.term_bytes {
                return Err(me.over(
                    "bytes in one term",
                    meta.bytes as usize,
                    q.term_bytes,
                    &place,
                ));
            }
            Ok(())
        };
        Ok(match (name, args) {
            ("member", [x, list]) => match list.proper_list() {
                Some(items) => Ok(items.into_iter().map(|i| vec![(x.clone(), i)]).collect()),
                None => Err(format!("{} is not a list", self.show(list))),
            },
            ("length", [list, n]) => match (list, list.proper_list()) {
                (_, Some(items)) => one(n, Term::Int(items.len() as i64)),
                (Term::Str(s), None) => one(n, Term::Int(s.chars().count() as i64)),
                _ => Err(format!("{} is not a list or a string", self.show(list))),
            },
            ("concat", [parts @ .., result]) if !parts.is_empty() => match concat(parts) {
                Some(joined) => {
                    built(self, &joined)?;
                    one(result, joined)
                }
                None => Err("concat takes lists, or strings".into()),
            },
            ("nth", [i, list, x]) => match (i, list.proper_list()) {
                (Term::Int(i), Some(items)) => {
                    match usize::try_from(*i).ok().and_then(|i| items.get(i)) {
                        Some(item) => one(x, item.clone()),
                        None => Ok(Vec::new()),
                    }
                }
                _ => Err("nth takes an index and a list".into()),
            },
            ("min" | "max", [list, x]) => match list.proper_list() {
                Some(items) => {
                    let symbols = &self.knowledge.symbols;
                    let pick = items.iter().reduce(|a, b| {
                        let less = order(b, a, symbols).is_lt();
                        if less == (name == "min") { b } else { a }
                    });
                    Ok(pick.map(|p| vec![(x.clone(), p.clone())]).into_iter().collect())
                }
                None => Err(format!("{} is not a list", self.show(list))),
            },
            ("sort", [list, sorted]) => match list.proper_list() {
                Some(mut items) => {
                    items.sort_by(|a, b| order(a, b, &self.knowledge.symbols));
                    one(sorted, Term::list(items))
                }
                None => Err(format!("{} is not a list", self.show(list))),
            },
            ("count", [query, n]) => {
                let found = self.all_answers(&Term::Int(0), query, env, world, at)?;
                one(n, Term::Int(found.len() as i64))
            }
            ("findall", [template, query, list]) => {
                let found = self.all_answers(template, query, env, world, at)?;
                let found = Term::list(found);
                built(self, &found)?;
                one(list, found)
            }
            ("my_name", [n]) => one(n, Term::Atom(self.knowledge.symbols.intern(&self.name))),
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
            ("nano_time", [t]) => {
                one(t, Term::Int(world.nano_time().unwrap_or(self.clock.nanos())))
            }
            ("intend", [goal]) => Ok(self.intended(goal, false, env)),
            ("desire", [goal]) => Ok(self.intended(goal, true, env)),
            _ => Err(format!("no internal action .{name} with {} argument(s)", args.len())),
        })
    }

    fn all_answers(
        &mut self,
        template: &Term,
        query: &Term,
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where,
    ) -> Result<Vec<Term>, Fault> {
        let literals = formula(query, &self.knowledge.symbols)
            .unwrap_or_else(|| vec![Literal::Belief(query.clone())]);
        let mut answers = Vec::new();
        let mut trail = Vec::new();
        let size = env.len();
        let mut found = |_: &mut Agent, env: &mut Bindings| {
            answers.push(instantiate(template, env));
            Ok(false)
        };
        let mut q = Query { env, trail: &mut trail, world, at, depth: 0, found: &mut found };
        self.solve(Goals { literals: &literals, then: None }, &mut q)?;
        undo(q.env, q.trail, 0);
        q.env.truncate(size);
        Ok(answers)
    }

    /// The goals intentions pursue (not the plans Jason's tail recursion optimisation
    /// removed), each in variables of its own above `env`'s.
    fn intended(&self, goal: &Term, desire: bool, env: &mut Bindings) -> Vec<Solution> {
        use profeta_syntax::{TriggerKind, TriggerOp};
        let mut goals = Vec::new();
        for intention in self.intentions.values() {
            for frame in intention.frames.iter().filter(|f| !f.hidden) {
                let plan = &self.program.plans[frame.plan as usize];
                if (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve) {
                    goals.push(instantiate(&plan.trigger, &frame.env));
                }
            }
        }
        if desire {
            let waiting = self
                .events
                .iter()
                .filter(|e| (e.op, e.kind) == (TriggerOp::Add, TriggerKind::Achieve));
            goals.extend(waiting.map(|e| e.atom.clone()));
        }
        goals
            .into_iter()
            .map(|g| {
                let (g, n) = super::own_variables(&g);
                let base = env.len() as u32;
                env.resize(env.len() + n as usize, None);
                vec![(goal.clone(), g.map_vars(&mut |v| Term::Var(base + v)))]
            })
            .collect()
    }
}

fn rename_literal(literal: &Literal, base: u32) -> Literal {
    let term = |t: &Term| t.map_vars(&mut |v| Term::Var(base + v));
    let all =
        |c: &Conjunction| -> Conjunction { c.iter().map(|l| rename_literal(l, base)).collect() };
    match literal {
        Literal::Belief(t) => Literal::Belief(term(t)),
        Literal::NotBelief(t) => Literal::NotBelief(term(t)),
        Literal::Relation(t) => Literal::Relation(term(t)),
        Literal::Guard { id, args } => {
            Literal::Guard { id: *id, args: args.iter().map(|v| v + base).collect() }
        }
        Literal::Internal { name, args } => {
            Literal::Internal { name: name.clone(), args: args.iter().map(term).collect() }
        }
        Literal::Not(c) => Literal::Not(all(c)),
        Literal::Or(alternatives) => Literal::Or(alternatives.iter().map(all).collect()),
    }
}

/// A term that stands for a formula rather than one belief, as literals.
fn formula(term: &Term, symbols: &Symbols) -> Option<Vec<Literal>> {
    let Term::Struct(s) = term else { return None };
    let conj = |t: &Term| -> Conjunction {
        formula(t, symbols).unwrap_or_else(|| vec![Literal::Belief(t.clone())]).into()
    };
    if let Some(name) = symbols.name(s.functor).strip_prefix('.')
        && crate::program::Ia::lookup(name, s.args().len(), false).is_some()
    {
        return Some(vec![Literal::Internal { name: name.into(), args: s.args().to_vec().into() }]);
    }
    Some(match (s.functor, s.args()) {
        (op::AND, [a, b]) => {
            let mut all = conj(a).to_vec();
            all.extend(conj(b).iter().cloned());
            all
        }
        (op::OR, [a, b]) => vec![Literal::Or(vec![conj(a), conj(b)].into())],
        (op::NOT, [a]) => vec![Literal::Not(conj(a))],
        (f, [_, _]) if op::is_relation(f) => vec![Literal::Relation(term.clone())],
        _ => return None,
    })
}
