//! Solving a conjunction against the belief base and the rules, with backtracking: plan
//! contexts, `if`/`while`/`for` conditions, rule bodies, `.findall` and `.count` queries.
//!
//! The solver is written with continuations: [`Goals`] is what remains to be solved, and each
//! solution is handed to a callback that says whether to stop; [`Query`] carries what every
//! level shares (bindings, trail, world, where, the callback). Bindings live in one frame's
//! slots; a rule's variables get fresh slots above them for the time the rule is in use.

use super::{Agent, Environment, Fault};
use crate::belief_base::{Belief, Place, signature};
use crate::context::BeliefContext;
use crate::counter::CounterStep;
use crate::program::{Conjunction, Literal, Program};
use crate::symbol::{Symbols, op};
use crate::template::{Comparison, Pattern};
use crate::term::{ArgKey, Term};
use crate::unify::{Bindings, deref, instantiate, relation, undo, unify};

/// How deeply rules may call rules: the solver recurses, and the host's stack is finite.
const MAX_RULE_DEPTH: usize = 1_000;

/// Literals still to solve: these, then the rest.
#[derive(Clone, Copy)]
pub(super) struct Goals<'a> {
    pub literals: &'a [Literal],
    pub then: Option<&'a Goals<'a>>,
}

impl<'a> Goals<'a> {
    /// Just `literals`.
    pub fn of(literals: &'a [Literal]) -> Goals<'a> {
        Goals { literals, then: None }
    }
}

/// What to do with a solution: `Ok(true)` stops the search (keeping its bindings).
pub(super) type Found<'f> = dyn FnMut(&mut Agent, &mut Bindings) -> Result<bool, Fault> + 'f;

/// Where a search runs, for messages about quotas; named only when a message needs it (the
/// search itself must not pay for it).
#[derive(Clone, Copy, Debug)]
pub(super) enum Where<'a> {
    /// Plan `.0`'s context.
    Context(u32),
    /// Something in plan `.0`'s body, e.g. "an `if` condition" or "`.count`".
    Body(u32, &'a str),
    /// A test goal.
    TestGoal,
}

/// A search under way: where, and how deeply rules call rules.
pub(super) struct Search<'a> {
    pub at: Where<'a>,
    depth: usize,
}

impl<'a> Search<'a> {
    pub fn new(at: Where<'a>) -> Search<'a> {
        Search { at, depth: 0 }
    }
}

/// What the solver's loop carries: the literals (beliefs and comparisons), the plan whose
/// context they are (for its compiled literals), the frame's bindings and the trail of what
/// the loop bound, and where it runs.
struct Loop<'q, 'a> {
    literals: &'q [Literal],
    compiled: Option<u32>,
    env: &'q mut Bindings,
    trail: &'q mut Vec<u32>,
    at: Where<'a>,
}

/// What a search carries down every level: the frame's bindings and the trail of what it
/// bound, the world guards are asked in, where it runs, and what to do with each solution.
pub(super) struct Query<'q, 'a> {
    pub env: &'q mut Bindings,
    pub trail: &'q mut Vec<u32>,
    pub world: &'q mut dyn Environment,
    pub search: &'q mut Search<'a>,
    pub found: &'q mut Found<'q>,
}

impl Agent {
    /// The first solution of `literals` in `env` (bound there); false, with `env` as it was,
    /// if there is none.
    pub(super) fn solve_first(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where<'_>,
    ) -> Result<bool, Fault> {
        if let Some(found) = self.solve_beliefs_and_comparisons(literals, env, at) {
            return found;
        }
        // The bindings stay; the record of them is only needed while searching.
        let mut trail = self.spare.trail();
        let mut search = Search::new(at);
        let mut query = Query {
            env,
            trail: &mut trail,
            world,
            search: &mut search,
            found: &mut |_, _| Ok(true),
        };
        let found = self.solve(Goals::of(literals), &mut query);
        self.spare.trail = trail;
        found
    }

    /// The usual context, `counter(C) & C < 10 & fact(C, V)`: beliefs that no rule defines,
    /// and comparisons. Its first solution is found by a loop that backtracks over the
    /// candidate beliefs exactly as the general search does (same order, same candidates
    /// counted), without the search's recursion and continuations. `None` when `literals` are
    /// not of that shape.
    fn solve_beliefs_and_comparisons(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        at: Where<'_>,
    ) -> Option<Result<bool, Fault>> {
        if !literals.iter().all(|l| loop_literal(&self.program, l)) {
            return None;
        }
        let mut trail = self.spare.trail();
        let found = self.solve_by_loop(literals, None, env, &mut trail, at);
        self.spare.trail = trail;
        Some(found)
    }

    /// [`Agent::solve_beliefs_and_comparisons`] for literals known to be of its shape (a
    /// plan's context marked by [`mark_loop_contexts`]); when they are plan `compiled`'s
    /// context, its comparisons are the compiled ones (`Plan::comparisons`). `trail` comes
    /// empty. The agent is only read (so the context can be the program's own, not a copy),
    /// but for the count of beliefs tried.
    pub(super) fn solve_by_loop(
        &self,
        literals: &[Literal],
        compiled: Option<u32>,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
        at: Where<'_>,
    ) -> Result<bool, Fault> {
        let one = match literals {
            [Literal::Belief(pattern), rest @ ..] => {
                evaluated_pattern(pattern, env).is_none()
                    && rest.iter().all(|l| matches!(l, Literal::Relation(_)))
            }
            _ => false,
        };
        let search = Loop { literals, compiled, env: &mut *env, trail: &mut *trail, at };
        let found = if one { self.one_belief(search) } else { self.backtrack(search) };
        if found.as_ref().is_ok_and(|found| !found) {
            undo(env, trail, 0);
        }
        found
    }

    /// The first solution of a plan's context compiled as a [`BeliefContext`] (`literals`
    /// the context itself), bound in `env`; false, with `env` as it was, if there is none.
    /// The same candidates in the same order as [`Agent::one_belief`], each counted.
    pub(super) fn solve_belief_context(
        &self,
        context: &BeliefContext,
        literals: &[Literal],
        env: &mut Bindings,
        at: Where<'_>,
    ) -> Result<bool, Fault> {
        let (sig, first) = context.candidates();
        let general =
            |i: usize, env: &mut Bindings| self.compared(&literals[i], None, env, &mut Vec::new());
        for belief in self.knowledge.beliefs.candidates_for(sig, first) {
            let matched = context.bind(belief.term.args(), env);
            self.count_match(at)?;
            if matched && context.comparisons_hold(env, general) {
                return Ok(true);
            }
            context.unbind(env);
        }
        Ok(false)
    }

    /// [`Agent::backtrack`] for the usual context of one belief, then comparisons
    /// (`counter(C) & C < 10`): one choice, so no stack of them. The same candidates in the
    /// same order, each counted.
    fn one_belief(&self, q: Loop<'_, '_>) -> Result<bool, Fault> {
        let Loop { literals, compiled, env, trail, at } = q;
        let Literal::Belief(pattern) = &literals[0] else { unreachable!("one belief first") };
        let Some(sig) = signature(pattern) else { return Ok(false) };
        let plan = compiled.map(|id| &self.program.plans[id as usize]);
        let matcher = plan.and_then(|plan| plan.patterns.first()?.as_ref());
        let comparison = |i: usize| plan.and_then(|plan| plan.comparisons.get(i)?.as_ref());
        // (Bound or not, the first argument is the same for every candidate: a failed one's
        // bindings are undone.)
        let first = pattern.args().first().and_then(|a| ArgKey::of(deref(a, env)));
        let mark = trail.len();
        for belief in self.knowledge.beliefs.candidates_for(sig, first) {
            let matched = match matcher {
                Some(compiled) => compiled.matches(belief.term.args(), env, trail),
                None => belief.matches(pattern, env, trail),
            };
            self.count_match(at)?;
            let holds = |i: usize| self.compared(&literals[i], comparison(i), env, trail);
            if matched && (1..literals.len()).all(holds) {
                return Ok(true);
            }
            undo(env, trail, mark);
        }
        Ok(false)
    }

    /// The next candidate for belief literal `pattern` after `after`, and whether it matched:
    /// by `compiled`, the literal's compiled pattern, if it has one, else by unification.
    #[inline]
    fn next_belief(
        &self,
        pattern: &Term,
        compiled: Option<&Pattern>,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
        after: Option<Place>,
    ) -> Option<(Place, bool)> {
        let beliefs = &self.knowledge.beliefs;
        match compiled {
            Some(compiled) => {
                let matches = |belief: &Belief, env: &mut Bindings, trail: &mut Vec<u32>| {
                    compiled.matches(belief.term.args(), env, trail)
                };
                beliefs.next_match_by(pattern, env, trail, after, matches)
            }
            None => beliefs.next_match(pattern, env, trail, after),
        }
    }

    /// Whether comparison `literal`, the `i`th of plan `compiled`'s context (if it is one),
    /// holds: see [`Agent::compared`].
    #[inline]
    fn comparison_holds(
        &self,
        literal: &Literal,
        i: usize,
        compiled: Option<u32>,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
    ) -> bool {
        let comparison = |plan: u32| -> Option<&Comparison> {
            self.program.plans[plan as usize].comparisons.get(i)?.as_ref()
        };
        self.compared(literal, compiled.and_then(comparison), env, trail)
    }

    /// Whether comparison `literal` holds: two integers by its compiled `comparison`, if it
    /// has one, anything else by [`relation`].
    #[inline(always)]
    pub(super) fn compared(
        &self,
        literal: &Literal,
        comparison: Option<&Comparison>,
        env: &mut Bindings,
        trail: &mut Vec<u32>,
    ) -> bool {
        if let Some(holds) = comparison.and_then(|c| c.holds(env)) {
            return holds;
        }
        let Literal::Relation(e) = literal else { unreachable!("a comparison") };
        relation(e, env, trail, &self.knowledge.symbols) == Some(true)
    }

    /// The loop of [`Agent::solve_beliefs_and_comparisons`].
    fn backtrack(&self, q: Loop<'_, '_>) -> Result<bool, Fault> {
        let Loop { literals, compiled, env, trail, at } = q;
        /// A belief literal being tried: which one, the last candidate tried, the trail before
        /// it, and its pattern if arguments had to be evaluated first.
        struct Choice {
            literal: usize,
            after: Option<Place>,
            mark: usize,
            evaluated: Option<Term>,
        }
        // The `i`th literal's compiled pattern, if the literals are a plan's context.
        let compiled_pattern = |i: usize| -> Option<&Pattern> {
            self.program.plans[compiled? as usize].patterns.get(i)?.as_ref()
        };
        let mut choices: smallvec::SmallVec<[Choice; 4]> = smallvec::SmallVec::new();
        let mut i = 0;
        loop {
            // Forward: comparisons are checked, a belief literal opens a choice.
            let retry = match literals.get(i) {
                None => return Ok(true),
                Some(literal @ Literal::Relation(_)) => {
                    if self.comparison_holds(literal, i, compiled, env, trail) {
                        i += 1;
                        continue;
                    }
                    false
                }
                Some(Literal::Belief(pattern)) => {
                    // Arguments that are expressions are evaluated when the literal is reached.
                    let evaluated = evaluated_pattern(pattern, env);
                    choices.push(Choice { literal: i, after: None, mark: trail.len(), evaluated });
                    true
                }
                Some(_) => unreachable!("checked by loop_literal"),
            };
            if !retry && choices.is_empty() {
                return Ok(false);
            }
            // The newest choice takes its next candidate; one with none left is dropped and
            // the one before it tries its next.
            loop {
                let Some(choice) = choices.last_mut() else { return Ok(false) };
                undo(env, trail, choice.mark);
                let Literal::Belief(pattern) = &literals[choice.literal] else {
                    unreachable!("choices are belief literals")
                };
                // An evaluated pattern is not the compiled one.
                let (found, matcher) = match &choice.evaluated {
                    Some(evaluated) => (evaluated, None),
                    None => (pattern, compiled_pattern(choice.literal)),
                };
                match self.next_belief(found, matcher, env, trail, choice.after) {
                    None => {
                        choices.pop();
                    }
                    Some((place, matched)) => {
                        choice.after = Some(place);
                        i = choice.literal + 1;
                        self.count_match(at)?;
                        if matched {
                            break;
                        }
                    }
                }
            }
        }
    }

    /// Every solution of `literals` in `env`, each as the frame's bindings; `env` is left as
    /// it was.
    pub(super) fn solve_all(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        at: Where<'_>,
    ) -> Result<Vec<Bindings>, Fault> {
        let mut solutions = Vec::new();
        let mut trail = Vec::new();
        let mut search = Search::new(at);
        let size = env.len();
        let mut found = |_: &mut Agent, env: &mut Bindings| {
            solutions.push(env.clone());
            Ok(false)
        };
        let mut query =
            Query { env, trail: &mut trail, world, search: &mut search, found: &mut found };
        self.solve(Goals::of(literals), &mut query)?;
        undo(query.env, query.trail, 0);
        query.env.truncate(size);
        Ok(solutions)
    }

    /// Solves `goals`, calling `found` on each solution until it says stop; true if it did.
    pub(super) fn solve(&mut self, goals: Goals<'_>, q: &mut Query<'_, '_>) -> Result<bool, Fault> {
        let mut goals = goals;
        // Comparisons bind nothing, so they are checked in a loop, not by recursion: a
        // context like `counter(C) & C < 10` costs one level, not two.
        while let Some((Literal::Relation(expr), rest)) = goals.literals.split_first()
            && is_comparison(expr)
        {
            if relation(expr, q.env, q.trail, &self.knowledge.symbols) != Some(true) {
                return Ok(false);
            }
            goals = Goals { literals: rest, then: goals.then };
        }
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
                if self.holds(std::slice::from_ref(&held), q.env, q.world, q.search)? {
                    return Ok(false);
                }
                self.solve(next, q)
            }
            Literal::Not(literals) => {
                if self.holds(literals, q.env, q.world, q.search)? {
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
                self.raise_belief_events();
                let name = self.program.guards.get(*id as usize).map_or("?", |g| g.name.as_str());
                self.check_quotas(&format!(" in guard {name}"))?;
                Ok(holds && self.solve(next, q)?)
            }
            Literal::Internal { name, args } => {
                let args: Vec<Term> = args.iter().map(|a| instantiate(a, q.env)).collect();
                let solutions = match self.query_internal(name, &args, q.env, q.world, q.search)? {
                    Ok(solutions) => solutions,
                    // In a context, an internal action that cannot run is false.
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

    /// Whether `literals` have a solution, binding nothing: whatever the search binds (and
    /// any slots rules add) is undone before this returns.
    pub(super) fn holds(
        &mut self,
        literals: &[Literal],
        env: &mut Bindings,
        world: &mut dyn Environment,
        search: &mut Search<'_>,
    ) -> Result<bool, Fault> {
        let (size, mut trail) = (env.len(), Vec::new());
        let mut query =
            Query { env, trail: &mut trail, world, search, found: &mut |_, _| Ok(true) };
        let found = self.solve(Goals::of(literals), &mut query);
        undo(query.env, query.trail, 0);
        query.env.truncate(size);
        found
    }

    /// A belief literal: the beliefs first (newest first), then the rules, in source order.
    fn solve_belief(
        &mut self,
        pattern: &Term,
        next: Goals<'_>,
        q: &mut Query<'_, '_>,
    ) -> Result<bool, Fault> {
        // A variable bound to a formula (`.findall(X, Q, L)` with `Q` given) stands for it;
        // arguments that are expressions (`fact(C mod 10000, V)`) are evaluated first, as
        // Jason does. Otherwise the pattern is used as it is, not copied.
        let evaluated;
        let pattern = match pattern {
            Term::Var(_) => {
                evaluated = deref(pattern, q.env).clone();
                &evaluated
            }
            _ => pattern,
        };
        let instantiated = evaluated_pattern(pattern, q.env);
        let pattern = instantiated.as_ref().unwrap_or(pattern);
        if let Some(formula) = formula(pattern, &self.knowledge.symbols) {
            let goals = Goals { literals: &formula, then: Some(&next) };
            return self.solve(goals, q);
        }
        let Some(sig) = signature(pattern) else { return Ok(false) };
        let mark = q.trail.len();
        let mut after = None;
        // Each candidate is matched while the belief base is borrowed, so the belief is not
        // copied out; only the search that goes on needs the agent.
        while let Some((place, matched)) =
            self.knowledge.beliefs.next_match(pattern, q.env, q.trail, after)
        {
            after = Some(place);
            self.count_match(q.search.at)?;
            if matched && self.solve(next, q)? {
                return Ok(true);
            }
            undo(q.env, q.trail, mark);
        }
        let rules = self.program.rules(sig).to_vec();
        if rules.is_empty() {
            return Ok(false);
        }
        if q.search.depth >= MAX_RULE_DEPTH {
            let (name, place) = (&self.name, self.describe(q.search.at));
            return Err(Fault(format!(
                "strategy `{name}`: rules call rules more than {MAX_RULE_DEPTH} deep in {place}"
            )));
        }
        for rule in rules {
            self.count_match(q.search.at)?;
            // The rule's variables, renamed into fresh slots above the frame's.
            let base = q.env.len() as u32;
            q.env.resize(q.env.len() + rule.vars as usize, None);
            let rename = |t: &Term| t.map_vars(&mut |v| Term::Var(base + v));
            let head = rename(&rule.head);
            if unify(pattern, &head, q.env, q.trail) {
                let body: Vec<Literal> =
                    rule.body.iter().map(|l| rename_literal(l, base)).collect();
                q.search.depth += 1;
                let goals = Goals { literals: &body, then: Some(&next) };
                let stop = self.solve(goals, q);
                q.search.depth -= 1;
                if stop? {
                    return Ok(true);
                }
            }
            undo(q.env, q.trail, mark);
            q.env.truncate(base as usize);
        }
        Ok(false)
    }

    /// Where `at` is, in words.
    fn describe(&self, at: Where<'_>) -> String {
        let source = |plan: u32| &self.program.plans[plan as usize].source;
        match at {
            Where::Context(plan) => format!("the context of `{}`", source(plan)),
            Where::Body(plan, what) => format!("{what} of `{}`", source(plan)),
            Where::TestGoal => "a test goal".into(),
        }
    }

    #[inline]
    fn count_match(&self, at: Where<'_>) -> Result<(), Fault> {
        self.matches.set(self.matches.get() + 1);
        if self.matches.get() > self.quotas.matches_per_cycle {
            return Err(self.too_many_matches(at));
        }
        Ok(())
    }

    #[cold]
    fn too_many_matches(&self, at: Where<'_>) -> Fault {
        let (n, limit) = (self.matches.get(), self.quotas.matches_per_cycle);
        let place = format!(" in {}", self.describe(at));
        self.over("beliefs tried in contexts in one cycle", n, limit, &place)
    }
}

/// A belief pattern with its arguments that are expressions (`fact(C mod 10000, V)`)
/// evaluated, as Jason does before it looks the belief up; `None` when it has none.
fn evaluated_pattern(pattern: &Term, env: &Bindings) -> Option<Term> {
    let expression = |a: &Term| matches!(a, Term::Struct(s) if op::is_arithmetic(s.functor));
    pattern.args().iter().any(expression).then(|| instantiate(pattern, env))
}

/// Marks each plan whose context [`Agent::solve_by_loop`] can solve (`Plan::loop_context`).
pub(super) fn mark_loop_contexts(program: &mut Program) {
    let marks: Vec<bool> = (program.plans.iter())
        .map(|plan| plan.context.iter().all(|l| loop_literal(program, l)))
        .collect();
    for (plan, mark) in program.plans.iter_mut().zip(marks) {
        plan.loop_context = mark;
        plan.belief_context = BeliefContext::compile(plan);
        plan.counter = CounterStep::compile(plan);
    }
    program.has_counters = program.plans.iter().any(|plan| plan.counter.is_some());
}

/// Whether the solver's loop can solve `literal`: a comparison, or a belief no rule defines.
fn loop_literal(program: &Program, literal: &Literal) -> bool {
    match literal {
        Literal::Relation(e) => is_comparison(e),
        Literal::Belief(pattern @ (Term::Struct(_) | Term::Atom(_))) => {
            !is_formula(pattern)
                && signature(pattern).is_some_and(|sig| program.rules(sig).is_empty())
        }
        _ => false,
    }
}

/// Whether `expr` is a comparison (`<`, `==`, ...: not `=`, which binds).
fn is_comparison(expr: &Term) -> bool {
    matches!(expr, Term::Struct(s) if s.args.len() == 2 && op::is_comparison(s.functor))
}

/// A literal with every variable moved up by `base`.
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

/// Whether [`formula`] would take `term` apart (without building the literals).
fn is_formula(term: &Term) -> bool {
    let Term::Struct(s) = term else { return false };
    match (s.functor, s.args.len()) {
        (op::AND | op::OR, 2) | (op::NOT, 1) => true,
        (f, 2) => op::is_relation(f),
        _ => false,
    }
}

/// A term that stands for a formula rather than one belief, as literals: `a & b`, `a | b`,
/// `not a`, a relation, an internal query (`.member(X, L)`, `.intend(g(X))`, a term named
/// with its dot). `None` for an atomic formula.
pub(super) fn formula(term: &Term, symbols: &Symbols) -> Option<Vec<Literal>> {
    let Term::Struct(s) = term else { return None };
    let conj = |t: &Term| -> Conjunction {
        formula(t, symbols).unwrap_or_else(|| vec![Literal::Belief(t.clone())]).into()
    };
    if let Some(name) = symbols.name(s.functor).strip_prefix('.')
        && super::internal_known(name, s.args.len(), false)
    {
        return Some(vec![Literal::Internal { name: name.into(), args: s.args.to_vec().into() }]);
    }
    Some(match (s.functor, &s.args[..]) {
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
