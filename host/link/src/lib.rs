//! `profeta-link`: a robot at the other end of a byte stream.
//!
//! [`LinkRobot`] implements [`profeta_sim::Robot`] over the line protocol of `docs/link.md`
//! ([`protocol`]): JSON objects, one per line, over TCP or a serial device ([`transport`]).
//! It turns every fault ([`LinkFault`]) into a log line, a safe stop and failed commands, and
//! reconnects where that makes sense. The [`emulator`] serves the simulated table behind the
//! same protocol. Nothing here knows of wasm or of the AgentSpeak engine.

#![warn(missing_docs)]

pub mod emulator;
pub mod fault;
pub mod protocol;
pub mod robot;
pub mod transport;

pub use emulator::Emulator;
pub use fault::{LinkFault, shortened};
pub use robot::{Connector, LinkOptions, LinkRobot, Signals};
pub use transport::Transport;
