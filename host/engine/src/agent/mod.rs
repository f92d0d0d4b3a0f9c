//! The reasoning cycle, as Jason's `TransitionSystem` runs it: handle one event (select the
//! first applicable plan, push it on an intention), then run one step of one intention.
//!
//! Where each rule of the cycle lives:
//! - `events.rs`: events from where they come (belief changes, goals posted) to the plan
//!   selected for them: the one place plans are selected and triggers unified.
//! - `solve.rs`: the solver, the one place contexts, conditions, rules and queries are solved.
//! - `step.rs`: the intention interpreter, one body instruction a cycle; belief updates.
//! - `failure.rs`: a failed goal unwound to its `-!g` plan.
//! - `internal.rs`, `wait.rs`: Jason's library of internal actions, and `.wait`.
//! - `intention.rs`: frames over a stack of cells; `trace.rs`: what is recorded.

mod events;
mod failure;
mod intention;
mod interface;
mod internal;
mod selection;
mod solve;
mod step;
mod trace;
mod wait;

pub use interface::{
    ActionRequest, Environment, Fault, FrameView, IntentionStatus, IntentionView, Outcome,
    ProgramError, Quotas, Trace,
};
pub use selection::{EventInfo, JasonSelection, Selection};

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::num::NonZeroU64;

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp};

use crate::belief_base::Annots;
use crate::knowledge::{Knowledge, Source};
use crate::program::Program;
use crate::symbol::Sym;
use crate::term::{Args, Term};
use crate::unify::Work;
use intention::{Intention, Intentions, State};
use trace::Record;

/// A pending event: a trigger, its formula and, for internal events, the intention waiting
/// for it.
#[derive(Debug, Clone)]
struct Event {
    op: TriggerOp,
    kind: TriggerKind,
    functor: Sym,
    /// The formula's arguments. An intention's event refers to its cells; any other event's
    /// variables are numbered `0..locals`, and become the first cells of the intention its
    /// plan starts.
    args: Args,
    locals: u32,
    /// The intention waiting for it (internal events).
    intention: Option<NonZeroU64>,
    /// The event's annotations (`source(self)`, `error(ia_failed)`, ...), which a plan's
    /// trigger may ask for; `None` for the agent's own `[source(self)]`, what most goals
    /// carry.
    annots: Option<Annots>,
}

impl Event {
    /// The intention waiting for the event, if it is internal.
    fn intention(&self) -> Option<u64> {
        self.intention.map(NonZeroU64::get)
    }

    /// Its formula as a term.
    fn atom(&self) -> Term {
        Term::compound(self.functor, self.args.clone())
    }
}

/// What the engine knows of time: set by the host before each cycle.
#[derive(Debug, Clone, Copy, Default)]
pub struct Clock {
    /// Match (or run) time in milliseconds: `.wait`, `.time`, and `.nano_time` in
    /// nanoseconds (only `profeta run --wall-clock` answers the real clock instead, through
    /// the environment).
    pub ms: u64,
}

impl Clock {
    /// What `.nano_time` answers: the same time in nanoseconds.
    pub fn nanos(&self) -> i64 {
        i64::try_from(self.ms).unwrap_or(i64::MAX).saturating_mul(1_000_000)
    }
}

/// An AgentSpeak agent: knowledge, plan library, events and intentions.
pub struct Agent {
    /// Beliefs and names.
    pub knowledge: Knowledge,
    name: String,
    quotas: Quotas,
    /// A quota exceeded mid-cycle, reported when the cycle ends.
    breach: Option<Fault>,
    /// The compiled program, taken out while the agent runs (see [`Agent::with_program`]),
    /// so that every part of the cycle reads it while changing the rest of the agent.
    program: Option<Box<Program>>,
    events: VecDeque<Event>,
    intentions: Intentions,
    runnable: VecDeque<u64>,
    /// Durative actions under way: ticket -> (intention, the action as traced).
    pending_actions: BTreeMap<u64, (u64, String)>,
    next_id: u64,
    cycles: u64,
    /// See [`Agent::changes`].
    changes: u64,
    trace: Vec<Record>,
    /// The last event the trace put into words (see [`trace::LastEvent`]).
    last_event: trace::LastEvent,
    /// Set by `.stopMAS`: the agent does nothing more.
    stopped: bool,
    clock: Clock,
    /// The state of `.random`'s generator.
    random: u64,
    /// Intentions waiting for an event, by id.
    waiters: BTreeMap<u64, wait::Waiter>,
    /// Intentions asleep in `.wait(ms)`, by wake-up time; an entry whose intention has
    /// moved on since is stale and skipped.
    sleepers: BTreeSet<(u64, u64)>,
    /// Replaced selection functions; `None` is Jason's, without the cost of asking.
    selection: Option<Box<dyn Selection>>,
    /// Whether the trace says how the agent reasons (events, plans selected, intentions,
    /// belief changes), not only what it does; see [`Agent::set_detailed_trace`].
    detailed: bool,
    /// The work done for the agent in this cycle, in units of [`Quotas::work_per_cycle`].
    work: Work,
    /// Beliefs tried against context literals in this cycle.
    matches: u64,
    /// The intentions running an atomic plan (`@l[atomic]`): the oldest runs alone.
    atomic: BTreeSet<u64>,
    /// The solver's stacks, kept between searches so that a search allocates nothing.
    solver: solve::Stacks,
}

impl Agent {
    /// An agent named `agent` running `program` within the default [`Quotas`].
    pub fn new(program: &syntax::Agent) -> Result<Agent, ProgramError> {
        Agent::with_quotas("agent", program, Quotas::default())
    }

    /// An agent named `name` running `agent` (validated here: malformed plan data is refused)
    /// within `quotas`.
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
        let program = Box::new(Program::compile(agent, &mut knowledge.symbols));
        let (beliefs, goals) = (program.beliefs.clone(), program.goals.clone());
        let work = Work::new(quotas.work_per_cycle).with_term_nodes(quotas.built_term_nodes());
        let mut me = Agent {
            knowledge,
            name: name.to_string(),
            quotas,
            breach: None,
            program: Some(program),
            events: VecDeque::new(),
            intentions: Intentions::default(),
            runnable: VecDeque::new(),
            pending_actions: BTreeMap::new(),
            next_id: 1,
            cycles: 0,
            changes: 0,
            trace: Vec::new(),
            last_event: Default::default(),
            stopped: false,
            clock: Clock::default(),
            random: 0,
            waiters: BTreeMap::new(),
            sleepers: BTreeSet::new(),
            selection: None,
            detailed: true,
            work,
            matches: 0,
            solver: solve::Stacks::default(),
            atomic: BTreeSet::new(),
        };
        // As Jason: initial beliefs keep their source order (each `+b` adds at the front, so
        // they go in last first) and raise events, handled before the initial goals.
        for belief in beliefs.into_iter().rev() {
            let (belief, annots) = me.knowledge.sourced(belief, Source::Agent);
            me.knowledge.add_with(belief, annots, false);
        }
        me.knowledge
            .take_changes()
            .into_iter()
            .rev()
            .for_each(|change| me.knowledge.replay(change));
        me.with_program(|me, p| me.raise_belief_events(p));
        for goal in goals {
            me.post_goal(goal);
        }
        Ok(me)
    }

    /// Runs `f` with the program taken out of the agent, so that it may read the program
    /// while it changes the rest.
    #[inline(always)]
    fn with_program<R>(&mut self, f: impl FnOnce(&mut Agent, &Program) -> R) -> R {
        let program = self.program.take().expect("the program is in place between two calls");
        let result = f(self, &program);
        self.program = Some(program);
        result
    }

    /// Sets what the clock reads from now on (`.wait`, `.time`, `.nano_time`).
    pub fn set_clock(&mut self, clock: Clock) {
        self.clock = clock;
    }

    /// Whether the trace records how the agent reasons ([`Trace::Event`], `BeliefAdded`,
    /// `BeliefRemoved`, `PlanSelected`, `IntentionStarted`, `Suspended`, `Resumed`, `Ended`),
    /// as replays need; on by default. Off, it records only what the agent does (actions,
    /// prints, warnings, failures, `.stopMAS`). Either way the agent reasons the same.
    pub fn set_detailed_trace(&mut self, detailed: bool) {
        self.detailed = detailed;
    }

    /// Seeds `.random`: the same seed, the same numbers.
    pub fn seed(&mut self, seed: u64) {
        self.random = seed;
    }

    /// Whether the program ended the run (`.stopMAS`).
    pub fn is_stopped(&self) -> bool {
        self.stopped
    }

    /// The agent's name (the strategy's, in the host).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The compiled program.
    pub fn program(&self) -> &Program {
        self.program.as_deref().expect("the program is in place between two calls")
    }

    /// Reasoning cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// A count that moves whenever the intentions may have changed: an event handled, an
    /// intention step run, an action finished, a waiting intention woken. The same count
    /// means the same [`Agent::intentions`], so a recorder need not build them again.
    pub fn changes(&self) -> u64 {
        self.changes
    }

    /// The live intentions, in id order: what each one is doing, plan by plan. Formats every
    /// frame's event: meant for keyframes and inspection, not for every cycle.
    pub fn intentions(&self) -> Vec<IntentionView> {
        self.intentions
            .iter()
            .map(|(id, intention)| IntentionView {
                id,
                state: match intention.state {
                    State::Runnable => IntentionStatus::Runnable,
                    State::AwaitingPlan => IntentionStatus::AwaitingPlan,
                    State::AwaitingAction(_) => IntentionStatus::AwaitingAction,
                    State::AwaitingTime(_) | State::AwaitingEvent => IntentionStatus::AwaitingTime,
                },
                stack: intention
                    .frames
                    .iter()
                    .map(|frame| {
                        let plan = &self.program().plans[frame.plan as usize];
                        let trigger = self.frame_trigger(intention, frame);
                        let (functor, args) =
                            (trigger.signature().expect("a formula").0, trigger.args());
                        FrameView {
                            plan: frame.plan as usize,
                            event: trace::show_event(
                                &self.knowledge.symbols,
                                plan.op,
                                plan.kind,
                                functor,
                                args,
                            ),
                            // `pc` stays on a running step (a pending action, a posted goal, a
                            // belief change whose plan runs on top) until it is done.
                            step: frame.pc as usize,
                        }
                    })
                    .collect(),
            })
            .collect()
    }

    /// A frame's trigger with its bindings.
    fn frame_trigger(&self, intention: &Intention, frame: &intention::Frame) -> Term {
        let plan = &self.program().plans[frame.plan as usize];
        let work = &mut self.view_work();
        crate::unify::instantiate_at(&plan.trigger, frame.base, &intention.stack.cells, work)
    }

    /// The tickets of the durative actions under way (issued with [`Outcome::Pending`] and not
    /// yet reported to [`Agent::finish_action`]), in ascending order.
    pub fn pending_tickets(&self) -> Vec<u64> {
        self.pending_actions.keys().copied().collect()
    }

    /// Whether there is nothing to do now: no event and no runnable intention (intentions
    /// may still wait for durative actions or for time; see [`Agent::is_finished`]), or the
    /// program ended the run.
    pub fn is_idle(&self) -> bool {
        self.stopped || (self.events.is_empty() && self.runnable.is_empty())
    }

    /// Whether the agent has nothing to do and nothing under way.
    pub fn is_finished(&self) -> bool {
        self.stopped || (self.is_idle() && self.intentions.is_empty())
    }

    /// Posts an external achievement goal (`!g` from outside, like PROFETA's
    /// `generate_external_event(+~go())`).
    pub fn post_goal(&mut self, goal: Term) {
        self.with_program(|me, p| me.post_external(p, goal));
    }

    /// [`Agent::post_goal`], with the program out (a plan's `!!g` posts this way too).
    fn post_external(&mut self, p: &Program, goal: Term) {
        let (op, kind) = (TriggerOp::Add, TriggerKind::Achieve);
        let (goal, locals) = events::own_variables(&goal);
        let (atom, annots) = self.knowledge.goal_annots(goal);
        let Some((functor, _)) = atom.signature() else {
            let shown = atom.show(&self.knowledge.symbols);
            self.record(Trace::Warning(format!("`{shown}` is not a goal: not posted")));
            return;
        };
        let args: Args = atom.args().iter().cloned().collect();
        self.detail(|| Record::Event { op, kind, functor, args: args.clone() });
        self.notify_waiters(p, op, kind, &atom);
        let event = Event { op, kind, functor, args, locals, intention: None, annots };
        self.events.push_back(event);
    }

    /// A perception: adds a belief (raising `+b` if it is new), annotated `source(percept)`.
    pub fn perceive(&mut self, belief: Term) {
        let (belief, annots) = self.knowledge.sourced(belief, Source::Percept);
        self.knowledge.add_with(belief, annots, false);
        self.with_program(|me, p| me.raise_belief_events(p));
    }

    /// A perception: removes the first belief unifying with `pattern` (raising `-b`).
    pub fn forget(&mut self, pattern: &Term) {
        self.knowledge.remove_matching(pattern, &mut Vec::new());
        self.with_program(|me, p| me.raise_belief_events(p));
    }

    /// Reports the end of a durative action; unknown tickets are ignored.
    pub fn finish_action(
        &mut self,
        ticket: u64,
        result: Result<(), String>,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let Some((id, action)) = self.pending_actions.remove(&ticket) else {
            return Ok(());
        };
        self.changes += 1;
        self.with_program(|me, p| {
            me.with_intention(id, |me, it| match result {
                Ok(()) => {
                    me.record(Trace::ActionDone { ticket, action });
                    me.detail(|| Record::Done(Trace::IntentionResumed(id)));
                    me.advance(p, it, env)
                }
                Err(reason) => {
                    me.record(Trace::ActionFailed { ticket, action, reason: reason.clone() });
                    me.detail(|| Record::Done(Trace::IntentionResumed(id)));
                    me.fail(p, it, reason, None, env)
                }
            })
            .unwrap_or(Ok(()))
        })
    }

    /// One reasoning cycle: handle one event, then run one step of one intention. Returns
    /// whether anything happened.
    ///
    /// A fault from the environment, or a [`Quotas`] limit exceeded during the cycle, stops the
    /// agent: the error says which limit, by how much, and where.
    pub fn cycle(&mut self, env: &mut dyn Environment) -> Result<bool, Fault> {
        if self.stopped {
            return Ok(false);
        }
        self.with_program(|me, p| me.run_cycle(p, env))
    }

    /// [`Agent::cycle`], with the program out.
    fn run_cycle(&mut self, p: &Program, env: &mut dyn Environment) -> Result<bool, Fault> {
        self.cycles += 1;
        self.knowledge.added = 0;
        self.matches = 0;
        self.work.reset();
        if !self.waiters.is_empty() || !self.sleepers.is_empty() {
            self.changes += 1;
            self.wake_sleepers(p, env)?;
        }
        let mut worked = false;
        // While an `@l[atomic]` plan runs, its intention is the only one to advance, and only
        // its own events are handled.
        let atomic = self.atomic.first().copied();
        let event = match atomic {
            Some(a) => self.events.iter().position(|e| e.intention() == Some(a)),
            None => self.choose_event(),
        };
        let event = match event {
            Some(0) => self.events.pop_front(),
            Some(i) => self.events.remove(i),
            None => None,
        };
        let mut held = None;
        if let Some(event) = event {
            worked = true;
            self.changes += 1;
            held = self.handle(p, &event, env)?;
        }
        let next = match atomic {
            Some(a) => self.runnable.iter().position(|r| *r == a),
            None => self.choose_intention(),
        };
        let next = match next {
            Some(0) => self.runnable.pop_front(),
            Some(i) => self.runnable.remove(i),
            None => None,
        };
        if let Some(id) = next {
            self.changes += 1;
            worked = true;
            match held.take() {
                // The intention whose event was just handled runs on, not put back first.
                Some(mut it) if it.id == id && !it.ended => {
                    let stepped = self.step(p, &mut it, env);
                    self.put_back(it);
                    stepped?;
                }
                other => {
                    if let Some(it) = other {
                        self.put_back(it);
                    }
                    self.execute(p, id, env)?;
                }
            }
        }
        if let Some(it) = held {
            self.put_back(it);
        }
        self.check_quotas("")?;
        Ok(worked)
    }

    #[inline]
    fn choose_event(&mut self) -> Option<usize> {
        if self.events.is_empty() {
            return None;
        }
        let Some(selection) = self.selection.as_mut() else { return Some(0) };
        let atoms: Vec<Term> = self.events.iter().map(Event::atom).collect();
        let info: Vec<EventInfo<'_>> = (self.events.iter().zip(&atoms))
            .map(|(e, atom)| EventInfo { op: e.op, kind: e.kind, atom, intention: e.intention() })
            .collect();
        Some(selection.event(&info).min(self.events.len() - 1))
    }

    #[inline]
    fn choose_intention(&mut self) -> Option<usize> {
        if self.runnable.is_empty() {
            return None;
        }
        let Some(selection) = self.selection.as_mut() else { return Some(0) };
        let runnable: Vec<u64> = self.runnable.iter().copied().collect();
        Some(selection.intention(&runnable).min(runnable.len() - 1))
    }

    /// Replaces the selection functions (Jason's by default).
    pub fn set_selection(&mut self, selection: Box<dyn Selection>) {
        self.selection = Some(selection);
    }

    /// Whether every counting quota holds (no breach recorded either, and work left).
    #[inline(always)]
    fn quotas_hold(&self) -> bool {
        let q = &self.quotas;
        self.breach.is_none()
            && self.events.len() <= q.events
            && self.intentions.len() <= q.intentions
            && self.knowledge.beliefs.len() <= q.beliefs
            && self.knowledge.added <= q.beliefs_per_cycle
            && !self.work.spent()
    }

    /// Checks the counting quotas; `place` (e.g. " in action flood") says where, when known.
    #[inline(always)]
    fn check_quotas(&mut self, place: &str) -> Result<(), Fault> {
        // The usual case, every count well within its limit, without building the list.
        if self.quotas_hold() {
            return Ok(());
        }
        self.quota_exceeded(place)
    }

    /// The fault [`Agent::check_quotas`] found.
    #[cold]
    #[inline(never)]
    fn quota_exceeded(&mut self, place: &str) -> Result<(), Fault> {
        if let Some(fault) = self.breach.take() {
            return Err(fault);
        }
        if self.work.spent() {
            return Err(self.work_fault(place));
        }
        let q = &self.quotas;
        let counts = [
            ("pending events", self.events.len(), q.events),
            ("live intentions", self.intentions.len(), q.intentions),
            ("beliefs", self.knowledge.beliefs.len(), q.beliefs),
            ("beliefs added in one cycle", self.knowledge.added, q.beliefs_per_cycle),
        ];
        match counts.into_iter().find(|(_, n, limit)| n > limit) {
            Some((what, n, limit)) => Err(self.over(what, n as u64, limit as u64, place)),
            None => Ok(()),
        }
    }

    /// The fault for a quota exceeded: `n` of `what` where `limit` are allowed, at `place`.
    fn over(&self, what: &str, n: u64, limit: u64, place: &str) -> Fault {
        let name = &self.name;
        Fault(format!("strategy `{name}` exceeded its limit of {limit} {what} ({n}{place})"))
    }

    /// A meter for a term built only to be shown or compared (an intention's goals): ample
    /// for any term within the size quotas, and a bound on one whose bindings share parts.
    fn view_work(&self) -> Work {
        Work::new(16 * self.quotas.term_nodes as u64).with_term_nodes(self.work.term_nodes())
    }

    /// The plan `plan`'s source, for messages.
    fn source(p: &Program, plan: u32) -> &str {
        &p.plans[plan as usize].source
    }

    /// A new intention, its first `locals` cells its event's variables (not yet in the
    /// table: see [`Agent::with_intention`]).
    fn new_intention(&mut self, locals: u32) -> Box<Intention> {
        let id = self.next_id;
        self.next_id += 1;
        self.detail(|| Record::Done(Trace::IntentionStarted(id)));
        Box::new(Intention::new(id, locals))
    }

    /// Runs `f` on intention `id` taken out of the table, then puts it back (or lets it go,
    /// if it ended); `None` if it is not live.
    #[inline]
    fn with_intention<R>(
        &mut self,
        id: u64,
        f: impl FnOnce(&mut Agent, &mut Intention) -> R,
    ) -> Option<R> {
        let mut intention = self.intentions.take(id)?;
        let result = f(self, &mut intention);
        self.put_back(intention);
        Some(result)
    }

    /// Puts an intention taken out back into the table (the table lets it go if it ended).
    #[inline]
    fn put_back(&mut self, intention: Box<Intention>) {
        if intention.ended {
            self.atomic.remove(&intention.id);
        }
        self.intentions.put(intention);
    }

    /// Pops `it`'s top frame (its cells are the caller's to release), keeping count of the
    /// loops and atomic plans on the intention.
    fn pop_frame(&mut self, p: &Program, it: &mut Intention) -> intention::Frame {
        let frame = it.frames.pop().expect("a frame to pop");
        it.loops -= frame.loops.as_ref().map_or(0, |l| l.len() as u32);
        if p.plans[frame.plan as usize].atomic {
            it.atomic -= 1;
            if it.atomic == 0 {
                self.atomic.remove(&it.id);
            }
        }
        frame
    }
}
