//! The three choices of the reasoning cycle, replaceable from Rust as in Jason
//! (`selectEvent`, `selectOption`, `selectIntention`): which event to handle, which applicable
//! plan to run, which intention to advance. The defaults are Jason's.

use profeta_syntax::{TriggerKind, TriggerOp};

use crate::term::Term;

/// A pending event, as a selection function sees it.
#[derive(Debug, Clone, Copy)]
pub struct EventInfo<'a> {
    /// `+` or `-`.
    pub op: TriggerOp,
    /// Belief, achievement or test goal.
    pub kind: TriggerKind,
    /// Its formula.
    pub atom: &'a Term,
    /// The intention waiting for it (`None` for an external event or a belief change).
    pub intention: Option<u64>,
}

/// Chooses, each cycle, among what the agent could do. Every method returns an index into
/// its slice (out of range means the first); the slices are never empty.
pub trait Selection: Send {
    /// The event to handle. Jason's default: the oldest (a queue).
    fn event(&mut self, events: &[EventInfo<'_>]) -> usize {
        let _ = events;
        0
    }

    /// The plan to run among the applicable ones, given as plan indexes in source order.
    /// Jason's default: the first. Only when this is replaced does the engine solve every
    /// relevant plan's context (the default stops at the first that applies).
    fn option(&mut self, plans: &[usize]) -> usize {
        let _ = plans;
        0
    }

    /// Whether [`Selection::option`] is replaced (so the engine must find every option).
    fn chooses_options(&self) -> bool {
        false
    }

    /// The intention to advance, among the runnable ones in queue order. Jason's default:
    /// the first, round robin (an intention goes to the back after its step).
    fn intention(&mut self, runnable: &[u64]) -> usize {
        let _ = runnable;
        0
    }
}

/// Jason's choices.
#[derive(Debug, Default, Clone, Copy)]
pub struct JasonSelection;

impl Selection for JasonSelection {}
