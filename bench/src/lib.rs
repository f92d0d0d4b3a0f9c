//! The reference AgentSpeak benchmark programs (`bench/programs`, copies of
//! `../shared/bench`), at any size, with the `done(...)` line each must print and the work it
//! does; and a runner for the engine alone.
//!
//! A program's size is the bound of its measured loop (`I < 100000` in count.asl): [`Bench::
//! source`] rewrites that one number, nothing else.

use std::time::Instant;

pub mod counting;

use profeta_engine::{ActionRequest, Agent, Environment, Fault, Knowledge, Outcome, Term};

/// One reference program.
#[derive(Clone, Copy, Debug)]
pub struct Bench {
    /// File name without `.asl`.
    pub name: &'static str,
    /// Its text as it came.
    pub text: &'static str,
    /// The comparison that bounds the measured loop, up to the number (`"I < "`).
    knob: &'static str,
    /// The size it comes with.
    pub default_size: u64,
    /// The size CI checks it at.
    pub small_size: u64,
    /// What one unit of its work is.
    pub unit: &'static str,
}

/// The six programs, in the order of `../shared/bench/README.md`.
pub const ALL: [Bench; 6] = [
    Bench {
        name: "count",
        text: include_str!("../programs/count.asl"),
        knob: "I < ",
        default_size: 100_000,
        small_size: 1_000,
        unit: "plan executions",
    },
    Bench {
        name: "churn",
        text: include_str!("../programs/churn.asl"),
        knob: "C < ",
        default_size: 200_000,
        small_size: 1_000,
        unit: "iterations",
    },
    Bench {
        name: "query",
        text: include_str!("../programs/query.asl"),
        knob: "C < ",
        default_size: 30_000,
        small_size: 12_000,
        unit: "iterations",
    },
    Bench {
        name: "plans",
        text: include_str!("../programs/plans.asl"),
        knob: "R < ",
        default_size: 300,
        small_size: 3,
        unit: "plan executions",
    },
    Bench {
        name: "plans_same",
        text: include_str!("../programs/plans_same.asl"),
        knob: "R < ",
        default_size: 30,
        small_size: 2,
        unit: "plan executions",
    },
    Bench {
        name: "concurrent",
        text: include_str!("../programs/concurrent.asl"),
        knob: "K < ",
        default_size: 10_000,
        small_size: 100,
        unit: "plan executions",
    },
];

impl Bench {
    /// The program called `name`.
    pub fn named(name: &str) -> Option<Bench> {
        ALL.iter().copied().find(|b| b.name == name)
    }

    /// The program's text with its loop bound set to `size`.
    pub fn source(&self, size: u64) -> String {
        let knob = self.text.find(self.knob).expect("every program has its knob");
        // The bound sits in the first plan line that has the knob, after the setup plans.
        let start = knob + self.knob.len();
        let end = start + self.text[start..].find(|c: char| !c.is_ascii_digit()).unwrap_or(0);
        format!("{}{size}{}", &self.text[..start], &self.text[end..])
    }

    /// Units of work a run at `size` does.
    pub fn work(&self, size: u64) -> u64 {
        match self.name {
            "plans" | "plans_same" => size * 1000,
            "concurrent" => size * 10,
            _ => size,
        }
    }

    /// The `done(...)` line a correct run at `size` prints, as Jason writes terms.
    pub fn expected_done(&self, size: u64) -> String {
        match self.name {
            "query" => {
                let sum: u64 = (0..size).map(|c| 3 * (c % 10_000)).sum();
                format!("done(query,{size},{sum})")
            }
            "concurrent" => {
                let each = vec![size.to_string(); 10].join(",");
                format!("done(concurrent,[{each}])")
            }
            name => format!("done({name},{size})"),
        }
    }
}

/// What a program printed, and how long its measured loop took by its own clock
/// (`elapsed_ns`).
#[derive(Clone, Debug)]
pub struct Run {
    /// Every `.print` line, in order.
    pub printed: Vec<String>,
    /// The value of the first `elapsed_ns(..)` line.
    pub elapsed_ns: Option<u64>,
    /// Reasoning cycles run.
    pub cycles: u64,
}

impl Run {
    /// A run that printed `printed` in `cycles` reasoning cycles (its `elapsed_ns` read from
    /// them), however it was run: the engine alone or a component in the host.
    pub fn from_printed(printed: Vec<String>, cycles: u64) -> Run {
        let elapsed_ns = printed
            .iter()
            .find_map(|l| l.strip_prefix("elapsed_ns(")?.strip_suffix(')')?.parse().ok());
        Run { printed, elapsed_ns, cycles }
    }

    /// The first `done(...)` line.
    pub fn done(&self) -> Option<&str> {
        self.printed.iter().map(String::as_str).find(|l| l.starts_with("done("))
    }
}

/// Actions do nothing (the programs have none but internal ones); `.nano_time` reads the
/// wall clock, as in `profeta run`.
struct Alone(Instant);

impl Environment for Alone {
    fn act(&mut self, _: &mut Knowledge, _: ActionRequest<'_>) -> Result<Outcome, Fault> {
        Ok(Outcome::Done)
    }
    fn guard(&mut self, _: &mut Knowledge, id: u32, _: &[Term]) -> Result<bool, Fault> {
        Err(Fault(format!("no Rust guard #{id} in an AgentSpeak program")))
    }
    fn nano_time(&mut self) -> Option<i64> {
        Some(self.0.elapsed().as_nanos() as i64)
    }
}

/// Parses `source` and runs it on the engine alone until it stops (at most `max_cycles`).
///
/// Timing uses the wall clock: this measures the engine, it decides nothing a robot does.
pub fn run_engine(source: &str, max_cycles: u64) -> Result<Run, String> {
    let program = profeta_syntax::parse_agent(source).map_err(|e| e.message)?;
    let mut agent = Agent::new(&program).map_err(|e| e.to_string())?;
    agent.set_detailed_trace(false);
    let mut printed = Vec::new();
    let mut env = Alone(Instant::now());
    for _ in 0..max_cycles {
        let more = agent.cycle(&mut env).map_err(|f| f.0)?;
        // Most cycles print nothing: the harness should not cost the engine's figures.
        if agent.has_trace() {
            for entry in agent.take_trace() {
                if let profeta_engine::Trace::Print(p) = entry {
                    printed.push(p);
                }
            }
        }
        if !more || agent.is_stopped() {
            break;
        }
    }
    Ok(Run::from_printed(printed, agent.cycles()))
}

/// A bench binary's arguments: program names to run (none: all) and `--size N`. Cargo's own
/// `--bench` flag is ignored.
pub fn bench_args() -> (Vec<String>, Option<u64>) {
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench");
    let (mut names, mut size) = (Vec::new(), None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--size" => size = args.next().and_then(|n| n.parse().ok()),
            _ => names.push(arg),
        }
    }
    if let Some(unknown) = names.iter().find(|n| Bench::named(n).is_none()) {
        eprintln!(
            "unknown program `{unknown}`: the programs are count, churn, query, plans, plans_same, concurrent"
        );
        std::process::exit(2);
    }
    (names, size)
}
