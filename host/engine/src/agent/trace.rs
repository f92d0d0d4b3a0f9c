//! The trace: what happened, recorded as it happens and put into words when the host takes it.
//!
//! Recording is a hook on the interpreter: the same instructions run whether it records or
//! not. The entries of the detailed trace (events, plans selected, belief changes) are kept
//! as the terms involved, copied cheaply, and formatted only in [`Agent::take_trace`], so a
//! replay's mind log costs the reasoning little.

use profeta_syntax::{self as syntax, TriggerKind, TriggerOp};

use super::{Agent, Trace};
use crate::symbol::{Sym, Symbols};
use crate::term::{Args, Term, write_formula, write_term};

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
    let mut out = String::with_capacity(32);
    write_event(&mut out, symbols, op, kind, functor, args);
    out
}

/// Appends the event as [`show_event`] shows it.
fn write_event(
    out: &mut String,
    symbols: &Symbols,
    op: TriggerOp,
    kind: TriggerKind,
    functor: Sym,
    args: &[Term],
) {
    let trigger = syntax::Trigger { op, kind, atom: syntax::Term::Int(0) };
    out.push_str(trigger.prefix());
    crate::term::write_formula(out, functor, args, symbols);
}

/// The last event put into words, and its words: the plan selected for an event is most
/// often traced right after the event itself, and shown with the same words.
#[derive(Debug, Default)]
pub(super) struct LastEvent {
    event: Option<(TriggerOp, TriggerKind, Sym, Args)>,
    shown: String,
}

impl LastEvent {
    /// The words for an event, from the last one's if it is the same.
    fn show(
        &mut self,
        symbols: &Symbols,
        op: TriggerOp,
        kind: TriggerKind,
        functor: Sym,
        args: Args,
    ) -> String {
        let same = self
            .event
            .as_ref()
            .is_some_and(|(o, k, f, a)| (*o, *k, *f) == (op, kind, functor) && a[..] == args[..]);
        if !same {
            // Written over the last words, in the buffer they had.
            self.shown.clear();
            write_event(&mut self.shown, symbols, op, kind, functor, &args);
            self.event = Some((op, kind, functor, args));
        }
        self.shown.clone()
    }
}

impl Record {
    fn format(self, symbols: &Symbols, last: &mut LastEvent) -> Trace {
        match self {
            Record::Event { op, kind, functor, args } => {
                Trace::Event(last.show(symbols, op, kind, functor, args))
            }
            Record::PlanSelected { op, kind, functor, args, plan, intention } => {
                let event = last.show(symbols, op, kind, functor, args);
                Trace::PlanSelected { event, plan: plan as usize, intention }
            }
            Record::Belief { op, belief } => {
                let mut shown = String::with_capacity(32);
                match &belief {
                    Term::Struct(s) => write_formula(&mut shown, s.functor, s.args(), symbols),
                    belief => write_term(&mut shown, belief, symbols),
                }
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
        // The records' buffer stays, for the next cycle's.
        let symbols = &self.knowledge.symbols;
        let mut shown = Vec::with_capacity(self.trace.len());
        for record in self.trace.drain(..) {
            shown.push(record.format(symbols, &mut self.last_event));
        }
        shown
    }

    /// Whether anything happened since the last [`Agent::take_trace`] (most cycles of an
    /// untraced run record nothing: a host can skip taking the empty trace).
    pub fn has_trace(&self) -> bool {
        !self.trace.is_empty()
    }
}
