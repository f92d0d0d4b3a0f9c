//! A store's data and the host side of the profeta imports (`knowledge`, `log`, `clock`; the
//! robot's are in `robot.rs`).

use super::limiter::StrategyLimiter;
use profeta_engine::{Knowledge, Term};
use wasmtime::component::ResourceTable;
use wasmtime_wasi::p2::pipe::MemoryOutputPipe;
use wasmtime_wasi::{WasiCtx, WasiCtxView, WasiView};

use super::bindings::profeta::strategy::{clock, knowledge, log, types};
use super::convert;
use super::robot::RobotLink;

/// One line a strategy logged (through `profeta:strategy/log`, or on stdout/stderr).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogLine {
    /// `debug`, `info`, `warn`, `error`, `stdout` or `stderr`.
    pub level: &'static str,
    /// The text.
    pub message: String,
}

/// What one store holds: WASI's context, the limits, and what the profeta imports work on.
pub struct GuestState {
    pub(super) wasi: WasiCtx,
    pub(super) table: ResourceTable,
    pub(super) limits: StrategyLimiter,
    /// The agent's knowledge, moved in for the duration of a call.
    pub(super) knowledge: Knowledge,
    pub(super) log: Vec<LogLine>,
    log_bytes: usize,
    log_cap: usize,
    /// The guest's stdout and stderr, and how much of each was already turned into lines.
    pipes: [(MemoryOutputPipe, usize, &'static str); 2],
    pub(super) now_ms: u64,
    pub(super) cycle: u64,
    /// Host-side work (beliefs looked at) done for the current call, and its budget.
    pub(super) host_work: u64,
    pub(super) host_work_cap: u64,
    /// The most nodes a term from the guest may have.
    term_nodes: usize,
    term_bytes: usize,
    /// The robot as the guest reaches it: the latest readings and the commands queued.
    pub(super) robot: RobotLink,
    /// What WASI's clocks read (set with `now_ms`).
    pub(super) clock: super::match_time::MatchClock,
}

impl GuestState {
    pub(super) fn new(
        wasi: WasiCtx,
        limits: StrategyLimiter,
        log_cap: usize,
        pipes: [MemoryOutputPipe; 2],
    ) -> Self {
        let [stdout, stderr] = pipes;
        GuestState {
            wasi,
            table: ResourceTable::new(),
            limits,
            knowledge: Knowledge::default(),
            log: Vec::new(),
            log_bytes: 0,
            log_cap,
            pipes: [(stdout, 0, "stdout"), (stderr, 0, "stderr")],
            now_ms: 0,
            cycle: 0,
            host_work: 0,
            host_work_cap: u64::MAX,
            term_nodes: usize::MAX,
            term_bytes: usize::MAX,
            robot: RobotLink::default(),
            clock: Default::default(),
        }
    }

    /// Limits the terms the guest may send to `nodes` nodes and `bytes` bytes; the resource
    /// table (streams and the like a guest can open) to a small size too.
    pub(super) fn set_term_limit(&mut self, nodes: usize, bytes: usize) {
        self.term_nodes = nodes;
        self.term_bytes = bytes;
        self.table.set_max_capacity(1024);
    }

    /// Refuses a term over the size limits before any work is spent on it, and charges the
    /// host work it costs: one unit for each 64 bytes, so that sending a large term again and
    /// again runs out of the call's budget at the same call in every run.
    fn sized(&mut self, term: &types::Term) -> wasmtime::Result<()> {
        if term.len() > self.term_nodes {
            let (n, limit) = (term.len(), self.term_nodes);
            return Err(trap(format!("sent a term of {n} nodes, over the limit of {limit}")));
        }
        let text = |node: &types::Node| match node {
            types::Node::Atom(s) | types::Node::Str(s) => s.len(),
            types::Node::Compound(f) => f.name.len(),
            _ => 0,
        };
        let bytes = term.iter().map(|n| 16 + text(n)).sum::<usize>();
        if bytes > self.term_bytes {
            let limit = self.term_bytes;
            return Err(trap(format!("sent a term of {bytes} bytes, over the limit of {limit}")));
        }
        self.charge(bytes / 64)
    }

    /// A term the guest sends to be stored: interned.
    fn read(&mut self, term: &types::Term) -> wasmtime::Result<Term> {
        self.sized(term)?;
        let term = convert::syntax_from_wit(term).map_err(malformed)?;
        Ok(Term::from_syntax(&term, &mut self.knowledge.symbols))
    }

    /// A pattern the guest sends to be matched: variables renumbered densely (their numbers
    /// are the guest's, and would size the bindings), names looked up but never interned
    /// (`None`: it names something no belief has, so it matches nothing).
    fn pattern(&mut self, term: &types::Term) -> wasmtime::Result<Option<Term>> {
        self.sized(term)?;
        let term = convert::syntax_from_wit(term).map_err(malformed)?;
        // Looked up only, never iterated.
        let mut seen: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
        let dense = term.map_vars(&mut |v| {
            let next = seen.len() as u32;
            profeta_syntax::Term::Var(*seen.entry(v).or_insert(next))
        });
        Ok(Term::from_syntax_known(&dense, &self.knowledge.symbols))
    }

    /// Charges `units` of host work to the current call; traps past the budget, so a guest
    /// cannot spend unmetered host time (fuel counts only wasm instructions).
    pub(super) fn charge(&mut self, units: usize) -> wasmtime::Result<()> {
        self.host_work += units as u64 + 1;
        if self.host_work > self.host_work_cap {
            let cap = self.host_work_cap;
            return Err(trap(format!(
                "exceeded its budget of {cap} units of host work per call (belief-base \
                 operations, and a unit for each 64 bytes of the terms it sends)"
            )));
        }
        Ok(())
    }

    /// Whether the guest filled its stdout or stderr pipe (writes then fail inside the guest).
    pub(super) fn output_full(&self) -> bool {
        self.pipes.iter().any(|(pipe, _, _)| pipe.contents().len() >= self.log_cap)
    }

    /// Keeps a log line, or traps once the run's log budget is spent.
    fn push_log(&mut self, level: &'static str, message: String) -> wasmtime::Result<()> {
        // A line costs its length plus one, so empty lines are not free.
        self.log_bytes += message.len() + 1;
        if self.log_bytes > self.log_cap {
            return Err(trap(format!("exceeded its log budget of {} bytes", self.log_cap)));
        }
        self.log.push(LogLine { level, message });
        Ok(())
    }

    /// Turns complete lines the guest printed since the last call into log lines.
    pub(super) fn collect_output(&mut self) -> wasmtime::Result<()> {
        for i in 0..self.pipes.len() {
            let (pipe, seen, level) = &self.pipes[i];
            let contents = pipe.contents();
            let fresh = &contents[*seen..];
            let Some(end) = fresh.iter().rposition(|b| *b == b'\n') else { continue };
            let text = String::from_utf8_lossy(&fresh[..end]).into_owned();
            let level = *level;
            self.pipes[i].1 += end + 1;
            for line in text.lines() {
                self.push_log(level, line.to_string())?;
            }
        }
        Ok(())
    }
}

impl WasiView for GuestState {
    fn ctx(&mut self) -> WasiCtxView<'_> {
        WasiCtxView { ctx: &mut self.wasi, table: &mut self.table }
    }
}

impl GuestState {
    /// How many beliefs a lookup of `pattern` may look at.
    fn candidates(&self, pattern: &Term) -> usize {
        let sig = profeta_engine::belief_base::signature(pattern);
        sig.map_or(0, |sig| self.knowledge.beliefs.candidates(sig).len())
    }
}

fn malformed(e: profeta_syntax::FlatError) -> wasmtime::Error {
    trap(format!("sent a malformed term: {e}"))
}

/// An error that traps the guest; its message completes "strategy `name` ...".
pub(super) fn trap(message: String) -> wasmtime::Error {
    wasmtime::Error::msg(message)
}

impl types::Host for GuestState {}

impl knowledge::Host for GuestState {
    fn query(&mut self, pattern: types::Term) -> wasmtime::Result<Option<types::Term>> {
        self.charge(0)?;
        let Some(pattern) = self.pattern(&pattern)? else { return Ok(None) };
        self.charge(self.candidates(&pattern))?;
        let found = self.knowledge.beliefs.query(&pattern, &mut Vec::new(), &mut Vec::new());
        Ok(found.map(|b| convert::term_to_wit(&b, &self.knowledge.symbols)))
    }

    fn query_all(&mut self, pattern: types::Term) -> wasmtime::Result<Vec<types::Term>> {
        self.charge(0)?;
        let Some(pattern) = self.pattern(&pattern)? else { return Ok(Vec::new()) };
        self.charge(self.candidates(&pattern))?;
        let all = self.knowledge.query_all(&pattern);
        Ok(all.iter().map(|b| convert::term_to_wit(b, &self.knowledge.symbols)).collect())
    }

    fn add_belief(&mut self, belief: types::Term) -> wasmtime::Result<bool> {
        self.charge(1)?;
        if let Err((limit, _)) = self.knowledge.may_add() {
            return Err(trap(format!("exceeded its limit of {limit} beliefs added in one cycle")));
        }
        let belief = self.read(&belief)?;
        if !belief.is_ground() || belief.signature().is_none() {
            let shown = belief.show(&self.knowledge.symbols);
            return Err(trap(format!(
                "tried to add `{shown}`, which is not a ground atomic formula"
            )));
        }
        Ok(self.knowledge.add_from(belief, profeta_engine::Source::Agent))
    }

    fn remove_belief(&mut self, pattern: types::Term) -> wasmtime::Result<bool> {
        self.charge(0)?;
        let Some(pattern) = self.pattern(&pattern)? else { return Ok(false) };
        self.charge(self.candidates(&pattern))?;
        Ok(self.knowledge.remove_matching(&pattern, &mut Vec::new()).is_some())
    }
}

impl log::Host for GuestState {
    fn write(&mut self, level: log::Level, message: String) -> wasmtime::Result<()> {
        let level = match level {
            log::Level::Debug => "debug",
            log::Level::Info => "info",
            log::Level::Warn => "warn",
            log::Level::Error => "error",
        };
        // What the guest printed before this line comes before it.
        self.collect_output()?;
        self.push_log(level, message)
    }
}

impl clock::Host for GuestState {
    fn now_ms(&mut self) -> wasmtime::Result<u64> {
        Ok(self.now_ms)
    }

    fn cycle(&mut self) -> wasmtime::Result<u64> {
        Ok(self.cycle)
    }
}
