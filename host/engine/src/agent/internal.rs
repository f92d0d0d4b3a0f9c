//! Jason's standard library of internal actions (`.print`, `.member`, `.wait`, ...): the ones
//! that answer a question (in contexts and bodies; `.findall` and `.count` are the solver's
//! own `Op::Collect`) and the ones that act on the agent (bodies only).

use profeta_syntax::{TriggerKind, TriggerOp};

use super::intention::{Frame, Intention, Stack, State};
use super::solve::Where;
use super::{Agent, Environment, Fault, Trace};
use crate::program::{Ia, Program};
use crate::term::Term;
use crate::unify::{instantiate_at, order, unify};

/// The answers of a question: each a list of pairs of terms to unify.
pub(super) type Answers = Vec<Vec<(Term, Term)>>;

impl Agent {
    /// Runs a question internal action on instantiated `args` (their variables cells of
    /// `stack`, the cells of intention `current` if there is one): its answers, or why it
    /// could not run (wrong arguments). A term it builds over the quotas is a fault.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn query(
        &mut self,
        p: &Program,
        ia: Ia,
        args: &[Term],
        current: Option<(u64, &[Frame])>,
        world: &mut dyn Environment,
        stack: &mut Stack,
        at: Where,
    ) -> Result<Result<Answers, String>, Fault> {
        let one = |a: &Term, b: Term| Ok(vec![vec![(a.clone(), b)]]);
        let built =
            |me: &Self, term: &Term| me.check_term(term, || format!(" in {}", me.describe(p, at)));
        Ok(match (ia, args) {
            (Ia::Member, [x, list]) => match list.proper_list() {
                Some(items) => Ok(items.into_iter().map(|i| vec![(x.clone(), i)]).collect()),
                None => Err(format!("{} is not a list", self.show(list))),
            },
            (Ia::Length, [list, n]) => match (list, list.proper_list()) {
                (_, Some(items)) => one(n, Term::Int(items.len() as i64)),
                (Term::Str(s), None) => one(n, Term::Int(s.chars().count() as i64)),
                _ => Err(format!("{} is not a list or a string", self.show(list))),
            },
            (Ia::Concat, [parts @ .., result]) if !parts.is_empty() => match concat(parts) {
                Some(joined) => {
                    self.work.add(joined.meta().nodes as u64 + joined.meta().bytes as u64 / 64);
                    built(self, &joined)?;
                    one(result, joined)
                }
                None => Err("concat takes lists, or strings".into()),
            },
            (Ia::Nth, [i, list, x]) => match (i, list.proper_list()) {
                (Term::Int(i), Some(items)) => {
                    match usize::try_from(*i).ok().and_then(|i| items.get(i)) {
                        Some(item) => one(x, item.clone()),
                        None => Ok(Vec::new()),
                    }
                }
                _ => Err("nth takes an index and a list".into()),
            },
            (Ia::Min | Ia::Max, [list, x]) => match list.proper_list() {
                Some(items) => {
                    let symbols = &self.knowledge.symbols;
                    let pick = items.iter().reduce(|a, b| {
                        let less = order(b, a, symbols).is_lt();
                        if less == (ia == Ia::Min) { b } else { a }
                    });
                    Ok(pick.map(|p| vec![(x.clone(), p.clone())]).into_iter().collect())
                }
                None => Err(format!("{} is not a list", self.show(list))),
            },
            (Ia::Sort, [list, sorted]) => match list.proper_list() {
                Some(mut items) => {
                    self.work.add(
                        items.len() as u64 * (1 + items.len().checked_ilog2().unwrap_or(0) as u64),
                    );
                    items.sort_by(|a, b| order(a, b, &self.knowledge.symbols));
                    one(sorted, Term::list(items))
                }
                None => Err(format!("{} is not a list", self.show(list))),
            },
            (Ia::MyName, [n]) => {
                let me = Term::Atom(self.knowledge.symbols.intern(&self.name));
                one(n, me)
            }
            (Ia::Random, [r]) => {
                let value = self.next_random();
                one(r, Term::Float(value))
            }
            (Ia::Time, [h, m, s, rest @ ..]) => {
                let ms = self.clock.ms as i64;
                let mut pairs = vec![
                    (h.clone(), Term::Int(ms / 3_600_000)),
                    (m.clone(), Term::Int(ms / 60_000 % 60)),
                    (s.clone(), Term::Int(ms / 1_000 % 60)),
                ];
                pairs.extend(rest.first().map(|x| (x.clone(), Term::Int(ms % 1_000))));
                Ok(vec![pairs])
            }
            (Ia::NanoTime, [t]) => {
                one(t, Term::Int(world.nano_time().unwrap_or(self.clock.nanos())))
            }
            (Ia::Intend, [goal]) => Ok(self.intended(p, goal, false, current, stack)),
            (Ia::Desire, [goal]) => Ok(self.intended(p, goal, true, current, stack)),
            _ => Err(format!("no internal action .{} with {} argument(s)", ia.name(), args.len())),
        })
    }

    /// Answers binding `goal` to each goal an intention pursues (and, for `desire`, each
    /// achievement goal still waiting in the event queue), in id order. Another intention's
    /// variables get fresh cells in `stack`, so they are not mistaken for this one's.
    fn intended(
        &self,
        p: &Program,
        goal: &Term,
        desire: bool,
        current: Option<(u64, &[Frame])>,
        stack: &mut Stack,
    ) -> Answers {
        let foreign = |term: Term, stack: &mut Stack| -> Term {
            let (renamed, n) = super::events::own_variables(&term);
            let base = stack.cells.len() as u32;
            stack.cells.resize(stack.cells.len() + n as usize, None);
            crate::unify::renumber(&renamed, &mut |v| base + v)
        };
        let view = self.view_work();
        let pursued = |frames: &[Frame], cells: &crate::unify::Bindings| -> Vec<Term> {
            let goals = frames.iter().filter(|f| {
                let plan = &p.plans[f.plan as usize];
                (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve)
            });
            goals
                .map(|f| {
                    instantiate_at(&p.plans[f.plan as usize].trigger, f.base, cells, &mut { view })
                })
                .collect()
        };
        let mut goals = Vec::new();
        let mut own = current;
        for (id, intention) in self.intentions.iter() {
            if let Some((cid, frames)) = own.filter(|(cid, _)| *cid < id) {
                let _ = cid;
                goals.extend(pursued(frames, &stack.cells));
                own = None;
            }
            for term in pursued(&intention.frames, &intention.stack.cells) {
                goals.push(foreign(term, stack));
            }
        }
        if let Some((_, frames)) = own {
            goals.extend(pursued(frames, &stack.cells));
        }
        if desire {
            let mine = current.map(|(id, _)| id);
            let waiting: Vec<(Term, bool)> = self
                .events
                .iter()
                .filter(|e| (e.op, e.kind) == (TriggerOp::Add, TriggerKind::Achieve))
                .map(|e| (e.atom(), e.intention().is_some() && e.intention() == mine))
                .collect();
            for (term, own) in waiting {
                goals.push(if own { term } else { foreign(term, stack) });
            }
        }
        goals.into_iter().map(|g| vec![(goal.clone(), g)]).collect()
    }

    /// The internal actions that act on the agent rather than answer a question.
    pub(super) fn act_internally(
        &mut self,
        p: &Program,
        it: &mut Intention,
        ia: Ia,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        match (ia, args) {
            (Ia::Print | Ia::Println, _) => {
                let text = self.print_text(args);
                self.record(Trace::Print(text));
                self.advance(p, it, env)
            }
            (Ia::StopMas, _) => {
                self.stopped = true;
                self.record(Trace::Stopped);
                self.advance(p, it, env)
            }
            (Ia::Fail, _) => self.fail(p, it, ".fail".into(), None, env),
            (Ia::Wait, [trigger @ Term::Struct(_), rest @ ..]) if rest.len() <= 2 => {
                // `.wait({+e}, ms, Elapsed)` does not fail on the timeout: it tells how long
                // it waited.
                let elapsed = rest.get(1).cloned();
                let timeout = match rest.first() {
                    Some(Term::Int(ms)) if *ms >= 0 => Some(*ms as u64),
                    None => None,
                    _ => {
                        let reason = ".wait: the timeout is not a number of ms".into();
                        return self.fail(p, it, reason, None, env);
                    }
                };
                if self.wait_for_event(it, trigger, timeout, elapsed) {
                    Ok(())
                } else {
                    let reason =
                        format!(".wait: {} is not an event such as {{+b}}", self.show(trigger));
                    self.fail(p, it, reason, None, env)
                }
            }
            (Ia::Wait, [Term::Int(ms)]) if *ms >= 0 => {
                let until = self.clock.ms.saturating_add(*ms as u64);
                it.state = State::AwaitingTime(until);
                self.sleepers.insert((until, it.id));
                Ok(())
            }
            (Ia::Abolish, [pattern]) => {
                while self.knowledge.remove_matching(pattern, &mut Vec::new()).is_some() {
                    self.work.add(1);
                }
                if !self.raise_belief_events_in(p, Some(it)) {
                    self.advance(p, it, env)?;
                }
                Ok(())
            }
            (Ia::DropIntention, []) => {
                self.drop(it, ".drop_intention".into());
                Ok(())
            }
            (Ia::DropIntention | Ia::SucceedGoal | Ia::FailGoal, [goal]) => {
                self.goal_action(p, it, ia, goal, env)
            }
            _ => self.fail(p, it, format!(".{}: wrong arguments", ia.name()), None, env),
        }
    }

    /// `.drop_intention(g)`, `.succeed_goal(g)`, `.fail_goal(g)`: on every intention pursuing
    /// a goal that unifies with `goal` (the lowest such plan in each), in id order, then the
    /// current one goes on if it is still there.
    fn goal_action(
        &mut self,
        p: &Program,
        it: &mut Intention,
        ia: Ia,
        goal: &Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let view = self.view_work();
        let position = |intention: &Intention| {
            intention.frames.iter().position(|frame| {
                let plan = &p.plans[frame.plan as usize];
                let pursued =
                    instantiate_at(&plan.trigger, frame.base, &intention.stack.cells, &mut {
                        view
                    });
                // Each side in its own variables.
                let (pursued, _) = super::events::own_variables(&pursued);
                let (wanted, n) = super::events::own_variables(goal);
                let pursued = crate::unify::renumber(&pursued, &mut |v| v + n);
                (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve)
                    && unify(&wanted, &pursued, &mut Vec::new(), &mut Vec::new())
            })
        };
        let mut targets: Vec<(u64, usize)> = self
            .intentions
            .iter()
            .filter_map(|(i, intention)| Some((i, position(intention)?)))
            .collect();
        let current = position(it).map(|at| (it.id, at));
        targets.extend(current);
        targets.sort_unstable();
        let what = match ia {
            Ia::DropIntention => "drop_intention",
            Ia::FailGoal => "fail_goal",
            _ => "succeed_goal",
        };
        let reason = format!(".{what}({})", self.show(goal));
        for (i, at) in targets {
            if i == it.id {
                self.act_on_goal(p, it, ia, at, &reason, env)?;
            } else {
                let reason = reason.clone();
                self.with_intention(i, |me, target| {
                    me.act_on_goal(p, target, ia, at, &reason, env)
                })
                .unwrap_or(Ok(()))?;
            }
        }
        if current.is_none() {
            self.advance(p, it, env)?;
        }
        Ok(())
    }

    /// [`Agent::goal_action`] on one intention, whose goal is its plan at `at`.
    fn act_on_goal(
        &mut self,
        p: &Program,
        it: &mut Intention,
        ia: Ia,
        at: usize,
        reason: &str,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        self.forget_pending(it.id);
        while it.frames.len() > at + 1 {
            let frame = self.pop_frame(p, it);
            let len = it.stack.cells.len() as u32;
            it.release(frame.base, len);
        }
        it.state = State::Runnable;
        match ia {
            Ia::DropIntention => {
                self.drop(it, reason.to_string());
                Ok(())
            }
            Ia::FailGoal => self.fail(p, it, reason.to_string(), None, env),
            _ => {
                let end = p.plans[it.top().plan as usize].body.len() as u32;
                self.go_to(p, it, end, env)
            }
        }
    }

    /// Drops intention `it` for `reason`.
    fn drop(&mut self, it: &mut Intention, reason: String) {
        it.ended = true;
        self.forget_pending(it.id);
        self.record(Trace::IntentionDropped { intention: it.id, reason });
    }

    /// The next number of the agent's own seeded generator, in [0, 1).
    pub(super) fn next_random(&mut self) -> f64 {
        // SplitMix64: small, fast, and the same everywhere for the same seed.
        self.random = self.random.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.random;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A term as AgentSpeak text.
    pub(super) fn show(&self, term: &Term) -> String {
        term.show(&self.knowledge.symbols).to_string()
    }

    /// What `.print` writes for `args`: Jason's way, the arguments one after the other,
    /// strings without their quotes (quoted inside terms), whole numbers without a fraction
    /// (Jason's numbers are all doubles, shown as integers when they are whole).
    pub(super) fn print_text(&self, args: &[Term]) -> String {
        args.iter()
            .map(|a| match whole_numbers(a) {
                Term::Str(s) => s.to_string(),
                other => self.show(&other),
            })
            .collect()
    }
}

/// `.concat` of lists (one list) or of strings (one string).
fn concat(parts: &[Term]) -> Option<Term> {
    if parts.iter().all(|p| matches!(p, Term::List { .. })) {
        let mut items = Vec::new();
        for part in parts {
            items.extend(part.proper_list()?);
        }
        return Some(Term::list(items));
    }
    let mut text = String::new();
    for part in parts {
        let Term::Str(s) = part else { return None };
        text.push_str(s);
    }
    Some(Term::string(text))
}

/// `term` with every float that Jason shows as an integer turned into one: Jason rounds a
/// number to the nearest `long` (saturating) and shows that when it equals the number, so
/// `3.0` is `3`, `1e16` is `10000000000000000` and `2^63` is `9223372036854775807`.
fn whole_numbers(term: &Term) -> Term {
    crate::term::rebuild(term, &mut |t| match t {
        Term::Float(x) if x.fract() == 0.0 && (*x as i64) as f64 == *x => {
            Some(Term::Int(*x as i64))
        }
        t if t.is_constant() || matches!(t, Term::Var(_)) => Some(t.clone()),
        _ => None,
    })
}
