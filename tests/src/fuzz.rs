//! A seeded fuzzer for every decoder of untrusted input: what a component hands over as its
//! program, AgentSpeak source, scenario and replay JSON, link messages from a robot, `serve`'s
//! commands, and the files of the component cache.
//!
//! Each target starts from valid inputs of its kind (its seeds) and feeds the decoder
//! mutations of them: bytes flipped, chunks cut, repeated or spliced from another seed,
//! numbers swapped for extremes, nodes of a flattened term or plan body changed. A target
//! fails when the code under test panics; a malformed input must come back as an error.
//! The same seed gives the same inputs, so a failure is reproduced by its seed and iteration.
//! `cargo run -p profeta-tests --bin profeta-fuzz -- --help` runs one for a while;
//! `tests/tests/fuzz.rs` runs each briefly in CI and replays `tests/fuzz/regressions`.

use std::io::{Cursor, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use profeta_engine::{ActionRequest, Agent, Environment, Fault, Knowledge, Outcome, Quotas, Term};
use profeta_syntax as syntax;

/// The decoders, by name.
pub const TARGETS: &[&str] = &["asl", "program", "scenario", "replay", "link", "serve", "cache"];

/// A small, seeded generator (SplitMix64): the same seed, the same inputs on any machine.
pub struct Rng(u64);

impl Rng {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn bits(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number below `n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.bits() % n as u64) as usize }
    }

    /// True one time in `n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }
}

/// Numbers that break code which assumes sane ones.
const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967295",
    "NaN",
    "null",
    "\"\"",
    "[]",
    "{}",
    "99999999999999999999",
];

/// `input` changed by one to four random edits, drawing on `others` for splices.
pub fn mutate(rng: &mut Rng, input: &[u8], others: &[Vec<u8>]) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..=rng.below(4) {
        let at = rng.below(out.len() + 1);
        match rng.below(8) {
            0 if !out.is_empty() => {
                let i = rng.below(out.len());
                out[i] ^= 1 << rng.below(8);
            }
            1 if !out.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(out.len());
                out.drain(at.min(end)..end);
            }
            2 if at < out.len() => {
                let end = (at + 1 + rng.below(64)).min(out.len());
                let chunk = out[at..end].to_vec();
                let times = 1 + rng.below(8);
                for _ in 0..times {
                    out.splice(at..at, chunk.iter().copied());
                }
            }
            3 if !others.is_empty() => {
                let other = &others[rng.below(others.len())];
                let from = rng.below(other.len());
                let end = (from + 1 + rng.below(64)).min(other.len());
                out.splice(at..at, other[from..end].iter().copied());
            }
            4 => {
                // A number, replaced by an extreme one.
                let digits = out.iter().position(|b| b.is_ascii_digit());
                let text = EXTREMES[rng.below(EXTREMES.len())].as_bytes();
                let start = digits.map_or(at, |d| (d + rng.below(out.len() - d)).min(out.len()));
                let end =
                    (start..out.len()).find(|&i| !out[i].is_ascii_digit()).unwrap_or(out.len());
                out.splice(start..end, text.iter().copied());
            }
            5 => {
                let special =
                    ["\u{0}", "\u{1b}[2J", "\u{2028}", "\u{feff}", "(", "[", "{", "\"", "\\", "\n"];
                let text = special[rng.below(special.len())].repeat(1 + rng.below(4));
                out.splice(at..at, text.bytes());
            }
            6 => out.truncate(at),
            _ => {
                // Deep nesting, which recursive code pays for in stack.
                let (open, close) = [("(", ")"), ("[", "]"), ("{", "}"), ("f(", ")")][rng.below(4)];
                let depth = 1 + rng.below(2000);
                let mut deep = open.repeat(depth).into_bytes();
                deep.extend(close.repeat(depth).bytes());
                out.splice(at..at, deep);
            }
        }
    }
    out
}

/// What one target does with one input: `Err` only for a failure of the code under test
/// (an error the decoder returns is the right answer to a bad input).
type Check = fn(&[u8]) -> Result<(), String>;

/// The target named `name`: its seeds and its check.
pub fn target(name: &str) -> Option<(Vec<Vec<u8>>, Check)> {
    let target: (Vec<Vec<u8>>, Check) = match name {
        "asl" => (asl_seeds(), check_asl),
        "program" => (asl_seeds(), check_program),
        "scenario" => (files_with_extension("strategies", "json"), check_scenario),
        "replay" => (vec![replay_seed()], check_replay),
        "link" => (link_seeds(), check_link),
        "serve" => (serve_seeds(), check_serve),
        "cache" => (vec![b"\0asm\x0d\0\x01\0".to_vec(), crate::compile_bomb(3, 2)], check_cache),
        _ => return None,
    };
    Some(target)
}

/// One input that made a target fail.
#[derive(Debug)]
pub struct Failure {
    /// The iteration it came at.
    pub iteration: u64,
    /// The input.
    pub input: Vec<u8>,
    /// The panic's message, or what was wrong.
    pub message: String,
}

/// Feeds `check` one input, turning a panic into a failure message.
pub fn run_one(check: Check, input: &[u8]) -> Result<(), String> {
    match catch_unwind(AssertUnwindSafe(|| check(input))) {
        Ok(result) => result,
        Err(panic) => Err(panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "a panic".into())),
    }
}

/// Runs target `name` from `seed` for `iterations` inputs (the seeds themselves first), or
/// until `until` says stop; `current` (if given) is written with each input before it is
/// tried, so that an input that aborts the process (a stack overflow) is not lost.
pub fn run(
    name: &str,
    seed: u64,
    iterations: u64,
    current: Option<&Path>,
    mut until: impl FnMut(u64) -> bool,
) -> Result<(u64, Vec<Failure>), String> {
    let (seeds, check) = target(name).ok_or(format!("no fuzz target `{name}`"))?;
    let mut rng = Rng::new(seed);
    let mut failures = Vec::new();
    let mut done = 0;
    while done < iterations && !until(done) {
        let input = match seeds.get(done as usize) {
            Some(seed) => seed.clone(),
            None => {
                let from = rng.below(seeds.len());
                mutate(&mut rng, &seeds[from], &seeds)
            }
        };
        if let Some(path) = current {
            std::fs::write(path, &input).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        if let Err(message) = run_one(check, &input) {
            failures.push(Failure { iteration: done, input, message });
        }
        done += 1;
    }
    Ok((done, failures))
}

fn text(input: &[u8]) -> String {
    String::from_utf8_lossy(input).into_owned()
}

/// Every file under `dir` (in the repository) ending in `.extension`, sorted.
fn files_with_extension(dir: &str, extension: &str) -> Vec<Vec<u8>> {
    let mut paths = Vec::new();
    let mut todo = vec![crate::root().join(dir)];
    while let Some(dir) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() && !path.ends_with("target") {
                todo.push(path);
            } else if path.extension().is_some_and(|e| e == extension) {
                paths.push(path);
            }
        }
    }
    paths.sort();
    paths.iter().filter_map(|p| std::fs::read(p).ok()).collect()
}

fn asl_seeds() -> Vec<Vec<u8>> {
    let mut seeds = files_with_extension("bench/programs", "asl");
    seeds.extend(files_with_extension("strategies/conformance", "asl"));
    seeds
}

/// Quotas small enough that a mutated program's run stays quick.
fn small_quotas() -> Quotas {
    Quotas { work_per_cycle: 200_000, term_nodes: 2_000, ..Quotas::default() }
}

/// Actions do nothing; guards are false.
struct Nothing;

impl Environment for Nothing {
    fn act(&mut self, _: &mut Knowledge, _: ActionRequest<'_>) -> Result<Outcome, Fault> {
        Ok(Outcome::Done)
    }
    fn guard(&mut self, _: &mut Knowledge, _: u32, _: &[Term]) -> Result<bool, Fault> {
        Ok(false)
    }
}

/// Loads `program` and runs it a few cycles: every refusal or fault is an answer.
fn load_and_run(program: &syntax::Agent) {
    if let Ok(mut agent) = Agent::with_quotas("fuzz", program, small_quotas()) {
        for _ in 0..200 {
            if agent.cycle(&mut Nothing).is_err() || agent.is_finished() {
                break;
            }
        }
    }
}

fn check_asl(input: &[u8]) -> Result<(), String> {
    if let Ok(program) = syntax::parse_agent(&text(input)) {
        load_and_run(&program);
    }
    Ok(())
}

/// The program as a component hands it over: every term, context and body flattened to the
/// nodes that cross the boundary, some of them changed, then read back as the host reads a
/// component's program (depth limit 64), validated, compiled and run.
fn check_program(input: &[u8]) -> Result<(), String> {
    let Ok(mut program) = syntax::parse_agent(&text(input)) else { return Ok(()) };
    let mut rng =
        Rng::new(input.iter().fold(7u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(*b))));
    let term = |t: &syntax::Term, rng: &mut Rng| {
        let mut nodes = Vec::new();
        syntax::flatten(t, &mut nodes);
        if rng.one_in(3) && !nodes.is_empty() {
            let i = rng.below(nodes.len());
            nodes[i] = match rng.below(6) {
                0 => syntax::Node::Compound("f".into(), rng.below(5) as u32),
                1 => syntax::Node::List(rng.below(5) as u32),
                2 => syntax::Node::Var(rng.below(40) as u32),
                3 => syntax::Node::Annotated(rng.below(4) as u32),
                4 => syntax::Node::Cons(rng.below(4) as u32),
                _ => syntax::Node::Int(i64::MIN),
            };
        }
        syntax::unflatten(&nodes, 64).ok()
    };
    for belief in &mut program.beliefs {
        if let Some(t) = term(belief, &mut rng) {
            *belief = t;
        }
    }
    for plan in &mut program.plans {
        if let Some(t) = term(&plan.trigger.atom, &mut rng) {
            plan.trigger.atom = t;
        }
        let mut context = syntax::flatten_conjunction(&plan.context);
        if !context.is_empty() && rng.one_in(3) {
            let i = rng.below(context.len());
            context[i] = match rng.below(3) {
                0 => syntax::LiteralNode::Negation(rng.below(4) as u32),
                1 => syntax::LiteralNode::Disjunction(rng.below(4) as u32),
                _ => syntax::LiteralNode::Guard { guard: rng.below(3) as u32, args: vec![99] },
            };
        }
        if let Ok(c) = syntax::unflatten_conjunction(&context, 64) {
            plan.context = c;
        }
        let mut body = syntax::flatten_body(&plan.body);
        if !body.is_empty() && rng.one_in(3) {
            let i = rng.below(body.len());
            body[i] = match rng.below(3) {
                0 => syntax::StepNode::Else(rng.below(4) as u32),
                1 => syntax::StepNode::While { condition: Vec::new(), steps: rng.below(4) as u32 },
                _ => syntax::StepNode::Simple(syntax::Step::Act {
                    action: rng.below(5) as u32,
                    args: Vec::new(),
                }),
            };
            if rng.one_in(2) {
                let j = rng.below(body.len());
                body.swap(i, j);
            }
        }
        if let Ok(b) = syntax::unflatten_body(&body, 64) {
            plan.body = b;
        }
        if rng.one_in(4) {
            plan.var_names.truncate(rng.below(plan.var_names.len() + 1));
        }
    }
    if program.validate().is_ok() {
        load_and_run(&program);
    }
    Ok(())
}

/// A small program the scenario target runs against the scenario.
const SCENARIO_AGENT: &str =
    "!go.\n+!go <- act(1); !go.\n+b(X) <- act(X).\n+!park <- .wait(100).\n";

fn check_scenario(input: &[u8]) -> Result<(), String> {
    let Ok(file) = serde_json::from_str::<profeta_host::scenario::ScenarioFile>(&text(input))
    else {
        return Ok(());
    };
    let program = profeta_host::run::SourceProgram::parse("fuzz", "fuzz.asl", SCENARIO_AGENT)
        .map_err(|e| format!("the scenario target's program: {e}"))?;
    if let Ok((mut agent, scenario)) =
        profeta_host::run::prepare(&program, &file, "fuzz", small_quotas())
    {
        let mut program = program;
        let options = profeta_host::run::Options {
            max_cycles: Some(300),
            record_bytes: Some(1 << 20),
            ..Default::default()
        };
        let report = profeta_host::run::run(&mut agent, &mut program, &scenario, &options);
        let _ = report.render("fuzz", &scenario);
    }
    Ok(())
}

/// A replay of a short match of two strategies that do nothing (written once).
fn replay_seed() -> Vec<u8> {
    use profeta_replay::{ElementInput, PlaceInput, Pose, ReplayWriter, RobotInput, StepInput};
    let header = profeta_host::arena::record::header("1:1", 0, ["idle", "idle"]);
    let elements = header.elements.len();
    let mut writer = ReplayWriter::new(header).expect("a valid header");
    for step in 0..3 {
        let robots = ["blue", "yellow"]
            .map(|team| {
                RobotInput::new(team, Pose { x: 250.0 + f64::from(step), y: 1850.0, theta: 0.0 })
            })
            .into_iter()
            .map(|mut r| {
                r.beliefs = Some(vec!["pose(250,1850,0)".into()]);
                r.intentions = Some(Vec::new());
                r
            })
            .collect();
        let elements = (0..elements)
            .map(|i| ElementInput { x: i as f64, y: 100.0, place: PlaceInput::Table })
            .collect();
        writer.record(StepInput { robots, elements }).expect("a valid step");
    }
    writer.finish().to_json().into_bytes()
}

fn check_replay(input: &[u8]) -> Result<(), String> {
    if let Ok(replay) = profeta_replay::Replay::from_json(&text(input)) {
        let _ = replay.to_html();
        let again = replay.to_json();
        profeta_replay::Replay::from_json(&again)
            .map_err(|e| format!("a replay written does not read back: {e}"))?;
    }
    Ok(())
}

fn link_seeds() -> Vec<Vec<u8>> {
    use profeta_link::protocol::{FromRobot, Reading, VERSION, line};
    let table = profeta_sim::Table::new("1:1".parse().expect("a configuration"));
    let reading = Reading::new(table.sensors(profeta_sim::Team::Blue), Some(0));
    let hello = line(&FromRobot::Hello { version: VERSION, team: Some(profeta_sim::Team::Blue) });
    let mut session = hello.clone();
    session.push_str(&line(&FromRobot::Start));
    session.push_str(&line(&FromRobot::Sensors(reading.clone())));
    session.push_str(&line(&FromRobot::Done { id: profeta_sim::CommandId(1), time_ms: 20 }));
    session.push_str(&line(&FromRobot::Sensors(reading.clone())));
    let fault = FromRobot::Fault { slot: profeta_sim::Slot::Motion, message: "stuck".into() };
    let mut faulty = hello;
    faulty.push_str(&line(&fault));
    faulty.push_str(&line(&FromRobot::Sensors(reading)));
    vec![session.into_bytes(), faulty.into_bytes()]
}

/// The robot's side of a session is `input`, line by line; the host connects, issues a
/// command and polls, as `drive` does.
fn check_link(input: &[u8]) -> Result<(), String> {
    use profeta_link::{LinkOptions, LinkRobot, Transport};
    use profeta_sim::Robot;
    let bytes = input.to_vec();
    let mut first = true;
    let connect = Box::new(move |_| {
        if !std::mem::take(&mut first) {
            return Err(std::io::Error::other("gone"));
        }
        Ok(Transport::new(Cursor::new(bytes.clone()), std::io::sink(), None))
    });
    let options = LinkOptions {
        timeout: Duration::from_millis(50),
        retry_first: Duration::from_millis(1),
        retry_max: Duration::from_millis(1),
        give_up: Duration::from_millis(1),
        ..LinkOptions::DEFAULT
    };
    if let Ok(mut robot) = LinkRobot::connect(connect, options) {
        robot.go_to(400.0, 1378.0);
        for _ in 0..4 {
            let report = robot.poll();
            let _ = report.sensors.pose.translation.vector.norm();
        }
        let _ = robot.take_log();
    }
    Ok(())
}

fn serve_seeds() -> Vec<Vec<u8>> {
    let corn = crate::component("figure6");
    let scenario = crate::scenario("figure6", "c0-only-white.json");
    let commands = format!(
        "help\nstatus\nload corn {}\nstatus\nstart corn {scenario}\nstop\nunload corn\nunload corn\nload a\nmatch corn corn 4:2 7\nstop\nquit\n",
        corn.display()
    );
    vec![commands.into_bytes(), b"load x /dev/null\nstart x /nowhere\n\xff\xfe\nstatus\n".to_vec()]
}

/// `serve` reads `input` as its commands, then its input ends.
fn check_serve(input: &[u8]) -> Result<(), String> {
    use profeta_host::sandbox::{Limits, Runtime};
    let limits = Limits { compiler: crate::compile_worker(), ..Limits::default() };
    let runtime = Runtime::new(limits).map_err(|e| e.to_string())?;
    let out = Arc::new(Mutex::new(Vec::new()));
    let shared: profeta_host::serve::Output = out.clone();
    let code = profeta_host::serve::serve(runtime, None, None, Cursor::new(input.to_vec()), shared);
    if code != 0 {
        return Err(format!("serve exited with {code}"));
    }
    let written = out.lock().map_err(|_| "the output lock")?.clone();
    let text = String::from_utf8(written).map_err(|_| "serve wrote bytes that are not UTF-8")?;
    let first = text.lines().next().unwrap_or_default();
    if first != "ok profeta serve ready (type `help`)" {
        return Err(format!("serve did not greet: {first:?}"));
    }
    Ok(())
}

/// A cache entry (or its key) replaced by `input`: the cache must refuse it and compile.
fn check_cache(input: &[u8]) -> Result<(), String> {
    use profeta_host::sandbox::{ComponentCache, Limits, Runtime, Source};
    let dir = std::env::temp_dir().join(format!("profeta-fuzz-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let runtime = Runtime::new(Limits::default()).map_err(|e| e.to_string())?;
    let bytes = b"\0asm\x0d\0\x01\0";
    let cache = ComponentCache::open(&dir).map_err(|e| e.to_string())?;
    runtime.compile_cached(&cache, "empty", bytes).map_err(|e| e.to_string())?;
    let entry = std::fs::read_dir(&dir)
        .map_err(|e| e.to_string())?
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|x| x == "cwasm"))
        .ok_or("no cache entry written")?;
    // Half the time the entry is replaced, else the key.
    let victim = if input.first().is_some_and(|b| b % 2 == 0) { entry } else { dir.join("key") };
    std::fs::File::create(&victim)
        .and_then(|mut f| f.write_all(input))
        .map_err(|e| e.to_string())?;
    match ComponentCache::open(&dir) {
        Ok(cache) => {
            let (_, source) =
                runtime.compile_cached(&cache, "empty", bytes).map_err(|e| e.to_string())?;
            if source == Source::Cache {
                return Err("a file this host did not write was deserialised".into());
            }
        }
        Err(e) if victim.ends_with("key") => drop(e),
        Err(e) => return Err(format!("the cache did not open after its entry changed: {e}")),
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
