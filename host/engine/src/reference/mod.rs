//! The reference engine: the reasoning cycle written as directly as it is specified, to test
//! the interpreter against (`cargo test` builds it with the `reference` feature; the product
//! never does).
//!
//! It shares the engine's terms, belief base and interface, and nothing of its interpreter:
//! each plan instance has bindings of its own, a subgoal's event links its variables to the
//! caller's slots, and when a plan ends its trigger is unified back into its caller's goal;
//! contexts and rules are solved by a recursive search over literals; body steps are
//! interpreted from their terms. Jason's tail recursion optimisation is followed by counting:
//! a plan it would replace stays on the stack, hidden, and finishes with the plan above it.

mod program;
mod solve;

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp, trigger_functor};

use crate::agent::{
    ActionRequest, Clock, Environment, Fault, FrameView, IntentionStatus, IntentionView, Outcome,
    ProgramError, Quotas, Selection, Trace,
};
use crate::belief_base::{Annots, signature};
use crate::knowledge::{Knowledge, Source, source_annot};
use crate::symbol::op;
use crate::term::Term;
use crate::unify::{Bindings, instantiate, relation, unify};
use program::{Literal, Plan, Program, Step};

/// A pending event.
#[derive(Debug, Clone)]
struct Event {
    op: TriggerOp,
    kind: TriggerKind,
    atom: Term,
    /// `atom`'s variables are numbered `0..links.len()`; variable `i` is the posting frame's
    /// slot `links[i]`.
    links: Box<[u32]>,
    intention: Option<u64>,
    annots: Option<Annots>,
}

/// A goal that failed.
struct Failed {
    kind: TriggerKind,
    goal: Term,
}

#[derive(Debug, Clone)]
struct Frame {
    plan: u32,
    pc: usize,
    env: Bindings,
    links: Box<[u32]>,
    loops: Vec<Loop>,
    /// Replaced by the plan above it under Jason's tail recursion optimisation.
    hidden: bool,
}

#[derive(Debug, Clone)]
struct Loop {
    start: Bindings,
    solutions: VecDeque<Bindings>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Runnable,
    AwaitingPlan,
    AwaitingAction(u64),
    AwaitingTime(u64),
    AwaitingEvent,
}

#[derive(Debug)]
struct Intention {
    frames: Vec<Frame>,
    state: State,
}

#[derive(Debug, Clone)]
struct Waiter {
    op: TriggerOp,
    kind: TriggerKind,
    pattern: Term,
    deadline: Option<u64>,
    since: u64,
    elapsed: Option<Term>,
}

/// The reference agent: the same interface as [`crate::Agent`].
pub struct Agent {
    /// Beliefs and names.
    pub knowledge: Knowledge,
    name: String,
    quotas: Quotas,
    breach: Option<Fault>,
    matches: usize,
    program: Program,
    events: VecDeque<Event>,
    intentions: BTreeMap<u64, Intention>,
    runnable: VecDeque<u64>,
    pending_actions: BTreeMap<u64, (u64, String)>,
    next_id: u64,
    trace: Vec<Trace>,
    stopped: bool,
    clock: Clock,
    random: u64,
    waiters: BTreeMap<u64, Waiter>,
    sleepers: BTreeSet<(u64, u64)>,
    selection: Option<Box<dyn Selection>>,
    detailed: bool,
}

impl Agent {
    /// An agent named `name` running `agent` within `quotas`.
    pub fn with_quotas(
        name: &str,
        agent: &syntax::Agent,
        quotas: Quotas,
    ) -> Result<Agent, ProgramError> {
        agent.validate()?;
        if let Some(construct) = crate::unsupported::first_unsupported(agent) {
            return Err(ProgramError::Unsupported(construct));
        }
        if agent.plans.len() > quotas.plans {
            return Err(ProgramError::TooManyPlans {
                plans: agent.plans.len(),
                limit: quotas.plans,
            });
        }
        let mut knowledge = Knowledge::default();
        knowledge.added_limit = quotas.beliefs_per_cycle;
        let program = Program::compile(agent, &mut knowledge.symbols);
        let mut me = Agent {
            knowledge,
            name: name.to_string(),
            quotas,
            breach: None,
            matches: 0,
            program,
            events: VecDeque::new(),
            intentions: BTreeMap::new(),
            runnable: VecDeque::new(),
            pending_actions: BTreeMap::new(),
            next_id: 1,
            trace: Vec::new(),
            stopped: false,
            clock: Clock::default(),
            random: 0,
            waiters: BTreeMap::new(),
            sleepers: BTreeSet::new(),
            selection: None,
            detailed: true,
        };
        for belief in me.program.beliefs.clone().into_iter().rev() {
            let (belief, annots) = me.knowledge.sourced(belief, Source::Agent);
            me.knowledge.add_with(belief, annots, false);
        }
        me.knowledge.take_changes().into_iter().rev().for_each(|c| me.knowledge.replay(c));
        me.raise_belief_events(None);
        for goal in me.program.goals.clone() {
            me.post_goal(goal);
        }
        Ok(me)
    }

    /// As [`crate::Agent::set_clock`].
    pub fn set_clock(&mut self, clock: Clock) {
        self.clock = clock;
    }

    /// As [`crate::Agent::set_detailed_trace`].
    pub fn set_detailed_trace(&mut self, detailed: bool) {
        self.detailed = detailed;
    }

    /// As [`crate::Agent::seed`].
    pub fn seed(&mut self, seed: u64) {
        self.random = seed;
    }

    /// As [`crate::Agent::set_selection`].
    pub fn set_selection(&mut self, selection: Box<dyn Selection>) {
        self.selection = Some(selection);
    }

    /// As [`crate::Agent::is_stopped`].
    pub fn is_stopped(&self) -> bool {
        self.stopped
    }

    /// As [`crate::Agent::take_trace`].
    pub fn take_trace(&mut self) -> Vec<Trace> {
        std::mem::take(&mut self.trace)
    }

    /// As [`crate::Agent::is_idle`].
    pub fn is_idle(&self) -> bool {
        self.stopped || (self.events.is_empty() && self.runnable.is_empty())
    }

    /// As [`crate::Agent::is_finished`].
    pub fn is_finished(&self) -> bool {
        self.stopped || (self.is_idle() && self.intentions.is_empty())
    }

    /// As [`crate::Agent::pending_tickets`].
    pub fn pending_tickets(&self) -> Vec<u64> {
        self.pending_actions.keys().copied().collect()
    }

    /// As [`crate::Agent::intentions`]: the frames Jason's tail recursion optimisation
    /// removes are not shown.
    pub fn intentions(&self) -> Vec<IntentionView> {
        self.intentions
            .iter()
            .map(|(id, intention)| IntentionView {
                id: *id,
                state: match intention.state {
                    State::Runnable => IntentionStatus::Runnable,
                    State::AwaitingPlan => IntentionStatus::AwaitingPlan,
                    State::AwaitingAction(_) => IntentionStatus::AwaitingAction,
                    State::AwaitingTime(_) | State::AwaitingEvent => IntentionStatus::AwaitingTime,
                },
                stack: intention
                    .frames
                    .iter()
                    .filter(|f| !f.hidden)
                    .map(|frame| {
                        let plan = &self.program.plans[frame.plan as usize];
                        let trigger = instantiate(&plan.trigger, &frame.env);
                        FrameView {
                            plan: frame.plan as usize,
                            event: self.show_event(plan.op, plan.kind, &trigger),
                            step: frame.pc,
                        }
                    })
                    .collect(),
            })
            .collect()
    }

    /// As [`crate::Agent::next_wake`].
    pub fn next_wake(&self) -> Option<u64> {
        let asleep = |(until, id): &&(u64, u64)| {
            self.intentions.get(id).is_some_and(|i| i.state == State::AwaitingTime(*until))
        };
        let sleepers = self.sleepers.iter().filter(asleep).map(|(until, _)| *until);
        sleepers.chain(self.waiters.values().filter_map(|w| w.deadline)).min()
    }

    /// As [`crate::Agent::post_goal`].
    pub fn post_goal(&mut self, goal: Term) {
        let (atom, links) = compact(&goal);
        let (op, kind) = (TriggerOp::Add, TriggerKind::Achieve);
        let (atom, annots) = self.knowledge.goal_annots(atom);
        if atom.signature().is_none() {
            let shown = goal.show(&self.knowledge.symbols);
            self.trace.push(Trace::Warning(format!("`{shown}` is not a goal: not posted")));
            return;
        }
        self.detail(|me| Trace::Event(me.show_event(op, kind, &atom)));
        self.notify_waiters(op, kind, &atom);
        self.events.push_back(Event {
            op,
            kind,
            atom,
            links: links.into(),
            intention: None,
            annots,
        });
    }

    /// As [`crate::Agent::perceive`].
    pub fn perceive(&mut self, belief: Term) {
        let (belief, annots) = self.knowledge.sourced(belief, Source::Percept);
        self.knowledge.add_with(belief, annots, false);
        self.raise_belief_events(None);
    }

    /// As [`crate::Agent::finish_action`].
    pub fn finish_action(
        &mut self,
        ticket: u64,
        result: Result<(), String>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let Some((id, action)) = self.pending_actions.remove(&ticket) else { return Ok(()) };
        match result {
            Ok(()) => {
                self.trace.push(Trace::ActionDone { ticket, action });
                self.detail(|_| Trace::IntentionResumed(id));
                self.advance(id, env)
            }
            Err(reason) => {
                self.trace.push(Trace::ActionFailed { ticket, action, reason: reason.clone() });
                self.detail(|_| Trace::IntentionResumed(id));
                self.fail(id, reason, None, env)
            }
        }
    }

    /// As [`crate::Agent::cycle`].
    pub fn cycle(&mut self, env: &mut dyn Environment) -> Result<bool, Fault> {
        if self.stopped {
            return Ok(false);
        }
        self.knowledge.added = 0;
        self.matches = 0;
        self.wake_sleepers(env)?;
        let mut worked = false;
        let atomic = self.atomic_intention();
        let event = match atomic {
            Some(a) => self.events.iter().position(|e| e.intention == Some(a)),
            None => self.choose_event(),
        };
        if let Some(event) = event.and_then(|i| self.events.remove(i)) {
            worked = true;
            self.handle(event, env)?;
        }
        let next = match atomic {
            Some(a) => self.runnable.iter().position(|r| *r == a),
            None => self.choose_intention(),
        };
        if let Some(id) = next.and_then(|i| self.runnable.remove(i)) {
            self.execute(id, env)?;
            worked = true;
        }
        self.check_quotas("")?;
        Ok(worked)
    }

    fn choose_event(&mut self) -> Option<usize> {
        if self.events.is_empty() {
            return None;
        }
        let Some(selection) = self.selection.as_mut() else { return Some(0) };
        let info: Vec<crate::EventInfo<'_>> = self
            .events
            .iter()
            .map(|e| crate::EventInfo {
                op: e.op,
                kind: e.kind,
                atom: &e.atom,
                intention: e.intention,
            })
            .collect();
        Some(selection.event(&info).min(self.events.len() - 1))
    }

    fn choose_intention(&mut self) -> Option<usize> {
        if self.runnable.is_empty() {
            return None;
        }
        let Some(selection) = self.selection.as_mut() else { return Some(0) };
        let runnable: Vec<u64> = self.runnable.iter().copied().collect();
        Some(selection.intention(&runnable).min(runnable.len() - 1))
    }

    fn atomic_intention(&self) -> Option<u64> {
        let atomic =
            |i: &Intention| i.frames.iter().any(|f| self.program.plans[f.plan as usize].atomic);
        self.intentions.iter().find(|(_, i)| atomic(i)).map(|(id, _)| *id)
    }

    fn detail(&mut self, entry: impl FnOnce(&Agent) -> Trace) {
        if self.detailed {
            let entry = entry(self);
            self.trace.push(entry);
        }
    }

    fn check_quotas(&mut self, place: &str) -> Result<(), Fault> {
        if let Some(fault) = self.breach.take() {
            return Err(fault);
        }
        let q = &self.quotas;
        let counts = [
            ("pending events", self.events.len(), q.events),
            ("live intentions", self.intentions.len(), q.intentions),
            ("beliefs", self.knowledge.beliefs.len(), q.beliefs),
            ("beliefs added in one cycle", self.knowledge.added, q.beliefs_per_cycle),
        ];
        match counts.into_iter().find(|(_, n, limit)| n > limit) {
            Some((what, n, limit)) => Err(self.over(what, n, limit, place)),
            None => Ok(()),
        }
    }

    fn over(&self, what: &str, n: usize, limit: usize, place: &str) -> Fault {
        let name = &self.name;
        Fault(format!("strategy `{name}` exceeded its limit of {limit} {what} ({n}{place})"))
    }

    /// Faults if `term` is over the size quotas; otherwise says whether it is ground.
    fn check_size(&self, term: &Term, id: u64) -> Result<bool, Fault> {
        let q = &self.quotas;
        let place = || format!(" in `{}`", self.program.plans[self.top(id).plan as usize].source);
        let meta = term.meta();
        if meta.nodes as usize > q.term_nodes {
            return Err(self.over(
                "nodes in one term",
                meta.nodes as usize,
                q.term_nodes,
                &place(),
            ));
        }
        if meta.depth as usize > q.term_depth {
            return Err(self.over(
                "levels of nesting in one term",
                meta.depth as usize,
                q.term_depth,
                &place(),
            ));
        }
        if meta.bytes as usize > q.term_bytes {
            return Err(self.over(
                "bytes in one term",
                meta.bytes as usize,
                q.term_bytes,
                &place(),
            ));
        }
        Ok(term.is_ground())
    }

    fn show(&self, term: &Term) -> String {
        term.show(&self.knowledge.symbols).to_string()
    }

    fn show_event(&self, op: TriggerOp, kind: TriggerKind, atom: &Term) -> String {
        let trigger = syntax::Trigger { op, kind, atom: syntax::Term::Int(0) };
        format!("{}{}", trigger.prefix(), atom.show(&self.knowledge.symbols))
    }

    fn start_intention(&mut self) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        self.intentions.insert(id, Intention { frames: Vec::new(), state: State::Runnable });
        self.detail(|_| Trace::IntentionStarted(id));
        id
    }

    fn top(&self, id: u64) -> &Frame {
        self.intentions[&id].frames.last().expect("a frame")
    }

    fn top_mut(&mut self, id: u64) -> &mut Frame {
        self.intentions.get_mut(&id).expect("live").frames.last_mut().expect("a frame")
    }

    /// Pushes `frame` on intention `id`, runnable; the frames Jason would not keep do not
    /// count towards the stack quota.
    fn push_frame(&mut self, id: u64, mut frame: Frame) {
        let plan = frame.plan;
        let body = self.program.plans[plan as usize].body.clone();
        take_jumps(&mut frame, &body);
        let intention = self.intentions.get_mut(&id).expect("live");
        intention.frames.push(frame);
        intention.state = State::Runnable;
        let depth = intention.frames.iter().filter(|f| !f.hidden).count();
        self.runnable.push_back(id);
        if depth > self.quotas.stack_depth && self.breach.is_none() {
            let place =
                format!(" in intention {id}, at `{}`", self.program.plans[plan as usize].source);
            self.breach = Some(self.over(
                "plans on an intention's stack",
                depth,
                self.quotas.stack_depth,
                &place,
            ));
        }
    }

    // ---- events ----

    fn raise_belief_events(&mut self, focus: Option<u64>) -> bool {
        let mut waits = false;
        for crate::knowledge::Change { op, belief, annots } in self.knowledge.take_changes() {
            let relevant = signature(&belief).is_some_and(|sig| {
                !self.program.relevant(&(op, TriggerKind::Belief, sig)).is_empty()
            });
            self.detail(|me| {
                let shown = me.show(&belief);
                match op {
                    TriggerOp::Add => Trace::BeliefAdded(shown),
                    TriggerOp::Del => Trace::BeliefRemoved(shown),
                }
            });
            self.notify_waiters(op, TriggerKind::Belief, &belief);
            if !relevant {
                continue;
            }
            self.detail(|me| Trace::Event(me.show_event(op, TriggerKind::Belief, &belief)));
            let intention = if waits { None } else { focus };
            if let Some(id) = intention {
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingPlan;
                waits = true;
            }
            let kind = TriggerKind::Belief;
            self.events.push_back(Event {
                op,
                kind,
                atom: belief,
                links: Box::new([]),
                intention,
                annots: Some(annots),
            });
        }
        waits
    }

    /// The first applicable plan for an event and its bindings.
    fn select(
        &mut self,
        key: program::TriggerKey,
        atom: &Term,
        links: &[u32],
        annots: Option<&[Term]>,
        env: &mut dyn Environment,
    ) -> Result<Option<(u32, Bindings)>, Fault> {
        let every = self.selection.as_ref().is_some_and(|s| s.chooses_options());
        let mut options = Vec::new();
        for id in self.program.relevant(&key).to_vec() {
            let plan = &self.program.plans[id as usize];
            let base = plan.vars;
            let mut bindings: Bindings = vec![None; (base as usize) + links.len()];
            let renamed = atom.map_vars(&mut |v| Term::Var(base + v));
            let held = annots.unwrap_or(&self.knowledge.self_annots).to_vec();
            let mut trail = Vec::new();
            let pairs = plan.trigger.args().iter().zip(renamed.args());
            let relevant = pairs.into_iter().all(|(x, y)| unify(x, y, &mut bindings, &mut trail))
                && crate::unify::unify_annots(
                    &plan.trigger_annots,
                    &held,
                    &mut bindings,
                    &mut trail,
                );
            if !relevant {
                continue;
            }
            let context = plan.context.clone();
            if self.solve_first(&context, &mut bindings, env, solve::Where::Context(id))? {
                if !every {
                    return Ok(Some((id, bindings)));
                }
                options.push((id, bindings));
            }
        }
        let (Some(selection), false) = (self.selection.as_mut(), options.is_empty()) else {
            return Ok(options.pop());
        };
        let plans: Vec<usize> = options.iter().map(|(plan, _)| *plan as usize).collect();
        let chosen = selection.option(&plans).min(options.len() - 1);
        Ok(Some(options.swap_remove(chosen)))
    }

    fn handle(&mut self, event: Event, env: &mut dyn Environment) -> Result<(), Fault> {
        let sig = signature(&event.atom).expect("a formula");
        let key = (event.op, event.kind, sig);
        if let Some((plan_id, bindings)) =
            self.select(key, &event.atom, &event.links, event.annots.as_deref(), env)?
        {
            let plan = plan_id as usize;
            let id = match event.intention {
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
            self.detail(|me| Trace::PlanSelected {
                event: me.show_event(event.op, event.kind, &event.atom),
                plan,
                intention: id,
            });
            if event.intention.is_some()
                && event.op == TriggerOp::Add
                && event.kind != TriggerKind::Belief
            {
                self.mark_replaced(id, sig);
            }
            let frame = Frame {
                plan: plan_id,
                pc: 0,
                env: bindings,
                links: event.links,
                loops: Vec::new(),
                hidden: false,
            };
            self.push_frame(id, frame);
            return Ok(());
        }
        if event.kind == TriggerKind::Belief {
            return match event.intention {
                Some(id) => self.advance(id, env),
                None => Ok(()),
            };
        }
        let shown = self.show_event(event.op, event.kind, &event.atom);
        let none = if self.program.relevant(&key).is_empty() { "relevant" } else { "applicable" };
        let (id, reason) = match event.intention {
            Some(id) => (id, format!("no {none} plan for {shown}")),
            None => (self.start_intention(), format!("no {none} plan for external event {shown}")),
        };
        let goal = event.atom.map_vars(&mut |v| Term::Var(event.links[v as usize]));
        self.fail(id, reason, Some(Failed { kind: event.kind, goal }), env)
    }

    /// Jason's tail recursion optimisation: the top plan is a goal's, at its last step, which
    /// posted a goal of the same predicate; Jason removes it, the reference hides it.
    fn mark_replaced(&mut self, id: u64, sig: crate::belief_base::Signature) {
        let Some(top) = self.intentions.get(&id).and_then(|i| i.frames.last()) else { return };
        let plan = &self.program.plans[top.plan as usize];
        let goal_step = matches!(plan.body.get(top.pc), Some(Step::Achieve(_) | Step::Test(_)));
        if goal_step
            && plan.last_step(top.pc)
            && plan.op == TriggerOp::Add
            && plan.kind != TriggerKind::Belief
            && signature(&plan.trigger) == Some(sig)
        {
            self.top_mut(id).hidden = true;
        }
    }

    fn post_subgoal(
        &mut self,
        id: u64,
        kind: TriggerKind,
        atom: Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let ground = self.check_size(&atom, id)?;
        if atom.signature().is_none() {
            let shown = self.show(&atom);
            return self.fail(id, format!("`{shown}` is not a goal"), None, env);
        }
        let (atom, links) = if ground { (atom, Vec::new()) } else { compact(&atom) };
        let (atom, annots) = self.knowledge.goal_annots(atom);
        self.intentions.get_mut(&id).expect("live").state = State::AwaitingPlan;
        let op = TriggerOp::Add;
        self.detail(|me| Trace::Event(me.show_event(op, kind, &atom)));
        self.notify_waiters(op, kind, &atom);
        let atom = atom.split_annots().0.clone();
        self.events.push_back(Event {
            op,
            kind,
            atom,
            links: links.into(),
            intention: Some(id),
            annots,
        });
        Ok(())
    }

    // ---- steps ----

    fn execute(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        if !self.intentions.contains_key(&id) {
            return Ok(());
        }
        let frame = self.top(id);
        let plan: &Plan = &self.program.plans[frame.plan as usize];
        let body = plan.body.clone();
        let Some(step) = body.get(frame.pc) else {
            return self.advance_finished(id, env);
        };
        let frame_env = frame.env.clone();
        match step {
            Step::Achieve(goal) => {
                let atom = instantiate(goal, &frame_env);
                self.post_subgoal(id, TriggerKind::Achieve, atom, env)
            }
            Step::AddBelief { belief, last } => {
                let belief = instantiate(belief, &frame_env);
                if !self.check_size(&belief, id)? {
                    let shown = self.show(&belief);
                    return self.fail(id, format!("+{shown}: belief is not ground"), None, env);
                }
                let (belief, annots) = self.knowledge.sourced(belief, Source::Agent);
                self.knowledge.add_with(belief, annots, *last);
                self.after_change(id, env)
            }
            Step::ReplaceBelief(belief) => {
                let belief = instantiate(belief, &frame_env);
                let ground = self.check_size(&belief, id)?;
                let Some(sig) = signature(&belief) else {
                    return self.fail(
                        id,
                        format!("-+{}: not a belief", self.show(&belief)),
                        None,
                        env,
                    );
                };
                if !ground {
                    return self.fail(
                        id,
                        format!("-+{}: belief is not ground", self.show(&belief)),
                        None,
                        env,
                    );
                }
                let (belief, annots) = self.knowledge.sourced(belief, Source::Agent);
                self.knowledge.replace_first(sig, belief, annots);
                self.after_change(id, env)
            }
            Step::DelBelief(pattern) => {
                let mut frame_env = frame_env;
                let pattern = instantiate(pattern, &frame_env);
                self.knowledge.remove_matching(&pattern, &mut frame_env);
                self.top_mut(id).env = frame_env;
                self.after_change(id, env)
            }
            Step::Check(expr) => {
                let mut frame_env = frame_env;
                if relation(expr, &mut frame_env, &mut Vec::new(), &self.knowledge.symbols)
                    == Some(true)
                {
                    self.top_mut(id).env = frame_env;
                    self.advance(id, env)
                } else {
                    let shown = instantiate(expr, &self.top(id).env);
                    let reason = format!("{} does not hold", self.show(&shown));
                    self.fail(id, reason, None, env)
                }
            }
            Step::Act { id: action, args } => {
                let args: Vec<Term> = args.iter().map(|a| instantiate(a, &frame_env)).collect();
                self.act(id, *action, args, env)
            }
            Step::Test(pattern) => {
                let mut frame_env = frame_env;
                let pattern = instantiate(pattern, &frame_env);
                let query = [Literal::Belief(pattern.clone())];
                let found = self.solve_first(
                    &query,
                    &mut frame_env,
                    env,
                    solve::Where::TestGoal(self.top(id).plan),
                );
                self.top_mut(id).env = frame_env;
                if found? {
                    return self.advance(id, env);
                }
                let relevant = signature(&pattern).is_some_and(|sig| {
                    !self.program.relevant(&(TriggerOp::Add, TriggerKind::Test, sig)).is_empty()
                });
                if !relevant {
                    let reason = format!(
                        "test goal ?{} failed: no such belief and no +? plan",
                        self.show(&pattern)
                    );
                    return self.fail(id, reason, None, env);
                }
                self.post_subgoal(id, TriggerKind::Test, pattern, env)
            }
            Step::AchieveNew(goal) => {
                let goal = instantiate(goal, &frame_env);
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
            Step::Internal { name, args } => {
                let args: Vec<Term> = args.iter().map(|a| instantiate(a, &frame_env)).collect();
                self.internal_step(id, name, &args, env)
            }
            Step::Branch { condition, otherwise } => {
                let mut bindings = frame_env;
                let at = solve::Where::Body(self.top(id).plan, "an `if` condition");
                let holds = self.solve_first(condition, &mut bindings, env, at)?;
                self.top_mut(id).env = bindings;
                if holds { self.advance(id, env) } else { self.go_to(id, *otherwise, env) }
            }
            Step::WhileTest { condition, exit } => {
                let mut bindings = self.loop_start(id);
                let at = solve::Where::Body(self.top(id).plan, "a `while` condition");
                let holds = self.solve_first(condition, &mut bindings, env, at)?;
                self.top_mut(id).env = bindings;
                if holds { self.advance(id, env) } else { self.go_to(id, *exit, env) }
            }
            Step::ForSolve { condition, exit } => {
                let mut bindings = self.loop_start(id);
                let at = solve::Where::Body(self.top(id).plan, "a `for` condition");
                let solutions = self.solve_all(condition, &mut bindings, env, at)?;
                self.top_mut(id).loops.last_mut().expect("a loop").solutions = solutions.into();
                self.next_solution(id, *exit, env)
            }
            Step::ForNext { exit } => self.next_solution(id, *exit, env),
            Step::Jump(_) | Step::LoopEnter | Step::LoopExit => {
                unreachable!("jumps are taken as they come")
            }
        }
    }

    fn next_solution(
        &mut self,
        id: u64,
        exit: usize,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let top = self.top_mut(id);
        match top.loops.last_mut().expect("a loop").solutions.pop_front() {
            Some(solution) => {
                top.env = solution;
                self.advance(id, env)
            }
            None => self.go_to(id, exit, env),
        }
    }

    fn loop_start(&mut self, id: u64) -> Bindings {
        let top = self.top_mut(id);
        let size = top.env.len();
        let mut start = top.loops.last().expect("a loop").start.clone();
        start.resize(size.max(start.len()), None);
        start
    }

    fn after_change(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        if !self.raise_belief_events(Some(id)) {
            self.advance(id, env)?;
        }
        Ok(())
    }

    fn act(
        &mut self,
        id: u64,
        action: u32,
        args: Vec<Term>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        for arg in &args {
            self.check_size(arg, id)?;
        }
        let decl = self.program.actions[action as usize].clone();
        let call = Term::structure(self.knowledge.symbols.intern(&decl.name), args.clone());
        let shown = self.show(&call);
        let ticket = self.next_id;
        self.next_id += 1;
        self.trace.push(Trace::Action { intention: id, ticket, action: shown.clone() });
        let request = ActionRequest { id: action, decl: &decl, args: &args, ticket };
        let outcome = env.act(&mut self.knowledge, request)?;
        self.raise_belief_events(None);
        self.check_quotas(&format!(" in action {}", decl.name))?;
        match outcome {
            Outcome::Done => {
                self.trace.push(Trace::ActionDone { ticket, action: shown });
                self.advance(id, env)
            }
            Outcome::Failed(reason) => {
                let why = format!("action {shown} failed: {reason}");
                self.trace.push(Trace::ActionFailed { ticket, action: shown, reason });
                self.fail(id, why, None, env)
            }
            Outcome::Pending => {
                let reason = shown.clone();
                self.detail(|_| Trace::IntentionSuspended { intention: id, reason });
                self.pending_actions.insert(ticket, (id, shown));
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingAction(ticket);
                Ok(())
            }
        }
    }

    fn advance(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        let pc = self.top(id).pc + 1;
        self.go_to(id, pc, env)
    }

    fn go_to(&mut self, id: u64, pc: usize, env: &mut dyn Environment) -> Result<(), Fault> {
        let body = self.program.plans[self.top(id).plan as usize].body.clone();
        let top = self.top_mut(id);
        top.pc = pc;
        if take_jumps(top, &body) {
            self.intentions.get_mut(&id).expect("live").state = State::Runnable;
            self.runnable.push_back(id);
            return Ok(());
        }
        self.advance_finished(id, env)
    }

    /// Pops finished plans, unifying each one's trigger back into the goal that posted it.
    fn advance_finished(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        loop {
            let intention = self.intentions.get_mut(&id).expect("live");
            let done = intention.frames.pop().expect("a frame");
            let plan = &self.program.plans[done.plan as usize];
            let Some(caller) = intention.frames.last_mut() else {
                self.intentions.remove(&id);
                self.detail(|_| Trace::IntentionEnded(id));
                return Ok(());
            };
            let result = export(&plan.trigger, plan.vars, &done.links, &done.env, caller);
            let caller_plan = &self.program.plans[caller.plan as usize];
            let posted = match &caller_plan.body[caller.pc] {
                Step::Achieve(goal) => Some(instantiate(goal, &caller.env)),
                Step::Test(t) => Some(instantiate(t, &caller.env)),
                _ => None,
            };
            if let Some(posted) = posted {
                let posted = posted.split_annots().0.clone();
                if !unify(&posted, &result, &mut caller.env, &mut Vec::new()) {
                    let reason = "the finished subgoal does not unify with its goal".to_string();
                    return self.fail(id, reason, None, env);
                }
            }
            caller.pc += 1;
            let body = caller_plan.body.clone();
            if take_jumps(caller, &body) {
                self.intentions.get_mut(&id).expect("live").state = State::Runnable;
                self.runnable.push_back(id);
                return Ok(());
            }
        }
    }

    // ---- failure ----

    fn fail(
        &mut self,
        id: u64,
        reason: String,
        pending: Option<Failed>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mut failed = pending;
        let mut reason = reason;
        let mut looked_at = failed.as_ref().map(|f| (f.kind, f.goal.clone()));
        let mut jason = None;
        loop {
            if let Some(f) = failed.take() {
                let sig = signature(&f.goal).expect("goals are atomic");
                let key = (TriggerOp::Del, f.kind, sig);
                let relevant = !self.program.relevant(&key).is_empty();
                let (atom, links) = compact(&f.goal);
                let annots = self.failure_annots(&reason);
                if relevant
                    && let Some((plan, bindings)) =
                        self.select(key, &atom, &links, Some(&annots), env)?
                {
                    let shown = self.show_event(TriggerOp::Add, f.kind, &f.goal);
                    self.trace.push(Trace::GoalFailed { goal: shown, reason: reason.clone() });
                    let event = self.show_event(TriggerOp::Del, f.kind, &f.goal);
                    self.trace.push(Trace::Event(event.clone()));
                    self.trace.push(Trace::PlanSelected {
                        event,
                        plan: plan as usize,
                        intention: id,
                    });
                    let frame = Frame {
                        plan,
                        pc: 0,
                        env: bindings,
                        links: links.into(),
                        loops: Vec::new(),
                        hidden: false,
                    };
                    self.push_frame(id, frame);
                    return Ok(());
                }
                if relevant {
                    let shown = self.show_event(TriggerOp::Del, f.kind, &f.goal);
                    reason = format!("{reason}; no failure plan for {shown} applies");
                    self.trace.push(Trace::Event(shown));
                    break;
                }
            }
            let intention = self.intentions.get_mut(&id).expect("live");
            let Some(frame) = intention.frames.pop() else {
                if let Some((kind, goal)) = looked_at.take() {
                    let annots = Term::list(self.failure_annots(&reason));
                    let trigger = self.show_event(TriggerOp::Add, kind, &goal);
                    jason = Some(format!(
                        "No failure event was generated for {trigger}{}",
                        self.show(&annots)
                    ));
                }
                break;
            };
            if frame.hidden {
                // Jason removed this plan already: the failure goes past it.
                continue;
            }
            let plan = &self.program.plans[frame.plan as usize];
            if plan.op == TriggerOp::Del && plan.kind != TriggerKind::Belief {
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
                    loops: Vec::new(),
                    hidden: false,
                };
                let caller = intention.frames.iter_mut().rev().find(|f| !f.hidden);
                let caller = match caller {
                    Some(c) => c,
                    None => &mut scratch,
                };
                let goal = export(&plan.trigger, plan.vars, &frame.links, &frame.env, caller);
                looked_at = Some((plan.kind, instantiate(&goal, &caller.env)));
                failed = Some(Failed { kind: plan.kind, goal });
            }
        }
        self.intentions.remove(&id);
        self.forget_pending(id);
        let ours = format!("intention {id} dropped: {reason}");
        let message = match jason {
            Some(jason) => format!("{jason} ({ours})"),
            None => ours,
        };
        self.trace.push(Trace::Warning(message));
        self.trace.push(Trace::IntentionDropped { intention: id, reason });
        Ok(())
    }

    fn forget_pending(&mut self, id: u64) {
        self.runnable.retain(|i| *i != id);
        self.pending_actions.retain(|_, (i, _)| *i != id);
        self.events.retain_mut(|event| {
            if event.intention != Some(id) {
                return true;
            }
            event.intention = None;
            event.kind == TriggerKind::Belief
        });
    }

    fn failure_annots(&mut self, reason: &str) -> Vec<Term> {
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

    // ---- internal actions ----

    fn internal_step(
        &mut self,
        id: u64,
        name: &str,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let acting = crate::program::Ia::lookup(name, args.len(), true).is_some_and(|ia| ia.acts());
        if acting {
            return self.act_internally(id, name, args, env);
        }
        let mut bindings = self.top(id).env.clone();
        let at = solve::Where::Body(self.top(id).plan, "an internal action");
        let answer = self.query_internal(name, args, &mut bindings, env, at)?;
        let bound = match answer {
            Ok(solutions) => solutions.into_iter().next().map(|pairs| {
                let mut trail = Vec::new();
                pairs.iter().all(|(a, b)| unify(a, b, &mut bindings, &mut trail))
            }),
            Err(reason) => return self.fail(id, format!(".{name} failed: {reason}"), None, env),
        };
        if bound == Some(true) {
            self.top_mut(id).env = bindings;
            return self.advance(id, env);
        }
        let call = Term::structure(self.knowledge.symbols.intern(name), args.to_vec());
        self.fail(id, format!(".{} failed", self.show(&call)), None, env)
    }

    fn act_internally(
        &mut self,
        id: u64,
        name: &str,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        match (name, args) {
            ("print" | "println", _) => {
                let text = print_text(self, args);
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
                let Term::Struct(s) = trigger else { unreachable!() };
                let Some((op, kind)) = trigger_functor(self.knowledge.symbols.name(s.functor))
                else {
                    let reason =
                        format!(".wait: {} is not an event such as {{+b}}", self.show(trigger));
                    return self.fail(id, reason, None, env);
                };
                let [pattern] = s.args() else {
                    let reason =
                        format!(".wait: {} is not an event such as {{+b}}", self.show(trigger));
                    return self.fail(id, reason, None, env);
                };
                let deadline = timeout.map(|ms| self.clock.ms.saturating_add(ms));
                let waiter = Waiter {
                    op,
                    kind,
                    pattern: pattern.clone(),
                    deadline,
                    since: self.clock.ms,
                    elapsed,
                };
                self.waiters.insert(id, waiter);
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingEvent;
                Ok(())
            }
            ("wait", [Term::Int(ms)]) if *ms >= 0 => {
                let until = self.clock.ms.saturating_add(*ms as u64);
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingTime(until);
                self.sleepers.insert((until, id));
                Ok(())
            }
            ("abolish", [pattern]) => {
                while self.knowledge.remove_matching(pattern, &mut Vec::new()).is_some() {}
                self.after_change(id, env)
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

    fn goal_action(
        &mut self,
        id: u64,
        name: &str,
        goal: &Term,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let mut targets = Vec::new();
        for (&i, intention) in self.intentions.iter() {
            let position = intention.frames.iter().position(|frame| {
                let plan = &self.program.plans[frame.plan as usize];
                let pursued = instantiate(&plan.trigger, &frame.env);
                let (pursued, n) = own_variables(&pursued);
                let (wanted, _) = own_variables(goal);
                let wanted = wanted.map_vars(&mut |v| Term::Var(v + n));
                !frame.hidden
                    && (plan.op, plan.kind) == (TriggerOp::Add, TriggerKind::Achieve)
                    && unify(&wanted, &pursued, &mut Vec::new(), &mut Vec::new())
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
                    let end = self.program.plans[self.top(i).plan as usize].body.len();
                    self.go_to(i, end, env)?;
                }
            }
        }
        if !current_hit {
            self.advance(id, env)?;
        }
        Ok(())
    }

    fn drop(&mut self, id: u64, reason: String) {
        self.intentions.remove(&id);
        self.forget_pending(id);
        self.trace.push(Trace::IntentionDropped { intention: id, reason });
    }

    fn next_random(&mut self) -> f64 {
        self.random = self.random.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.random;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    // ---- wait ----

    fn notify_waiters(&mut self, op: TriggerOp, kind: TriggerKind, atom: &Term) {
        let matching: Vec<u64> = self
            .waiters
            .iter()
            .filter(|(_, w)| (w.op, w.kind) == (op, kind))
            .map(|(id, _)| *id)
            .collect();
        for id in matching {
            let Some(intention) = self.intentions.get_mut(&id) else { continue };
            if intention.state != State::AwaitingEvent {
                continue;
            }
            let body = self.program.plans[intention.frames.last().expect("a frame").plan as usize]
                .body
                .clone();
            let frame = intention.frames.last_mut().expect("a frame");
            let base = frame.env.len() as u32;
            let (event, n) = own_variables(atom);
            let event = event.map_vars(&mut |v| Term::Var(base + v));
            let mut env = frame.env.clone();
            env.resize(base as usize + n as usize, None);
            let waiter = &self.waiters[&id];
            let waited = Term::Int(self.clock.ms.saturating_sub(waiter.since) as i64);
            let mut trail = Vec::new();
            if unify(&waiter.pattern, &event, &mut env, &mut trail)
                && waiter.elapsed.as_ref().is_none_or(|e| unify(e, &waited, &mut env, &mut trail))
            {
                frame.env = env;
                frame.pc += 1;
                take_jumps(frame, &body);
                intention.state = State::Runnable;
                self.waiters.remove(&id);
                self.runnable.push_back(id);
            }
        }
    }

    fn wake_sleepers(&mut self, env: &mut dyn Environment) -> Result<(), Fault> {
        let now = self.clock.ms;
        self.waiters.retain(|id, _| self.intentions.contains_key(id));
        let mut due = Vec::new();
        while let Some(&(until, id)) = self.sleepers.first().filter(|(until, _)| *until <= now) {
            self.sleepers.pop_first();
            if self.intentions.get(&id).is_some_and(|i| i.state == State::AwaitingTime(until)) {
                due.push(id);
            }
        }
        due.sort_unstable();
        for id in due {
            self.advance(id, env)?;
        }
        let timed_out: Vec<u64> = self
            .waiters
            .iter()
            .filter(|(_, w)| w.deadline.is_some_and(|d| d <= now))
            .map(|(id, _)| *id)
            .collect();
        for id in timed_out {
            let waiter = self.waiters.remove(&id).expect("listed");
            self.intentions.get_mut(&id).expect("live").state = State::Runnable;
            match waiter.elapsed {
                None => self.fail(id, "timeout in .wait".into(), None, env)?,
                Some(elapsed) => {
                    let waited = Term::Int(now.saturating_sub(waiter.since) as i64);
                    let top = self.top_mut(id);
                    if unify(&elapsed, &waited, &mut top.env, &mut Vec::new()) {
                        self.advance(id, env)?;
                    } else {
                        self.fail(id, ".wait: the elapsed time does not unify".into(), None, env)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// Takes the jumps from the frame's `pc` on: true if a step is left to run.
fn take_jumps(frame: &mut Frame, body: &[Step]) -> bool {
    loop {
        match body.get(frame.pc) {
            None => return false,
            Some(Step::Jump(to)) => frame.pc = *to,
            Some(Step::LoopEnter) => {
                frame.loops.push(Loop { start: frame.env.clone(), solutions: VecDeque::new() });
                frame.pc += 1;
            }
            Some(Step::LoopExit) => {
                let done = frame.loops.pop().expect("entered");
                let size = frame.env.len();
                frame.env = done.start;
                frame.env.resize(size.max(frame.env.len()), None);
                frame.pc += 1;
            }
            Some(_) => return true,
        }
    }
}

/// A finished (or failed) plan's trigger with its bindings, in the caller's variable space.
fn export(trigger: &Term, base: u32, links: &[u32], env: &Bindings, caller: &mut Frame) -> Term {
    let mut fresh: Vec<(u32, u32)> = Vec::new();
    instantiate(trigger, env).map_vars(&mut |v| {
        if let Some(link) = v.checked_sub(base).and_then(|i| links.get(i as usize)) {
            return Term::Var(*link);
        }
        let slot = fresh.iter().find(|(old, _)| *old == v).map(|(_, new)| *new);
        Term::Var(slot.unwrap_or_else(|| {
            caller.env.push(None);
            let new = caller.env.len() as u32 - 1;
            fresh.push((v, new));
            new
        }))
    })
}

/// `term` with its variables renumbered `0..n` in order of appearance, and for each new
/// number the old one.
fn compact(term: &Term) -> (Term, Vec<u32>) {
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

fn own_variables(term: &Term) -> (Term, u32) {
    let (renamed, links) = compact(term);
    (renamed, links.len() as u32)
}

fn print_text(agent: &Agent, args: &[Term]) -> String {
    fn whole(term: &Term) -> Term {
        match term {
            Term::Float(x) if x.fract() == 0.0 && (*x as i64) as f64 == *x => Term::Int(*x as i64),
            Term::Struct(s) => Term::structure(s.functor, s.args().iter().map(whole).collect()),
            Term::List { .. } => match term.proper_list() {
                Some(items) => Term::list(items.iter().map(whole).collect()),
                None => term.clone(),
            },
            Term::Annotated(a) => {
                Term::annotated(whole(&a.term), a.annots.iter().map(whole).collect())
            }
            other => other.clone(),
        }
    }
    args.iter()
        .map(|a| match whole(a) {
            Term::Str(s) => s.to_string(),
            other => agent.show(&other),
        })
        .collect()
}

fn concat(parts: &[Term]) -> Option<Term> {
    if parts.iter().all(|p| matches!(p, Term::List { .. })) {
        let mut items = Vec::new();
        for p in parts {
            items.extend(p.proper_list()?);
        }
        return Some(Term::list(items));
    }
    let mut text = String::new();
    for p in parts {
        let Term::Str(s) = p else { return None };
        text.push_str(s);
    }
    Some(Term::string(text))
}
