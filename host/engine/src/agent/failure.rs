//! Failure handling as Jason 2.5+ does it: unwinding an intention to the nearest goal with a
//! relevant failure plan, the `-!g` event's error annotations, and the warning when nothing
//! handles a failure.

use profeta_syntax::{TriggerKind, TriggerOp};

use super::events::compact;
use super::{Agent, Environment, Failed, Fault, Frame, Trace, export};
use crate::belief_base::signature;
use crate::knowledge::source_annot;
use crate::symbol::op;
use crate::term::Term;
use crate::unify::instantiate;

impl Agent {
    /// Handles a failure in intention `id`; `pending` is a goal just posted that found no
    /// applicable plan. Unwinds to the nearest goal that has a failure plan (`-!g`, or `-?g`
    /// for a test goal); its first applicable one runs in the goal's place, and when it ends
    /// the caller goes on after `!g`. As in Jason, the intention is dropped with a warning if
    /// no goal has a failure plan, if none of the nearest one's applies, or if a failure plan
    /// itself fails.
    pub(super) fn fail(
        &mut self,
        id: u64,
        reason: String,
        pending: Option<Failed>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mut failed = pending;
        let mut reason = reason;
        // Jason's warning names the last goal it looked at for a failure plan, and says
        // differently why the intention could not go on.
        let mut looked_at = failed.as_ref().map(|f| (f.kind, f.goal.clone()));
        let mut jason = None;
        loop {
            if let Some(f) = failed.take() {
                let sig = signature(&f.goal).expect("goals are atomic");
                let key = (TriggerOp::Del, f.kind, sig);
                // As Jason: the nearest goal with a *relevant* failure plan handles the
                // failure; if none of its failure plans applies, the intention is dropped.
                let relevant = !self.program.relevant(&key).is_empty();
                let (atom, links) = compact(&f.goal);
                let annots = self.failure_annots(&reason);
                if relevant
                    && let Some((plan, bindings)) =
                        self.select(key, atom.args(), &links, Some(&annots), env)?
                {
                    let frame = super::Frame::fresh(plan, bindings, links.into(), f.result);
                    let shown = self.show_event(TriggerOp::Add, f.kind, &f.goal);
                    self.trace.push(Trace::GoalFailed { goal: shown, reason: reason.clone() });
                    let event = self.show_event(TriggerOp::Del, f.kind, &f.goal);
                    self.trace.push(Trace::Event(event.clone()));
                    let plan = frame.plan as usize;
                    self.trace.push(Trace::PlanSelected { event, plan, intention: id });
                    self.push_frame(id, frame, true);
                    return Ok(());
                }
                if relevant {
                    let shown = self.show_event(TriggerOp::Del, f.kind, &f.goal);
                    reason = format!("{reason}; no failure plan for {shown} applies");
                    self.trace.push(Trace::Event(shown));
                    break;
                }
            }
            let intention = self.intentions.get_mut(&id).expect("live intention");
            let Some(frame) = intention.frames.pop() else {
                if let Some((kind, goal)) = looked_at.take() {
                    let annots = Term::List(self.failure_annots(&reason).into());
                    let trigger = self.show_event(TriggerOp::Add, kind, &goal);
                    let annots = annots.show(&self.knowledge.symbols).to_string();
                    jason = Some(format!("No failure event was generated for {trigger}{annots}"));
                }
                break;
            };
            let plan = &self.program.plans[frame.plan as usize];
            if plan.op == TriggerOp::Del && plan.kind != TriggerKind::Belief {
                // A failure plan failed: as in Jason, nothing handles that.
                reason = format!("{reason}, inside the failure plan `{}`", plan.source);
                jason = Some(format!("Could not finish intention {id}"));
                break;
            }
            if plan.op == TriggerOp::Add && plan.kind != TriggerKind::Belief {
                let mut scratch = Frame {
                    plan: 0,
                    pc: 0,
                    env: Vec::new(),
                    links: Box::new([]),
                    result: None,
                    loops: None,
                };
                let caller = intention.frames.last_mut().unwrap_or(&mut scratch);
                let goal = export(&plan.trigger, plan.vars, &frame.links, &frame.env, caller);
                looked_at = Some((plan.kind, instantiate(&goal, &caller.env)));
                failed = Some(Failed { kind: plan.kind, goal, result: frame.result });
            }
        }
        self.intentions.remove(&id);
        self.forget_pending(id);
        let ours = format!("intention {id} dropped: {reason}");
        let message = match jason {
            Some(jason) => format!("{jason} ({ours})"),
            None => ours,
        };
        self.trace.push(Trace::Warning(message.clone()));
        self.trace.push(Trace::IntentionDropped { intention: id, reason });
        Ok(())
    }

    /// Forgets what intention `id` was waiting for, now that it is dropped or its plans are
    /// cut back from outside (`.drop_intention`, `.fail_goal`, `.succeed_goal`): its turn to
    /// run, its durative actions, and the events of goals it posted (nothing is left to take
    /// their plans). A belief change it made is still reacted to, on an intention of its own.
    pub(super) fn forget_pending(&mut self, id: u64) {
        self.runnable.retain(|i| *i != id);
        self.pending_actions.retain(|_, (i, _)| *i != id);
        self.events.retain_mut(|event| {
            if event.intention() != Some(id) {
                return true;
            }
            event.intention = None;
            event.kind == TriggerKind::Belief
        });
    }

    /// The annotations of a `-!g` event, as Jason 2.5 gives them: `error(kind)` (what
    /// failed), `error_msg(text)` and `source(self)`.
    pub(super) fn failure_annots(&mut self, reason: &str) -> Vec<Term> {
        let kind = match reason {
            r if r.starts_with("action ") => "action_failed",
            r if r.starts_with('.') => "ia_failed",
            r if r.starts_with("no relevant plan") => "no_relevant",
            r if r.starts_with("no applicable plan") => "no_applicable",
            r if r.starts_with("test goal") => "test_goal_failed",
            "timeout in .wait" => "wait_timeout",
            r if r.contains("does not hold") => "constraint_failed",
            _ => "unknown",
        };
        let kind = Term::Atom(self.knowledge.symbols.intern(kind));
        vec![
            Term::structure(op::ERROR, vec![kind]),
            Term::structure(op::ERROR_MSG, vec![Term::string(reason)]),
            source_annot(op::SELF),
        ]
    }
}
