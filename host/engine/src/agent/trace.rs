//! The trace: what happened, recorded as it happens and put into words when the host takes it.
//!
//! Recording is a hook on the interpreter: the same instructions run whether it records or
//! not. The entries of the detailed trace (events, plans selected, belief changes) are kept
//! as the terms involved, copied cheaply, and formatted only in [`Agent::take_trace`], so a
//! replay's mind log costs the reasoning little.

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp};

use super::{Agent, Trace};
use crate::symbol::{Sym, Symbols};
use crate::term::{Args, Term};

/// One entry of the trace as recorded.
#[derive(Debug, Clone)]
pub(super) enum Record {
    /// An event (a trigger and its formula).
    Event { op: TriggerOp, kind: TriggerKind, functor: Sym, args: Args },
    /// A plan selected for an event.
    PlanSelected {
        op: TriggerOp,
        kind: TriggerKind,
        functor: Sym,
        args: Args,
        plan: u32,
        intention: u64,
    },
    /// A belief added or removed.
    Belief { op: TriggerOp, belief: Term },
    /// Anything else, in words already.
    Done(Trace),
}

/// `prefix` then `functor(args)`, as Jason shows an event.
pub(super) fn show_event(
    symbols: &Symbols,
    op: TriggerOp,
    kind: TriggerKind,
    functor: Sym,
    args: &[Term],
) -> String {
    let trigger = syntax::Trigger { op, kind, atom: syntax::Term::Int(0) };
    let mut out = trigger.prefix().to_string();
    let atom = Term::compound(functor, args.iter().cloned().collect());
    crate::term::write_term(&mut out, &atom, symbols);
    out
}

impl Record {
    fn format(self, symbols: &Symbols) -> Trace {
        match self {
            Record::Event { op, kind, functor, args } => {
                Trace::Event(show_event(symbols, op, kind, functor, &args))
            }
            Record::PlanSelected { op, kind, functor, args, plan, intention } => {
                let event = show_event(symbols, op, kind, functor, &args);
                Trace::PlanSelected { event, plan: plan as usize, intention }
            }
            Record::Belief { op, belief } => {
                let shown = belief.show(symbols).to_string();
                match op {
                    TriggerOp::Add => Trace::BeliefAdded(shown),
                    TriggerOp::Del => Trace::BeliefRemoved(shown),
                }
            }
            Record::Done(trace) => trace,
        }
    }
}

impl Agent {
    /// Records `entry`, always (what the agent does: actions, prints, warnings).
    #[inline]
    pub(super) fn record(&mut self, entry: Trace) {
        self.trace.push(Record::Done(entry));
    }

    /// Records what `entry` builds, if the trace is detailed (how the agent reasons).
    #[inline(always)]
    pub(super) fn detail(&mut self, entry: impl FnOnce() -> Record) {
        if self.detailed {
            self.trace.push(entry());
        }
    }

    /// Takes what happened since the last call, in words.
    pub fn take_trace(&mut self) -> Vec<Trace> {
        let records = std::mem::take(&mut self.trace);
        let symbols = &self.knowledge.symbols;
        records.into_iter().map(|r| r.format(symbols)).collect()
    }

    /// Whether anything happened since the last [`Agent::take_trace`] (most cycles of an
    /// untraced run record nothing: a host can skip taking the empty trace).
    pub fn has_trace(&self) -> bool {
        !self.trace.is_empty()
    }
}
