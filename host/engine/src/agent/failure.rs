//! Failure handling as Jason 2.5+ does it: unwinding an intention to the nearest goal with a
//! relevant failure plan, the `-!g` event's error annotations, and the warning when nothing
//! handles a failure.

use profeta_syntax::{TriggerKind, TriggerOp};

use super::intention::Intention;
use super::trace::show_event;
use super::{Agent, Environment, Event, Fault, Trace};
use crate::belief_base::signature;
use crate::knowledge::source_annot;
use crate::program::Program;
use crate::symbol::op;
use crate::term::Term;
use crate::unify::instantiate_at;

/// A goal that failed: what to look for a failure plan for. Its variables are its
/// intention's cells.
pub(super) struct Failed {
    pub kind: TriggerKind,
    pub goal: Term,
}

impl Agent {
    /// Handles a failure in intention `it`; `pending` is a goal just posted that found no
    /// applicable plan. Unwinds to the nearest goal that has a failure plan (`-!g`, or `-?g`
    /// for a test goal); its first applicable one runs in the goal's place, and when it ends
    /// the caller goes on after `!g`. As in Jason, the intention is dropped with a warning if
    /// no goal has a failure plan, if none of the nearest one's applies, or if a failure plan
    /// itself fails.
    pub(super) fn fail(
        &mut self,
        p: &Program,
        it: &mut Intention,
        reason: String,
        pending: Option<Failed>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        // A walk that gave up at the work limit answers `false`: not a failure to handle.
        if self.work.spent() {
            let plan = it.frames.last().map(|f| f.plan);
            let place = plan.map(|f| format!(" in `{}`", Agent::source(p, f)));
            return Err(self.work_fault(&place.unwrap_or_default()));
        }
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
                if p.has_relevant(&key) {
                    if self.recover(p, it, &f, &reason, env)? {
                        return Ok(());
                    }
                    let shown = self.show_goal(TriggerOp::Del, f.kind, &f.goal);
                    reason = format!("{reason}; no failure plan for {shown} applies");
                    self.record(Trace::Event(shown));
                    break;
                }
            }
            if it.frames.is_empty() {
                if let Some((kind, goal)) = looked_at.take() {
                    let annots = Term::list(self.failure_annots(&reason));
                    let trigger = self.show_goal(TriggerOp::Add, kind, &goal);
                    let annots = self.show(&annots);
                    jason = Some(format!("No failure event was generated for {trigger}{annots}"));
                }
                break;
            }
            let frame = self.pop_frame(p, it);
            let plan = &p.plans[frame.plan as usize];
            let len = it.stack.cells.len() as u32;
            if plan.op == TriggerOp::Del && plan.kind != TriggerKind::Belief {
                // A failure plan failed: as in Jason, nothing handles that.
                reason = format!("{reason}, inside the failure plan `{}`", plan.source);
                jason = Some(format!("Could not finish intention {}", it.id));
                break;
            }
            if plan.op == TriggerOp::Add && plan.kind != TriggerKind::Belief {
                let goal =
                    instantiate_at(&plan.trigger, frame.base, &it.stack.cells, &mut self.work);
                let mut held = [goal];
                it.release_with(frame.base, len, &mut held);
                let [goal] = held;
                looked_at = Some((plan.kind, goal.clone()));
                failed = Some(Failed { kind: plan.kind, goal });
            } else {
                it.release(frame.base, len);
            }
        }
        let id = it.id;
        it.ended = true;
        self.forget_pending(id);
        let ours = format!("intention {id} dropped: {reason}");
        let message = match jason {
            Some(jason) => format!("{jason} ({ours})"),
            None => ours,
        };
        self.record(Trace::Warning(message));
        self.record(Trace::IntentionDropped { intention: id, reason });
        Ok(())
    }

    /// Runs the first applicable failure plan for `failed` on `it`, if there is one: true if
    /// it was pushed.
    fn recover(
        &mut self,
        p: &Program,
        it: &mut Intention,
        failed: &Failed,
        reason: &str,
        env: &mut dyn Environment,
    ) -> Result<bool, Fault> {
        let (functor, args) = match &failed.goal {
            Term::Atom(a) => (*a, Default::default()),
            Term::Struct(s) => (s.functor, s.args().iter().cloned().collect()),
            _ => unreachable!("goals are atomic"),
        };
        let annots = self.failure_annots(reason).into();
        let event = Event {
            op: TriggerOp::Del,
            kind: failed.kind,
            functor,
            args,
            locals: 0,
            intention: std::num::NonZeroU64::new(it.id),
            annots: Some(annots),
        };
        let key = (TriggerOp::Del, failed.kind, (functor, event.args.len() as u32));
        let mark = it.stack.trail.len();
        let current = Some((it.id, &it.frames[..]));
        let Some((plan, base)) = self.select(p, &event, key, &mut it.stack, current, env)? else {
            return Ok(false);
        };
        it.commit(mark, base);
        let goal = self.show_goal(TriggerOp::Add, failed.kind, &failed.goal);
        self.record(Trace::GoalFailed { goal, reason: reason.to_string() });
        let shown = self.show_goal(TriggerOp::Del, failed.kind, &failed.goal);
        self.record(Trace::Event(shown.clone()));
        self.record(Trace::PlanSelected { event: shown, plan: plan as usize, intention: it.id });
        self.push_plan(p, it, plan, base);
        Ok(true)
    }

    fn show_goal(&self, op: TriggerOp, kind: TriggerKind, goal: &Term) -> String {
        let (functor, _) = goal.signature().expect("goals are atomic");
        show_event(&self.knowledge.symbols, op, kind, functor, goal.args())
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
