//! The body instructions beyond AgentSpeak(L)'s: `!!g`, `-+b`, internal actions, and the
//! jumps that `if`, `while` and `for` compile to.

use std::collections::VecDeque;

use profeta_syntax::{TriggerKind, TriggerOp};

use super::internal::ACTING;
use super::solve::{Search, Where};
use super::{Agent, Environment, Fault, Loop, State, Trace};
use crate::program::Step;
use crate::term::Term;
use crate::unify::{Bindings, instantiate, unify};

impl Agent {
    /// Runs one of the instructions [`Agent::execute`] leaves to this module.
    pub(super) fn execute_extended(
        &mut self,
        id: u64,
        step: &Step,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        match step {
            Step::AchieveNew(goal) => {
                let goal = instantiate(goal, &self.top(id).env);
                self.check_size(&goal, id)?;
                if goal.signature().is_none() {
                    return self.fail(
                        id,
                        format!("`{}` is not a goal", self.show(&goal)),
                        None,
                        env,
                    );
                }
                self.post_goal(goal);
                self.advance(id, env)
            }
            Step::Internal { name, args } => self.internal_step(id, name, args, env),
            Step::Branch { condition, otherwise } => {
                let mut bindings = std::mem::take(&mut self.top_mut(id).env);
                let place = self.place(id, "an `if` condition");
                let holds = self.solve_first(condition, &mut bindings, env, place);
                self.top_mut(id).env = bindings;
                if holds? { self.advance(id, env) } else { self.jump(id, *otherwise, env) }
            }
            Step::Jump(to) => self.jump(id, *to, env),
            Step::LoopEnter => {
                let top = self.top_mut(id);
                let start = top.env.clone();
                top.loops().push(Loop { start, solutions: VecDeque::new() });
                self.advance(id, env)
            }
            Step::WhileTest { condition, exit } => {
                let mut bindings = self.loop_start(id);
                let place = self.place(id, "a `while` condition");
                let holds = self.solve_first(condition, &mut bindings, env, place)?;
                self.top_mut(id).env = bindings;
                if holds { self.advance(id, env) } else { self.jump(id, *exit, env) }
            }
            Step::ForSolve(condition) => {
                let mut bindings = self.loop_start(id);
                let place = self.place(id, "a `for` condition");
                let solutions = self.solve_all(condition, &mut bindings, env, place)?;
                let top = self.top_mut(id);
                top.innermost().solutions = solutions.into();
                self.advance(id, env)
            }
            Step::ForNext { exit } => {
                let top = self.top_mut(id);
                match top.innermost().solutions.pop_front() {
                    Some(solution) => {
                        top.env = solution;
                        self.advance(id, env)
                    }
                    None => self.jump(id, *exit, env),
                }
            }
            Step::LoopExit => {
                let top = self.top_mut(id);
                let done = top.loops().pop().expect("entered");
                // Bindings made inside the loop stay inside it; slots added since remain
                // (terms may refer to them) but unbound.
                let size = top.env.len();
                top.env = done.start;
                top.env.resize(size.max(top.env.len()), None);
                self.advance(id, env)
            }
            _ => unreachable!("execute handles the AgentSpeak(L) steps"),
        }
    }

    /// The bindings of the innermost loop's start, as a fresh copy (slots added since kept).
    fn loop_start(&mut self, id: u64) -> Bindings {
        let top = self.top_mut(id);
        let size = top.env.len();
        let mut start = top.innermost().start.clone();
        start.resize(size.max(start.len()), None);
        start
    }

    fn jump(&mut self, id: u64, to: usize, env: &mut dyn Environment) -> Result<(), Fault> {
        self.top_mut(id).pc = to;
        self.advance_finished(id, env)
    }

    fn place<'w>(&self, id: u64, what: &'w str) -> Where<'w> {
        Where::Body(self.top(id).plan, what)
    }

    /// `-+functor(args)`, its arguments constants (from a template): when nothing would see
    /// the change and it is small enough for the size quota, the first belief's formula takes
    /// the new arguments in place; anything else is [`Agent::replace_belief`].
    pub(super) fn replace_belief_args(
        &mut self,
        id: u64,
        functor: crate::Sym,
        args: crate::term::Args,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let sig = (functor, args.len() as u32);
        let args = match self.flat_fits(args.len()) && self.unheard(sig) {
            true => match self.knowledge.replace_first_args_unheard(sig, args) {
                Ok(()) => {
                    if !self.raise_belief_events_in(Some(id)) {
                        self.advance(id, env)?;
                    }
                    return Ok(());
                }
                Err(args) => args,
            },
            false => args,
        };
        let belief = self.spare.formula(functor, args);
        self.replace_belief(id, belief, env)
    }

    /// `-+b(X)`: the first `b(_)` goes, then `b(X)` comes (`belief` instantiated).
    pub(super) fn replace_belief(
        &mut self,
        id: u64,
        belief: Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let ground = self.check_size(&belief, id)?;
        let Some(sig) = crate::belief_base::signature(&belief) else {
            return self.fail(id, format!("-+{}: not a belief", self.show(&belief)), None, env);
        };
        if !ground {
            return self.fail(
                id,
                format!("-+{}: belief is not ground", self.show(&belief)),
                None,
                env,
            );
        }
        let (belief, annots) = self.knowledge.sourced(belief, crate::Source::Agent);
        // A change nothing would see (`-+counter(C + 1)` in a loop) is not recorded only to
        // be dropped when events are raised.
        let replaced = match self.unheard(sig) {
            true => self.knowledge.replace_first_unheard(sig, belief, annots),
            false => Err((belief, annots)),
        };
        match replaced {
            Ok(removed) => self.spare.recycle(removed.term),
            Err((belief, annots)) => self.knowledge.replace_first(sig, belief, annots),
        }
        if !self.raise_belief_events_in(Some(id)) {
            self.advance(id, env)?;
        }
        Ok(())
    }

    /// `.name(args)` as a step.
    fn internal_step(
        &mut self,
        id: u64,
        name: &str,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let args: Vec<Term> = args.iter().map(|a| instantiate(a, &self.top(id).env)).collect();
        if ACTING.iter().any(|(n, _)| *n == name) {
            return self.act_internally(id, name, &args, env);
        }
        let mut bindings = std::mem::take(&mut self.top_mut(id).env);
        let place = self.place(id, "an internal action");
        let answer = self.query_internal(name, &args, &mut bindings, env, &mut Search::new(place));
        let mut trail = Vec::new();
        let bound = match answer? {
            Ok(solutions) => solutions
                .into_iter()
                .next()
                .map(|pairs| pairs.iter().all(|(a, b)| unify(a, b, &mut bindings, &mut trail))),
            Err(reason) => {
                self.top_mut(id).env = bindings;
                return self.fail(id, format!(".{name} failed: {reason}"), None, env);
            }
        };
        self.top_mut(id).env = bindings;
        match bound {
            Some(true) => self.advance(id, env),
            _ => {
                let call = Term::structure(self.knowledge.symbols.intern(name), args);
                self.fail(id, format!(".{} failed", self.show(&call)), None, env)
            }
        }
    }

    /// The internal actions that act on the agent rather than answer a question.
    fn act_internally(
        &mut self,
        id: u64,
        name: &str,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        match (name, args) {
            ("print" | "println", _) => {
                let text = self.print_text(args);
                self.trace.push(Trace::Print(text));
                self.advance(id, env)
            }
            ("stopMAS", _) => {
                self.stopped = true;
                self.trace.push(Trace::Stopped);
                self.advance(id, env)
            }
            ("fail", _) => self.fail(id, ".fail".into(), None, env),
            ("wait", [trigger @ Term::Struct(_), rest @ ..]) if rest.len() <= 2 => {
                // `.wait({+e}, ms, Elapsed)` does not fail on the timeout: it tells how long
                // it waited.
                let elapsed = rest.get(1).cloned();
                let timeout = match rest.first() {
                    Some(Term::Int(ms)) if *ms >= 0 => Some(*ms as u64),
                    None => None,
                    _ => {
                        return self.fail(
                            id,
                            ".wait: the timeout is not a number of ms".into(),
                            None,
                            env,
                        );
                    }
                };
                if self.wait_for_event(id, trigger, timeout, elapsed) {
                    Ok(())
                } else {
                    self.fail(
                        id,
                        format!(".wait: {} is not an event such as {{+b}}", self.show(trigger)),
                        None,
                        env,
                    )
                }
            }
            ("wait", [Term::Int(ms)]) if *ms >= 0 => {
                let until = self.clock.ms.saturating_add(*ms as u64);
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingTime(until);
                self.sleepers.insert((until, id));
                Ok(())
            }
            ("abolish", [pattern]) => {
                while self.knowledge.remove_matching(pattern, &mut Vec::new()).is_some() {}
                if !self.raise_belief_events_in(Some(id)) {
                    self.advance(id, env)?;
                }
                Ok(())
            }
            ("drop_intention", []) => {
                self.drop(id, ".drop_intention".into());
                Ok(())
            }
            ("drop_intention" | "succeed_goal" | "fail_goal", [goal]) => {
                self.goal_action(id, name, goal, env)
            }
            _ => self.fail(id, format!(".{name}: wrong arguments"), None, env),
        }
    }

    /// `.drop_intention(g)`, `.succeed_goal(g)`, `.fail_goal(g)`: on every intention pursuing
    /// a goal that unifies with `goal` (the lowest such plan in each), then the current one
    /// goes on if it is still there.
    fn goal_action(
        &mut self,
        id: u64,
        name: &str,
        goal: &Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        self.settle_deferred();
        let mut targets = Vec::new();
        for (&i, intention) in self.intentions.iter() {
            let position = intention.frames.iter().position(|frame| {
                let plan = &self.program.plans[frame.plan as usize];
                let pursued = instantiate(&plan.trigger, &frame.env);
                (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve)
                    && unify(goal, &pursued, &mut Vec::new(), &mut Vec::new())
            });
            targets.extend(position.map(|p| (i, p)));
        }
        let current_hit = targets.iter().any(|(i, _)| *i == id);
        for (i, position) in targets {
            self.forget_pending(i);
            let intention = self.intentions.get_mut(&i).expect("live");
            intention.frames.truncate(position + 1);
            intention.state = State::Runnable;
            match name {
                "drop_intention" => self.drop(i, format!(".drop_intention({})", self.show(goal))),
                "fail_goal" => {
                    self.fail(i, format!(".fail_goal({})", self.show(goal)), None, env)?
                }
                _ => {
                    let top = self.top_mut(i);
                    top.pc = usize::MAX;
                    self.advance_finished(i, env)?;
                }
            }
        }
        if !current_hit {
            self.advance(id, env)?;
        }
        Ok(())
    }

    /// Removes intention `id` for `reason`.
    fn drop(&mut self, id: u64, reason: String) {
        self.intentions.remove(&id);
        self.forget_pending(id);
        self.trace.push(Trace::IntentionDropped { intention: id, reason });
    }
}
