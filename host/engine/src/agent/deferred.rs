//! A plan with a shortcut (`crate::shortcut`) selected for an intention that waits its turn
//! to run (ten intentions looping, each a `+!cnt(I, K) : K < N <- !cnt(I, K + 1)`): its one
//! step posts a goal that depends on nothing but the event, so the goal is built when the plan
//! is selected and kept on the intention, in place of the plan's frame, until the intention's
//! turn comes and the goal is posted. No bindings, no frame pushed and popped.
//!
//! Whoever looks at an intention's plans sees the kept plan as the frame it stands for:
//! [`Agent::intentions`] shows it, `.intend`/`.desire` find its goal, and `.drop_intention`,
//! `.succeed_goal` and `.fail_goal` first turn every kept plan into its frame
//! ([`Agent::settle_deferred`]). Nothing else reads a waiting intention's plans.

use std::num::NonZeroU64;

use profeta_syntax::{TriggerKind, TriggerOp};

use super::{Agent, Event, Frame, Handled, State};
use crate::program::Program;
use crate::symbol::Sym;
use crate::term::{Args, Formula, Term};

/// A plan selected and not yet run, kept on its intention in place of its frame.
#[derive(Debug, Clone)]
pub(super) struct Deferred {
    pub plan: u32,
    /// The event's functor and arguments: the plan's trigger as it stands.
    functor: Sym,
    args: Args,
    /// The goal its step posts.
    goal: Formula,
    /// What the event carried back for a tail call (the frame's `result`).
    result: Option<Term>,
}

impl Deferred {
    /// The plan's trigger as its bindings make it.
    pub fn trigger(&self) -> Term {
        Term::compound(self.functor, self.args.clone())
    }

    /// The frame it stands for, the trigger's variables bound to the event's arguments.
    fn into_frame(self, program: &Program, spare: &mut super::Spare) -> Frame {
        let plan = &program.plans[self.plan as usize];
        let mut bindings = spare.bindings(plan.vars as usize);
        let shortcut = plan.shortcut.as_ref().expect("kept only for a plan with a shortcut");
        shortcut.bind(&self.args, &mut bindings);
        Frame::fresh(self.plan, bindings, Box::new([]), self.result)
    }
}

impl Agent {
    /// Handles `event` by keeping its plan's goal on the intention waiting for it, when the
    /// plan has a shortcut and the intention is not the one to run next (then it waits its
    /// turn, queued, as it would with the frame pushed). Gives `event` back when not.
    // The event moves in and, when not kept, back out by value: taken apart from a `&mut`
    // instead, it cost concurrent 46 instructions a plan execution (854 against 808).
    #[allow(clippy::result_large_err)]
    pub(super) fn defer_by_shortcut(&mut self, event: Event) -> Result<Handled, Event> {
        let plain = self.program.has_shortcuts && self.selection.is_none() && !self.detailed;
        let Some(id) = event.intention().filter(|_| plain) else { return Err(event) };
        let Some(plan) = self.shortcut_for(&event) else { return Err(event) };
        let Some(goal) = self.shortcut_goal(plan, &event.atom.args) else { return Err(event) };
        let intention = self.intentions.get_mut(&id).expect("the poster is live");
        // The push would have checked the stack's depth with the frame on it.
        let depth = intention.frames.len() + 1;
        let Event { atom, result, .. } = event;
        let (functor, args) = (atom.functor, atom.args);
        intention.deferred = Some(Deferred { plan, functor, args, goal, result });
        intention.state = State::Runnable;
        self.runnable.push_back(id);
        self.check_depth(id, depth, plan);
        Ok(Handled::Queued)
    }

    /// Runs intention `id`'s kept plan: its goal posted as the step would post it, a tail
    /// call (the plan is done with it).
    pub(super) fn run_deferred(&mut self, id: u64) {
        let intention = self.intentions.get_mut(&id).expect("live intention");
        let Deferred { functor, args, goal, result, .. } =
            intention.deferred.take().expect("a kept plan");
        // What `passed_back` gives: the trigger as it stands, to a caller below.
        let result = match result {
            Some(result) => Some(result),
            None if !intention.frames.is_empty() => Some(Term::compound(functor, args)),
            None => {
                crate::term::discard(args);
                None
            }
        };
        intention.state = State::AwaitingPlan;
        self.announce_goal(TriggerKind::Achieve, &goal);
        let (op, kind, links) = (TriggerOp::Add, TriggerKind::Achieve, Box::new([]) as Box<[u32]>);
        let intention = NonZeroU64::new(id);
        self.events.push_back(Event {
            op,
            kind,
            atom: goal,
            links,
            intention,
            result,
            annots: None,
        });
    }

    /// Turns every kept plan into the frame it stands for, before something reads or changes
    /// the intentions' stacks.
    pub(super) fn settle_deferred(&mut self) {
        let (program, spare) = (&self.program, &mut self.spare);
        for intention in self.intentions.values_mut() {
            if let Some(deferred) = intention.deferred.take() {
                intention.frames.push(deferred.into_frame(program, spare));
            }
        }
    }
}
