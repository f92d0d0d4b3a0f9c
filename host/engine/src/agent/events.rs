//! Events, from where they come to the plan that handles them: belief changes turned into
//! events, subgoals posted (a tail call popping its plan first), and an event's plan selected:
//! the relevant plans in source order, the trigger matched, the context solved.

use std::num::NonZeroU64;

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp};

use super::solve;
use super::{Agent, Environment, Event, Failed, Fault, Frame, Handled, State, Trace, export};
use crate::belief_base::{Annots, signature};
use crate::program::{Compiled, Plan, Program, Step, TriggerKey};
use crate::term::{Args, Formula, Term};
use crate::unify::{Bindings, instantiate_flat_args, unify, unify_annots};

impl Agent {
    pub(super) fn raise_belief_events(&mut self) {
        self.raise_belief_events_in(None);
    }

    /// Turns recorded belief changes into events. A change made by a plan body (`focus` is
    /// its intention) is handled in that intention, as Jason does by default (`sameFocus`):
    /// the intention waits while the `+b` plan runs on top of it. Returns whether it waits.
    #[inline]
    pub(super) fn raise_belief_events_in(&mut self, focus: Option<u64>) -> bool {
        // Most steps change no belief, or one nothing hears (recorded by nobody).
        self.knowledge.has_changes() && self.raise_recorded_events(focus)
    }

    /// [`Agent::raise_belief_events_in`] when changes are recorded.
    fn raise_recorded_events(&mut self, focus: Option<u64>) -> bool {
        let mut waits = false;
        let mut changes = self.knowledge.take_changes();
        for crate::knowledge::Change { op, belief, annots } in changes.drain(..) {
            // As in Jason, an event no plan could handle is not queued at all.
            let relevant = signature(&belief).is_some_and(|sig| {
                !self.program.relevant(&(op, TriggerKind::Belief, sig)).is_empty()
            });
            self.detail(|me| {
                let shown = belief.show(&me.knowledge.symbols).to_string();
                match op {
                    TriggerOp::Add => Trace::BeliefAdded(shown),
                    TriggerOp::Del => Trace::BeliefRemoved(shown),
                }
            });
            // `.wait` sees every belief change, relevant or not (as Jason's listeners do).
            self.notify_waiters(op, TriggerKind::Belief, &belief);
            if !relevant {
                // A removed belief nothing reacts to: its formula can hold the next one. (An
                // added one is held by the belief base.)
                if op == TriggerOp::Del {
                    self.spare.recycle(belief);
                }
                continue;
            }
            self.detail(|me| Trace::Event(me.show_event(op, TriggerKind::Belief, &belief)));
            let Some(atom) = Formula::of(belief) else { continue };
            let intention = if waits { None } else { focus };
            if let Some(id) = intention {
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingPlan;
                waits = true;
            }
            let kind = TriggerKind::Belief;
            let event = Event {
                op,
                kind,
                atom,
                links: Box::new([]),
                intention: intention.and_then(NonZeroU64::new),
                result: None,
                annots: Some(annots),
                first_plan: None,
            };
            self.events.push_back(event);
        }
        self.knowledge.return_changes(changes);
        waits
    }

    pub(super) fn show_event(&self, op: TriggerOp, kind: TriggerKind, atom: &Term) -> String {
        let trigger = syntax::Trigger { op, kind, atom: syntax::Term::Int(0) };
        format!("{}{}", trigger.prefix(), atom.show(&self.knowledge.symbols))
    }

    /// Finds the first applicable plan for an event: relevant plans in source order, the
    /// trigger unified with the event, then the context solved. Returns the plan and its
    /// bindings, what the new frame starts from.
    pub(super) fn select(
        &mut self,
        key: TriggerKey,
        args: &[Term],
        links: &[u32],
        annots: Option<&[Term]>,
        env: &mut dyn Environment,
    ) -> Result<Option<(u32, Bindings)>, Fault> {
        let every = self.selection.as_ref().is_some_and(|s| s.chooses_options());
        let mut options = Vec::new();
        // The first argument, as far as the event binds it.
        let first = args.first().filter(|a| !matches!(a, Term::Var(_)));
        let mut candidates = self.program.candidates(&key, first);
        while let Some(id) = candidates.next(&self.program) {
            let Some(mut bindings) = self.match_trigger(id, args, links, annots) else {
                continue;
            };
            if self.context_holds(id, &mut bindings, env)? {
                if !every {
                    return Ok(Some((id, bindings)));
                }
                options.push((id, bindings));
                continue;
            }
            self.spare.keep(bindings);
        }
        let (Some(selection), false) = (self.selection.as_mut(), options.is_empty()) else {
            return Ok(options.pop());
        };
        let plans: Vec<usize> = options.iter().map(|(plan, _)| *plan as usize).collect();
        let chosen = selection.option(&plans).min(options.len() - 1);
        Ok(Some(options.swap_remove(chosen)))
    }

    /// Plan `id`'s bindings with its trigger unified with the event (whose arguments are
    /// `args`: the plan is relevant, so functor and arity are the trigger's), if they unify.
    pub(super) fn match_trigger(
        &mut self,
        id: u32,
        args: &[Term],
        links: &[u32],
        annots: Option<&[Term]>,
    ) -> Option<Bindings> {
        let plan = &self.program.plans[id as usize];
        let base = plan.vars;
        let mut bindings = self.spare.bindings(base as usize + links.len());
        // A ground event against `+!g(X, Y)`: unification would only bind the slots.
        if let Some(slots) = plan.open_trigger.as_deref()
            && links.is_empty()
        {
            for (slot, value) in slots.iter().zip(args) {
                bindings[*slot as usize] = Some(value.clone());
            }
            return Some(bindings);
        }
        self.unify_trigger(id, args, links, annots, bindings)
    }

    /// [`Agent::match_trigger`] by unification, `bindings` fresh (out of line: the usual
    /// trigger needs none of it).
    #[inline(never)]
    fn unify_trigger(
        &mut self,
        id: u32,
        args: &[Term],
        links: &[u32],
        annots: Option<&[Term]>,
        mut bindings: Bindings,
    ) -> Option<Bindings> {
        let plan = &self.program.plans[id as usize];
        let base = plan.vars;
        // The event's own variables (a caller's unbound ones) live above the plan's.
        let renamed: Args;
        let args = if links.is_empty() {
            args
        } else {
            renamed = args.iter().map(|a| a.map_vars(&mut |v| Term::Var(base + v))).collect();
            &renamed
        };
        let annots = annots.unwrap_or(&self.knowledge.self_annots);
        let mut trail = self.spare.trail();
        let pairs = plan.trigger.args().iter().zip(args);
        let relevant = pairs.into_iter().all(|(x, y)| unify(x, y, &mut bindings, &mut trail))
            && unify_annots(&plan.trigger_annots, annots, &mut bindings, &mut trail);
        self.spare.trail = trail;
        if relevant {
            return Some(bindings);
        }
        self.spare.keep(bindings);
        None
    }

    /// Whether plan `id`'s context has a solution (bound in `bindings`).
    pub(super) fn context_holds(
        &mut self,
        id: u32,
        bindings: &mut Bindings,
        env: &mut dyn Environment,
    ) -> Result<bool, Fault> {
        let plan = &self.program.plans[id as usize];
        if plan.plain_context {
            // Comparisons bind nothing: no search, no trail.
            let holds = |(literal, compiled): (_, &Option<_>)| {
                self.compared(literal, compiled.as_ref(), bindings, &mut Vec::new())
            };
            return Ok(plan.context.iter().zip(&plan.comparisons).all(holds));
        }
        if let Some(context) = &plan.belief_context {
            let at = solve::Where::Context(id);
            return self.solve_belief_context(context, &plan.context, bindings, at);
        }
        if plan.loop_context {
            let mut trail = self.spare.trail();
            let plan = &self.program.plans[id as usize];
            let at = solve::Where::Context(id);
            let found = self.solve_by_loop(&plan.context, Some(id), bindings, &mut trail, at);
            self.spare.trail = trail;
            return found;
        }
        let context = plan.context.clone();
        self.solve_first(&context, bindings, env, solve::Where::Context(id))
    }

    /// Handles `event`: selects its plan and pushes it (on the intention waiting for the
    /// event, or on a new one), or fails the goal. `next` says that the intention the plan
    /// goes on will be the one this cycle runs a step of (nothing else is runnable, Jason's
    /// selection): then it is not queued, only to be taken off the queue again ([`Handled`]),
    /// and a plan whose whole body is one goal (`+!g(X) <- !h(X).`) runs that step at once,
    /// without being pushed and popped. (When it is not, the cycle first tries to keep the
    /// plan, [`Agent::defer_by_shortcut`].)
    pub(super) fn handle(
        &mut self,
        event: Event,
        next: bool,
        env: &mut dyn Environment,
    ) -> Result<Handled, Fault> {
        let key = (event.op, event.kind, event.atom.signature());
        if let Some((plan_id, bindings)) =
            self.select(key, &event.atom.args, &event.links, event.annots.as_deref(), env)?
        {
            let waiting = event.intention();
            let plan = plan_id as usize;
            let id = match waiting {
                Some(id) => id,
                None => {
                    if self.intentions.len() >= self.quotas.intentions {
                        let (n, limit) = (self.intentions.len() + 1, self.quotas.intentions);
                        let place = format!(" started by `{}`", self.program.plans[plan].source);
                        return Err(self.over("live intentions", n, limit, &place));
                    }
                    self.start_intention()
                }
            };
            self.detail(|me| {
                let event = me.show_event(event.op, event.kind, &event.atom.to_term());
                Trace::PlanSelected { event, plan, intention: id }
            });
            let (links, result, atom) = (event.links, event.result, event.atom);
            // (Nothing made another intention runnable meanwhile: checked all the same.)
            let next = next && self.runnable.is_empty();
            if next && self.program.plans[plan].body.len() == 1 {
                crate::term::discard(atom.args);
                return Ok(match self.run_lone_goal(id, plan_id, bindings, links, result) {
                    Ok(()) => Handled::Stepped,
                    Err(frame) => {
                        self.push_frame(id, frame, false);
                        Handled::Next(id)
                    }
                });
            }
            // A loop's first step rewriting its counter (`-+counter(C + 1)`) runs before the
            // push, which then leaves the intention at its second step, queued.
            let frame = Frame::fresh(plan_id, bindings, links, result);
            if next && self.first_step_rewritten(&frame) {
                self.after_first_step(id, frame, atom);
                return Ok(Handled::Stepped);
            }
            crate::term::discard(atom.args);
            self.push_frame(id, frame, !next);
            return Ok(if next { Handled::Next(id) } else { Handled::Queued });
        }
        if event.kind == TriggerKind::Belief {
            // A belief change with no applicable plan is simply not reacted to; the intention
            // that made it (if any) goes on.
            return match event.intention() {
                Some(id) => self.advance(id, env).map(|()| Handled::Queued),
                None => Ok(Handled::Queued),
            };
        }
        let atom = event.atom.to_term();
        let shown = self.show_event(event.op, event.kind, &atom);
        // As Jason tells them apart (`error(no_relevant)`, `error(no_applicable)`).
        let none = if self.program.relevant(&key).is_empty() { "relevant" } else { "applicable" };
        let (id, reason) = match event.intention() {
            Some(id) => (id, format!("no {none} plan for {shown}")),
            None => (self.start_intention(), format!("no {none} plan for external event {shown}")),
        };
        // Back in the poster's variable space, where failure handling looks for it.
        let goal = atom.map_vars(&mut |v| Term::Var(event.links[v as usize]));
        let (kind, result) = (event.kind, event.result);
        self.fail(id, reason, Some(Failed { kind, goal, result }), env).map(|()| Handled::Queued)
    }

    /// Whether `frame`'s first step, a `-+b` with another step after it, was made in place
    /// ([`super::rewrite`]), as running it would have made it.
    #[inline]
    fn first_step_rewritten(&mut self, frame: &Frame) -> bool {
        let body = &self.program.plans[frame.plan as usize].body;
        let [Step::ReplaceBelief(belief), _, ..] = &body[..] else { return false };
        let Some(template) = &belief.template else { return false };
        self.rewritten_in_place(template)
            && super::rewrite(&mut self.knowledge, template, &frame.env)
    }

    /// Leaves intention `id` at the second step of `frame`, whose first was made
    /// ([`Agent::first_step_rewritten`]), queued: the plan kept, its event in place, when the
    /// goal is all that is left ([`Deferred::after_first_step`](super::deferred::Deferred::after_first_step)), else the frame pushed.
    /// `atom` is the formula of the event the plan was selected for.
    fn after_first_step(&mut self, id: u64, mut frame: Frame, atom: Formula) {
        let plan = &self.program.plans[frame.plan as usize];
        if plan.rewrite_then_goal && frame.links.is_empty() {
            let Frame { plan, env, result, .. } = frame;
            let (op, kind, links, intention) = (
                TriggerOp::Add,
                TriggerKind::Achieve,
                Box::new([]) as Box<[u32]>,
                NonZeroU64::new(id),
            );
            let event =
                Event { op, kind, atom, links, intention, result, annots: None, first_plan: None };
            let event = self.events.keep(event);
            self.keep_plan(id, super::deferred::Deferred::after_first_step(plan, event));
            self.spare.keep(env);
            return;
        }
        crate::term::discard(atom.args);
        frame.pc = 1;
        self.push_frame(id, frame, true);
    }

    /// What pushing a frame for plan `plan_id`, a plan of one step, on intention `id`, the
    /// intention to run next, and running that step would do, done without the push and the
    /// pop when the step is a flat goal ([`flat_goal`]) within the size quota: the goal is
    /// posted as a tail call. Gives back the frame to push if not.
    #[inline(never)]
    fn run_lone_goal(
        &mut self,
        id: u64,
        plan_id: u32,
        bindings: Bindings,
        links: Box<[u32]>,
        result: Option<Term>,
    ) -> Result<(), Frame> {
        let plan = &self.program.plans[plan_id as usize];
        let atom = match &plan.body[..] {
            [Step::Achieve(goal)] => flat_goal(goal, &bindings),
            _ => None,
        };
        let Some(atom) = atom.filter(|atom| self.within_flat_quota(atom)) else {
            return Err(Frame::fresh(plan_id, bindings, links, result));
        };
        let intention = self.intentions.get_mut(&id).expect("live");
        // The push would have checked the stack's depth with the frame on it.
        let depth = intention.frames.len() + 1;
        let result = passed_back(plan, result, &links, &bindings, intention.frames.last_mut());
        intention.state = State::AwaitingPlan;
        self.check_depth(id, depth, plan_id);
        self.spare.keep(bindings);
        let event = Event {
            op: TriggerOp::Add,
            kind: TriggerKind::Achieve,
            atom,
            links,
            intention: NonZeroU64::new(id),
            result,
            annots: None,
            first_plan: self.program.plans[plan_id as usize].goal_first,
        };
        self.announce_goal(event.kind, &event.atom);
        self.events.push_back(event);
        Ok(())
    }

    /// Handles the event at the front of the queue as [`Agent::handle`] would, when its plan
    /// is the first applicable one, that plan has a [`Shortcut`](crate::shortcut), and the
    /// cycle is one where `handle` would run the plan's lone goal at once
    /// ([`Agent::run_lone_goal`]): the event itself becomes the goal's, at the back of the
    /// queue. Returns whether it did; when not, nothing has changed. The caller checks what
    /// `handle` would have been given: the intention will run next, nothing is traced in
    /// detail and nobody waits for an event.
    pub(super) fn handle_by_shortcut(&mut self) -> bool {
        let Some(event) = self.events.front_mut() else { return false };
        let Some(id) = event.intention() else { return false };
        let Some(plan_id) = shortcut_for(&self.program, event) else { return false };
        let intention = self.intentions.get_mut(&id).expect("the poster is live");
        // The push would have checked the stack's depth with the frame on it.
        let depth = intention.frames.len() + 1;
        let has_caller = !intention.frames.is_empty();
        // What `passed_back` gives: the trigger as it stands is the event's own formula.
        let trigger = (event.result.is_none() && has_caller).then(|| event.atom.to_term());
        let goal = self.program.plans[plan_id as usize].kept_goal.as_ref().expect("a shortcut's");
        if !goal.rewrite(&mut event.atom) {
            return false;
        }
        if trigger.is_some() {
            event.result = trigger;
        }
        (event.op, event.kind, event.annots) = (TriggerOp::Add, TriggerKind::Achieve, None);
        event.first_plan = self.program.plans[plan_id as usize].goal_first;
        intention.state = State::AwaitingPlan;
        self.events.rotate_front_to_back();
        self.check_depth(id, depth, plan_id);
        true
    }

    /// Posts `!g` or `?g` for intention `id` and suspends it until the event is handled.
    ///
    /// A `!g` that is the last step of its plan is a tail call: the finished plan is popped
    /// first, so a recursive loop runs in constant memory. What it would have passed back to
    /// its caller travels with the event instead. (When the goal shares an unbound variable
    /// with the plan's trigger, the plan has to wait for its result, and stays.)
    pub(super) fn post_subgoal(
        &mut self,
        id: u64,
        kind: TriggerKind,
        atom: Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let ground = self.check_size(&atom, id)?;
        if atom.signature().is_none() {
            let shown = atom.show(&self.knowledge.symbols);
            return self.fail(id, format!("`{shown}` is not a goal"), None, env);
        }
        let (atom, links) = if ground { (atom, Vec::new()) } else { compact(&atom) };
        let (atom, annots) = self.knowledge.goal_annots(atom);
        let atom = Formula::of(atom).expect("an atomic formula, checked above");
        self.post_event(id, kind, atom, links.into(), annots);
        Ok(())
    }

    /// [`Agent::post_subgoal`] for the usual goal, a formula of constants
    /// ([`flat_goal`]): nothing to compact, no annotations, and its size known at a glance.
    pub(super) fn post_flat(
        &mut self,
        id: u64,
        atom: Formula,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if !self.within_flat_quota(&atom) {
            return self.post_subgoal(id, TriggerKind::Achieve, atom.to_term(), env);
        }
        self.post_event(id, TriggerKind::Achieve, atom, Box::new([]), None);
        Ok(())
    }

    /// Whether a flat goal is within the size quota (it is, unless the quota is tiny).
    #[inline]
    fn within_flat_quota(&self, atom: &Formula) -> bool {
        self.flat_fits(atom.args.len())
    }

    /// Whether a formula of `arity` constants (1 + `arity` nodes, one level more when it has
    /// arguments) is within the size quota.
    #[inline]
    pub(super) fn flat_fits(&self, arity: usize) -> bool {
        let depth = if arity == 0 { 1 } else { 2 };
        arity < self.quotas.term_nodes && depth <= self.quotas.term_depth
    }

    /// Whether a change to a belief of signature `sig` would go unseen: no plan reacts to it,
    /// no intention waits for one, and the trace is not detailed.
    #[inline]
    pub(super) fn unheard(&self, sig: crate::belief_base::Signature) -> bool {
        !self.detailed && self.waiters.is_empty() && !self.program.reacts_to_belief(sig)
    }

    /// Queues intention `id`'s event for `atom` and suspends the intention (popping its plan
    /// first for a tail call; see [`Agent::post_subgoal`]).
    pub(super) fn post_event(
        &mut self,
        id: u64,
        kind: TriggerKind,
        atom: Formula,
        links: Box<[u32]>,
        annots: Option<Annots>,
    ) {
        let intention = self.intentions.get_mut(&id).expect("live");
        let frames = &mut intention.frames;
        let bottom = frames.len() == 1;
        let top = frames.last().expect("a posting intention has a plan");
        let plan = &self.program.plans[top.plan as usize];
        let tail = kind == TriggerKind::Achieve && top.pc + 1 == plan.body.len();
        let shared = || shares_unbound(&links, &plan.trigger, &top.env);
        let mut result = None;
        if tail && (bottom || top.result.is_some() || !shared()) {
            // Taken apart, so that what a plan without loops does not hold costs nothing to
            // drop.
            let Frame { env: done, links, result: passed, loops, .. } =
                frames.pop().expect("checked");
            if let Some(loops) = loops {
                drop(loops);
            }
            result = passed_back(plan, passed, &links, &done, frames.last_mut());
            self.spare.keep(done);
        }
        intention.state = State::AwaitingPlan;
        self.announce_goal(kind, &atom);
        let intention = NonZeroU64::new(id);
        let op = TriggerOp::Add;
        self.events.push_back(Event {
            op,
            kind,
            atom,
            links,
            intention,
            result,
            annots,
            first_plan: None,
        });
    }

    /// Whether [`Agent::announce_goal`] has anything to do: a detailed trace, or an
    /// intention waiting for an event.
    #[inline(always)]
    pub(super) fn announces(&self) -> bool {
        self.detailed || !self.waiters.is_empty()
    }

    /// Traces a goal an intention posts, and shows it to the intentions waiting for one
    /// (`.wait`), before it is queued.
    #[inline(always)]
    pub(super) fn announce_goal(&mut self, kind: TriggerKind, atom: &Formula) {
        let op = TriggerOp::Add;
        self.detail(|me| Trace::Event(me.show_event(op, kind, &atom.to_term())));
        if !self.waiters.is_empty() {
            self.notify_waiters(op, kind, &atom.to_term());
        }
    }
}

/// The plan [`Agent::select`] would find for `event` in `program`, when the candidates'
/// shortcuts decide it: every candidate before it has a shortcut that says it does not apply,
/// and it has one that says it does. `None` in every other case, which the general path
/// decides. (A function of the program alone, so that a caller can hold the event it reads
/// as it changes it. The plan, not its goal too: a formula handed back from here, built and
/// then moved, made count 1.5 times slower on the wall clock for 10 fewer instructions.)
#[inline]
pub(super) fn shortcut_for(program: &Program, event: &Event) -> Option<u32> {
    // The first plan relevant to the event, as the goal that posted it knew: no need to
    // look them up.
    if let Some(plan_id) = event.first_plan()
        && event.links.is_empty()
        && let Some(shortcut) = &program.plans[plan_id as usize].shortcut
        && shortcut.applies(&event.atom.args) == Some(true)
    {
        return Some(plan_id);
    }
    let (args, mut candidates) = ground_candidates(program, event)?;
    loop {
        let plan_id = candidates.next(program)?;
        let shortcut = program.plans[plan_id as usize].shortcut.as_ref()?;
        if shortcut.applies(args)? {
            return Some(plan_id);
        }
    }
}

/// A ground event's arguments and its candidate plans in `program`, in the order
/// [`Agent::select`] tries them, for a fast path to decide by its plans' compiled forms;
/// `None` for an event with links, whose arguments may hold variables.
#[inline(always)]
pub(super) fn ground_candidates<'e>(
    program: &Program,
    event: &'e Event,
) -> Option<(&'e [Term], crate::program::Candidates)> {
    if !event.links.is_empty() {
        return None;
    }
    let args = &event.atom.args[..];
    let key = (event.op, event.kind, event.atom.signature());
    let first = args.first().filter(|a| !matches!(a, Term::Var(_)));
    Some((args, program.candidates(&key, first)))
}

/// What a plan replaced by a tail call (its `result`, `links` and `env`) passes back to its
/// caller, if it has one: its own caller's result if it got one, else its trigger as it
/// stands.
fn passed_back(
    plan: &Plan,
    result: Option<Term>,
    links: &[u32],
    env: &Bindings,
    caller: Option<&mut Frame>,
) -> Option<Term> {
    match (result, caller) {
        (Some(result), _) => Some(result),
        (None, Some(caller)) => Some(export(&plan.trigger, plan.vars, links, env, caller)),
        (None, None) => None,
    }
}

/// A goal of constants, variables bound to constants and integer arithmetic over those
/// (`!count(I + 1)`, `!g_1`), instantiated in `env` as a formula held by value (by its
/// template when it has one); `None` for anything else.
#[inline]
pub(super) fn flat_goal(goal: &Compiled, env: &Bindings) -> Option<Formula> {
    if let Some(template) = &goal.template {
        return Some(Formula { functor: template.functor(), args: template.args(env)? });
    }
    match &goal.term {
        Term::Atom(functor) => Some(Formula { functor: *functor, args: Args::new() }),
        Term::Struct(s) if !crate::symbol::op::is_arithmetic(s.functor) => {
            let args = instantiate_flat_args(s, env)?.unwrap_or_else(|| s.args.clone());
            Some(Formula { functor: s.functor, args })
        }
        _ => None,
    }
}

/// Whether `term`, with `env`'s bindings, still has an unbound variable among `vars`.
pub(super) fn shares_unbound(vars: &[u32], term: &Term, env: &Bindings) -> bool {
    if vars.is_empty() {
        return false;
    }
    match crate::unify::deref(term, env) {
        Term::Var(v) => vars.contains(v),
        other => other.children().any(|child| shares_unbound(vars, child, env)),
    }
}

/// `term` with its variables renumbered `0..n` in order of appearance, and for each new number
/// the old one: events carry only the variables they use, whatever the poster's size.
pub(super) fn compact(term: &Term) -> (Term, Vec<u32>) {
    if term.is_ground() {
        return (term.clone(), Vec::new());
    }
    let mut links: Vec<u32> = Vec::new();
    let atom = term.map_vars(&mut |v| {
        let i = links.iter().position(|l| *l == v).unwrap_or_else(|| {
            links.push(v);
            links.len() - 1
        });
        Term::Var(i as u32)
    });
    (atom, links)
}
