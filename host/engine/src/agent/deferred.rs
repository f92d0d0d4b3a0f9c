//! A plan whose only step left posts a goal that depends on nothing but the event: the plan
//! is kept on the intention, in place of its frame, with the event it was selected for left
//! in its slot of the queue (`queue.rs`); when the intention's turn comes the goal is written
//! over that event ([`Plan::kept_goal`](crate::program::Plan)), which is queued again. No
//! bindings kept, no frame pushed and popped, no event copied. Two plans are kept so:
//!
//! - a plan with a shortcut (`crate::shortcut`) selected for an intention that waits its
//!   turn (ten intentions looping, each a `+!cnt(I, K) : K < N <- !cnt(I, K + 1)`), before
//!   its one step;
//! - a loop whose first step rewrote its counter before its frame was pushed, and whose
//!   second and last posts a goal over its trigger's variables (`+!churn : counter(C) &
//!   C < N <- -+counter(C + 1); !churn`), after that first step.
//!
//! Whoever looks at an intention's plans sees the kept plan as the frame it stands for:
//! [`Agent::intentions`] shows it, `.intend`/`.desire` find its goal, and `.drop_intention`,
//! `.succeed_goal` and `.fail_goal` first turn every kept plan into its frame
//! ([`Agent::settle_deferred`]), its trigger's variables bound (no later step reads any
//! other). Nothing else reads a waiting intention's plans.

use profeta_syntax::{TriggerKind, TriggerOp};

use super::queue::{Events, Place};
use super::{Agent, Environment, Fault, Frame, State};
use crate::program::Program;
use crate::term::Term;

/// A plan selected and not yet run, kept on its intention in place of its frame.
#[derive(Debug)]
pub(super) struct Deferred {
    pub plan: u32,
    /// The step the plan is at: its goal's.
    pub pc: usize,
    /// The event the plan was selected for, kept in its slot of the queue (`queue.rs`):
    /// its formula is the plan's trigger as it stands, turned into the goal when the step
    /// runs ([`Goal::rewrite`](crate::shortcut::Goal)), and it carries what flows back for a
    /// tail call (the frame's `result`).
    event: Place,
}

impl Deferred {
    /// The plan's trigger as its bindings make it.
    pub fn trigger(&self, events: &Events) -> Term {
        events.at(&self.event).atom.to_term()
    }

    /// A plan of [`Plan::rewrite_then_goal`](crate::program::Plan) whose first step was made,
    /// selected for the event kept at `event`.
    pub fn after_first_step(plan: u32, event: Place) -> Self {
        Deferred { plan, pc: 1, event }
    }

    /// The frame it stands for, the trigger's variables bound to the event's arguments; the
    /// event's slot is freed.
    fn into_frame(self, program: &Program, spare: &mut super::Spare, events: &mut Events) -> Frame {
        let plan = &program.plans[self.plan as usize];
        let event = events.release(self.event);
        let mut bindings = spare.bindings(plan.vars as usize);
        match (&plan.shortcut, &plan.open_trigger) {
            (Some(shortcut), _) => shortcut.bind(&event.atom.args, &mut bindings),
            (None, Some(slots)) => {
                for (slot, arg) in slots.iter().zip(&event.atom.args) {
                    bindings[*slot as usize] = Some(arg.clone());
                }
            }
            (None, None) => unreachable!("kept only for a plan whose trigger binds by position"),
        }
        let mut frame = Frame::fresh(self.plan, bindings, Box::new([]), event.result);
        frame.pc = self.pc;
        frame
    }
}

/// Puts `kept` in an intention's `slot`, empty but for a bug (an intention's kept plan is run
/// or settled before the intention waits for another event), without the call to the drop
/// glue an assignment makes (14 instructions a kept plan).
#[inline(always)]
pub(super) fn keep(slot: &mut Option<Deferred>, kept: Deferred) {
    match slot {
        None => *slot = Some(kept),
        Some(old) => *old = kept,
    }
}

impl Agent {
    /// Handles the event at the front of the queue by keeping its plan on the intention
    /// waiting for it, when the plan has a shortcut and the intention is not the one to run
    /// next (the caller checks that: then it waits its turn, queued, as it would with the
    /// frame pushed). The event stays in its slot. Returns whether it did; when not, nothing
    /// has changed.
    pub(super) fn defer_by_shortcut(&mut self) -> bool {
        if !self.program.has_shortcuts || self.selection.is_some() || self.detailed {
            return false;
        }
        let Some(event) = self.events.front() else { return false };
        let Some(id) = event.intention() else { return false };
        let Some(plan) = super::events::shortcut_for(&self.program, event) else { return false };
        let event = self.events.take_front().expect("checked");
        self.keep_plan(id, Deferred { plan, pc: 0, event });
        true
    }

    /// Keeps `kept` on intention `id` in place of its frame, the intention queued to run.
    #[inline(always)]
    pub(super) fn keep_plan(&mut self, id: u64, kept: Deferred) {
        let plan = kept.plan;
        let intention = self.intentions.get_mut(&id).expect("the poster is live");
        // The push would have checked the stack's depth with the frame on it.
        let depth = intention.frames.len() + 1;
        keep(&mut intention.deferred, kept);
        intention.state = State::Runnable;
        self.runnable.push_back(id);
        self.check_depth(id, depth, plan);
    }

    /// Runs intention `id`'s kept plan, the intention at position `at`: its goal posted as
    /// the step would post it, a tail call (the plan is done with it). The goal is written
    /// over the kept event, which is queued again.
    pub(super) fn run_deferred(
        &mut self,
        id: u64,
        at: usize,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let intention = self.intentions.at_mut(at);
        let Deferred { plan, pc, event: place } = intention.deferred.take().expect("a kept plan");
        let has_caller = !intention.frames.is_empty();
        let goal = self.program.plans[plan as usize].kept_goal.as_ref().expect("a kept goal");
        let event = self.events.at_mut(&place);
        // What `passed_back` gives: the trigger as it stands, to a caller below.
        let trigger = (event.result.is_none() && has_caller).then(|| event.atom.to_term());
        if !goal.rewrite(&mut event.atom) {
            return self.run_as_frame(id, Deferred { plan, pc, event: place }, env);
        }
        if trigger.is_some() {
            event.result = trigger;
        }
        (event.op, event.kind, event.annots) = (TriggerOp::Add, TriggerKind::Achieve, None);
        event.first_plan = self.program.plans[plan as usize].goal_first;
        intention.state = State::AwaitingPlan;
        if self.announces() {
            // (A copy: announcing reads the agent, which holds the event.)
            let atom = self.events.at(&place).atom.clone();
            self.announce_goal(TriggerKind::Achieve, &atom);
        }
        self.events.requeue(place);
        Ok(())
    }

    /// Runs `kept`, intention `id`'s kept plan whose goal is not a formula of constants
    /// (`!g(X)` for an event `g(f(a))`), as its frame: pushed, its step run by the general
    /// path.
    #[cold]
    fn run_as_frame(
        &mut self,
        id: u64,
        kept: Deferred,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let frame = kept.into_frame(&self.program, &mut self.spare, &mut self.events);
        self.intentions.get_mut(&id).expect("live intention").frames.push(frame);
        self.execute(id, env)
    }

    /// Leaves a kept goal (`Plan::kept_goal`) only to plans whose goal, a formula of
    /// constants, is within the size quota, and with it their shortcuts and counter steps:
    /// the others run by the general path, which reports the breach. (Checked once, so that
    /// no kept plan needs to check it.)
    pub(super) fn keep_only_goals_that_fit(&mut self) {
        let fits: Vec<bool> = (self.program.plans.iter())
            .map(|plan| plan.kept_goal.as_ref().is_none_or(|g| self.flat_fits(g.arity())))
            .collect();
        self.program.forget_kept_goals(|id| !fits[id]);
    }

    /// Turns every kept plan into the frame it stands for, before something reads or changes
    /// the intentions' stacks.
    pub(super) fn settle_deferred(&mut self) {
        let (program, spare, events) = (&self.program, &mut self.spare, &mut self.events);
        for intention in self.intentions.values_mut() {
            if let Some(deferred) = intention.deferred.take() {
                intention.frames.push(deferred.into_frame(program, spare, events));
            }
        }
    }
}
