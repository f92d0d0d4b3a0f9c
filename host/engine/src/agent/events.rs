//! Events, from where they come to the plan that handles them: belief changes turned into
//! events, and an event's plan selected. [`Agent::select`] is the one place a plan is chosen:
//! the relevant plans in source order, each one's trigger matched against the event and its
//! context solved, the first that applies taken.

use std::num::NonZeroU64;

use profeta_syntax::{TriggerKind, TriggerOp};

use super::failure::Failed;
use super::intention::{Frame, Intention, Stack, State};
use super::solve::{Want, Where};
use super::trace::{Record, show_event};
use super::{Agent, Environment, Event, Fault};
use crate::program::{ArgMatch, Plan, Program, Step, TriggerKey};
use crate::term::{Formula, Term};
use crate::unify::{undo, unify_annots_at, unify_at};

impl Agent {
    pub(super) fn raise_belief_events(&mut self, p: &Program) {
        self.raise_belief_events_in(p, None);
    }

    /// Turns recorded belief changes into events. A change made by a plan body (`focus` is
    /// its intention) is handled in that intention, as Jason does by default (`sameFocus`):
    /// the intention waits while the `+b` plan runs on top of it. Returns whether it waits.
    #[inline]
    pub(super) fn raise_belief_events_in(
        &mut self,
        p: &Program,
        focus: Option<&mut Intention>,
    ) -> bool {
        // Most steps change no belief, or one nothing hears.
        self.knowledge.has_changes() && self.raise_recorded_events(p, focus)
    }

    /// [`Agent::raise_belief_events_in`] when changes are recorded.
    fn raise_recorded_events(&mut self, p: &Program, mut focus: Option<&mut Intention>) -> bool {
        let mut waits = false;
        let mut changes = self.knowledge.take_changes();
        for crate::knowledge::Change { op, belief, annots } in changes.drain(..) {
            let kind = TriggerKind::Belief;
            self.detail(|| Record::Belief { op, belief: belief.clone() });
            // `.wait` sees every belief change, relevant or not (as Jason's listeners do).
            self.notify_waiters(p, op, kind, &belief);
            // As in Jason, an event no plan could handle is not queued at all.
            let Some(atom) = Formula::of(belief) else { continue };
            if !p.has_relevant(&(op, kind, atom.signature())) {
                continue;
            }
            let Formula { functor, args } = atom;
            self.detail(|| Record::Event { op, kind, functor, args: args.clone() });
            let intention = match (&mut focus, waits) {
                (Some(it), false) => {
                    it.state = State::AwaitingPlan;
                    waits = true;
                    NonZeroU64::new(it.id)
                }
                _ => None,
            };
            let event =
                Event { op, kind, functor, args, locals: 0, intention, annots: Some(annots) };
            self.events.push_back(event);
        }
        self.knowledge.return_changes(changes);
        waits
    }

    /// Handles `event`: selects its plan and pushes it (on the intention waiting for the
    /// event, or on a new one), or fails the goal. The intention the event was waited for on
    /// comes back still out of its table: the cycle most often runs its next step at once.
    pub(super) fn handle(
        &mut self,
        p: &Program,
        event: &Event,
        env: &mut dyn Environment,
    ) -> Result<Option<Box<Intention>>, Fault> {
        let key: TriggerKey = (event.op, event.kind, (event.functor, event.args.len() as u32));
        match event.intention() {
            Some(id) => {
                let Some(mut it) = self.intentions.take(id) else { return Ok(None) };
                match self.handle_on(p, &mut it, event, key, env) {
                    Ok(()) => Ok(Some(it)),
                    Err(fault) => {
                        self.put_back(it);
                        Err(fault)
                    }
                }
            }
            None => self.handle_external(p, event, key, env).map(|()| None),
        }
    }

    /// [`Agent::handle`] for an event that starts an intention of its own.
    fn handle_external(
        &mut self,
        p: &Program,
        event: &Event,
        key: TriggerKey,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mut stack = Stack { cells: vec![None; event.locals as usize], trail: Vec::new() };
        let Some((plan, base)) = self.select(p, event, key, &mut stack, None, env)? else {
            // A belief change no plan applies to is not reacted to.
            if event.kind == TriggerKind::Belief {
                return Ok(());
            }
            let mut it = self.new_intention(event.locals);
            let result = self.unhandled(p, &mut it, event, key, true, env);
            self.intentions.insert(*it);
            return result;
        };
        if self.intentions.len() >= self.quotas.intentions {
            let (n, limit) = (self.intentions.len() + 1, self.quotas.intentions);
            let place = format!(" started by `{}`", Agent::source(p, plan));
            return Err(self.over("live intentions", n as u64, limit as u64, &place));
        }
        let mut it = self.new_intention(event.locals);
        it.stack = stack;
        it.commit(0, base);
        self.select_plan(p, &mut it, event, plan, base);
        self.intentions.insert(*it);
        Ok(())
    }

    /// [`Agent::handle`] for `it`'s own event.
    fn handle_on(
        &mut self,
        p: &Program,
        it: &mut Intention,
        event: &Event,
        key: TriggerKey,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mark = it.stack.trail.len();
        let current = Some((it.id, &it.frames[..]));
        let Some((plan, mut base)) = self.select(p, event, key, &mut it.stack, current, env)?
        else {
            return self.unhandled(p, it, event, key, false, env);
        };
        it.commit(mark, base);
        // Jason's tail recursion optimisation: a subgoal of the same predicate posted as the
        // last step of a goal's plan replaces that plan, whose cells the new one takes.
        if event.kind != TriggerKind::Belief
            && event.op == TriggerOp::Add
            && replaces_top(p, it, event)
        {
            let dying = self.pop_frame(p, it);
            it.release(dying.base, base);
            base = dying.base;
        }
        self.select_plan(p, it, event, plan, base);
        Ok(())
    }

    /// Records plan `plan` selected for `event` on `it`, and pushes it.
    fn select_plan(
        &mut self,
        p: &Program,
        it: &mut Intention,
        event: &Event,
        plan: u32,
        base: u32,
    ) {
        let id = it.id;
        self.detail(|| Record::PlanSelected {
            op: event.op,
            kind: event.kind,
            functor: event.functor,
            args: event.args.clone(),
            plan,
            intention: id,
        });
        self.push_plan(p, it, plan, base);
    }

    /// Pushes plan `plan`, with its cells from `base`, on `it`, which becomes runnable.
    pub(super) fn push_plan(&mut self, p: &Program, it: &mut Intention, plan: u32, base: u32) {
        let compiled = &p.plans[plan as usize];
        it.frames.push(Frame { plan, pc: 0, base, loops: None });
        super::step::take_jumps(it, &compiled.body);
        it.state = State::Runnable;
        if compiled.atomic {
            it.atomic += 1;
            self.atomic.insert(it.id);
        }
        self.runnable.push_back(it.id);
        let depth = it.frames.len();
        if depth > self.quotas.stack_depth && self.breach.is_none() {
            let place = format!(" in intention {}, at `{}`", it.id, Agent::source(p, plan));
            let limit = self.quotas.stack_depth as u64;
            self.breach =
                Some(self.over("plans on an intention's stack", depth as u64, limit, &place));
        }
    }

    /// An event no plan applies to: a belief change is simply not reacted to (the intention
    /// that made it goes on); a goal fails (`external`: it came from outside, and `it` is the
    /// intention started for it).
    fn unhandled(
        &mut self,
        p: &Program,
        it: &mut Intention,
        event: &Event,
        key: TriggerKey,
        external: bool,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if event.kind == TriggerKind::Belief {
            return self.advance(p, it, env);
        }
        let shown =
            show_event(&self.knowledge.symbols, event.op, event.kind, event.functor, &event.args);
        // As Jason tells them apart (`error(no_relevant)`, `error(no_applicable)`).
        let none = if p.has_relevant(&key) { "applicable" } else { "relevant" };
        let reason = match external {
            false => format!("no {none} plan for {shown}"),
            true => format!("no {none} plan for external event {shown}"),
        };
        let goal = event.atom();
        self.fail(p, it, reason, Some(Failed { kind: event.kind, goal }), env)
    }

    /// The first applicable plan for `event` in `stack` (the cells of the intention it will
    /// run on): relevant plans in source order, each one's trigger matched against the event,
    /// then its context solved. The plan and the base of its cells, which stay bound; `None`,
    /// with the stack as it was, when no plan applies. A replaced option selection function
    /// chooses among every applicable plan instead.
    pub(super) fn select(
        &mut self,
        p: &Program,
        event: &Event,
        key: TriggerKey,
        stack: &mut Stack,
        current: Option<(u64, &[Frame])>,
        env: &mut dyn Environment,
    ) -> Result<Option<(u32, u32)>, Fault> {
        let every = self.selection.as_ref().is_some_and(|s| s.chooses_options());
        // Only a replaced option selection function keeps the applicable plans.
        let mut options: Option<Vec<Applicable>> = None;
        let base = stack.cells.len() as u32;
        let first = event.args.first().filter(|a| !matches!(a, Term::Var(_)));
        let mut candidates = p.candidates(&key, first);
        while let Some(id) = candidates.next(p) {
            let plan = &p.plans[id as usize];
            crate::unify::grow(&mut stack.cells, plan.vars);
            let mark = stack.trail.len();
            self.work.add(1);
            let applies = self.match_head(plan, event, base, stack)
                && match plan.context {
                    None => true,
                    Some(block) => self.solve(
                        p,
                        block,
                        base,
                        stack,
                        current,
                        Where::Context(id),
                        env,
                        Want::First,
                    )?,
                };
            if self.work.spent() {
                return Err(self.too_much_work(p, Where::Context(id)));
            }
            if applies && !every {
                return Ok(Some((id, base)));
            }
            if applies {
                let cells = stack.cells[base as usize..].to_vec();
                let below = stack.trail[mark..]
                    .iter()
                    .filter(|&&c| c < base)
                    .filter_map(|&c| Some((c, stack.cells[c as usize].clone()?)))
                    .collect();
                options.get_or_insert_with(Vec::new).push((id, cells, below));
            }
            undo(&mut stack.cells, &mut stack.trail, mark);
            stack.cells.truncate(base as usize);
        }
        let (Some(selection), Some(mut options)) = (self.selection.as_mut(), options) else {
            return Ok(None);
        };
        let plans: Vec<usize> = options.iter().map(|(plan, ..)| *plan as usize).collect();
        let chosen = selection.option(&plans).min(options.len() - 1);
        let (plan, cells, below) = options.swap_remove(chosen);
        stack.cells.extend(cells);
        for (cell, value) in below {
            stack.cells[cell as usize] = Some(value);
            stack.trail.push(cell);
        }
        Ok(Some((plan, base)))
    }

    /// Whether `plan`'s trigger, its cells from `base`, matches `event` (the plan is relevant,
    /// so functor and arity are the trigger's): arguments, then annotations.
    #[inline]
    fn match_head(&mut self, plan: &Plan, event: &Event, base: u32, stack: &mut Stack) -> bool {
        for (head, arg) in plan.head.iter().zip(&event.args) {
            match head {
                // A fresh cell: nothing to undo should the plan not apply (the cells go).
                ArgMatch::Bind(slot) => stack.cells[(base + slot) as usize] = Some(arg.clone()),
                ArgMatch::Unify(pattern) => {
                    let (cells, trail) = (&mut stack.cells, &mut stack.trail);
                    if !unify_at(pattern, base, arg, 0, cells, trail, &mut self.work) {
                        return false;
                    }
                }
            }
        }
        if plan.trigger_annots.is_empty() {
            return true;
        }
        let held = event.annots.as_deref().unwrap_or(&self.knowledge.self_annots);
        let (cells, trail) = (&mut stack.cells, &mut stack.trail);
        unify_annots_at(&plan.trigger_annots, base, held, 0, cells, trail, &mut self.work, 0)
    }
}

/// An applicable plan kept for a replaced option selection function: the plan, the values of
/// its cells, and the cells below them that matching it bound, with their values.
type Applicable = (u32, Vec<Option<Term>>, Vec<(u32, Term)>);

/// Whether `it`'s top plan is a goal's plan whose last step posted `event`, a goal of the
/// same predicate: Jason's condition for its tail recursion optimisation.
fn replaces_top(p: &Program, it: &Intention, event: &Event) -> bool {
    let Some(top) = it.frames.last() else { return false };
    let plan = &p.plans[top.plan as usize];
    let tail = matches!(
        plan.body.get(top.pc as usize),
        Some(Step::Achieve { tail: true, .. } | Step::Test { tail: true, .. })
    );
    tail && plan.op == TriggerOp::Add
        && plan.kind != TriggerKind::Belief
        && plan.trigger.signature() == Some((event.functor, event.args.len()))
}

/// `term` with its variables renumbered `0..n` in order of appearance, and `n`: an event
/// from outside an intention carries variables of its own.
pub(super) fn own_variables(term: &Term) -> (Term, u32) {
    if term.is_ground() {
        return (term.clone(), 0);
    }
    let mut seen: Vec<u32> = Vec::new();
    let renamed = crate::unify::renumber(term, &mut |v| {
        let i = seen.iter().position(|s| *s == v).unwrap_or_else(|| {
            seen.push(v);
            seen.len() - 1
        });
        i as u32
    });
    (renamed, seen.len() as u32)
}
