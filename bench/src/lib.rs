//! The benchmark programs (`bench/programs`: the six reference ones, copies of
//! `../shared/bench`, and programs of other shapes), at any size, with the `done(...)` line
//! each must print and the work it does; and a runner for the engine alone.
//!
//! A program's size is the bound of its measured loop (`I < 100000` in count.asl): [`Bench::
//! source`] rewrites that one number, nothing else.

use std::time::Instant;

pub mod counting;

use profeta_engine::{ActionRequest, Agent, Environment, Fault, Knowledge, Outcome, Term};

/// One benchmark program.
#[derive(Clone, Copy, Debug)]
pub struct Bench {
    /// File name without `.asl`.
    pub name: &'static str,
    /// Its text as it came.
    pub text: &'static str,
    /// The comparison that bounds the measured loop, up to the number (`"I < "`).
    knob: &'static str,
    /// The size the engine benchmark runs it at.
    pub default_size: u64,
    /// The size CI checks it at.
    pub small_size: u64,
    /// What one unit of its work is.
    pub unit: &'static str,
    /// Units of work per step of the knob.
    per_step: u64,
    /// Whether it is one of the six reference programs (a copy of `../shared/bench`).
    pub reference: bool,
}

/// A program of `bench/programs`.
const fn program(
    name: &'static str,
    text: &'static str,
    knob: &'static str,
    sizes: (u64, u64),
    unit: &'static str,
    per_step: u64,
    reference: bool,
) -> Bench {
    let (default_size, small_size) = sizes;
    Bench { name, text, knob, default_size, small_size, unit, per_step, reference }
}

/// Every program: the six reference ones in the order of `../shared/bench/README.md`, then
/// the programs of other shapes (`bench/programs/expected.md`).
pub const ALL: [Bench; 17] = [
    program(
        "count",
        include_str!("../programs/count.asl"),
        "I < ",
        (100_000, 1_000),
        "plan executions",
        1,
        true,
    ),
    program(
        "churn",
        include_str!("../programs/churn.asl"),
        "C < ",
        (200_000, 1_000),
        "iterations",
        1,
        true,
    ),
    program(
        "query",
        include_str!("../programs/query.asl"),
        "C < ",
        (30_000, 12_000),
        "iterations",
        1,
        true,
    ),
    program(
        "plans",
        include_str!("../programs/plans.asl"),
        "R < ",
        (300, 3),
        "plan executions",
        1000,
        true,
    ),
    program(
        "plans_same",
        include_str!("../programs/plans_same.asl"),
        "R < ",
        (30, 2),
        "plan executions",
        1000,
        true,
    ),
    program(
        "concurrent",
        include_str!("../programs/concurrent.asl"),
        "K < ",
        (10_000, 100),
        "plan executions",
        10,
        true,
    ),
    program(
        "findall_rules",
        include_str!("../programs/findall_rules.asl"),
        "R < ",
        (300, 3),
        "rounds",
        1,
        false,
    ),
    program(
        "fib",
        include_str!("../programs/fib.asl"),
        "R < ",
        (200, 2),
        "plan executions",
        1973,
        false,
    ),
    program(
        "failure",
        include_str!("../programs/failure.asl"),
        "R < ",
        (20_000, 30),
        "rounds",
        1,
        false,
    ),
    program(
        "rules_list",
        include_str!("../programs/rules_list.asl"),
        "R < ",
        (2_000, 10),
        "rounds",
        1,
        false,
    ),
    program(
        "belief_chain",
        include_str!("../programs/belief_chain.asl"),
        "N < ",
        (3_000, 100),
        "links",
        1,
        false,
    ),
    program(
        "alternatives",
        include_str!("../programs/alternatives.asl"),
        "I < ",
        (100_000, 100),
        "calls",
        1,
        false,
    ),
    program(
        "intentions200",
        include_str!("../programs/intentions200.asl"),
        "K < ",
        (2_000, 5),
        "plan executions",
        200,
        false,
    ),
    program("grid", include_str!("../programs/grid.asl"), "R < ", (20, 2), "rounds", 1, false),
    program("loops", include_str!("../programs/loops.asl"), "R < ", (1_000, 3), "rounds", 1, false),
    program(
        "testgoals",
        include_str!("../programs/testgoals.asl"),
        "R < ",
        (100_000, 100),
        "rounds",
        1,
        false,
    ),
    program(
        "strings",
        include_str!("../programs/strings.asl"),
        "R < ",
        (10_000, 20),
        "rounds",
        1,
        false,
    ),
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
        size * self.per_step
    }

    /// The `done(...)` line a correct run at `size` prints, as Jason writes terms: what each
    /// program's header says its values are (checked against the lines Jason 3.2.2 printed,
    /// `bench/programs/expected.md`).
    pub fn expected_done(&self, size: u64) -> String {
        let n = size;
        match self.name {
            "query" => {
                let sum: u64 = (0..n).map(|c| 3 * (c % 10_000)).sum();
                format!("done(query,{n},{sum})")
            }
            "concurrent" => {
                let each = vec![n.to_string(); 10].join(",");
                format!("done(concurrent,[{each}])")
            }
            "findall_rules" => format!("done(findall_rules,{n},{})", n * 23_400),
            "fib" => format!("done(fib,{n},{})", n * 610),
            "failure" => format!("done(failure,{n},{n},{},{})", n.div_ceil(3), (n + 1) / 3),
            "rules_list" => format!("done(rules_list,{n},{})", n * 178),
            "belief_chain" => format!("done(belief_chain,{n},1,0)"),
            "alternatives" => {
                format!("done(alternatives,{n},{})", (0..n).map(|i| i % 8).sum::<u64>())
            }
            "intentions200" => format!("done(intentions200,200,{n},{n})"),
            "grid" => format!("done(grid,{n},{},114,270)", n * 114),
            "loops" => format!("done(loops,{n},{})", n * 22_101),
            "testgoals" => {
                format!("done(testgoals,{n},{})", (0..n).map(|r| 9 + r % 7).sum::<u64>())
            }
            "strings" => format!("done(strings,{n},{},\"{}\")", n * 45, "abc".repeat(15)),
            name => format!("done({name},{n})"),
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
    run_engine_traced(source, max_cycles, false)
}

/// [`run_engine`], with the detailed trace (events, plans, intentions, belief changes: what a
/// match records for its replay) on or off. With it on, the trace is taken, and so
/// formatted, after every cycle, as a match does.
pub fn run_engine_traced(source: &str, max_cycles: u64, detailed: bool) -> Result<Run, String> {
    let program = profeta_syntax::parse_agent(source).map_err(|e| e.message)?;
    let mut agent = Agent::new(&program).map_err(|e| e.to_string())?;
    agent.set_detailed_trace(detailed);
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
    // `--no-trace` is the engine bench's own flag (`no_trace_column`).
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench" && a != "--no-trace");
    let (mut names, mut size) = (Vec::new(), None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--size" => size = args.next().and_then(|n| n.parse().ok()),
            _ => names.push(arg),
        }
    }
    if let Some(unknown) = names.iter().find(|n| Bench::named(n).is_none()) {
        eprintln!(
            "unknown program `{unknown}`: the programs are {}",
            ALL.iter().map(|b| b.name).collect::<Vec<_>>().join(", ")
        );
        std::process::exit(2);
    }
    (names, size)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The done lines Jason 3.2.2 printed (`bench/programs/expected.md`), at the CI size and
    /// at Jason's benchmark size, are what `expected_done` says.
    #[test]
    fn expected_done_lines_are_jasons() {
        let jason = [
            ("findall_rules", 3000, "done(findall_rules,3000,70200000)"),
            ("fib", 1600, "done(fib,1600,976000)"),
            ("failure", 200_000, "done(failure,200000,200000,66667,66667)"),
            ("rules_list", 10_000, "done(rules_list,10000,1780000)"),
            ("belief_chain", 18_000, "done(belief_chain,18000,1,0)"),
            ("alternatives", 800_000, "done(alternatives,800000,2800000)"),
            ("intentions200", 35_000, "done(intentions200,200,35000,35000)"),
            ("grid", 80, "done(grid,80,9120,114,270)"),
            ("loops", 6000, "done(loops,6000,132606000)"),
            ("testgoals", 800_000, "done(testgoals,800000,9599995)"),
            ("query", 10_000, "done(query,10000,149985000)"),
        ];
        for (name, size, line) in jason {
            assert_eq!(Bench::named(name).expect(name).expected_done(size), line);
        }
        let small = [
            ("findall_rules", "done(findall_rules,3,70200)"),
            ("fib", "done(fib,2,1220)"),
            ("failure", "done(failure,30,30,10,10)"),
            ("rules_list", "done(rules_list,10,1780)"),
            ("belief_chain", "done(belief_chain,100,1,0)"),
            ("alternatives", "done(alternatives,100,342)"),
            ("intentions200", "done(intentions200,200,5,5)"),
            ("grid", "done(grid,2,228,114,270)"),
            ("loops", "done(loops,3,66303)"),
            ("testgoals", "done(testgoals,100,1195)"),
            ("strings", "done(strings,20,900,\"abcabcabcabcabcabcabcabcabcabcabcabcabcabcabc\")"),
            ("query", "done(query,12000,155982000)"),
        ];
        for (name, line) in small {
            let bench = Bench::named(name).expect(name);
            assert_eq!(bench.expected_done(bench.small_size), line);
        }
    }
}
