//! One strategy instance: guarded calls into the guest.

use profeta_engine::{Fault, Knowledge, Term};
use profeta_syntax as syntax;
use wasmtime::Store;

use profeta_sim::Command;

use super::bindings::{self, profeta::strategy::types};
use super::robot::{Call, Misuse, Readings};
use super::state::{GuestState, LogLine};
use super::{Limits, convert};

/// A loaded strategy instance. After a fault it is never entered again: every later call
/// returns the same fault.
pub struct Guest {
    pub(super) name: String,
    pub(super) store: Store<GuestState>,
    pub(super) bindings: bindings::RobotStrategy,
    pub(super) program: syntax::Agent,
    pub(super) limits: Limits,
    /// Fuel left for the current reasoning cycle.
    pub(super) cycle_fuel: u64,
    pub(super) fault: Option<Fault>,
}

impl Guest {
    /// The strategy's name (its file stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The budgets the strategy runs within.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The program it handed over at load, validated.
    pub fn program(&self) -> &syntax::Agent {
        &self.program
    }

    /// The fault that stopped it, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// Starts a reasoning cycle: sets the match time and cycle count the guest's clock reports
    /// and refills the per-cycle fuel budget.
    pub fn start_cycle(&mut self, now_ms: u64, cycle: u64) {
        let state = self.store.data_mut();
        state.now_ms = now_ms;
        state.clock.set(now_ms);
        state.cycle = cycle;
        self.cycle_fuel = self.limits.fuel_per_cycle;
    }

    /// Attaches the robot, or gives its latest readings (in the strategy's own frame): what
    /// `motion.current-pose` and `perception.read-sensors` return until the next call of this.
    /// A match sets them each step before reasoning. Without readings there is no robot, and
    /// the robot's imports trap (`profeta run`).
    pub fn set_readings(&mut self, readings: Readings) {
        self.store.data_mut().robot.readings = Some(readings);
    }

    /// Takes the robot commands the last [`Guest::act`] issued, in order, in the strategy's own
    /// frame; empty unless that action returned `Ok`. The caller sends them to the robot, and
    /// the action lasts until they have all completed.
    pub fn take_commands(&mut self) -> Vec<Command> {
        std::mem::take(&mut self.store.data_mut().robot.commands)
    }

    /// Takes the lines logged since the last call (including captured stdout/stderr).
    pub fn take_log(&mut self) -> Vec<LogLine> {
        std::mem::take(&mut self.store.data_mut().log)
    }

    /// Evaluates guard `id` in the guest.
    pub fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault> {
        let args = wit_args(args, kb);
        self.store.data_mut().robot.call = Call::Guard;
        let what = Called::Guard(id);
        self.call(kb, what, |b, s| b.profeta_strategy_agent().call_guard(s, id, &args))
    }

    /// Runs Rust action `id` in the guest: `Ok(Err(reason))` is an ordinary action failure
    /// (its reason cut to [`MAX_REASON`] bytes: it ends up in warnings and reports). Robot
    /// commands the action issued wait in [`Guest::take_commands`] if it returned `Ok`; on a
    /// failure or a fault they are dropped.
    pub fn act(
        &mut self,
        kb: &mut Knowledge,
        id: u32,
        args: &[Term],
    ) -> Result<Result<(), String>, Fault> {
        let args = wit_args(args, kb);
        self.store.data_mut().robot.call = Call::Action;
        let what = Called::Action(id);
        let result = self.call(kb, what, |b, s| b.profeta_strategy_agent().call_act(s, id, &args));
        if !matches!(result, Ok(Ok(()))) {
            self.store.data_mut().robot.commands.clear();
        }
        Ok(result?.map_err(shorten))
    }

    /// `agent.load`: the guest's program, as WIT records, built on the load budget.
    pub(super) fn load(&mut self) -> Result<types::Program, Fault> {
        let per_call = self.limits.fuel_per_call;
        self.limits.fuel_per_call = self.limits.fuel_for_load;
        self.cycle_fuel = self.limits.fuel_for_load;
        self.store.data_mut().robot.call = Call::Load;
        let load = |b: &bindings::RobotStrategy, s: &mut Store<GuestState>| {
            b.profeta_strategy_agent().call_load(s)
        };
        let program = self.call(&mut Knowledge::default(), Called::Load, load);
        self.limits.fuel_per_call = per_call;
        program
    }

    /// Calls into the guest with `kb` moved into the store, a fuel budget (the smaller of the
    /// per-call budget and what is left of the cycle's), and a wall-clock deadline as a safety
    /// net. A trap becomes a fault naming the strategy, what it was doing, and why.
    fn call<R>(
        &mut self,
        kb: &mut Knowledge,
        what: Called,
        f: impl FnOnce(&bindings::RobotStrategy, &mut Store<GuestState>) -> wasmtime::Result<R>,
    ) -> Result<R, Fault> {
        if let Some(fault) = &self.fault {
            return Err(fault.clone());
        }
        let fuel = self.limits.fuel_per_call.min(self.cycle_fuel);
        let by_cycle = fuel < self.limits.fuel_per_call;
        std::mem::swap(kb, &mut self.store.data_mut().knowledge);
        let state = self.store.data_mut();
        (state.host_work, state.host_work_cap) = (0, self.limits.host_work_per_call);
        state.robot.commands.clear();
        self.store.set_epoch_deadline(self.limits.wall_clock_ticks());
        let metered = self.limits.metered;
        let budget = if metered { self.store.set_fuel(fuel) } else { Ok(()) };
        let result = budget.and_then(|()| f(&self.bindings, &mut self.store));
        let output = self.store.data_mut().collect_output();
        std::mem::swap(kb, &mut self.store.data_mut().knowledge);
        let left = if metered { self.store.get_fuel().unwrap_or(0) } else { fuel };
        self.cycle_fuel = self.cycle_fuel.saturating_sub(fuel.saturating_sub(left));
        let fault = match result.and_then(|r| output.map(|()| r)) {
            Ok(r) => return Ok(r),
            Err(e) => self.explain(what, e, by_cycle),
        };
        self.fault = Some(fault.clone());
        Err(fault)
    }

    /// The fault for a trap: which limit, or what the guest did, plus its panic message.
    fn explain(&self, what: Called, error: wasmtime::Error, by_cycle: bool) -> Fault {
        let l = &self.limits;
        let name = &self.name;
        let loading = what == Called::Load;
        let what = self.describe(what);
        if let Some(misuse) = error.downcast_ref::<Misuse>() {
            return Fault(format!("strategy `{name}` in {what}: {misuse}"));
        }
        let cause = match error.downcast_ref::<wasmtime::Trap>() {
            // A full stdout/stderr pipe makes std's print! panic: that is the log budget.
            _ if self.store.data().output_full() => {
                format!("exceeded its log budget of {} bytes", l.log_bytes)
            }
            Some(wasmtime::Trap::OutOfFuel) if loading => {
                format!("ran out of fuel: its budget of {} for loading", l.fuel_for_load)
            }
            Some(wasmtime::Trap::OutOfFuel) if by_cycle => {
                format!("ran out of fuel: its budget of {} per reasoning cycle", l.fuel_per_cycle)
            }
            Some(wasmtime::Trap::OutOfFuel) => {
                format!("ran out of fuel: its budget of {} per call", l.fuel_per_call)
            }
            Some(wasmtime::Trap::Interrupt) => {
                format!("overran the wall-clock safety net of {} ms", l.wall_clock_ms)
            }
            Some(wasmtime::Trap::StackOverflow) => {
                format!("overflowed its stack of {} bytes", l.stack_bytes)
            }
            Some(wasmtime::Trap::UnreachableCodeReached) => "trapped (a panic or abort)".into(),
            Some(trap) => format!("trapped: {trap}"),
            None => match error.downcast_ref::<super::limiter::MemoryCapReached>() {
                Some(cap) => format!("exceeded its memory limit of {} bytes", cap.cap),
                None => error.root_cause().to_string(),
            },
        };
        let log = &self.store.data().log;
        let panic = log.iter().rev().find(|l| l.message.starts_with("strategy panicked"));
        match panic {
            Some(p) => Fault(format!("strategy `{name}` {cause} in {what}: {}", p.message)),
            None => Fault(format!("strategy `{name}` {cause} in {what}")),
        }
    }
}

/// What a call into the guest runs, named in words only for a fault.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Called {
    Load,
    Guard(u32),
    Action(u32),
}

impl Guest {
    /// `what` in words: `load`, `guard near`, `action grab`.
    fn describe(&self, what: Called) -> String {
        let named = |kind: &str, id: u32, name: Option<&String>| match name {
            Some(name) => format!("{kind} {name}"),
            None => format!("{kind} #{id}"),
        };
        match what {
            Called::Load => "load".into(),
            Called::Guard(id) => {
                named("guard", id, self.program.guards.get(id as usize).map(|g| &g.name))
            }
            Called::Action(id) => {
                named("action", id, self.program.actions.get(id as usize).map(|a| &a.name))
            }
        }
    }
}

/// The longest failure reason kept from a strategy, in bytes.
pub const MAX_REASON: usize = 1024;

/// `reason`, cut to [`MAX_REASON`] bytes on a character boundary, saying how long it was.
fn shorten(reason: String) -> String {
    if reason.len() <= MAX_REASON {
        return reason;
    }
    let cut = (0..=MAX_REASON).rev().find(|i| reason.is_char_boundary(*i)).unwrap_or(0);
    format!("{}... ({} bytes in all)", &reason[..cut], reason.len())
}

fn wit_args(args: &[Term], kb: &Knowledge) -> Vec<types::Value> {
    let value = |a: &Term| match a {
        Term::Int(i) => types::Value::Int(*i),
        Term::Float(x) => types::Value::Float(*x),
        a => types::Value::Term(convert::term_to_wit(a, &kb.symbols)),
    };
    args.iter().map(value).collect()
}
