//! `.wait`: an intention that sleeps until a time, or until an event (`.wait({+b(X)}, 500)`).

use profeta_syntax::{TriggerKind, TriggerOp, trigger_functor};

use super::intention::{Intention, State};
use super::{Agent, Environment, Fault};
use crate::program::Program;
use crate::term::Term;
use crate::unify::{Work, undo, unify_at};

/// What a waiting intention waits for.
#[derive(Debug, Clone)]
pub(super) struct Waiter {
    op: TriggerOp,
    kind: TriggerKind,
    /// The event's atom, its variables the waiting intention's cells.
    pattern: Term,
    /// When it gives up, in clock milliseconds.
    deadline: Option<u64>,
    /// When it started waiting.
    since: u64,
    /// `.wait(E, T, Elapsed)`: what to bind to the time waited; with it, a timeout does not
    /// fail the `.wait`.
    elapsed: Option<Term>,
}

impl Agent {
    /// Suspends intention `id` until an event matching `trigger` (a `{+b}` term, its variables
    /// the intention's cells) happens, or `timeout` ms pass (then the `.wait` fails, unless
    /// `elapsed` is given: it is bound to the time waited). False if `trigger` is not a trigger.
    pub(super) fn wait_for_event(
        &mut self,
        it: &mut Intention,
        trigger: &Term,
        timeout: Option<u64>,
        elapsed: Option<Term>,
    ) -> bool {
        let Term::Struct(s) = trigger else { return false };
        let Some((op, kind)) = trigger_functor(self.knowledge.symbols.name(s.functor)) else {
            return false;
        };
        let [pattern] = s.args() else { return false };
        let deadline = timeout.map(|ms| self.clock.ms.saturating_add(ms));
        let (pattern, since) = (pattern.clone(), self.clock.ms);
        self.waiters.insert(it.id, Waiter { op, kind, pattern, deadline, since, elapsed });
        it.state = State::AwaitingEvent;
        true
    }

    /// An event happened: every intention waiting for one like it goes on, with the event's
    /// bindings.
    #[inline]
    pub(super) fn notify_waiters(
        &mut self,
        p: &Program,
        op: TriggerOp,
        kind: TriggerKind,
        atom: &Term,
    ) {
        if !self.waiters.is_empty() {
            self.changes += 1;
            self.wake_waiters(p, op, kind, atom);
        }
    }

    /// [`Agent::notify_waiters`] when someone waits.
    fn wake_waiters(&mut self, p: &Program, op: TriggerOp, kind: TriggerKind, atom: &Term) {
        let matching: Vec<u64> = (self.waiters.iter())
            .filter(|(_, w)| (w.op, w.kind) == (op, kind))
            .map(|(id, _)| *id)
            .collect();
        let program = p;
        for id in matching {
            let waited = self.clock.ms.saturating_sub(self.waiters[&id].since);
            let Some(intention) = self.intentions.get_mut(id) else { continue };
            if intention.state != State::AwaitingEvent {
                continue;
            }
            let waiter = &self.waiters[&id];
            // The event's variables are not the intention's: they get fresh cells.
            let stack = &mut intention.stack;
            let (base, cells) = (stack.cells.len() as u32, stack.cells.len());
            let (event, n) = super::events::own_variables(atom);
            stack.cells.resize(cells + n as usize, None);
            let mark = stack.trail.len();
            let mut work = self.work;
            let waited = Term::Int(waited as i64);
            let matched = unify_at(
                &waiter.pattern,
                0,
                &event,
                base,
                &mut stack.cells,
                &mut stack.trail,
                &mut work,
            ) && waiter.elapsed.as_ref().is_none_or(|e| {
                unify_at(e, 0, &waited, 0, &mut stack.cells, &mut stack.trail, &mut work)
            });
            self.work = work;
            if !matched {
                undo(&mut stack.cells, &mut stack.trail, mark);
                stack.cells.truncate(cells);
                continue;
            }
            let top_base = intention.top().base;
            intention.commit(mark, top_base);
            intention.top_mut().pc += 1;
            let body = &program.plans[intention.top().plan as usize].body;
            super::step::take_jumps(intention, body);
            intention.state = State::Runnable;
            self.waiters.remove(&id);
            self.runnable.push_back(id);
        }
    }

    /// Wakes the intentions whose `.wait(ms)` is over and fails those whose `.wait` for an
    /// event timed out, in order of id.
    pub(super) fn wake_sleepers(
        &mut self,
        p: &Program,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if self.waiters.is_empty() && self.sleepers.is_empty() {
            return Ok(());
        }
        let now = self.clock.ms;
        let live: Vec<u64> =
            self.waiters.keys().copied().filter(|id| self.intentions.get(*id).is_none()).collect();
        for id in live {
            self.waiters.remove(&id);
        }
        let mut due = Vec::new();
        while let Some(&(until, id)) = self.sleepers.first().filter(|(until, _)| *until <= now) {
            self.sleepers.pop_first();
            // An intention dropped or failed meanwhile is no longer asleep.
            let asleep = |i: &Intention| i.state == State::AwaitingTime(until);
            if self.intentions.get(id).is_some_and(asleep) {
                due.push(id);
            }
        }
        // In id order, as they were before sleepers were kept apart.
        due.sort_unstable();
        for id in due {
            self.with_intention(id, |me, it| me.advance(p, it, env)).unwrap_or(Ok(()))?;
        }
        let timed_out: Vec<u64> = (self.waiters.iter())
            .filter(|(_, w)| w.deadline.is_some_and(|d| d <= now))
            .map(|(id, _)| *id)
            .collect();
        for id in timed_out {
            let waiter = self.waiters.remove(&id).expect("listed");
            let woken = self.with_intention(id, |me, it| {
                it.state = State::Runnable;
                match waiter.elapsed {
                    // As Jason: `error(wait_timeout)`, `error_msg("timeout in .wait")`.
                    None => me.fail(p, it, "timeout in .wait".into(), None, env),
                    Some(elapsed) => {
                        let waited = Term::Int(now.saturating_sub(waiter.since) as i64);
                        let base = it.top().base;
                        let stack = &mut it.stack;
                        let mark = stack.trail.len();
                        if unify_at(
                            &elapsed,
                            0,
                            &waited,
                            0,
                            &mut stack.cells,
                            &mut stack.trail,
                            &mut Work::unlimited(),
                        ) {
                            it.commit(mark, base);
                            me.advance(p, it, env)
                        } else {
                            me.fail(
                                p,
                                it,
                                ".wait: the elapsed time does not unify".into(),
                                None,
                                env,
                            )
                        }
                    }
                }
            });
            woken.unwrap_or(Ok(()))?;
        }
        Ok(())
    }

    /// When the first intention waiting for time (`.wait`) wakes up or gives up, in clock
    /// milliseconds.
    pub fn next_wake(&self) -> Option<u64> {
        let asleep = |(until, id): &&(u64, u64)| {
            self.intentions.get(*id).is_some_and(|i| i.state == State::AwaitingTime(*until))
        };
        let sleepers = self.sleepers.iter().filter(asleep).map(|(until, _)| *until);
        sleepers.chain(self.waiters.values().filter_map(|w| w.deadline)).min()
    }
}
