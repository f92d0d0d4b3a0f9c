//! The first step of a counter loop (`crate::counter`) made straight from its event, when the
//! cycle would handle the event and make that step at once: what `handle` leaves after
//! selecting the plan, making its `-+` in place and keeping it on its intention
//! ([`Agent::after_first_step`]), without the bindings and the frame it goes through.

use super::deferred::Deferred;
use super::{Agent, Event};
use crate::counter::CounterStep;

impl Agent {
    /// Handles the event at the front of the queue as [`Agent::handle`] would, when the plan
    /// it selects is a counter loop's and every plan before it is decided by comparing
    /// constants and integers. Returns whether it did; when not, nothing has changed (the
    /// beliefs tried are not counted twice). The caller checks what `handle` would have been
    /// given: the intention will run next, nothing is traced in detail and nobody waits.
    pub(super) fn handle_by_counter(&mut self) -> bool {
        let tried = self.matches.get();
        let handled = self.counter_step();
        if !handled {
            self.matches.set(tried);
        }
        handled
    }

    /// [`Agent::handle_by_counter`], the count of beliefs tried left to the caller to restore.
    fn counter_step(&mut self) -> bool {
        let Some(event) = self.events.front() else { return false };
        let Some(id) = event.intention() else { return false };
        let Some(plan_id) = self.counter_for(event) else { return false };
        let step = self.program.plans[plan_id as usize].counter.as_ref().expect("selected");
        if !self.rewritten_in_place(&step.rewrite) {
            return false;
        }
        // Alone in its group, the belief rewritten is the one the context held for.
        let write = |args: &mut [crate::Term]| step.rewrite(&event.atom.args, args);
        if !self.knowledge.rewrite_lone_unheard(step.rewrite.signature(), write) {
            return false;
        }
        let event = self.events.take_front().expect("checked");
        self.keep_plan(id, Deferred::after_first_step(plan_id, event));
        true
    }

    /// The plan [`Agent::select`] would find for `event` when it is a counter loop's: every
    /// candidate before it decided by its counter step or its shortcut (`crate::shortcut`)
    /// not to apply. `None` in every other case, which the general path decides.
    fn counter_for(&self, event: &Event) -> Option<u32> {
        // The first plan relevant to the event, as the goal that posted it knew: no need to
        // look them up. (When it does not hold, the beliefs it tried are not counted twice.)
        if let Some(plan_id) = event.first_plan()
            && event.links.is_empty()
            && let Some(step) = &self.program.plans[plan_id as usize].counter
        {
            let (args, tried) = (&event.atom.args[..], self.matches.get());
            if step.trigger.matches(args) == Some(true)
                && self.counter_holds(step, args) == Some(true)
            {
                return Some(plan_id);
            }
            self.matches.set(tried);
        }
        let (args, mut candidates) = super::events::ground_candidates(&self.program, event)?;
        loop {
            let plan_id = candidates.next(&self.program)?;
            let plan = &self.program.plans[plan_id as usize];
            match (&plan.counter, &plan.shortcut) {
                (Some(step), _) => {
                    if step.trigger.matches(args)? && self.counter_holds(step, args)? {
                        return Some(plan_id);
                    }
                }
                (None, Some(shortcut)) if !shortcut.applies(args)? => {}
                _ => return None,
            }
        }
    }

    /// Whether `step`'s context holds for an event with arguments `event`, each candidate
    /// belief counted as the solver counts it. `None` when the solver must decide, or would
    /// stop at the quota of beliefs tried.
    fn counter_holds(&self, step: &CounterStep, event: &[crate::Term]) -> Option<bool> {
        let (sig, first) = step.candidates();
        for belief in self.knowledge.beliefs.candidates_for(sig, first) {
            let tried = self.matches.get() + 1;
            if tried > self.quotas.matches_per_cycle {
                return None;
            }
            self.matches.set(tried);
            if step.holds(event, belief.term.args())? {
                return Some(true);
            }
        }
        Some(false)
    }
}
