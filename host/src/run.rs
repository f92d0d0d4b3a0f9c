//! One strategy against one scripted world, cycle by cycle, recording what it does.

use std::time::Instant;

use profeta_engine::{
    ActionRequest, Agent, Clock, Environment, Fault, Knowledge, Outcome, Quotas, Term, Trace,
};

use profeta_syntax as syntax;

use crate::sandbox::{Guest, LogLine};
use crate::scenario::{Perception, Scenario, ScenarioFile};
use crate::terminal::one_line;

/// One line of a run's output, in the order things happened.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Line {
    /// An executed action, in AgentSpeak syntax: `reach_corn("c0")`.
    Action(String),
    /// A line the strategy logged.
    Log(LogLine),
    /// A warning from the engine (e.g. an intention dropped after an unhandled failure).
    Warning(String),
    /// What the engine did (plan selected, intention ended...), with `--trace`.
    Trace(String),
    /// A line the program printed (`.print`).
    Print(String),
}

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Overrides the scenario's cycle limit.
    pub max_cycles: Option<u64>,
    /// Records the engine's trace as [`Line::Trace`].
    pub trace: bool,
    /// Set from another thread to stop the run between two cycles.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// `.nano_time` reads the host's real clock (`profeta run --wall-clock`, for programs that
    /// time themselves). Off, it reads run time: the same inputs always take the same branches.
    pub wall_clock: bool,
    /// The most bytes of report lines kept (each its text plus
    /// [`RECORD_OVERHEAD`](crate::sandbox::RECORD_OVERHEAD)); past it the strategy faults.
    /// `None`: no limit (the benchmarks).
    pub record_bytes: Option<u64>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum End {
    /// Nothing left to do and no perception still to come.
    Idle,
    /// The cycle limit was reached.
    CycleLimit,
    /// The strategy faulted (trap, budget) or the scenario was inconsistent.
    Fault(String),
    /// Stopped from outside ([`Options::stop`]).
    Stopped,
    /// The program ended the run (`.stopMAS`).
    Finished,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct Report {
    /// Everything, in order.
    pub lines: Vec<Line>,
    /// Reasoning cycles the scenario went through (idle ones it skipped count too).
    pub cycles: u64,
    /// How it ended.
    pub end: End,
    /// The beliefs at the end, sorted.
    pub beliefs: Vec<String>,
}

impl Report {
    /// The report as `profeta run` prints it: one line per action, log line, warning and
    /// trace entry, then a two-line summary.
    pub fn render(&self, strategy: &str, scenario: &Scenario) -> String {
        let mut out = String::new();
        for line in &self.lines {
            match line {
                Line::Action(a) => out.push_str(&one_line(a)),
                // Every physical line carries the prefix, so output stays line-oriented.
                Line::Log(l) => {
                    let lines: Vec<String> = (l.message.lines())
                        .map(|m| format!("[{}] {}", l.level, one_line(m)))
                        .collect();
                    out.push_str(&lines.join("\n"));
                }
                // Text that may come from a strategy stays on its line.
                Line::Warning(w) => out.push_str(&format!("[warning] {}", one_line(w))),
                Line::Trace(t) => out.push_str(&format!("[trace] {}", one_line(t))),
                Line::Print(p) => out.push_str(&one_line(p)),
            }
            out.push('\n');
        }
        let how = match &self.end {
            End::Idle => "idle".to_string(),
            End::CycleLimit => "cycle limit reached".to_string(),
            End::Fault(f) => format!("stopped: {}", one_line(f)),
            End::Stopped => "stopped from outside".to_string(),
            End::Finished => "ended by the program (.stopMAS)".to_string(),
        };
        let (actions, cycles) = (self.actions().len(), self.cycles);
        let (strategy, name) = (one_line(strategy), one_line(&scenario.name));
        out.push_str(&format!(
            "-- {strategy} on {name}: {actions} action(s) in {cycles} cycle(s), {how}\n"
        ));
        let beliefs: Vec<String> = self.beliefs.iter().map(|b| one_line(b)).collect();
        out.push_str(&format!("-- beliefs: {}\n", beliefs.join(" ")));
        out
    }

    /// The report of a run with no scenario, as Jason prints a run: what the program printed
    /// (for stdout), and the warnings and, with `--trace`, the trace (for stderr), each line
    /// prefixed with the agent's name.
    pub fn render_program(&self, agent: &str) -> (String, String) {
        let (mut out, mut err) = (String::new(), String::new());
        let agent = one_line(agent);
        for line in &self.lines {
            match line {
                Line::Print(p) => out.push_str(&format!("{}\n", one_line(p))),
                // As Jason's console shows its warnings.
                Line::Warning(w) => err.push_str(&format!("[{agent}] {}\n", one_line(w))),
                Line::Trace(t) => err.push_str(&format!("[{agent}] {}\n", one_line(t))),
                Line::Log(l) => {
                    err.push_str(&format!("[{agent}] [{}] {}\n", l.level, one_line(&l.message)))
                }
                Line::Action(_) => {}
            }
        }
        match &self.end {
            End::Fault(f) => err.push_str(&format!("[{agent}] stopped: {}\n", one_line(f))),
            End::CycleLimit => err.push_str(&format!(
                "[{agent}] stopped at the cycle limit ({} cycles)\n",
                self.cycles
            )),
            _ => {}
        }
        (out, err)
    }

    /// Just the executed actions.
    pub fn actions<'a>(&'a self) -> Vec<&'a str> {
        let action = |l: &'a Line| {
            if let Line::Action(a) = l { Some(a.as_str()) } else { None }
        };
        self.lines.iter().filter_map(action).collect()
    }
}

/// The strategy side of a run: its plan library, and where its Rust actions and guards go.
/// A wasm component ([`Guest`]) or an AgentSpeak source file, which has no Rust side
/// ([`SourceProgram`]).
pub trait Mind {
    /// The strategy's name.
    fn name(&self) -> &str;
    /// Its plan library.
    fn program(&self) -> &syntax::Agent;
    /// Runs Rust action `id`: `Ok(Err(reason))` if it failed.
    fn act(
        &mut self,
        kb: &mut Knowledge,
        id: u32,
        args: &[Term],
    ) -> Result<Result<(), String>, Fault>;
    /// Evaluates Rust guard `id`.
    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault>;
    /// The lines logged since the last call.
    fn take_log(&mut self) -> Vec<LogLine>;
    /// A new reasoning cycle starts at match time `now_ms`.
    fn start_cycle(&mut self, now_ms: u64, cycle: u64);
}

impl Mind for Guest {
    fn name(&self) -> &str {
        Guest::name(self)
    }
    fn program(&self) -> &syntax::Agent {
        Guest::program(self)
    }
    fn act(
        &mut self,
        kb: &mut Knowledge,
        id: u32,
        args: &[Term],
    ) -> Result<Result<(), String>, Fault> {
        Guest::act(self, kb, id, args)
    }
    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault> {
        Guest::guard(self, kb, id, args)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        Guest::take_log(self)
    }
    fn start_cycle(&mut self, now_ms: u64, cycle: u64) {
        Guest::start_cycle(self, now_ms, cycle)
    }
}

/// A program read from AgentSpeak source (`profeta run agent.asl`): plans only, run by the
/// host's engine with nothing sandboxed, since there is no Rust code to call.
pub struct SourceProgram {
    name: String,
    program: syntax::Agent,
}

impl SourceProgram {
    /// Parses `text` (from a file shown as `path` in errors) as the agent `name`.
    pub fn parse(name: &str, path: &str, text: &str) -> Result<SourceProgram, String> {
        let program = syntax::parse_agent(text)
            .map_err(|e| format!("{path}:{}:{}: {}", e.line, e.column, e.message))?;
        Ok(SourceProgram { name: name.to_string(), program })
    }
}

impl Mind for SourceProgram {
    fn name(&self) -> &str {
        &self.name
    }
    fn program(&self) -> &syntax::Agent {
        &self.program
    }
    fn act(&mut self, _: &mut Knowledge, id: u32, _: &[Term]) -> Result<Result<(), String>, Fault> {
        Err(Fault(format!("an AgentSpeak source program has no Rust action #{id}")))
    }
    fn guard(&mut self, _: &mut Knowledge, id: u32, _: &[Term]) -> Result<bool, Fault> {
        Err(Fault(format!("an AgentSpeak source program has no Rust guard #{id}")))
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        Vec::new()
    }
    fn start_cycle(&mut self, _: u64, _: u64) {}
}

/// The environment of a scripted run: Rust actions and guards go to the strategy, every
/// action then to the scenario.
struct ScriptedWorld<'a, M: Mind> {
    guest: &'a mut M,
    scenario: &'a Scenario,
    lines: Vec<Line>,
    budget: Budget,
    /// With [`Options::wall_clock`], when the run started: `.nano_time` reads the real clock.
    started: Option<Instant>,
}

impl<M: Mind> ScriptedWorld<'_, M> {
    fn drain_log(&mut self) -> Result<(), Fault> {
        for line in self.guest.take_log() {
            self.keep(Line::Log(line))?;
        }
        Ok(())
    }

    fn keep(&mut self, line: Line) -> Result<(), Fault> {
        self.budget.charge(&line, self.guest.name())?;
        self.lines.push(line);
        Ok(())
    }
}

/// What is left of a run's byte budget for report lines ([`Options::record_bytes`]).
struct Budget {
    left: Option<u64>,
    limit: u64,
}

impl Budget {
    fn new(limit: Option<u64>) -> Budget {
        Budget { left: limit, limit: limit.unwrap_or(u64::MAX) }
    }

    /// Takes `line`'s bytes from what is left; past the limit, a fault naming it (and the
    /// line is not kept).
    fn charge(&mut self, line: &Line, strategy: &str) -> Result<(), Fault> {
        let Some(left) = self.left.as_mut() else { return Ok(()) };
        let text = match line {
            Line::Action(t) | Line::Warning(t) | Line::Trace(t) | Line::Print(t) => t.len(),
            Line::Log(l) => l.message.len(),
        };
        let weight = text as u64 + crate::sandbox::RECORD_OVERHEAD;
        *left = left.checked_sub(weight).ok_or_else(|| {
            Fault(format!(
                "strategy `{strategy}` exceeded its limit of {} bytes of report (`--limit \
                 record-bytes`)",
                self.limit
            ))
        })?;
        Ok(())
    }
}

impl<M: Mind> Environment for ScriptedWorld<'_, M> {
    fn act(&mut self, kb: &mut Knowledge, request: ActionRequest<'_>) -> Result<Outcome, Fault> {
        let functor = kb.symbols.intern(&request.decl.name);
        let call = Term::structure(functor, request.args.to_vec());
        self.keep(Line::Action(call.show(&kb.symbols).to_string()))?;
        if request.decl.rust {
            let result = self.guest.act(kb, request.id, request.args);
            self.drain_log()?;
            if let Err(reason) = result? {
                return Ok(Outcome::Failed(reason));
            }
        }
        self.scenario.perform(kb, &call).map_err(Fault)
    }

    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault> {
        let result = self.guest.guard(kb, id, args);
        self.drain_log()?;
        result
    }

    fn nano_time(&mut self) -> Option<i64> {
        let elapsed = self.started?.elapsed().as_nanos();
        Some(elapsed.min(i64::MAX as u128) as i64)
    }
}

/// An agent for `guest`'s program within `quotas`, and `file` compiled for it (`path` names
/// the scenario in messages, and in the summary when it has no name).
pub fn prepare(
    guest: &impl Mind,
    file: &ScenarioFile,
    path: &str,
    quotas: Quotas,
) -> Result<(Agent, Scenario), String> {
    let mut agent = Agent::with_quotas(guest.name(), guest.program(), quotas)
        .map_err(|e| format!("strategy `{}`: {e}", guest.name()))?;
    let mut scenario = file.compile(path, &mut agent.knowledge).map_err(|e| e.to_string())?;
    if scenario.name.is_empty() {
        scenario.name = path.to_string();
    }
    Ok((agent, scenario))
}

/// Runs `agent` (whose program came from `guest`) against `scenario` until it is idle, the
/// cycle limit is reached, or something faults.
pub fn run(
    agent: &mut Agent,
    guest: &mut impl Mind,
    scenario: &Scenario,
    options: &Options,
) -> Report {
    for belief in &scenario.beliefs {
        agent.perceive(belief.clone());
    }
    for goal in &scenario.goals {
        agent.post_goal(goal.clone());
    }
    // Only `--trace` shows how the agent reasons: without it, nothing formats a step.
    agent.set_detailed_trace(options.trace);
    let started = options.wall_clock.then(Instant::now);
    let budget = Budget::new(options.record_bytes);
    let mut world = ScriptedWorld { guest, scenario, lines: Vec::new(), budget, started };
    let mut lines = Vec::new();
    // The perceptions in the order they arrive (those of one cycle in file order), taken in
    // turn as the cycles pass.
    let mut arriving: Vec<&Perception> = scenario.perceptions.iter().collect();
    arriving.sort_by_key(|p| p.cycle);
    let mut arriving = arriving.into_iter().peekable();
    let mut end = End::CycleLimit;
    // Time waited for with `.wait` when nothing else could happen (see below).
    let mut skipped = 0;
    let max_cycles = options.max_cycles.unwrap_or(scenario.max_cycles);
    let (mut cycle, mut passed) = (0, 0);
    while cycle < max_cycles {
        if options.stop.as_ref().is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed)) {
            end = End::Stopped;
            break;
        }
        while let Some(p) = arriving.next_if(|p| p.cycle <= cycle) {
            perceive(agent, p);
        }
        let ms = cycle.saturating_mul(scenario.ms_per_cycle).saturating_add(skipped);
        agent.set_clock(Clock { ms });
        world.guest.start_cycle(ms, cycle);
        let mut result = agent.cycle(&mut world).map(drop);
        passed = cycle + 1;
        // Most cycles, unless traced, print and do nothing the world sees.
        if agent.has_trace() || !world.lines.is_empty() {
            let happened = std::mem::take(&mut world.lines);
            let trace = (agent.take_trace(), options.trace);
            let kept = merge(trace, happened, agent, &mut world.budget, &mut lines);
            result = result.and(kept);
        }
        if let Err(fault) = result {
            end = End::Fault(fault.0);
            break;
        }
        if agent.is_stopped() {
            end = End::Finished;
            break;
        }
        cycle += 1;
        if !agent.is_idle() {
            continue;
        }
        let wake = agent.next_wake();
        match arriving.peek() {
            // Every perception has arrived and nothing else will happen but wake-ups: time
            // jumps to the first of them rather than cycles passing one by one.
            None => match wake {
                Some(wake) => {
                    skipped += wake.saturating_sub(ms).saturating_sub(scenario.ms_per_cycle)
                }
                None => {
                    end = End::Idle;
                    break;
                }
            },
            // Idle cycles change nothing but the clock: the run goes straight to the cycle
            // of the next perception, or of the first wake-up if that comes sooner.
            Some(next) => {
                let mut to = next.cycle;
                if let (Some(wake), per @ 1..) = (wake, scenario.ms_per_cycle) {
                    to = to.min(wake.saturating_sub(skipped).div_ceil(per));
                }
                cycle = cycle.max(to);
            }
        }
    }
    // The cycles the scenario passed through, run or skipped as idle.
    let cycles = if end == End::CycleLimit { max_cycles } else { passed };
    let beliefs = agent.knowledge.beliefs.to_strings(&agent.knowledge.symbols);
    Report { lines, cycles, end, beliefs }
}

/// Hands the agent what arrives with `p`.
fn perceive(agent: &mut Agent, p: &Perception) {
    p.remove.iter().for_each(|pattern| agent.forget(pattern));
    p.add.iter().for_each(|belief| agent.perceive(belief.clone()));
    p.goals.iter().for_each(|goal| agent.post_goal(goal.clone()));
}

/// Puts one cycle's engine trace (and whether all of it is shown) and the world's lines
/// (actions and the logs that follow them, already charged to `budget`) in the order they
/// happened: the world's lines are cut at each action, and each piece goes where the trace
/// says that action was issued. The trace's lines are charged as they go in; past the budget
/// the rest of the trace is dropped, with the fault.
fn merge(
    (trace, all): (Vec<Trace>, bool),
    world: Vec<Line>,
    agent: &Agent,
    budget: &mut Budget,
    out: &mut Vec<Line>,
) -> Result<(), Fault> {
    let mut world = world.into_iter().peekable();
    // Logs before the first action come from guards, evaluated while selecting plans.
    while let Some(line) = world.next_if(|l| !matches!(l, Line::Action(_))) {
        out.push(line);
    }
    let mut kept = Ok(());
    for entry in trace {
        if let Trace::Action { .. } = entry {
            out.extend(world.next());
            while let Some(line) = world.next_if(|l| !matches!(l, Line::Action(_))) {
                out.push(line);
            }
            continue;
        }
        let Some(line) = trace_line(entry, agent, all).filter(|_| kept.is_ok()) else { continue };
        kept = budget.charge(&line, agent.name());
        if kept.is_ok() {
            out.push(line);
        }
    }
    out.extend(world);
    kept
}

fn trace_line(entry: Trace, agent: &Agent, all: bool) -> Option<Line> {
    let text = match entry {
        Trace::Warning(w) => return Some(Line::Warning(w)),
        Trace::Print(p) => return Some(Line::Print(p)),
        _ if !all => return None,
        Trace::PlanSelected { event, plan, intention } => {
            let source = &agent.program().plans[plan].source;
            format!("intention {intention}: {event} selects plan {plan}: {source}")
        }
        Trace::IntentionStarted(i) => format!("intention {i} started"),
        Trace::IntentionEnded(i) => format!("intention {i} ended"),
        Trace::GoalFailed { goal, reason } => format!("{goal} failed: {reason}"),
        Trace::ActionFailed { action, reason, .. } => format!("action {action} failed: {reason}"),
        Trace::BeliefAdded(b) => format!("+{b}"),
        Trace::BeliefRemoved(b) => format!("-{b}"),
        Trace::Action { .. }
        | Trace::IntentionDropped { .. }
        | Trace::Event(_)
        | Trace::ActionDone { .. }
        | Trace::IntentionSuspended { .. }
        | Trace::IntentionResumed(_)
        | Trace::Stopped => return None,
    };
    Some(Line::Trace(text))
}
