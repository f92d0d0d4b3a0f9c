//! The intention interpreter: one body instruction of one intention per reasoning cycle, and
//! what follows when a plan ends. Belief updates (`+b`, `-b`, `-+b`) are made here, the one
//! place a plan changes the belief base.
//!
//! Every step runs on its intention taken out of the table (`Agent::with_intention`), so that
//! it changes the intention and the rest of the agent at once, with no lookup by id.

use std::collections::VecDeque;

use profeta_syntax::{TriggerKind, TriggerOp};

use super::intention::{Intention, Loop, Solution, Stack, State};
use super::solve::{Want, Where};
use super::trace::Record;
use super::{ActionRequest, Agent, Environment, Event, Fault, Outcome, Trace};
use crate::knowledge::Source;
use crate::program::{Ia, Program, Step};
use crate::term::{Args, Term};
use crate::unify::{instantiate_at, relation_at};

impl Agent {
    /// Runs the next step of intention `id`'s top plan.
    pub(super) fn execute(
        &mut self,
        p: &Program,
        id: u64,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        self.with_intention(id, |me, it| me.step(p, it, env)).unwrap_or(Ok(()))
    }

    /// Runs the next step of `it`'s top plan.
    pub(super) fn step(
        &mut self,
        p: &Program,
        it: &mut Intention,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let Some(frame) = it.frames.last() else { return Ok(()) };
        let (plan_id, pc, base) = (frame.plan, frame.pc, frame.base);
        let plan = &p.plans[plan_id as usize];
        let Some(step) = plan.body.get(pc as usize) else {
            // An empty plan, or one whose last step was a jump: it ends now.
            return self.finish(p, it, env);
        };
        self.work.add(1);
        match step {
            Step::Achieve { goal, .. } => match goal.formula(base, &it.stack.cells, &mut self.work)
            {
                _ if self.work.spent() => {
                    Err(self.too_much_work(p, Where::Body(plan_id, "a step")))
                }
                Ok((functor, args)) => {
                    self.post_formula(p, it, TriggerKind::Achieve, functor, args, None)
                }
                Err(goal) => self.post_subgoal(p, it, TriggerKind::Achieve, goal, env),
            },
            Step::Test { pattern, query, .. } => {
                let pattern = pattern.build(base, &it.stack.cells, &mut self.work);
                self.test(p, it, pattern, *query, base, plan_id, env)
            }
            Step::AddBelief { belief, last } => {
                let belief = belief.build(base, &it.stack.cells, &mut self.work);
                self.add_belief(p, it, belief, *last, env)
            }
            Step::ReplaceBelief(belief) => {
                let belief = belief.build(base, &it.stack.cells, &mut self.work);
                self.replace_belief(p, it, belief, env)
            }
            Step::DelBelief(pattern) => {
                let pattern = instantiate_at(pattern, base, &it.stack.cells, &mut self.work);
                self.within_budget(p, plan_id)?;
                let mark = it.stack.trail.len();
                let Stack { cells, trail } = &mut it.stack;
                self.knowledge.remove_matching_with(&pattern, cells, trail);
                it.commit(mark, base);
                self.after_change(p, it, env)
            }
            Step::Check(expr) => {
                let (Term::Struct(s), 2) = (expr, expr.args().len()) else {
                    return self.fail(p, it, "not a relation".into(), None, env);
                };
                let (lhs, rhs) = (&s.args()[0], &s.args()[1]);
                let mark = it.stack.trail.len();
                let Stack { cells, trail } = &mut it.stack;
                let symbols = &self.knowledge.symbols;
                let holds =
                    relation_at(s.functor, lhs, rhs, base, cells, trail, symbols, &mut self.work);
                self.within_budget(p, plan_id)?;
                if holds == Some(true) {
                    it.commit(mark, base);
                    return self.advance(p, it, env);
                }
                crate::unify::undo(cells, trail, mark);
                let shown = instantiate_at(expr, base, cells, &mut self.view_work());
                let reason = format!("{} does not hold", self.show(&shown));
                self.fail(p, it, reason, None, env)
            }
            Step::Act { id: action, args } => {
                let args: Vec<Term> =
                    args.iter().map(|a| a.value(base, &it.stack.cells, &mut self.work)).collect();
                self.act(p, it, *action, args, env)
            }
            Step::AchieveNew(goal) => {
                let goal = goal.build(base, &it.stack.cells, &mut self.work);
                self.check_term(&goal, Agent::in_plan(p, plan_id))?;
                if goal.signature().is_none() {
                    let reason = format!("`{}` is not a goal", self.show(&goal));
                    return self.fail(p, it, reason, None, env);
                }
                self.post_external(p, goal);
                self.advance(p, it, env)
            }
            Step::Internal { ia, args, block } => {
                let args: Vec<Term> = args
                    .iter()
                    .map(|a| instantiate_at(a, base, &it.stack.cells, &mut self.work))
                    .collect();
                self.within_budget(p, plan_id)?;
                match block {
                    Some(block) => self.collect_step(p, it, *ia, args, *block, base, plan_id, env),
                    None if ia.acts() => self.act_internally(p, it, *ia, &args, env),
                    None => self.query_step(p, it, *ia, args, base, plan_id, env),
                }
            }
            Step::Branch { condition, otherwise } => {
                let at = Where::Body(plan_id, "an `if` condition");
                if self.condition(p, it, *condition, base, at, env)? {
                    self.advance(p, it, env)
                } else {
                    self.go_to(p, it, *otherwise, env)
                }
            }
            Step::WhileTest { condition, exit } => {
                restart_loop(it);
                let at = Where::Body(plan_id, "a `while` condition");
                if self.condition(p, it, *condition, base, at, env)? {
                    self.advance(p, it, env)
                } else {
                    self.go_to(p, it, *exit, env)
                }
            }
            Step::ForSolve { condition, exit } => {
                restart_loop(it);
                let mut solutions = Vec::new();
                let at = Where::Body(plan_id, "a `for` condition");
                let current = Some((it.id, &it.frames[..]));
                let want = Want::All(&mut solutions);
                self.solve(p, *condition, base, &mut it.stack, current, at, env, want)?;
                let innermost = it.top_mut().loops.as_mut().and_then(|l| l.last_mut());
                innermost.expect("a loop").solutions = VecDeque::from(solutions);
                self.next_solution(p, it, *exit, env)
            }
            Step::ForNext { exit } => {
                restart_loop(it);
                self.next_solution(p, it, *exit, env)
            }
            Step::Jump(_) | Step::LoopEnter | Step::LoopExit => {
                unreachable!("jumps are taken when the step before them ends")
            }
        }
    }

    /// Solves `condition` for `it`'s top frame (at `base`): its first solution bound, or
    /// false with nothing bound.
    fn condition(
        &mut self,
        p: &Program,
        it: &mut Intention,
        condition: u32,
        base: u32,
        at: Where,
        env: &mut dyn Environment,
    ) -> Result<bool, Fault> {
        let mark = it.stack.trail.len();
        let current = Some((it.id, &it.frames[..]));
        if self.solve(p, condition, base, &mut it.stack, current, at, env, Want::First)? {
            it.commit(mark, base);
            return Ok(true);
        }
        Ok(false)
    }

    /// Takes the innermost `for` loop's next solution and goes on into the loop's body, or
    /// on to `exit` when none is left.
    fn next_solution(
        &mut self,
        p: &Program,
        it: &mut Intention,
        exit: u32,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let base = it.top().base;
        let next = it
            .top_mut()
            .loops
            .as_mut()
            .and_then(|l| l.last_mut())
            .and_then(|l| l.solutions.pop_front());
        let Some(Solution { cells, bindings }) = next else {
            return self.go_to(p, it, exit, env);
        };
        let stack = &mut it.stack;
        let mark = stack.trail.len();
        if stack.cells.len() < cells as usize {
            stack.cells.resize(cells as usize, None);
        }
        for (cell, value) in bindings {
            stack.cells[cell as usize] = Some(value);
            stack.trail.push(cell);
        }
        it.commit(mark, base);
        self.advance(p, it, env)
    }

    /// `?b`: the beliefs and rules first, then `+?b` plans, else failure.
    #[allow(clippy::too_many_arguments)]
    fn test(
        &mut self,
        p: &Program,
        it: &mut Intention,
        pattern: Term,
        query: u32,
        base: u32,
        plan: u32,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if self.condition(p, it, query, base, Where::TestGoal(plan), env)? {
            return self.advance(p, it, env);
        }
        let relevant = crate::belief_base::signature(&pattern)
            .is_some_and(|sig| p.has_relevant(&(TriggerOp::Add, TriggerKind::Test, sig)));
        if !relevant {
            let reason =
                format!("test goal ?{} failed: no such belief and no +? plan", self.show(&pattern));
            return self.fail(p, it, reason, None, env);
        }
        self.post_subgoal(p, it, TriggerKind::Test, pattern, env)
    }

    /// Posts `!g` or `?g` for `it` and suspends it until the event is handled: `goal` any term
    /// (a formula, annotated or not, or anything else, which fails the plan).
    pub(super) fn post_subgoal(
        &mut self,
        p: &Program,
        it: &mut Intention,
        kind: TriggerKind,
        goal: Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let (goal, annots) = self.knowledge.goal_annots(goal);
        match goal {
            Term::Atom(functor) => self.post_formula(p, it, kind, functor, Args::new(), annots),
            Term::Struct(s) => {
                let args = s.args().iter().cloned().collect();
                self.post_formula(p, it, kind, s.functor, args, annots)
            }
            other => {
                let reason = format!("`{}` is not a goal", self.show(&other));
                self.fail(p, it, reason, None, env)
            }
        }
    }

    /// [`Agent::post_subgoal`] for the goal `functor(args)`.
    pub(super) fn post_formula(
        &mut self,
        p: &Program,
        it: &mut Intention,
        kind: TriggerKind,
        functor: crate::Sym,
        args: Args,
        annots: Option<crate::belief_base::Annots>,
    ) -> Result<(), Fault> {
        let meta = crate::term::formula_meta(functor, &args);
        let q = &self.quotas;
        if (meta.nodes as usize) > q.term_nodes
            || (meta.depth as usize) > q.term_depth
            || (meta.bytes as usize) > q.term_bytes
        {
            let goal = Term::compound(functor, args);
            return Err(self.term_too_big(&goal, &Agent::in_plan(p, it.top().plan)()));
        }
        it.state = State::AwaitingPlan;
        let op = TriggerOp::Add;
        if self.detailed || !self.waiters.is_empty() {
            self.announce(p, op, kind, functor, &args);
        }
        let intention = std::num::NonZeroU64::new(it.id);
        self.events.push_back(Event { op, kind, functor, args, locals: 0, intention, annots });
        Ok(())
    }

    /// Traces an event posted and shows it to the intentions waiting for one (`.wait`).
    pub(super) fn announce(
        &mut self,
        p: &Program,
        op: TriggerOp,
        kind: TriggerKind,
        functor: crate::Sym,
        args: &Args,
    ) {
        self.detail(|| Record::Event { op, kind, functor, args: args.clone() });
        if !self.waiters.is_empty() {
            let atom = Term::compound(functor, args.clone());
            self.notify_waiters(p, op, kind, &atom);
        }
    }

    /// `+b` (`+>b` if `last`), `belief` instantiated.
    fn add_belief(
        &mut self,
        p: &Program,
        it: &mut Intention,
        belief: Term,
        last: bool,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if !self.check_term(&belief, Agent::in_plan(p, it.top().plan))? {
            let reason = format!("+{}: belief is not ground", self.show(&belief));
            return self.fail(p, it, reason, None, env);
        }
        let (belief, annots) = self.knowledge.sourced(belief, Source::Agent);
        self.knowledge.add_with(belief, annots, last);
        self.after_change(p, it, env)
    }

    /// `-+b(X)`: the first `b(_)` goes, then `b(X)` comes (`belief` instantiated). When no
    /// plan and no `.wait` hears the change, it is made in place, unrecorded but in the trace.
    fn replace_belief(
        &mut self,
        p: &Program,
        it: &mut Intention,
        belief: Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let ground = self.check_term(&belief, Agent::in_plan(p, it.top().plan))?;
        let Some(sig) = crate::belief_base::signature(&belief) else {
            let reason = format!("-+{}: not a belief", self.show(&belief));
            return self.fail(p, it, reason, None, env);
        };
        if !ground {
            let reason = format!("-+{}: belief is not ground", self.show(&belief));
            return self.fail(p, it, reason, None, env);
        }
        let (belief, annots) = self.knowledge.sourced(belief, Source::Agent);
        let unheard = self.waiters.is_empty() && !p.reacts_to_belief(sig);
        if unheard {
            let added = self.detailed.then(|| belief.clone());
            match self.knowledge.replace_first_unheard(sig, belief, annots) {
                Ok(removed) => {
                    self.detail(|| Record::Belief { op: TriggerOp::Del, belief: removed.term });
                    if let Some(belief) = added {
                        self.detail(|| Record::Belief { op: TriggerOp::Add, belief });
                    }
                }
                Err((belief, annots)) => self.knowledge.replace_first(sig, belief, annots),
            }
        } else {
            self.knowledge.replace_first(sig, belief, annots);
        }
        self.after_change(p, it, env)
    }

    /// After a step that changed beliefs: their events raised, the intention waiting for
    /// the first one a plan handles (Jason's default), or going on.
    fn after_change(
        &mut self,
        p: &Program,
        it: &mut Intention,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if !self.raise_belief_events_in(p, Some(it)) {
            self.advance(p, it, env)?;
        }
        Ok(())
    }

    fn act(
        &mut self,
        p: &Program,
        it: &mut Intention,
        action: u32,
        args: Vec<Term>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        for arg in &args {
            self.check_term(arg, Agent::in_plan(p, it.top().plan))?;
        }
        let decl = &p.actions[action as usize];
        let functor = self.knowledge.symbols.intern(&decl.name);
        let call = Term::structure(functor, args.clone());
        let shown = self.show(&call);
        let (id, ticket) = (it.id, self.next_id);
        self.next_id += 1;
        self.record(Trace::Action { intention: id, ticket, action: shown.clone() });
        let request = ActionRequest { id: action, decl, args: &args, ticket };
        let outcome = env.act(&mut self.knowledge, request)?;
        self.raise_belief_events(p);
        if !self.quotas_hold() {
            self.check_quotas(&format!(" in action {}", decl.name))?;
        }
        match outcome {
            Outcome::Done => {
                self.record(Trace::ActionDone { ticket, action: shown });
                self.advance(p, it, env)
            }
            Outcome::Failed(reason) => {
                let why = format!("action {shown} failed: {reason}");
                self.record(Trace::ActionFailed { ticket, action: shown, reason });
                self.fail(p, it, why, None, env)
            }
            Outcome::Pending => {
                let reason = shown.clone();
                self.detail(|| Record::Done(Trace::IntentionSuspended { intention: id, reason }));
                self.pending_actions.insert(ticket, (id, shown));
                it.state = State::AwaitingAction(ticket);
                Ok(())
            }
        }
    }

    /// `.findall` or `.count` as a step: its block solved, the result bound.
    #[allow(clippy::too_many_arguments)]
    fn collect_step(
        &mut self,
        p: &Program,
        it: &mut Intention,
        ia: Ia,
        args: Vec<Term>,
        block: u32,
        base: u32,
        plan: u32,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let at = Where::Body(plan, if ia == Ia::Count { "`.count`" } else { "`.findall`" });
        if self.condition(p, it, block, base, at, env)? {
            return self.advance(p, it, env);
        }
        let call = Term::structure(self.knowledge.symbols.intern(ia.name()), args);
        self.fail(p, it, format!(".{} failed", self.show(&call)), None, env)
    }

    /// An internal action answering a question, as a step: its first answer bound.
    #[allow(clippy::too_many_arguments)]
    fn query_step(
        &mut self,
        p: &Program,
        it: &mut Intention,
        ia: Ia,
        args: Vec<Term>,
        base: u32,
        plan: u32,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mark = it.stack.trail.len();
        let current = Some((it.id, &it.frames[..]));
        let at = Where::Body(plan, "an internal action");
        let answers = self.query(p, ia, &args, current, env, &mut it.stack, at)?;
        let bound = match &answers {
            Ok(answers) => answers.first().map(|pairs| {
                let Stack { cells, trail } = &mut it.stack;
                pairs
                    .iter()
                    .all(|(a, b)| crate::unify::unify_at(a, 0, b, 0, cells, trail, &mut self.work))
            }),
            Err(_) => None,
        };
        if bound == Some(true) {
            it.commit(mark, base);
            return self.advance(p, it, env);
        }
        crate::unify::undo(&mut it.stack.cells, &mut it.stack.trail, mark);
        match answers {
            Err(reason) => self.fail(p, it, format!(".{} failed: {reason}", ia.name()), None, env),
            Ok(_) => {
                let call = Term::structure(self.knowledge.symbols.intern(ia.name()), args);
                self.fail(p, it, format!(".{} failed", self.show(&call)), None, env)
            }
        }
    }

    /// Moves past the current step, then on past the jumps after it, popping every plan
    /// that has finished.
    #[inline]
    pub(super) fn advance(
        &mut self,
        p: &Program,
        it: &mut Intention,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let pc = it.top().pc + 1;
        self.go_to(p, it, pc, env)
    }

    /// Goes on at step `pc` of `it`'s top plan (past the jumps from there): the intention
    /// queued to run it, or, when the plan has finished, its plans popped.
    pub(super) fn go_to(
        &mut self,
        p: &Program,
        it: &mut Intention,
        pc: u32,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let body = &p.plans[it.top().plan as usize].body;
        it.top_mut().pc = pc;
        if take_jumps(it, body) {
            it.state = State::Runnable;
            self.runnable.push_back(it.id);
            return Ok(());
        }
        self.finish(p, it, env)
    }

    /// Pops `it`'s finished plans: each one's caller goes on past the step that waited for
    /// it (what the plan bound in its trigger, the caller's cells hold already). Requeues the
    /// intention, or ends it when its last plan is done.
    pub(super) fn finish(
        &mut self,
        p: &Program,
        it: &mut Intention,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let _ = env;
        loop {
            let done = self.pop_frame(p, it);
            let len = it.stack.cells.len() as u32;
            it.release(done.base, len);
            if it.frames.is_empty() {
                it.ended = true;
                let id = it.id;
                self.detail(|| Record::Done(Trace::IntentionEnded(id)));
                return Ok(());
            }
            let caller = it.top_mut();
            caller.pc += 1;
            let body = &p.plans[caller.plan as usize].body;
            if take_jumps(it, body) {
                it.state = State::Runnable;
                self.runnable.push_back(it.id);
                return Ok(());
            }
        }
    }

    /// " in `plan`", for messages, when one is needed.
    /// Faults when the cycle's work is spent, before a step acts on what a walk that gave up
    /// returned.
    #[inline(always)]
    fn within_budget(&self, p: &Program, plan: u32) -> Result<(), Fault> {
        if self.work.spent() {
            return Err(self.too_much_work(p, Where::Body(plan, "a step")));
        }
        Ok(())
    }

    pub(super) fn in_plan(p: &Program, plan: u32) -> impl Fn() -> String + '_ {
        move || format!(" in `{}`", Agent::source(p, plan))
    }

    /// Faults if `term`, which the agent is about to store, post or pass on, is over the size
    /// quotas (nodes, levels of nesting, bytes); otherwise says whether it is ground. `place`
    /// says where, for the message.
    #[inline]
    pub(super) fn check_term(
        &self,
        term: &Term,
        place: impl Fn() -> String,
    ) -> Result<bool, Fault> {
        let meta = term.meta();
        let q = &self.quotas;
        if (meta.nodes as usize) <= q.term_nodes
            && (meta.depth as usize) <= q.term_depth
            && (meta.bytes as usize) <= q.term_bytes
            && !self.work.spent()
        {
            return Ok(term.is_ground());
        }
        if self.work.spent() {
            return Err(self.work_fault(&place()));
        }
        Err(self.term_too_big(term, &place()))
    }

    #[cold]
    pub(super) fn term_too_big(&self, term: &Term, place: &str) -> Fault {
        let meta = term.meta();
        let q = &self.quotas;
        if meta.nodes as usize > q.term_nodes {
            return self.over("nodes in one term", meta.nodes as u64, q.term_nodes as u64, place);
        }
        if meta.depth as usize > q.term_depth {
            return self.over(
                "levels of nesting in one term",
                meta.depth as u64,
                q.term_depth as u64,
                place,
            );
        }
        self.over("bytes in one term", meta.bytes as u64, q.term_bytes as u64, place)
    }
}

/// Back to the bindings `it`'s innermost loop started with.
fn restart_loop(it: &mut Intention) {
    let Some(Loop { cells, trail, .. }) = it.frames.last().and_then(|f| f.loops.as_ref()?.last())
    else {
        return;
    };
    let (cells, trail) = (*cells, *trail);
    let stack = &mut it.stack;
    crate::unify::undo(&mut stack.cells, &mut stack.trail, trail as usize);
    stack.cells.truncate(cells as usize);
}

/// Takes the jumps from the top frame's `pc` on (entering and leaving loops as they come),
/// which cost no cycle: true if a step is left to run, false if the plan has finished.
#[inline]
pub(super) fn take_jumps(intention: &mut Intention, body: &[Step]) -> bool {
    loop {
        let frame = intention.frames.last_mut().expect("a frame");
        match body.get(frame.pc as usize) {
            None => return false,
            Some(Step::Jump(to)) => frame.pc = *to,
            Some(Step::LoopEnter) => {
                let (cells, trail) =
                    (intention.stack.cells.len() as u32, intention.stack.trail.len() as u32);
                let loops = frame.loops.get_or_insert_with(Default::default);
                loops.push(Loop { cells, trail, solutions: VecDeque::new() });
                frame.pc += 1;
                intention.loops += 1;
            }
            Some(Step::LoopExit) => {
                let done = frame.loops.as_mut().and_then(|l| l.pop()).expect("a loop was entered");
                frame.pc += 1;
                intention.loops -= 1;
                // Bindings made inside the loop stay inside it.
                let stack = &mut intention.stack;
                crate::unify::undo(&mut stack.cells, &mut stack.trail, done.trail as usize);
                stack.cells.truncate(done.cells as usize);
                if intention.loops == 0 {
                    intention.stack.trail.clear();
                }
            }
            Some(_) => return true,
        }
    }
}
