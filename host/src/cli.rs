//! The `profeta` command line: arguments, output and exit codes. The binary is a thin
//! wrapper around [`main`], so tests drive the real CLI in-process.

use std::ffi::OsString;
use std::io::Write;
use std::path::Path;
use std::path::PathBuf;

use crate::run::{self, End, Options};
use crate::sandbox::{Compiler, Limits, Runtime, WorkerSettings};
use crate::scenario::ScenarioFile;
use crate::terminal::Escaped;
use clap::{Args, Parser, Subcommand};

/// Run robot strategies written as AgentSpeak(L) agents and compiled to WebAssembly components.
///
/// A strategy component hands its plan library to the host once, at load; the host runs the
/// reasoning cycle (beliefs, events, intentions) and calls back into the component only for
/// Rust guards and Rust actions, inside a sandbox with a CPU and memory budget.
#[derive(Parser)]
#[command(name = "profeta", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a strategy against a scripted world and print every action it executes; or, with
    /// no scenario, run the program alone as Jason would and print what it prints.
    ///
    /// With a scenario, the output is one line per executed action in AgentSpeak syntax
    /// (`reach_corn("c0")`), the strategy's log lines as `[level] text`, `.print` output as
    /// is, engine warnings as `[warning] text`, and a summary line starting with `--`.
    ///
    /// With no scenario, the agent runs until it is idle, ends the run (`.stopMAS`) or reaches
    /// the cycle limit (default 100,000,000); `.print` output goes to stdout, and warnings
    /// (such as Jason's `No failure event was generated for ...` when an intention is dropped
    /// after a failure nothing handled) to stderr as `[agent] ...`. Time passes only while every intention waits (`.wait`).
    ///
    /// `.nano_time` reads run time in nanoseconds (the scenario's time, or the time waited),
    /// never the host's clock, unless `--wall-clock` is given.
    ///
    /// Exit code 0 if the run ended normally (idle, `.stopMAS` or cycle limit), 1 on a
    /// strategy fault, 2 on bad input.
    Run {
        /// The strategy component (.wasm, built for wasm32-wasip2), or an AgentSpeak program
        /// (.asl: plans only, parsed and run by the host's engine, nothing to sandbox).
        strategy: PathBuf,
        /// The scripted world: JSON with initial perceptions, timed perceptions and action
        /// effects (format in docs/scenarios.md).
        #[arg(long, short)]
        scenario: Option<PathBuf>,
        /// Stop after this many reasoning cycles (overrides the scenario's `max_cycles`).
        #[arg(long)]
        max_cycles: Option<u64>,
        /// Also print what the engine does: plans selected, intentions, belief changes.
        #[arg(long)]
        trace: bool,
        /// Let `.nano_time` read the host's real clock, for programs that time themselves
        /// (the benchmark programs). Off by default: a strategy that sees the wall clock can
        /// take different branches on the same inputs. Never available in a match.
        #[arg(long)]
        wall_clock: bool,
        /// Change a resource limit, as NAME=VALUE (repeatable). Names and defaults:
        /// fuel-per-call=100000000, fuel-per-cycle=200000000, fuel-for-load=1000000000 (about
        /// one fuel unit per wasm instruction), host-work-per-call=1000000 (beliefs looked at
        /// or added for the strategy in one call, and a unit for each 64 bytes of the terms it
        /// sends), memory=67108864 and stack=524288 (bytes),
        /// log=1048576 (bytes of log per run), record-bytes=268435456 (bytes of mind a match's
        /// replay keeps, or a run's report), wall-clock-ms=5000 (safety net per call),
        /// component-bytes=33554432 (the largest component compiled), compile-seconds=30 and
        /// compile-memory=2147483648 (CPU time and memory of one compile, in a worker process),
        /// robot-commands-per-call=16 (actuator commands one Rust action may queue),
        /// plans=10000, intentions=1000, stack-depth=10000 (plans on one intention),
        /// events=10000 (pending), beliefs=1000000, beliefs-per-cycle=10000,
        /// matches-per-cycle=10000000 (beliefs tried against contexts), term-nodes=10000,
        /// term-depth=100 (levels of nesting), term-bytes=1048576 (bytes in one term),
        /// rule-depth=10000 (rule calls nested in one search), work-per-cycle=50000000 (the
        /// engine's work in one cycle: instructions, beliefs and rules tried, nodes unified,
        /// built or compared).
        #[arg(long = "limit", value_name = "NAME=VALUE", value_parser = parse_limit)]
        limits: Vec<(String, u64)>,
    },
    /// Play a 90 s Eurobot 2010 match between two strategies on the simulated table and print
    /// the score and the winner.
    ///
    /// Each strategy drives one robot through the actuator actions and perception beliefs of
    /// docs/robot.md, and sees the table as blue does (the host mirrors yellow's view). The same
    /// components, configuration, seed and settings always give the same match, byte for byte.
    /// Exit code 0, or 1 if a strategy faulted (its robot stopped and the match went on), 2 on
    /// bad input.
    Match {
        /// The blue team's strategy component (.wasm).
        #[arg(long, value_name = "WASM")]
        blue: PathBuf,
        /// The yellow team's strategy component (.wasm).
        #[arg(long, value_name = "WASM")]
        yellow: PathBuf,
        /// The field configuration SIDE:CENTRE: the side card (1-9) and the centre card (1-4)
        /// that choose which ears of corn are fake.
        #[arg(long, default_value = "1:1", value_parser = parse_config)]
        config: profeta_sim::FieldConfig,
        /// Seed of the sensor noise (recorded in the replay).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Add Gaussian noise to the sensors: standard deviation of positions in mm.
        #[arg(long, value_name = "MM", value_parser = parse_noise)]
        noise: Option<f64>,
        /// Reasoning cycles each robot runs per 10 ms physics step.
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=1000))]
        cycles_per_step: u32,
        /// Write the replay (JSON, docs/replay.md) to this file.
        #[arg(long, value_name = "FILE")]
        replay: Option<PathBuf>,
        /// Write a self-contained HTML page that plays the match to this file.
        #[arg(long, value_name = "FILE")]
        html: Option<PathBuf>,
        /// Change a resource limit of both strategies, as NAME=VALUE (see `profeta run --help`).
        #[arg(long = "limit", value_name = "NAME=VALUE", value_parser = parse_limit)]
        limits: Vec<(String, u64)>,
    },
    /// Play every pair of strategies, both sides, over the field configurations and seeds, in
    /// parallel, and print a table: matches, wins, draws, losses, mean score, faults and a
    /// Weng-Lin rating with its uncertainty.
    ///
    /// Each match gets fresh instances of both strategies; a strategy that faults in a match
    /// stops its robot and the match goes on. The same inputs give the same table and JSON,
    /// byte for byte, however many threads play. `--shard I/N --json FILE` plays one slice on
    /// one machine; `profeta tournament merge SHARD.json...` combines the slices into the
    /// table and JSON of the whole tournament (docs/tournament.md). Exit code 0, or 1 if a
    /// strategy faulted in any match, 2 on bad input (no result is written if a strategy
    /// does not load; a file that is not a component is refused before anything is played).
    Tournament(TournamentArgs),
    /// Turn a match replay (JSON) into a self-contained HTML page that plays it: the table on
    /// a canvas, a timeline to scrub, and each robot's beliefs and intentions at that time.
    Replay {
        /// The replay, as `profeta match --replay` wrote it.
        replay: PathBuf,
        /// Where to write the page.
        #[arg(long, short, value_name = "FILE")]
        output: PathBuf,
    },
    /// Load a strategy without running it and report its world version, its plans, and
    /// warnings: goals posted with no plan, plans whose trigger nothing produces, actions only
    /// an environment script provides, beliefs tested but never added. Exit code 0 (even with
    /// warnings) or 2 if the component does not load.
    Check {
        /// The strategy component (.wasm).
        strategy: PathBuf,
    },
    /// Keep one host running and swap strategies between matches, driven by commands on
    /// stdin: `load NAME PATH`, `unload NAME`, `start NAME SCENARIO`, `stop`, `status`, `help`,
    /// `quit` (a PATH or SCENARIO is the rest of the line, spaces and all; a line that is not
    /// UTF-8 or is over 64 KiB gets an error). Each strategy is compiled once, in the
    /// background (in a worker process under `compile-seconds` and `compile-memory`): `ok load`
    /// or `error load` comes when it is done, and other commands are answered meanwhile. The
    /// compiled form is cached on disk (keyed by content and engine settings, and only ever
    /// read back if this host wrote it), so loading a known strategy and starting a match
    /// takes about a millisecond.
    Serve {
        /// Load every `*.wasm` in DIR under its file stem, and reload a file when it changes
        /// (between matches).
        #[arg(long, value_name = "DIR")]
        watch: Option<PathBuf>,
        /// Where to keep compiled components [default: ~/.cache/profeta/components]. A
        /// directory or key that another user owns or could write to is not used: a warning
        /// says why, and every strategy is compiled afresh.
        #[arg(long, value_name = "DIR")]
        cache: Option<PathBuf>,
        /// Change a resource limit, as NAME=VALUE (see `profeta run --help`).
        #[arg(long = "limit", value_name = "NAME=VALUE", value_parser = parse_limit)]
        limits: Vec<(String, u64)>,
    },
    /// Serve the simulated table behind the robot link protocol (docs/link.md), one robot, one
    /// connection after another, a fresh match each, in lockstep with the host (one 10 ms step
    /// per poll). Runs until interrupted.
    Emulate {
        /// Where to listen, HOST:PORT.
        #[arg(long, value_name = "ADDR")]
        listen: String,
        /// The field configuration SIDE:CENTRE.
        #[arg(long, default_value = "1:1", value_parser = parse_config)]
        config: profeta_sim::FieldConfig,
        /// The robot to emulate: blue or yellow.
        #[arg(long, default_value = "blue", value_parser = parse_team)]
        team: profeta_sim::Team,
    },
    /// Drive a robot over the link (docs/link.md) with one strategy, and print the actions it
    /// issues and how they end, one line each, as they happen, then our bin's score. Link
    /// faults are logged on stderr; the strategy goes on. While the link is down the host
    /// waits for the robot (match time is the robot's). Exit code 0, 1 if the strategy
    /// faulted, 2 on bad input, no robot, or a robot gone for good.
    Drive {
        /// The strategy component (.wasm).
        strategy: PathBuf,
        /// The robot: tcp:HOST:PORT, or serial:DEVICE (set the line up with stty first).
        #[arg(long, value_name = "LINK")]
        link: String,
        /// The side the robot plays: blue or yellow.
        #[arg(long, default_value = "blue", value_parser = parse_team)]
        team: profeta_sim::Team,
        /// Polls (10 ms steps) to drive, at most the 9000 of a match.
        #[arg(long, default_value_t = 9000)]
        steps: u32,
        /// Reasoning cycles per poll.
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=1000))]
        cycles_per_step: u32,
        /// How long to wait for a connection, or for the robot's answer, before calling the
        /// link stalled.
        #[arg(long, default_value_t = 500, value_name = "MS")]
        timeout_ms: u64,
        /// How long the link may stay down before the host gives up on the robot (exit code
        /// 2). Meanwhile no step passes: the host reconnects after 0.5, 1, 2, 4, 8, 8 ... s.
        #[arg(long, default_value_t = 60, value_name = "SECONDS")]
        give_up_s: u64,
        /// Write a replay (JSON, docs/replay.md): our robot's pose and mind step by step, and
        /// the opponent where the beacon saw it (the link tells nothing of the elements).
        /// `profeta replay` makes it a page.
        #[arg(long, value_name = "FILE")]
        replay: Option<PathBuf>,
    },
    /// Print a strategy's program (initial beliefs, rules, goals and plans) in AgentSpeak
    /// syntax, as `parse_agent` and `include_asl!` read it back.
    Plans {
        /// The strategy component (.wasm).
        strategy: PathBuf,
    },
    /// Internal: compile the component on stdin and write wasmtime's code to stdout, under
    /// CPU-time and memory limits. Every command compiles this way, in a child process.
    #[command(hide = true)]
    CompileWorker {
        /// Fuel metering on.
        #[arg(long, action = clap::ArgAction::Set)]
        metered: bool,
        /// The wasm stack limit.
        #[arg(long)]
        stack_bytes: usize,
        /// CPU seconds the compile may use.
        #[arg(long)]
        cpu_seconds: u64,
        /// Memory the compile may use.
        #[arg(long)]
        memory_bytes: u64,
    },
}

/// `profeta tournament`'s arguments.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct TournamentArgs {
    #[command(subcommand)]
    merge: Option<TournamentCommand>,
    /// The strategy components (.wasm), two or more; each is named after its file stem.
    #[arg(value_name = "STRATEGY.wasm", required = true)]
    strategies: Vec<PathBuf>,
    /// The seeds: a count N (seeds 0 to N-1), or a list of seeds and inclusive ranges such as
    /// `3,7,10-12` (`5-5` is seed 5 alone). Each seed plays every configuration.
    #[arg(long, default_value = "1", value_name = "N|LIST", value_parser = crate::tournament::schedule::parse_seeds)]
    seeds: std::vec::Vec<u64>,
    /// The field configurations: `all` (the 36 SIDE:CENTRE pairs) or a list such as `1:1,4:2`.
    #[arg(long, default_value = "all", value_name = "LIST", value_parser = crate::tournament::schedule::parse_configs)]
    configs: std::vec::Vec<profeta_sim::FieldConfig>,
    /// Play only slice I of N (I from 1): the matches whose index leaves remainder I-1 when
    /// divided by N. Needs --json; merge the slices with `profeta tournament merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<crate::tournament::Shard>,
    /// Write every match (pairing, sides, configuration, seed, scores, faults) and the table
    /// as JSON to this file (a shard file with --shard).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Matches played at once [default: the number of cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// Physics steps per match (10 ms each): 9000 is the whole 90 s match; fewer make a quick
    /// trial (and quick tests).
    #[arg(long, default_value_t = profeta_sim::MATCH_STEPS, value_parser = clap::value_parser!(u32).range(1..=i64::from(profeta_sim::MATCH_STEPS)))]
    steps: u32,
    /// Add Gaussian noise to the sensors: standard deviation of positions in mm.
    #[arg(long, value_name = "MM", value_parser = parse_noise)]
    noise: Option<f64>,
    /// Reasoning cycles each robot runs per 10 ms physics step.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=1000))]
    cycles_per_step: u32,
    /// Change a resource limit of every strategy, as NAME=VALUE (see `profeta run --help`).
    #[arg(long = "limit", value_name = "NAME=VALUE", value_parser = parse_limit)]
    limits: Vec<(String, u64)>,
}

#[derive(Subcommand)]
enum TournamentCommand {
    /// Combine shard files of one tournament into its table and JSON, exactly as an unsharded
    /// run gives them. Shards of different tournaments (strategies, configurations, seeds or
    /// match settings), and missing or duplicate matches, are refused.
    Merge {
        /// The shard files `profeta tournament --shard I/N --json FILE` wrote.
        #[arg(value_name = "SHARD.json", required = true)]
        shards: Vec<PathBuf>,
        /// Write the merged results to this file.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
    },
}

/// Exit code: the run ended normally.
pub const OK: u8 = 0;
/// Exit code: the strategy faulted during the run.
pub const FAULT: u8 = 1;
/// Exit code: bad input (arguments, files, components, scenarios).
pub const BAD_INPUT: u8 = 2;

/// Runs the command line `args` (program name first), writing to `out` and `err`; returns
/// the exit code. Components are compiled in worker processes running this executable
/// (`profeta compile-worker`), under the `compile-seconds` and `compile-memory` limits.
pub fn main(
    args: impl IntoIterator<Item = OsString>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> u8 {
    match std::env::current_exe() {
        Ok(exe) => main_with(args, out, err, &Compiler::Worker(exe)),
        Err(e) => {
            let _ = writeln!(err, "profeta: error: cannot find this program to compile with: {e}");
            BAD_INPUT
        }
    }
}

/// [`main`], compiling components with `compiler` (a test harness, which is not the `profeta`
/// executable, names one that is).
pub fn main_with(
    args: impl IntoIterator<Item = OsString>,
    out: &mut dyn Write,
    err: &mut dyn Write,
    compiler: &Compiler,
) -> u8 {
    // Whatever is printed, nothing a strategy, a scenario or a robot wrote reaches the
    // terminal raw (crate::terminal).
    let (mut out, mut err) = (Escaped::new(out), Escaped::new(err));
    command(args, &mut out, &mut err, compiler)
}

fn command(
    args: impl IntoIterator<Item = OsString>,
    out: &mut dyn Write,
    err: &mut dyn Write,
    compiler: &Compiler,
) -> u8 {
    let limits_with = |changes: &[(String, u64)]| limits_with(changes, compiler);
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().to_string();
            return if e.use_stderr() {
                let _ = write!(err, "{text}");
                BAD_INPUT
            } else {
                let _ = write!(out, "{text}");
                OK
            };
        }
    };
    let result = match cli.command {
        Command::Run { strategy, scenario, max_cycles, trace, wall_clock, limits } => {
            let options = Options { max_cycles, trace, wall_clock, ..Options::default() };
            match scenario {
                Some(scenario) => {
                    run_command(&strategy, &scenario, &options, limits_with(&limits), out)
                }
                None => run_program_command(&strategy, &options, limits_with(&limits), out, err),
            }
        }
        Command::Match {
            blue,
            yellow,
            config,
            seed,
            noise,
            cycles_per_step,
            replay,
            html,
            limits,
        } => {
            let mut settings = crate::arena::Settings::new(config);
            (settings.seed, settings.noise_mm, settings.cycles_per_step) =
                (seed, noise, cycles_per_step);
            settings.replay = replay.is_some() || html.is_some();
            let files = crate::matches::Files { blue, yellow, replay, html };
            crate::matches::match_command(&files, &settings, &limits_with(&limits), out)
        }
        Command::Tournament(args) => {
            let limits = limits_with(&args.limits);
            tournament_command(args, limits, out)
        }
        Command::Emulate { listen, config, team } => {
            let table = || profeta_sim::Table::new(config);
            profeta_link::emulator::listen(&listen, table, team)
                .map(|()| OK)
                .map_err(|e| format!("emulate: {e}"))
        }
        Command::Drive {
            strategy,
            link,
            team,
            steps,
            cycles_per_step,
            timeout_ms,
            give_up_s,
            replay,
        } => {
            let timeout = std::time::Duration::from_millis(timeout_ms);
            let give_up = std::time::Duration::from_secs(give_up_s);
            let how = crate::drive::How { team, steps, cycles: cycles_per_step, timeout, give_up };
            let limits = limits_with(&[]);
            crate::drive::drive_command(&strategy, &link, how, limits, replay.as_deref(), out, err)
        }
        Command::Replay { replay, output } => crate::matches::replay_command(&replay, &output, out),
        Command::Plans { strategy } => plans_command(&strategy, limits_with(&[]), out),
        Command::Check { strategy } => check_command(&strategy, limits_with(&[]), out),
        Command::Serve { watch, cache, limits } => {
            serve_command(watch, cache, limits_with(&limits), err)
        }
        Command::CompileWorker { metered, stack_bytes, cpu_seconds, memory_bytes } => {
            let settings = WorkerSettings { metered, stack_bytes, cpu_seconds, memory_bytes };
            Ok(crate::sandbox::worker(&settings))
        }
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            let _ = writeln!(err, "profeta: error: {message}");
            BAD_INPUT
        }
    }
}

fn run_command(
    strategy: &Path,
    scenario_path: &Path,
    options: &Options,
    limits: Limits,
    out: &mut dyn Write,
) -> Result<u8, String> {
    // Read the scenario first: a typo there should not wait for a compile.
    let scenario_file = ScenarioFile::read(scenario_path).map_err(|e| e.to_string())?;
    let options = &Options { record_bytes: Some(limits.record_bytes), ..options.clone() };
    let quotas = limits.quotas.clone();
    let shown = scenario_path.display().to_string();
    let world = (&scenario_file, shown.as_str());
    if is_source(strategy) {
        let mut program = read_source_program(strategy)?;
        return run_scripted(&mut program, world, options, quotas, out);
    }
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let mut guest = runtime.load_file(strategy).map_err(|e| e.to_string())?;
    run_scripted(&mut guest, world, options, quotas, out)
}

/// Runs `guest` against a scenario (`world`: the file and how to name it) and prints the report.
fn run_scripted(
    guest: &mut impl run::Mind,
    (file, shown): (&ScenarioFile, &str),
    options: &Options,
    quotas: profeta_engine::Quotas,
    out: &mut dyn Write,
) -> Result<u8, String> {
    let (mut agent, scenario) = run::prepare(guest, file, shown, quotas)?;
    let report = run::run(&mut agent, guest, &scenario, options);
    write!(out, "{}", report.render(guest.name(), &scenario)).map_err(|e| e.to_string())?;
    Ok(if matches!(report.end, End::Fault(_)) { FAULT } else { OK })
}

/// Whether `path` names an AgentSpeak source file rather than a component.
fn is_source(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "asl")
}

fn tournament_command(
    args: TournamentArgs,
    limits_now: Limits,
    out: &mut dyn Write,
) -> Result<u8, String> {
    if let Some(TournamentCommand::Merge { shards, json }) = args.merge {
        return crate::tournament::merge_command(&shards, json.as_deref(), out);
    }
    let limits = args.limits.iter().cloned().collect();
    let rules = crate::tournament::Rules {
        steps: args.steps,
        cycles_per_step: args.cycles_per_step,
        noise_mm: args.noise,
        limits,
    };
    let request = crate::tournament::Request {
        strategies: args.strategies,
        configs: args.configs,
        seeds: args.seeds,
        rules,
        limits: limits_now,
        shard: args.shard,
        json: args.json,
        jobs: args.jobs.map_or_else(crate::tournament::play::default_jobs, usize::from),
    };
    crate::tournament::tournament_command(&request, out)
}

/// `profeta run` with no scenario: the program alone, its output as Jason prints it.
fn run_program_command(
    strategy: &Path,
    options: &Options,
    limits: Limits,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<u8, String> {
    let options = &Options { record_bytes: Some(limits.record_bytes), ..options.clone() };
    let quotas = limits.quotas.clone();
    if is_source(strategy) {
        let mut program = read_source_program(strategy)?;
        return run_alone(&mut program, options, quotas, out, err);
    }
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let mut guest = runtime.load_file(strategy).map_err(|e| e.to_string())?;
    run_alone(&mut guest, options, quotas, out, err)
}

/// An AgentSpeak source file, parsed.
fn read_source_program(path: &Path) -> Result<run::SourceProgram, String> {
    let text = crate::files::read_text(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let name: String = path.file_stem().map_or("agent".into(), |s| s.to_string_lossy().into());
    run::SourceProgram::parse(&name, &path.display().to_string(), &text)
}

/// Runs `guest`'s program with no world and prints it as Jason would.
fn run_alone(
    guest: &mut impl run::Mind,
    options: &Options,
    quotas: profeta_engine::Quotas,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<u8, String> {
    // No world: no perceptions, actions succeed with no effect, time passes only in `.wait`.
    let alone = ScenarioFile {
        name: "no scenario".into(),
        max_cycles: Some(100_000_000),
        ms_per_cycle: Some(0),
        ..ScenarioFile::default()
    };
    let (mut agent, scenario) = run::prepare(guest, &alone, "no scenario", quotas)?;
    let report = run::run(&mut agent, guest, &scenario, options);
    let (printed, warnings) = report.render_program(guest.name());
    write!(out, "{printed}").map_err(|e| e.to_string())?;
    let _ = write!(err, "{warnings}");
    Ok(if matches!(report.end, End::Fault(_)) { FAULT } else { OK })
}

fn serve_command(
    watch: Option<PathBuf>,
    cache: Option<PathBuf>,
    limits: Limits,
    err: &mut dyn Write,
) -> Result<u8, String> {
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let cache = crate::serve::open_cache(cache, err);
    let input = std::io::BufReader::new(std::io::stdin());
    let stdout = Escaped::new(std::io::stdout());
    let out: crate::serve::Output = std::sync::Arc::new(std::sync::Mutex::new(stdout));
    Ok(crate::serve::serve(runtime, cache, watch, input, out))
}

fn check_command(strategy: &Path, limits: Limits, out: &mut dyn Write) -> Result<u8, String> {
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let guest = runtime.load_file(strategy).map_err(|e| e.to_string())?;
    let program = guest.program();
    let mut text = format!("{}: world {}\n", guest.name(), crate::sandbox::WORLD_VERSION);
    let rust = |rust| program.actions.iter().filter(move |a| a.rust == rust).count();
    let rules = match program.rules.len() {
        0 => String::new(),
        n => format!("{n} rule(s), "),
    };
    text.push_str(&format!(
        "{} plan(s), {rules}{} initial belief(s), {} initial goal(s), {} action(s) ({} in Rust), {} guard(s)\n",
        program.plans.len(),
        program.beliefs.len(),
        program.goals.len(),
        program.actions.len(),
        rust(true),
        program.guards.len()
    ));
    for rule in &program.rules {
        text.push_str(&format!("  rule: {}\n", rule.to_source(program)));
    }
    // Numbered as warnings and `run --trace` number them.
    for (i, plan) in program.plans.iter().enumerate() {
        text.push_str(&format!("  {i}: {}\n", plan.to_source(program)));
    }
    let warnings = crate::check::check(program);
    for w in &warnings {
        text.push_str(&format!("warning[{}]: {}\n", w.kind, w.message));
    }
    text.push_str(&format!("{} warning(s)\n", warnings.len()));
    write!(out, "{text}").map_err(|e| e.to_string())?;
    Ok(OK)
}

fn plans_command(strategy: &Path, limits: Limits, out: &mut dyn Write) -> Result<u8, String> {
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let guest = runtime.load_file(strategy).map_err(|e| e.to_string())?;
    write!(out, "{}", guest.program().to_source()).map_err(|e| e.to_string())?;
    Ok(OK)
}

/// Sets one limit.
type SetLimit = fn(&mut Limits, u64);

/// The limits `--limit` can change, with a setter each.
const LIMITS: &[(&str, SetLimit)] = &[
    ("fuel-per-call", |l, v| l.fuel_per_call = v),
    ("fuel-per-cycle", |l, v| l.fuel_per_cycle = v),
    ("fuel-for-load", |l, v| l.fuel_for_load = v),
    ("host-work-per-call", |l, v| l.host_work_per_call = v),
    ("memory", |l, v| l.memory_bytes = v as usize),
    ("stack", |l, v| l.stack_bytes = v as usize),
    ("log", |l, v| l.log_bytes = v as usize),
    ("record-bytes", |l, v| l.record_bytes = v),
    ("wall-clock-ms", |l, v| l.wall_clock_ms = v),
    ("component-bytes", |l, v| l.component_bytes = v),
    ("compile-seconds", |l, v| l.compile_seconds = v),
    ("compile-memory", |l, v| l.compile_memory = v),
    ("robot-commands-per-call", |l, v| {
        l.robot_commands_per_call = v.min(u64::from(u32::MAX)) as u32
    }),
    ("plans", |l, v| l.quotas.plans = v as usize),
    ("intentions", |l, v| l.quotas.intentions = v as usize),
    ("stack-depth", |l, v| l.quotas.stack_depth = v as usize),
    ("events", |l, v| l.quotas.events = v as usize),
    ("beliefs", |l, v| l.quotas.beliefs = v as usize),
    ("beliefs-per-cycle", |l, v| l.quotas.beliefs_per_cycle = v as usize),
    ("matches-per-cycle", |l, v| l.quotas.matches_per_cycle = v as usize),
    ("term-nodes", |l, v| l.quotas.term_nodes = v as usize),
    ("term-depth", |l, v| l.quotas.term_depth = v as usize),
    ("term-bytes", |l, v| l.quotas.term_bytes = v as usize),
    ("rule-depth", |l, v| l.quotas.rule_depth = v as usize),
    ("work-per-cycle", |l, v| l.quotas.work_per_cycle = v),
];

fn parse_limit(text: &str) -> Result<(String, u64), String> {
    let (name, value) =
        text.split_once('=').ok_or("expected NAME=VALUE, e.g. fuel-per-call=1000000")?;
    if !LIMITS.iter().any(|(n, _)| *n == name) {
        let names: Vec<&str> = LIMITS.iter().map(|(n, _)| *n).collect();
        return Err(format!("unknown limit `{name}` (known: {})", names.join(", ")));
    }
    let value = value.parse().map_err(|_| format!("`{value}` is not a whole number"))?;
    Ok((name.to_string(), value))
}

fn parse_team(text: &str) -> Result<profeta_sim::Team, String> {
    match text {
        "blue" => Ok(profeta_sim::Team::Blue),
        "yellow" => Ok(profeta_sim::Team::Yellow),
        _ => Err(format!("`{text}` is not a team (blue or yellow)")),
    }
}

fn parse_config(text: &str) -> Result<profeta_sim::FieldConfig, String> {
    text.parse().map_err(|e: profeta_sim::FieldConfigError| e.to_string())
}

fn parse_noise(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(mm) if mm.is_finite() && mm >= 0.0 => Ok(mm),
        _ => Err(format!("`{text}` is not a distance in mm (a number, 0 or more)")),
    }
}

/// The default limits with `--limit` changes applied, compiling with `compiler`.
pub(crate) fn limits_with(changes: &[(String, u64)], compiler: &Compiler) -> Limits {
    let mut limits = Limits { compiler: compiler.clone(), ..Limits::default() };
    for (name, value) in changes {
        if let Some((_, set)) = LIMITS.iter().find(|(n, _)| n == name) {
            set(&mut limits, *value);
        }
    }
    limits
}
