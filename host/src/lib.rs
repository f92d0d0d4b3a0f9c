//! The profeta host: it loads strategy components, runs their AgentSpeak engine, and owns the
//! world they act in.
//!
//! - [`arena`]: a Eurobot 2010 match between two strategies on the simulated table.
//! - [`sandbox`]: wasmtime, the host side of the WIT world, guarded calls into a guest.
//! - [`scenario`]: a scripted world, read from JSON, for `profeta run`.
//! - [`run`]: one strategy against one scenario, reasoning cycle by cycle.
//! - [`serve`]: a long-running host that swaps strategies between matches.
//! - [`check`]: static checks of a program (`profeta check`).
//! - [`matches`]: `profeta match` and `profeta replay`.
//! - [`tournament`]: `profeta tournament`: every pair, both sides, every configuration; shards.
//! - [`terminal`]: what is printed: strategy and robot text escaped, on every stream.
//! - [`cli`]: the `profeta` command line.

pub mod arena;
pub mod check;
pub mod cli;
pub mod drive;
pub mod files;
pub mod matches;
pub mod run;
pub mod sandbox;
pub mod scenario;
pub mod serve;
pub mod terminal;
pub mod tournament;
