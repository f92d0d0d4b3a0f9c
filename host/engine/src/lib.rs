//! The AgentSpeak(L) reasoning engine of profeta, following Jason's semantics.
//!
//! An [`Agent`] owns its [`Knowledge`] (belief base and names), its compiled [`Program`] (the
//! plan library), its event queue and its intentions. [`Agent::cycle`] runs one reasoning
//! cycle: handle one event (select the first applicable plan in source order), then run one
//! step of one intention (round robin). Whatever must happen outside the engine (actions,
//! Rust guards) goes through the [`Environment`] trait, so the same engine drives a scripted
//! world, a wasm strategy in a simulated match, or a robot.
//!
//! Nothing here reads a clock, draws a random number or iterates a hash map: the same program,
//! environment and inputs always give the same run.

mod agent;
pub mod belief_base;
mod knowledge;
pub mod program;
#[cfg(feature = "reference")]
pub mod reference;
pub mod symbol;
pub mod term;
pub mod unify;
mod unsupported;

pub use agent::{
    ActionRequest, Agent, Clock, Environment, EventInfo, Fault, FrameView, IntentionStatus,
    IntentionView, JasonSelection, Outcome, ProgramError, Quotas, Selection, Trace,
};
pub use belief_base::BeliefBase;
pub use knowledge::{Knowledge, Source};
pub use program::Program;
pub use symbol::{Sym, Symbols};
pub use term::Term;
