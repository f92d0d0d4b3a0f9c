//! The solver: the one place where logic code runs. Plan contexts, `if`/`while`/`for`
//! conditions, rule bodies, test goals and the queries of `.findall` and `.count` are blocks
//! of [`Op`]s, and this machine runs them with backtracking.
//!
//! It keeps all its state in explicit stacks, so the depth of a search is never the host's
//! stack depth: a *continuation* (where to go when a block returns: a rule's caller, the rest
//! of a conjunction after `(a | b)`) is an entry in an arena, linked to the next; a *choice*
//! (a belief not yet tried, the next rule, the other side of `|`) remembers where to resume
//! and how long the trail, the cells and the arena were, so that backtracking to it undoes
//! everything since. `not (..)` and `.findall` push a barrier choice and run their block with
//! a continuation that comes back to the barrier.
//!
//! Every instruction, every belief tried and every node unified is counted against the
//! cycle's quotas, so a runaway search ends in a fault naming where it ran.

use super::intention::{Frame, Solution, Stack};
use super::{Agent, Environment, Fault};
use crate::belief_base::{Place, Signature};
use crate::program::compile::Emit;
use crate::program::{Op, Operand, Program, Query};
use crate::term::{ArgKey, Term};
use crate::unify::{
    Bindings, Work, deref_at, instantiate_at, match_ground, order_counted, relation_at, undo,
    unify_annots_at, unify_at,
};

use std::sync::Arc;

/// Where a search runs, for messages about quotas.
#[derive(Clone, Copy, Debug)]
pub(super) enum Where {
    /// Plan `.0`'s context.
    Context(u32),
    /// Something in plan `.0`'s body, e.g. "an `if` condition".
    Body(u32, &'static str),
    /// A test goal in plan `.0`.
    TestGoal(u32),
}

/// What a search wants.
pub(super) enum Want<'a> {
    /// The first solution, its bindings kept.
    First,
    /// Every solution, each recorded; the bindings undone.
    All(&'a mut Vec<Solution>),
}

/// A continuation: go on at `pc`, at `base`, then with `next`.
#[derive(Debug, Clone, Copy)]
struct Cont {
    pc: u32,
    base: u32,
    next: u32,
    /// Rule calls under way below it.
    depth: u32,
}

/// The end of the continuation chain: the search has a solution.
const DONE: u32 = u32::MAX;
/// `pc` of a continuation that closes a `not (..)`: the block has a solution, so the `not`
/// fails. `next` is the barrier's choice.
const NOT_SOLVED: u32 = u32::MAX;
/// `pc` of a continuation that collects a `.findall` or `.count` solution; `next` is the
/// barrier's choice.
const COLLECTED: u32 = u32::MAX - 1;

/// What a choice resumes with.
#[derive(Debug)]
enum Alt {
    /// The beliefs after `after` (and then the rules, if any), for the pattern of the op at
    /// the choice's `pc`, or for `evaluated` when its arguments had to be evaluated.
    Beliefs { after: Place, evaluated: Option<Term> },
    /// Rule `next` of those for the literal, and on.
    Rules { next: u32, evaluated: Option<Term> },
    /// Alternative `next` of an `Op::Or`.
    Or { next: u32 },
    /// The answers of an internal action not yet tried, from `next` on.
    Answers { answers: Arc<Vec<Vec<(Term, Term)>>>, next: usize },
    /// A `not (..)` barrier: reached by backtracking, the block had no solution.
    Not,
    /// A `.findall`/`.count` barrier, with what was collected.
    Collect { found: Vec<Term>, count: u64 },
}

/// A point to backtrack to.
#[derive(Debug)]
struct Choice {
    alt: Alt,
    /// The op it belongs to, and where that op runs.
    pc: u32,
    base: u32,
    cont: u32,
    /// The trail's, the cells' and the arena's lengths when it was made.
    trail: u32,
    cells: u32,
    conts: u32,
    scratch: u32,
}

/// The solver's stacks, kept by the agent between searches so that a search allocates
/// nothing once they have grown.
#[derive(Debug, Default)]
pub(super) struct Stacks {
    choices: Vec<Choice>,
    conts: Vec<Cont>,
}

/// A search under way.
struct Search<'w, 'p, 'f> {
    program: &'p Program,
    at: Where,
    /// The intention whose cells are searched, and its frames, if it is live (`.intend`).
    current: Option<(u64, &'f [Frame])>,
    world: &'w mut dyn Environment,
}

impl Agent {
    /// Solves `block` at `base` in `stack`: the first solution, its bindings kept in the
    /// stack (`Want::First`), or every solution recorded (`Want::All`), the stack left as it
    /// was. False, with the stack as it was, when there is none.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve(
        &mut self,
        p: &Program,
        block: u32,
        base: u32,
        stack: &mut Stack,
        current: Option<(u64, &[Frame])>,
        at: Where,
        world: &mut dyn Environment,
        want: Want<'_>,
    ) -> Result<bool, Fault> {
        let start = (stack.trail.len(), stack.cells.len());
        let mut pc = block;
        if let Want::First = want {
            // A block's deterministic start (comparisons, relations) leaves no choice: it runs
            // here, and the machine, with its stacks, starts only at the first op that may.
            loop {
                self.work.add(1);
                if self.work.spent() {
                    return Err(self.too_much_work(p, at));
                }
                let holds = match &p.code[pc as usize] {
                    Op::Return => return Ok(true),
                    Op::Compare { rel, lhs, rhs } => self.compared(*rel, lhs, rhs, base, stack),
                    Op::Relation(expr) => self.related(expr, base, stack),
                    _ => break,
                };
                if !holds {
                    undo(&mut stack.cells, &mut stack.trail, start.0);
                    return Ok(false);
                }
                pc += 1;
            }
        }
        let mut search = Search { program: p, at, current, world };
        let found = self.run(p, &mut search, pc, base, stack, start, want);
        if !self.solver.choices.is_empty() {
            self.solver.choices.clear();
        }
        if !self.solver.conts.is_empty() {
            self.solver.conts.clear();
        }
        found
    }

    /// The machine's loop.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        p: &Program,
        search: &mut Search<'_, '_, '_>,
        block: u32,
        base: u32,
        stack: &mut Stack,
        (start_trail, start_cells): (usize, usize),
        mut want: Want<'_>,
    ) -> Result<bool, Fault> {
        let program = search.program;
        // Ops compiled while searching (a formula a variable stood for); pcs from the
        // program's end on.
        let mut scratch: Vec<Op> = Vec::new();
        let scratch = &mut scratch;
        let (mut pc, mut base, mut cont) = (block, base, DONE);
        let mut any = false;
        loop {
            self.work.add(1);
            if self.work.spent() {
                return Err(self.too_much_work(p, search.at));
            }
            // `forward` false: backtrack to the newest choice.
            let forward = match op_at(program, scratch, pc) {
                Op::Return => {
                    if cont == DONE {
                        any = true;
                        match &mut want {
                            Want::First => return Ok(true),
                            Want::All(solutions) => {
                                let bindings = stack.trail[start_trail..]
                                    .iter()
                                    .filter_map(|&c| {
                                        let value = stack.cells.get(c as usize)?.as_ref()?;
                                        Some((c, value.clone()))
                                    })
                                    .collect();
                                let cells = stack.cells.len() as u32;
                                solutions.push(Solution { cells, bindings });
                                false
                            }
                        }
                    } else {
                        let c = self.solver.conts[cont as usize];
                        match c.pc {
                            NOT_SOLVED => {
                                // The `not`'s block holds: cut back to its barrier, then fail.
                                let barrier = c.next as usize;
                                let choice = &self.solver.choices[barrier];
                                restore(
                                    stack,
                                    &mut self.solver.conts,
                                    scratch,
                                    choice.trail,
                                    choice.cells,
                                    choice.conts,
                                    choice.scratch,
                                );
                                self.solver.choices.truncate(barrier);
                                false
                            }
                            COLLECTED => {
                                let barrier = c.next as usize;
                                let (cpc, cbase) = (
                                    self.solver.choices[barrier].pc,
                                    self.solver.choices[barrier].base,
                                );
                                let Op::Collect { template, .. } = op_at(program, scratch, cpc)
                                else {
                                    unreachable!("a collect barrier")
                                };
                                let found = template.as_ref().map(|t| {
                                    instantiate_at(t, cbase, &stack.cells, &mut self.work)
                                });
                                self.check_built(p, found.as_ref(), search.at)?;
                                if let Alt::Collect { found: all, count } =
                                    &mut self.solver.choices[barrier].alt
                                {
                                    *count += 1;
                                    all.extend(found);
                                }
                                false
                            }
                            _ => {
                                (pc, base, cont) = (c.pc, c.base, c.next);
                                continue;
                            }
                        }
                    }
                }
                Op::Belief { pattern, sig, rules, eval } => {
                    let evaluated =
                        eval.then(|| instantiate_at(pattern, base, &stack.cells, &mut self.work));
                    let (sig, rules) = (*sig, *rules);
                    let mark = Marks::of(stack, &self.solver.conts, scratch);
                    match self.next_belief(
                        p,
                        search,
                        pattern,
                        evaluated.as_ref(),
                        base,
                        sig,
                        None,
                        stack,
                    )? {
                        Some(place) => {
                            let alt = Alt::Beliefs { after: place, evaluated };
                            self.solver.choices.push(mark.choice(alt, pc, base, cont));
                            pc += 1;
                            true
                        }
                        None if rules => {
                            match self.next_rule(
                                p, search, pattern, evaluated, base, sig, 0, pc, cont, mark, stack,
                            )? {
                                Some((p, b, c)) => {
                                    (pc, base, cont) = (p, b, c);
                                    true
                                }
                                None => false,
                            }
                        }
                        None => false,
                    }
                }
                Op::Compare { rel, lhs, rhs } => {
                    pc += 1;
                    self.compared(*rel, lhs, rhs, base, stack)
                }
                Op::Relation(expr) => {
                    pc += 1;
                    self.related(expr, base, stack)
                }
                Op::Not(inner) => {
                    let inner = *inner;
                    let mark = Marks::of(stack, &self.solver.conts, scratch);
                    let barrier = self.solver.choices.len() as u32;
                    self.solver.choices.push(mark.choice(Alt::Not, pc, base, cont));
                    cont = push_cont(&mut self.solver.conts, NOT_SOLVED, 0, barrier, 0);
                    pc = inner;
                    true
                }
                Op::Or(alternatives) => {
                    let first = alternatives[0];
                    if alternatives.len() > 1 {
                        let mark = Marks::of(stack, &self.solver.conts, scratch);
                        self.solver.choices.push(mark.choice(Alt::Or { next: 1 }, pc, base, cont));
                    }
                    let depth = depth_of(&self.solver.conts, cont);
                    cont = push_cont(&mut self.solver.conts, pc + 1, base, cont, depth);
                    pc = first;
                    true
                }
                Op::Guard { id, args } => {
                    let values: Vec<Term> = args
                        .iter()
                        .map(|v| instantiate_at(&Term::Var(*v), base, &stack.cells, &mut self.work))
                        .collect();
                    let id = *id;
                    let holds = search.world.guard(&mut self.knowledge, id, &values)?;
                    self.raise_belief_events(p);
                    let name = p.guards.get(id as usize).map_or("?", |g| g.name.as_str());
                    let place = format!(" in guard {name}");
                    self.check_quotas(&place)?;
                    pc += 1;
                    holds
                }
                Op::Internal { ia, args } => {
                    let args: Vec<Term> = args
                        .iter()
                        .map(|a| instantiate_at(a, base, &stack.cells, &mut self.work))
                        .collect();
                    let (current, world, at) = (search.current, &mut *search.world, search.at);
                    // In a context, an internal action that cannot run is false.
                    let answers =
                        self.query(p, *ia, &args, current, world, stack, at)?.unwrap_or_default();
                    let answers = Arc::new(answers);
                    let mark = Marks::of(stack, &self.solver.conts, scratch);
                    match self.next_answer(&answers, 0, stack) {
                        Some(next) => {
                            if next < answers.len() {
                                self.solver.choices.push(mark.choice(
                                    Alt::Answers { answers, next },
                                    pc,
                                    base,
                                    cont,
                                ));
                            }
                            pc += 1;
                            true
                        }
                        None => false,
                    }
                }
                Op::Collect { query, .. } => {
                    let (query, here) = (query.clone(), pc);
                    let mark = Marks::of(stack, &self.solver.conts, scratch);
                    let barrier = self.solver.choices.len() as u32;
                    self.solver.choices.push(mark.choice(
                        Alt::Collect { found: Vec::new(), count: 0 },
                        here,
                        base,
                        cont,
                    ));
                    let (qpc, qbase) = match query {
                        Query::Block(block) => (block, base),
                        Query::Term(term) => {
                            let value = deref_at(&term, base, &stack.cells).0.clone();
                            (self.emit(program, scratch, value, &stack.cells), 0)
                        }
                    };
                    cont = push_cont(&mut self.solver.conts, COLLECTED, 0, barrier, 0);
                    (pc, base) = (qpc, qbase);
                    true
                }
                Op::Call(term) => {
                    let value = deref_at(term, base, &stack.cells).0.clone();
                    match value {
                        // A variable with no formula, or a number: nothing to solve.
                        Term::Var(_)
                        | Term::Int(_)
                        | Term::Float(_)
                        | Term::Str(_)
                        | Term::List { .. } => false,
                        value => {
                            let block = self.emit(program, scratch, value, &stack.cells);
                            let depth = depth_of(&self.solver.conts, cont);
                            cont = push_cont(&mut self.solver.conts, pc + 1, base, cont, depth);
                            (pc, base) = (block, 0);
                            true
                        }
                    }
                }
            };
            if forward {
                continue;
            }
            // Backtrack: the newest choice resumes.
            loop {
                let Some(choice) = self.solver.choices.pop() else {
                    undo(&mut stack.cells, &mut stack.trail, start_trail);
                    stack.cells.truncate(start_cells);
                    return Ok(any);
                };
                restore(
                    stack,
                    &mut self.solver.conts,
                    scratch,
                    choice.trail,
                    choice.cells,
                    choice.conts,
                    choice.scratch,
                );
                let Choice { alt, pc: cpc, base: cbase, cont: ccont, .. } = choice;
                let mark = Marks::of(stack, &self.solver.conts, scratch);
                let resumed = match alt {
                    Alt::Beliefs { after, evaluated } => {
                        let Op::Belief { pattern, sig, rules, .. } = op_at(program, scratch, cpc)
                        else {
                            unreachable!("a belief choice")
                        };
                        let (sig, rules) = (*sig, *rules);
                        match self.next_belief(
                            p,
                            search,
                            pattern,
                            evaluated.as_ref(),
                            cbase,
                            sig,
                            Some(after),
                            stack,
                        )? {
                            Some(place) => {
                                self.solver.choices.push(mark.choice(
                                    Alt::Beliefs { after: place, evaluated },
                                    cpc,
                                    cbase,
                                    ccont,
                                ));
                                Some((cpc + 1, cbase, ccont))
                            }
                            None if rules => self.next_rule(
                                p, search, pattern, evaluated, cbase, sig, 0, cpc, ccont, mark,
                                stack,
                            )?,
                            None => None,
                        }
                    }
                    Alt::Rules { next, evaluated } => {
                        let Op::Belief { pattern, sig, .. } = op_at(program, scratch, cpc) else {
                            unreachable!("a rule choice")
                        };
                        let sig = *sig;
                        self.next_rule(
                            p, search, pattern, evaluated, cbase, sig, next, cpc, ccont, mark,
                            stack,
                        )?
                    }
                    Alt::Or { next } => {
                        let Op::Or(alternatives) = op_at(program, scratch, cpc) else {
                            unreachable!("an or choice")
                        };
                        let target = alternatives[next as usize];
                        if (next as usize) + 1 < alternatives.len() {
                            self.solver.choices.push(mark.choice(
                                Alt::Or { next: next + 1 },
                                cpc,
                                cbase,
                                ccont,
                            ));
                        }
                        let depth = depth_of(&self.solver.conts, ccont);
                        let c = push_cont(&mut self.solver.conts, cpc + 1, cbase, ccont, depth);
                        Some((target, cbase, c))
                    }
                    Alt::Answers { answers, next } => match self.next_answer(&answers, next, stack)
                    {
                        Some(after) => {
                            if after < answers.len() {
                                self.solver.choices.push(mark.choice(
                                    Alt::Answers { answers, next: after },
                                    cpc,
                                    cbase,
                                    ccont,
                                ));
                            }
                            Some((cpc + 1, cbase, ccont))
                        }
                        None => None,
                    },
                    // The `not`'s block has no solution: the `not` holds.
                    Alt::Not => Some((cpc + 1, cbase, ccont)),
                    Alt::Collect { found, count } => {
                        let Op::Collect { template, result, .. } = op_at(program, scratch, cpc)
                        else {
                            unreachable!("a collect barrier")
                        };
                        let value = match template {
                            Some(_) => Term::list(found),
                            None => Term::Int(count as i64),
                        };
                        self.check_built(p, Some(&value), search.at)?;
                        let trail_mark = stack.trail.len();
                        if unify_at(
                            result,
                            cbase,
                            &value,
                            0,
                            &mut stack.cells,
                            &mut stack.trail,
                            &mut self.work,
                        ) {
                            Some((cpc + 1, cbase, ccont))
                        } else {
                            undo(&mut stack.cells, &mut stack.trail, trail_mark);
                            None
                        }
                    }
                };
                if let Some((p, b, c)) = resumed {
                    (pc, base, cont) = (p, b, c);
                    break;
                }
            }
        }
    }

    /// Whether comparison `lhs rel rhs` holds at `base`: two integers as they are, anything
    /// else by the order of terms.
    #[inline(always)]
    fn compared(
        &mut self,
        rel: crate::Sym,
        lhs: &Operand,
        rhs: &Operand,
        base: u32,
        stack: &Stack,
    ) -> bool {
        match (lhs.int(base, &stack.cells), rhs.int(base, &stack.cells)) {
            (Some(x), Some(y)) => compare_ints(rel, x, y),
            _ => {
                let (l, r) = (
                    lhs.value(base, &stack.cells, &mut self.work),
                    rhs.value(base, &stack.cells, &mut self.work),
                );
                compare(rel, &l, &r, &self.knowledge.symbols, &mut self.work)
            }
        }
    }

    /// Whether relation `expr` (`=`, `=..`) holds at `base`, binding in `stack`.
    #[inline]
    fn related(&mut self, expr: &Term, base: u32, stack: &mut Stack) -> bool {
        let Term::Struct(st) = expr else { unreachable!("a relation") };
        let [lhs, rhs] = st.args() else { unreachable!("two operands") };
        let (cells, trail) = (&mut stack.cells, &mut stack.trail);
        relation_at(
            st.functor,
            lhs,
            rhs,
            base,
            cells,
            trail,
            &self.knowledge.symbols,
            &mut self.work,
        ) == Some(true)
    }

    /// The next belief after `after` that matches `pattern` (read at `base`, or `evaluated`),
    /// bound in `stack`: its place. Each belief tried counts.
    #[allow(clippy::too_many_arguments)]
    fn next_belief(
        &mut self,
        p: &Program,
        search: &Search<'_, '_, '_>,
        pattern: &Term,
        evaluated: Option<&Term>,
        base: u32,
        sig: Signature,
        after: Option<Place>,
        stack: &mut Stack,
    ) -> Result<Option<Place>, Fault> {
        let (pattern, base) = match evaluated {
            Some(evaluated) => (evaluated, 0),
            None => (pattern, base),
        };
        let (formula, annots) = pattern.split_annots();
        let first =
            formula.args().first().and_then(|a| ArgKey::of(deref_at(a, base, &stack.cells).0));
        let mut after = after;
        while let Some((place, belief)) = self.knowledge.beliefs.next_of(sig, first, after) {
            self.matches += 1;
            if self.matches > self.quotas.matches_per_cycle as u64 {
                return Err(self.too_many_matches(p, search.at));
            }
            let mark = stack.trail.len();
            let (cells, trail) = (&mut stack.cells, &mut stack.trail);
            if match_ground(formula, base, &belief.term, cells, trail, &mut self.work)
                && (annots.is_empty()
                    || unify_annots_at(
                        annots,
                        base,
                        &belief.annots,
                        0,
                        cells,
                        trail,
                        &mut self.work,
                        0,
                    ))
            {
                return Ok(Some(place));
            }
            undo(cells, trail, mark);
            after = Some(place);
        }
        Ok(None)
    }

    /// Rule `from` on of those for the literal at `pc` whose head unifies with `pattern`: its
    /// body entered (the choice for the rules after it pushed). `None` when none does.
    #[allow(clippy::too_many_arguments)]
    fn next_rule(
        &mut self,
        p: &Program,
        search: &Search<'_, '_, '_>,
        pattern: &Term,
        evaluated: Option<Term>,
        base: u32,
        sig: Signature,
        from: u32,
        pc: u32,
        cont: u32,
        mark: Marks,
        stack: &mut Stack,
    ) -> Result<Option<(u32, u32, u32)>, Fault> {
        let program = search.program;
        let rules = program.rules_for(sig);
        let (goal, goal_base) = match &evaluated {
            Some(evaluated) => (evaluated, 0),
            None => (pattern, base),
        };
        let goal = goal.split_annots().0;
        for (i, &r) in rules.iter().enumerate().skip(from as usize) {
            self.matches += 1;
            if self.matches > self.quotas.matches_per_cycle as u64 {
                return Err(self.too_many_matches(p, search.at));
            }
            let rule = &program.rules[r as usize];
            let rule_base = stack.cells.len() as u32;
            crate::unify::grow(&mut stack.cells, rule.vars);
            let trail = stack.trail.len();
            if unify_at(
                &rule.head,
                rule_base,
                goal,
                goal_base,
                &mut stack.cells,
                &mut stack.trail,
                &mut self.work,
            ) {
                if i + 1 < rules.len() {
                    let alt = Alt::Rules { next: i as u32 + 1, evaluated };
                    self.solver.choices.push(mark.choice(alt, pc, base, cont));
                }
                let depth = depth_of(&self.solver.conts, cont) + 1;
                if depth as usize > self.quotas.rule_depth {
                    let place = format!(" in {}", self.describe(p, search.at));
                    return Err(self.over(
                        "rule calls nested",
                        depth as u64,
                        self.quotas.rule_depth as u64,
                        &place,
                    ));
                }
                let c = push_cont(&mut self.solver.conts, pc + 1, base, cont, depth);
                return Ok(Some((rule.body, rule_base, c)));
            }
            undo(&mut stack.cells, &mut stack.trail, trail);
            stack.cells.truncate(rule_base as usize);
        }
        Ok(None)
    }

    /// The first answer from `from` on whose pairs all unify, bound in `stack`: the index
    /// after it.
    fn next_answer(
        &mut self,
        answers: &[Vec<(Term, Term)>],
        from: usize,
        stack: &mut Stack,
    ) -> Option<usize> {
        for (i, pairs) in answers.iter().enumerate().skip(from) {
            let mark = stack.trail.len();
            let (cells, trail) = (&mut stack.cells, &mut stack.trail);
            if pairs.iter().all(|(a, b)| unify_at(a, 0, b, 0, cells, trail, &mut self.work)) {
                return Some(i + 1);
            }
            undo(cells, trail, mark);
        }
        None
    }

    /// Compiles `formula` (a value: its variables are cells) into the scratch code: its pc.
    fn emit(
        &self,
        program: &Program,
        scratch: &mut Vec<Op>,
        formula: Term,
        cells: &Bindings,
    ) -> u32 {
        let origin = program.code.len() as u32 + scratch.len() as u32;
        let rules = |sig: Signature| !program.rules_for(sig).is_empty();
        let mut emit = Emit {
            out: scratch,
            origin,
            symbols: &self.knowledge.symbols,
            rules: &rules,
            cells: Some(cells),
        };
        emit.formula(formula)
    }

    /// Faults if a term a query built is over the size quotas.
    fn check_built(&self, p: &Program, term: Option<&Term>, at: Where) -> Result<(), Fault> {
        let Some(term) = term else { return Ok(()) };
        self.check_term(term, || format!(" in {}", self.describe(p, at))).map(|_| ())
    }

    /// Where `at` is, in words.
    pub(super) fn describe(&self, p: &Program, at: Where) -> String {
        match at {
            Where::Context(plan) => format!("the context of `{}`", Agent::source(p, plan)),
            Where::Body(plan, what) => format!("{what} of `{}`", Agent::source(p, plan)),
            Where::TestGoal(plan) => format!("a test goal of `{}`", Agent::source(p, plan)),
        }
    }

    #[cold]
    fn too_many_matches(&self, p: &Program, at: Where) -> Fault {
        let (n, limit) = (self.matches, self.quotas.matches_per_cycle as u64);
        let place = format!(" in {}", self.describe(p, at));
        self.over("beliefs tried in contexts in one cycle", n, limit, &place)
    }

    #[cold]
    pub(super) fn too_much_work(&self, p: &Program, at: Where) -> Fault {
        self.work_fault(&format!(" in {}", self.describe(p, at)))
    }

    /// The fault of a cycle whose work is spent, `place` saying where.
    #[cold]
    pub(super) fn work_fault(&self, place: &str) -> Fault {
        if let Some(n) = self.work.oversized() {
            let limit = self.work.term_nodes() as u64;
            let what = "nodes in a term built to print, compare or match";
            return self.over(what, n as u64, limit, place);
        }
        let (n, limit) = (self.work.used(), self.quotas.work_per_cycle);
        self.over("units of work in one cycle", n, limit, place)
    }
}

/// The op at `pc`: the program's, or the scratch code's past its end.
#[inline(always)]
fn op_at<'a>(program: &'a Program, scratch: &'a [Op], pc: u32) -> &'a Op {
    let n = program.code.len();
    match (pc as usize).checked_sub(n) {
        None => &program.code[pc as usize],
        Some(at) => &scratch[at],
    }
}

/// A comparison of two integers.
#[inline(always)]
fn compare_ints(rel: crate::Sym, x: i64, y: i64) -> bool {
    use crate::symbol::op;
    match rel {
        op::LT => x < y,
        op::LE => x <= y,
        op::GT => x > y,
        op::GE => x >= y,
        op::EQ => x == y,
        op::NE => x != y,
        _ => false,
    }
}

/// A comparison of two values: integers as they are, anything ground by the order of
/// terms; false while an operand is unbound.
#[inline]
fn compare(rel: crate::Sym, l: &Term, r: &Term, symbols: &crate::Symbols, work: &mut Work) -> bool {
    use crate::symbol::op;
    use std::cmp::Ordering::*;
    let order = match (l, r) {
        (Term::Int(x), Term::Int(y)) => x.cmp(y),
        // Two atoms are equal when they are the same symbol.
        (Term::Atom(x), Term::Atom(y)) if matches!(rel, op::EQ | op::NE) => {
            return (x == y) == (rel == op::EQ);
        }
        _ if l.is_ground() && r.is_ground() => order_counted(l, r, symbols, work),
        _ => return false,
    };
    match rel {
        op::LT => order == Less,
        op::LE => order != Greater,
        op::GT => order == Greater,
        op::GE => order != Less,
        op::EQ => order == Equal,
        op::NE => order != Equal,
        _ => false,
    }
}

/// The lengths of everything a choice must restore.
#[derive(Clone, Copy)]
struct Marks {
    trail: u32,
    cells: u32,
    conts: u32,
    scratch: u32,
}

impl Marks {
    fn of(stack: &Stack, conts: &[Cont], scratch: &[Op]) -> Marks {
        Marks {
            trail: stack.trail.len() as u32,
            cells: stack.cells.len() as u32,
            conts: conts.len() as u32,
            scratch: scratch.len() as u32,
        }
    }

    fn choice(self, alt: Alt, pc: u32, base: u32, cont: u32) -> Choice {
        let Marks { trail, cells, conts, scratch } = self;
        Choice { alt, pc, base, cont, trail, cells, conts, scratch }
    }
}

/// Undoes everything since the marks.
#[allow(clippy::too_many_arguments)]
fn restore(
    stack: &mut Stack,
    conts: &mut Vec<Cont>,
    scratch: &mut Vec<Op>,
    trail: u32,
    cells: u32,
    conts_len: u32,
    scratch_len: u32,
) {
    undo(&mut stack.cells, &mut stack.trail, trail as usize);
    stack.cells.truncate(cells as usize);
    conts.truncate(conts_len as usize);
    scratch.truncate(scratch_len as usize);
}

fn push_cont(conts: &mut Vec<Cont>, pc: u32, base: u32, next: u32, depth: u32) -> u32 {
    conts.push(Cont { pc, base, next, depth });
    conts.len() as u32 - 1
}

fn depth_of(conts: &[Cont], cont: u32) -> u32 {
    if cont == DONE { 0 } else { conts[cont as usize].depth }
}
