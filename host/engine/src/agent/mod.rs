//! The reasoning cycle: events, plan selection, intentions, failure handling.

mod blocks;
mod counter;
mod deferred;
mod events;
mod failure;
mod intentions;
mod interface;
mod internal;
mod queue;
mod selection;
mod solve;
mod spare;
mod wait;

use events::{compact, flat_goal};
use spare::{Spare, goal_formula};

pub use interface::{
    ActionRequest, Environment, Fault, FrameView, IntentionStatus, IntentionView, Outcome,
    ProgramError, Quotas, Trace,
};
pub(crate) use internal::known as internal_known;
pub use selection::{EventInfo, JasonSelection, Selection};

use std::collections::{BTreeMap, VecDeque};
use std::num::NonZeroU64;

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp};

use crate::belief_base::{Annots, signature};
use crate::knowledge::{Knowledge, Source};
use crate::program::{Plan, Program, Step};
use crate::template::Template;
use crate::term::{Formula, Term};
use crate::unify::{Bindings, instantiate, relation, unify};

/// A pending event: a trigger and, for internal events, the intention waiting for it.
#[derive(Debug, Clone)]
struct Event {
    op: TriggerOp,
    kind: TriggerKind,
    atom: Formula,
    /// `atom`'s variables are numbered `0..links.len()`; variable `i` is the posting frame's
    /// slot `links[i]`.
    links: Box<[u32]>,
    /// The intention waiting for it (internal events); one word, since an event moves through
    /// the queue at every step.
    intention: Option<NonZeroU64>,
    /// For a tail call: what flows back to the caller when the goal is achieved.
    result: Option<Term>,
    /// The event's annotations (`source(self)`, `error(ia_failed)`, ...), which a plan's
    /// trigger may ask for; `None` for the agent's own `[source(self)]`, what most goals
    /// carry.
    annots: Option<Annots>,
    /// A plan to try first, one more than its index: the first relevant to the event, as the
    /// kept goal that posted it knew at load ([`Plan::goal_first`](crate::program::Plan)).
    /// (Four bytes, in what would be the event's padding.)
    first_plan: Option<std::num::NonZeroU32>,
}

impl Event {
    /// The intention waiting for the event, if it is internal.
    fn intention(&self) -> Option<u64> {
        self.intention.map(NonZeroU64::get)
    }

    /// The plan to try first ([`Event::first_plan`]).
    #[inline(always)]
    fn first_plan(&self) -> Option<u32> {
        self.first_plan.map(|plan| plan.get() - 1)
    }
}

/// What handling an event leaves to the rest of the cycle.
enum Handled {
    /// Whatever became runnable is queued: the cycle chooses an intention to step.
    Queued,
    /// The step of the intention the event's plan went on was run already (a lone goal).
    Stepped,
    /// The plan went on intention `id`, the one to run next, which is not queued: the cycle
    /// runs its step now.
    Next(u64),
}

/// A goal that failed: what to look for a failure plan for.
struct Failed {
    kind: TriggerKind,
    /// In the variable space of the frame below the failed one.
    goal: Term,
    result: Option<Term>,
}

/// One plan instance on an intention's stack.
#[derive(Debug, Clone)]
struct Frame {
    plan: u32,
    pc: usize,
    /// Slots `0..vars` are the plan's variables, the next `links.len()` the event's (slot
    /// `vars + i` stands for the caller's slot `links[i]`), and anything after that fresh.
    env: Bindings,
    links: Box<[u32]>,
    /// Set when this plan replaced a finished caller (tail call): the caller's result, which
    /// flows back instead of this plan's own trigger.
    result: Option<Term>,
    /// Loops entered and not yet left, innermost last; out of line, since few plans have
    /// loops and a frame is moved around at every step (one word here, not three).
    #[allow(clippy::box_collection)]
    loops: Option<Box<Vec<Loop>>>,
}

impl Frame {
    /// Plan `plan` about to run its first step, its bindings `env`, with the event's `links`
    /// and what flows back instead of its trigger (`result`, for a tail call).
    fn fresh(plan: u32, env: Bindings, links: Box<[u32]>, result: Option<Term>) -> Frame {
        Frame { plan, pc: 0, env, links, result, loops: None }
    }

    /// The loops under way, for entering or leaving one.
    fn loops(&mut self) -> &mut Vec<Loop> {
        self.loops.get_or_insert_with(Default::default)
    }

    /// The innermost loop under way.
    fn innermost(&mut self) -> &mut Loop {
        self.loops().last_mut().expect("a loop was entered")
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Runnable,
    /// Waiting for the event it posted (`!g`, `?g`) to be handled.
    AwaitingPlan,
    /// Waiting for a durative action.
    AwaitingAction(u64),
    /// Waiting (`.wait(ms)`) until the clock reads this many milliseconds.
    AwaitingTime(u64),
    /// Waiting for an event (`.wait({+b})`; see `wait.rs`).
    AwaitingEvent,
}

/// A loop under way in a frame (`while`, `for`).
#[derive(Debug, Clone)]
struct Loop {
    /// The bindings when the loop was entered: each iteration starts from them.
    start: Bindings,
    /// A `for`'s solutions not yet run.
    solutions: VecDeque<Bindings>,
}

/// What the engine knows of time: set by the host before each cycle.
#[derive(Debug, Clone, Copy, Default)]
pub struct Clock {
    /// Match (or run) time in milliseconds: `.wait`, `.time`.
    pub ms: u64,
    /// What `.nano_time` answers: match time in a match, the wall clock in `profeta run`.
    pub nanos: i64,
}

#[derive(Debug)]
struct Intention {
    frames: Vec<Frame>,
    state: State,
    /// A plan selected and not yet run, standing for the frame on top of `frames`
    /// (`deferred.rs`).
    deferred: Option<deferred::Deferred>,
}

/// An AgentSpeak agent: knowledge, plan library, events and intentions.
pub struct Agent {
    /// Beliefs and names.
    pub knowledge: Knowledge,
    name: String,
    quotas: Quotas,
    /// A quota exceeded mid-cycle, reported when the cycle ends.
    breach: Option<Fault>,
    /// Beliefs tried against context literals in this cycle (counted where the agent is only
    /// read: the solver's loop).
    matches: std::cell::Cell<usize>,
    program: Program,
    events: queue::Events,
    intentions: intentions::Intentions,
    runnable: VecDeque<u64>,
    /// Durative actions under way: ticket -> (intention, the action as traced).
    pending_actions: BTreeMap<u64, (u64, String)>,
    next_id: u64,
    cycles: u64,
    trace: Vec<Trace>,
    /// Set by `.stopMAS`: the agent does nothing more.
    stopped: bool,
    clock: Clock,
    /// The state of `.random`'s generator.
    random: u64,
    /// Intentions waiting for an event, by id.
    waiters: BTreeMap<u64, wait::Waiter>,
    /// Intentions asleep in `.wait(ms)`, by wake-up time; an entry whose intention has
    /// moved on since is stale and skipped.
    sleepers: std::collections::BTreeSet<(u64, u64)>,
    /// Replaced selection functions; `None` is Jason's, without the cost of asking.
    selection: Option<Box<dyn Selection>>,
    /// Whether the trace says how the agent reasons (events, plans selected, intentions,
    /// belief changes), not only what it does; see [`Agent::set_detailed_trace`].
    detailed: bool,
    spare: Spare,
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
        let mut program = Program::compile(agent, &mut knowledge.symbols);
        solve::mark_loop_contexts(&mut program);
        let mut me = Agent {
            knowledge,
            name: name.to_string(),
            quotas,
            breach: None,
            matches: Default::default(),
            program,
            events: Default::default(),
            intentions: Default::default(),
            runnable: VecDeque::new(),
            pending_actions: BTreeMap::new(),
            next_id: 1,
            cycles: 0,
            trace: Vec::new(),
            stopped: false,
            clock: Clock::default(),
            random: 0,
            waiters: BTreeMap::new(),
            sleepers: Default::default(),
            selection: None,
            detailed: true,
            spare: Spare::default(),
        };
        me.keep_only_goals_that_fit();
        // As Jason: initial beliefs keep their source order (each `+b` adds at the front, so
        // they go in last first) and raise events, handled before the initial goals.
        for belief in me.program.beliefs.clone().into_iter().rev() {
            let (belief, annots) = me.knowledge.sourced(belief, Source::Agent);
            me.knowledge.add_with(belief, annots, false);
        }
        me.knowledge
            .take_changes()
            .into_iter()
            .rev()
            .for_each(|change| me.knowledge.replay(change));
        me.raise_belief_events();
        for goal in me.program.goals.clone() {
            me.post_goal(goal);
        }
        Ok(me)
    }

    /// Sets what the clock reads from now on (`.wait`, `.time`, `.nano_time`).
    pub fn set_clock(&mut self, clock: Clock) {
        self.clock = clock;
    }

    /// Whether the trace records how the agent reasons ([`Trace::Event`], `BeliefAdded`,
    /// `BeliefRemoved`, `PlanSelected`, `IntentionStarted`, `Suspended`, `Resumed`, `Ended`),
    /// as replays need; on by default. Off, it records only what the agent does (actions,
    /// prints, warnings, failures, `.stopMAS`), and no reasoning step formats a term.
    pub fn set_detailed_trace(&mut self, detailed: bool) {
        self.detailed = detailed;
    }

    /// Records the trace entry `entry` builds, if the trace is detailed.
    #[inline(always)]
    fn detail(&mut self, entry: impl FnOnce(&Agent) -> Trace) {
        if self.detailed {
            let entry = entry(self);
            self.trace.push(entry);
        }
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
        &self.program
    }

    /// Reasoning cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Takes what happened since the last call.
    pub fn take_trace(&mut self) -> Vec<Trace> {
        std::mem::take(&mut self.trace)
    }

    /// Whether anything happened since the last [`Agent::take_trace`] (most cycles of an
    /// untraced run record nothing: a host can skip taking the empty trace).
    pub fn has_trace(&self) -> bool {
        !self.trace.is_empty()
    }

    /// The live intentions, in id order: what each one is doing, plan by plan. Formats every
    /// frame's event: meant for keyframes and inspection, not for every cycle.
    pub fn intentions(&self) -> Vec<IntentionView> {
        let frame = |frame: &Frame| {
            let plan = &self.program.plans[frame.plan as usize];
            let trigger = instantiate(&plan.trigger, &frame.env);
            FrameView {
                plan: frame.plan as usize,
                event: self.show_event(plan.op, plan.kind, &trigger),
                // `pc` stays on a running step (a pending action, a posted goal, a belief
                // change whose plan runs on top) until it is done: see `advance`.
                step: frame.pc,
            }
        };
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
                stack: (intention.frames.iter().map(frame))
                    .chain(intention.deferred.as_ref().map(|kept| {
                        let plan = &self.program.plans[kept.plan as usize];
                        let event =
                            self.show_event(plan.op, plan.kind, &kept.trigger(&self.events));
                        FrameView { plan: kept.plan as usize, event, step: kept.pc }
                    }))
                    .collect(),
            })
            .collect()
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
        let (atom, links) = compact(&goal);
        let (op, kind) = (TriggerOp::Add, TriggerKind::Achieve);
        let (atom, annots) = self.knowledge.goal_annots(atom);
        let Some(formula) = Formula::of(atom.clone()) else {
            let shown = goal.show(&self.knowledge.symbols);
            self.trace.push(Trace::Warning(format!("`{shown}` is not a goal: not posted")));
            return;
        };
        self.detail(|me| Trace::Event(me.show_event(op, kind, &atom)));
        self.notify_waiters(op, kind, &atom);
        let atom = formula;
        let links = links.into();
        let event = Event {
            op,
            kind,
            atom,
            links,
            intention: None,
            result: None,
            annots,
            first_plan: None,
        };
        self.events.push_back(event);
    }

    /// A perception: adds a belief (raising `+b` if it is new), annotated `source(percept)`.
    pub fn perceive(&mut self, belief: Term) {
        let (belief, annots) = self.knowledge.sourced(belief, Source::Percept);
        self.knowledge.add_with(belief, annots, false);
        self.raise_belief_events();
    }

    /// A perception: removes the first belief unifying with `pattern` (raising `-b`).
    pub fn forget(&mut self, pattern: &Term) {
        self.knowledge.remove_matching(pattern, &mut Bindings::new());
        self.raise_belief_events();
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

    /// One reasoning cycle: handle one event, then run one step of one intention. Returns
    /// whether anything happened.
    ///
    /// A fault from the environment, or a [`Quotas`] limit exceeded during the cycle, stops the
    /// agent: the error says which limit, by how much, and where.
    pub fn cycle(&mut self, env: &mut dyn Environment) -> Result<bool, Fault> {
        if self.stopped {
            return Ok(false);
        }
        self.cycles += 1;
        self.knowledge.added = 0;
        self.matches.set(0);
        self.wake_sleepers(env)?;
        let mut worked = false;
        // While an `@l[atomic]` plan runs, its intention is the only one to advance, and only
        // its own events are handled.
        let atomic = self.atomic_intention();
        // The usual loop step, a plan of one goal run straight from its event, when the
        // cycle would run it at once and nothing is traced or waited for.
        let plain = atomic.is_none() && self.selection.is_none() && !self.detailed;
        let quiet = self.runnable.is_empty() && self.waiters.is_empty();
        if plain && quiet && self.program.has_shortcuts && self.handle_by_shortcut() {
            return self.check_quotas("").map(|()| true);
        }
        if plain && quiet && self.program.has_counters && self.handle_by_counter() {
            return self.check_quotas("").map(|()| true);
        }
        let event = match atomic {
            Some(a) => self.events.iter().position(|e| e.intention() == Some(a)),
            None => self.choose_event(),
        };
        // The chosen event is taken from the front: an event is large, and taken out by two
        // ways it would be copied twice (a selection function choosing another moves it
        // to the front first).
        if let Some(i @ 1..) = event {
            self.events.move_to_front(i);
        }
        if event.is_some() && !self.events.is_empty() {
            // The intention the event's plan goes on is the one to run next when nothing
            // else is runnable (and no selection function decides).
            let next = self.runnable.is_empty() && atomic.is_none() && self.selection.is_none();
            worked = true;
            // When it is not, a plan with a shortcut is kept on it, its event left in place.
            if next || !self.defer_by_shortcut() {
                let event = self.events.pop_front().expect("checked");
                match self.handle(event, next, env)? {
                    Handled::Queued => {}
                    Handled::Stepped => return self.check_quotas("").map(|()| true),
                    Handled::Next(id) => {
                        self.execute(id, env)?;
                        return self.check_quotas("").map(|()| true);
                    }
                }
            }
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
            self.execute(id, env)?;
            worked = true;
        }
        self.check_quotas("")?;
        Ok(worked)
    }

    fn choose_event(&mut self) -> Option<usize> {
        let Some(selection) = self.selection.as_mut() else {
            return (!self.events.is_empty()).then_some(0);
        };
        if self.events.is_empty() {
            return None;
        }
        let atoms: Vec<Term> = self.events.iter().map(|e| e.atom.to_term()).collect();
        let info: Vec<EventInfo<'_>> = (self.events.iter().zip(&atoms))
            .map(|(e, atom)| EventInfo { op: e.op, kind: e.kind, atom, intention: e.intention() })
            .collect();
        Some(selection.event(&info).min(self.events.len() - 1))
    }

    fn choose_intention(&mut self) -> Option<usize> {
        let Some(selection) = self.selection.as_mut() else {
            return (!self.runnable.is_empty()).then_some(0);
        };
        if self.runnable.is_empty() {
            return None;
        }
        let runnable: Vec<u64> = self.runnable.iter().copied().collect();
        Some(selection.intention(&runnable).min(runnable.len() - 1))
    }

    /// Replaces the selection functions (Jason's by default).
    pub fn set_selection(&mut self, selection: Box<dyn Selection>) {
        self.selection = Some(selection);
    }

    /// The intention running an atomic plan, if any (the oldest, should there be several).
    fn atomic_intention(&self) -> Option<u64> {
        if !self.program.has_atomic {
            return None;
        }
        let atomic =
            |i: &Intention| i.frames.iter().any(|f| self.program.plans[f.plan as usize].atomic);
        self.intentions.iter().find(|(_, i)| atomic(i)).map(|(id, _)| *id)
    }

    /// Checks the counting quotas; `place` (e.g. " in action flood") says where, when known.
    #[inline(always)]
    fn check_quotas(&mut self, place: &str) -> Result<(), Fault> {
        let q = &self.quotas;
        // The usual case, every count well within its limit, without building the list.
        if self.breach.is_none()
            && self.events.len() <= q.events
            && self.intentions.len() <= q.intentions
            && self.knowledge.beliefs.len() <= q.beliefs
            && self.knowledge.added <= q.beliefs_per_cycle
        {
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

    /// Faults if `term`, which intention `id` is about to store or post, is over the size
    /// quota; otherwise says whether it is ground.
    #[inline]
    fn check_size(&self, term: &Term, id: u64) -> Result<bool, Fault> {
        // A constant, the usual atom goal, is within any quota.
        if term.is_constant() && self.quotas.term_nodes >= 1 && self.quotas.term_depth >= 1 {
            return Ok(true);
        }
        self.check_extent(term, id)
    }

    /// [`Agent::check_size`] for a term that has parts.
    fn check_extent(&self, term: &Term, id: u64) -> Result<bool, Fault> {
        let (nodes, depth) = (self.quotas.term_nodes, self.quotas.term_depth);
        let place = || format!(" in `{}`", self.program.plans[self.top(id).plan as usize].source);
        match term.extent(nodes, depth) {
            e if e.nodes > nodes => Err(self.over("nodes in one term", e.nodes, nodes, &place())),
            e if e.depth > depth => {
                Err(self.over("levels of nesting in one term", e.depth, depth, &place()))
            }
            e => Ok(e.ground),
        }
    }

    fn over(&self, what: &str, n: usize, limit: usize, place: &str) -> Fault {
        let name = &self.name;
        Fault(format!("strategy `{name}` exceeded its limit of {limit} {what} ({n}{place})"))
    }

    fn start_intention(&mut self) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        let intention = Intention { frames: Vec::new(), state: State::Runnable, deferred: None };
        self.intentions.insert(id, intention);
        self.detail(|_| Trace::IntentionStarted(id));
        id
    }

    /// Pushes `frame` on intention `id`, which becomes runnable: queued to run, unless the
    /// caller runs its step at once (`queue` false).
    fn push_frame(&mut self, id: u64, frame: Frame, queue: bool) {
        let intention = self.intentions.get_mut(&id).expect("live intention");
        intention.frames.push(frame);
        intention.state = State::Runnable;
        let (depth, top) =
            (intention.frames.len(), intention.frames[intention.frames.len() - 1].plan);
        if queue {
            self.runnable.push_back(id);
        }
        self.check_depth(id, depth, top);
    }

    /// Records a breach if intention `id`'s stack, `depth` plans with plan `top` on top, is
    /// deeper than the quota.
    #[inline]
    fn check_depth(&mut self, id: u64, depth: usize, top: u32) {
        if depth > self.quotas.stack_depth && self.breach.is_none() {
            self.too_deep(id, depth, top);
        }
    }

    #[cold]
    fn too_deep(&mut self, id: u64, depth: usize, top: u32) {
        let place = format!(" in intention {id}, at `{}`", self.program.plans[top as usize].source);
        let limit = self.quotas.stack_depth;
        self.breach = Some(self.over("plans on an intention's stack", depth, limit, &place));
    }

    /// Runs the next step of intention `id`'s top plan.
    fn execute(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        let Some((at, intention)) = self.intentions.find(id) else {
            return Ok(());
        };
        let Some(frame) = intention.frames.last().filter(|_| intention.deferred.is_none()) else {
            return self.run_deferred(id, at, env);
        };
        let plan: &Plan = &self.program.plans[frame.plan as usize];
        // The usual steps read their term only to build a formula: no need to hold on to
        // the body while they run.
        match plan.body.get(frame.pc) {
            Some(Step::Achieve(goal)) => {
                if let Some(atom) = flat_goal(goal, &frame.env) {
                    return self.post_flat(id, atom, env);
                }
                let atom = instantiate(&goal.term, &frame.env);
                return self.post_subgoal(id, TriggerKind::Achieve, atom, env);
            }
            Some(Step::AddBelief { belief, last }) => {
                let last = *last;
                let belief = goal_formula(belief, &frame.env, &mut self.spare);
                return self.add_belief(id, belief, last, env);
            }
            Some(Step::ReplaceBelief(belief)) => {
                if let Some(template) = &belief.template {
                    if self.rewritten_in_place(template)
                        && rewrite(&mut self.knowledge, template, &frame.env)
                    {
                        return self.advance(id, env);
                    }
                    if let Some(args) = template.args(&frame.env) {
                        return self.replace_belief_args(id, template.functor(), args, env);
                    }
                }
                let belief = goal_formula(belief, &frame.env, &mut self.spare);
                return self.replace_belief(id, belief, env);
            }
            _ => {}
        }
        let body = plan.body.clone();
        let Some(step) = body.get(frame.pc) else {
            return self.advance_finished(id, env);
        };
        match step {
            Step::Act { id: action, args } => self.act(id, *action, args, env)?,
            Step::Achieve(_) | Step::AddBelief { .. } | Step::ReplaceBelief(_) => {
                unreachable!("run above")
            }
            Step::Test(pattern) => self.test(id, pattern, env)?,
            Step::DelBelief(pattern) => {
                let mut frame_env = std::mem::take(&mut self.top_mut(id).env);
                let pattern = instantiate(pattern, &frame_env);
                self.knowledge.remove_matching(&pattern, &mut frame_env);
                self.top_mut(id).env = frame_env;
                if !self.raise_belief_events_in(Some(id)) {
                    self.advance(id, env)?;
                }
            }
            Step::Check(expr) => {
                let intention = self.intentions.get_mut(&id).expect("live intention");
                let frame = intention.frames.last_mut().expect("intention has a frame");
                let symbols = &self.knowledge.symbols;
                if relation(expr, &mut frame.env, &mut Vec::new(), symbols) == Some(true) {
                    self.advance(id, env)?;
                } else {
                    let shown = instantiate(expr, &self.top(id).env);
                    let reason = format!("{} does not hold", shown.show(&self.knowledge.symbols));
                    self.fail(id, reason, None, env)?;
                }
            }
            other => self.execute_extended(id, other, env)?,
        }
        Ok(())
    }

    /// Whether `-+b` by `template` may be written in place, if its belief is alone in its
    /// group ([`rewrite`]): nothing would see the change, and it is within the size quota.
    #[inline]
    fn rewritten_in_place(&self, template: &Template) -> bool {
        self.flat_fits(template.arity()) && self.unheard(template.signature())
    }

    /// `+b` (`+>b` if `last`), `belief` instantiated.
    fn add_belief(
        &mut self,
        id: u64,
        belief: Term,
        last: bool,
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        if !self.check_size(&belief, id)? {
            let shown = belief.show(&self.knowledge.symbols);
            return self.fail(id, format!("+{shown}: belief is not ground"), None, env);
        }
        let (belief, annots) = self.knowledge.sourced(belief, Source::Agent);
        self.knowledge.add_with(belief, annots, last);
        if !self.raise_belief_events_in(Some(id)) {
            self.advance(id, env)?;
        }
        Ok(())
    }

    fn top(&self, id: u64) -> &Frame {
        self.intentions[&id].frames.last().expect("intention has a frame")
    }

    fn top_mut(&mut self, id: u64) -> &mut Frame {
        let intention = self.intentions.get_mut(&id).expect("live intention");
        intention.frames.last_mut().expect("intention has a frame")
    }

    fn act(
        &mut self,
        id: u64,
        action: u32,
        args: &[Term],
        env: &mut dyn Environment,
    ) -> Result<(), Fault> {
        let frame_env = &self.top(id).env;
        let args: Vec<Term> = args.iter().map(|a| instantiate(a, frame_env)).collect();
        for arg in &args {
            self.check_size(arg, id)?;
        }
        let decl = &self.program.actions[action as usize];
        let call = Term::structure(self.knowledge.symbols.intern(&decl.name), args.clone());
        let shown = call.show(&self.knowledge.symbols).to_string();
        let ticket = self.next_id;
        self.next_id += 1;
        self.trace.push(Trace::Action { intention: id, ticket, action: shown.clone() });
        let request = ActionRequest { id: action, decl, args: &args, ticket };
        let outcome = env.act(&mut self.knowledge, request)?;
        self.raise_belief_events();
        self.check_quotas(&format!(" in action {}", self.program.actions[action as usize].name))?;
        match outcome {
            Outcome::Done => {
                self.trace.push(Trace::ActionDone { ticket, action: shown });
                self.advance(id, env)?;
            }
            Outcome::Failed(reason) => {
                let why = format!("action {shown} failed: {reason}");
                self.trace.push(Trace::ActionFailed { ticket, action: shown, reason });
                self.fail(id, why, None, env)?;
            }
            Outcome::Pending => {
                let reason = shown.clone();
                self.detail(|_| Trace::IntentionSuspended { intention: id, reason });
                self.pending_actions.insert(ticket, (id, shown));
                self.intentions.get_mut(&id).expect("live").state = State::AwaitingAction(ticket);
            }
        }
        Ok(())
    }

    /// `?b`: the belief base first, then `+?b` plans, else failure.
    fn test(&mut self, id: u64, pattern: &Term, env: &mut dyn Environment) -> Result<(), Fault> {
        let mut frame_env = std::mem::take(&mut self.top_mut(id).env);
        let pattern = instantiate(pattern, &frame_env);
        // The beliefs and the rules, as in a context.
        let query = [crate::program::Literal::Belief(pattern.clone())];
        let found = self.solve_first(&query, &mut frame_env, env, solve::Where::TestGoal);
        self.top_mut(id).env = frame_env;
        if found? {
            return self.advance(id, env);
        }
        let relevant = signature(&pattern).is_some_and(|sig| {
            !self.program.relevant(&(TriggerOp::Add, TriggerKind::Test, sig)).is_empty()
        });
        if !relevant {
            let shown = pattern.show(&self.knowledge.symbols);
            let reason = format!("test goal ?{shown} failed: no such belief and no +? plan");
            return self.fail(id, reason, None, env);
        }
        self.post_subgoal(id, TriggerKind::Test, pattern, env)
    }

    /// Moves past the current step, then pops every plan that has finished.
    fn advance(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        let intention = self.intentions.get_mut(&id).expect("live intention");
        let top = intention.frames.last_mut().expect("intention has a frame");
        top.pc += 1;
        // The usual case, a step with another after it, without a second lookup.
        if top.pc < self.program.plans[top.plan as usize].body.len() {
            intention.state = State::Runnable;
            self.runnable.push_back(id);
            return Ok(());
        }
        self.advance_finished(id, env)
    }

    /// Pops finished plans, flowing each one's bindings back into the `!g` / `?g` step that
    /// posted it; requeues the intention, or ends it when its last plan is done.
    fn advance_finished(&mut self, id: u64, env: &mut dyn Environment) -> Result<(), Fault> {
        loop {
            let intention = self.intentions.get_mut(&id).expect("live intention");
            let top = intention.frames.last().expect("intention has a frame");
            let plan = &self.program.plans[top.plan as usize];
            if top.pc < plan.body.len() {
                intention.state = State::Runnable;
                self.runnable.push_back(id);
                return Ok(());
            }
            let done = intention.frames.pop().expect("checked");
            let Some(caller) = intention.frames.last_mut() else {
                self.intentions.remove(&id);
                self.detail(|_| Trace::IntentionEnded(id));
                return Ok(());
            };
            let result = match done.result {
                Some(result) => result,
                None => export(&plan.trigger, plan.vars, &done.links, &done.env, caller),
            };
            self.spare.keep(done.env);
            let posted = match &self.program.plans[caller.plan as usize].body[caller.pc] {
                Step::Achieve(goal) => instantiate(&goal.term, &caller.env),
                Step::Test(t) => instantiate(t, &caller.env),
                // A `+b` / `-b` plan run in the intention that changed the belief: nothing
                // flows back.
                Step::AddBelief { .. }
                | Step::DelBelief(_)
                | Step::ReplaceBelief(_)
                | Step::Internal { .. } => {
                    caller.pc += 1;
                    continue;
                }
                _ => unreachable!("a subplan is only pushed for a goal or belief step"),
            };
            // A goal's own annotations (`!g(1)[foo]`) went with its event, which the plan's
            // trigger matched; what flows back is the formula.
            let posted = match posted {
                Term::Annotated(annotated) => annotated.term.clone(),
                posted => posted,
            };
            if !unify(&posted, &result, &mut caller.env, &mut Vec::new()) {
                let reason = "the finished subgoal does not unify with its goal".to_string();
                return self.fail(id, reason, None, env);
            }
            caller.pc += 1;
        }
    }
}

/// `-+b` by `template` in `env` written over the lone belief of its signature, when it is one
/// ([`Knowledge::rewrite_lone_unheard`]: a counter churned in a loop); the caller has checked
/// [`Agent::rewritten_in_place`]. False, with nothing changed, when it cannot be done so.
#[inline]
fn rewrite(knowledge: &mut Knowledge, template: &Template, env: &Bindings) -> bool {
    let rewritten =
        knowledge.rewrite_lone_unheard(template.signature(), |args| template.rewrite(env, args));
    // (Changes are raised where they are made, so none is left for the step to raise.)
    debug_assert!(!knowledge.has_changes());
    rewritten
}

/// A finished (or failed) plan's trigger with its bindings, in the caller's variable space:
/// slots the plan inherited from the caller map back to the caller's own; variables the plan
/// left unbound become fresh caller slots (one per variable).
fn export(trigger: &Term, base: u32, links: &[u32], env: &Bindings, caller: &mut Frame) -> Term {
    if let Term::Atom(_) = trigger {
        return trigger.clone();
    }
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
