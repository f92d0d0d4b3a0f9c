//! `profeta serve`: a long-running host that keeps one wasmtime engine, compiles each strategy
//! once (and caches the compiled form on disk), and swaps strategies between matches.
//!
//! It reads one command per line (from stdin) and answers with lines that start with `ok `,
//! `error ` or, for a match's own output, `| `:
//!
//! ```text
//! load NAME PATH         compile (or fetch from the cache) the component at PATH as NAME,
//!                        in the background: `ok load` or `error load` comes when it is done
//! unload NAME            forget NAME
//! start NAME SCENARIO    run a match of NAME against the scenario file, in the background
//! match BLUE YELLOW [SIDE:CENTRE [SEED]]
//!                        play a match on the simulated table, in the background
//! stop                   stop the running match between two cycles
//! status                 the loaded strategies and the running match
//! help                   this list
//! quit                   stop any match and exit (end of input does the same)
//! ```
//!
//! A PATH or SCENARIO is the rest of the line, so it may hold spaces. A line that is not
//! UTF-8, or longer than [`MAX_LINE`] bytes, is answered with an error and skipped.
//!
//! With `--watch DIR`, every `*.wasm` in DIR is loaded under its file stem at start, and
//! reloaded when the file changes, but only between matches: a running match keeps the
//! strategy it started with.

use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime};

use profeta_sim::Team;
use wasmtime::component::Component;

use crate::run::{self, Options};
use crate::sandbox::{ComponentCache, Runtime, Source};
use crate::scenario::ScenarioFile;

/// Where the server writes; shared with the thread running a match.
pub type Output = Arc<Mutex<dyn Write + Send>>;

/// What wakes the server's loop.
enum Message {
    /// A command line.
    Command(String),
    /// A line that could not be read as a command: why.
    BadLine(String),
    /// End of input.
    Eof,
    /// A watched file appeared or changed.
    Changed(String, PathBuf),
    /// The running match finished.
    MatchEnded,
    /// A strategy's compile (and first instantiation) finished, well or not.
    Compiled(Box<Compiled>),
}

/// What a compile thread hands back.
struct Compiled {
    name: String,
    /// Which load of `name` this answers: only the latest counts.
    generation: u64,
    /// `load` or `reload`, for the answer.
    verb: &'static str,
    path: PathBuf,
    hash: String,
    started: Instant,
    result: Result<(Component, Source), String>,
}

struct Loaded {
    path: PathBuf,
    component: Component,
    hash: String,
}

struct Running {
    name: String,
    stop: Arc<AtomicBool>,
    thread: JoinHandle<()>,
}

/// The server's state.
struct Server {
    runtime: Arc<Runtime>,
    /// `None` when the cache could not be trusted: every load compiles.
    cache: Option<Arc<ComponentCache>>,
    strategies: BTreeMap<String, Loaded>,
    /// Strategies being compiled, each on a thread of its own: the generation of the latest
    /// load of each, and its path.
    compiling: BTreeMap<String, (u64, PathBuf)>,
    /// Loads started so far, to tell a compile's answer from an older one's.
    loads: u64,
    running: Option<Running>,
    /// Reloads that arrived during a match, applied when it ends.
    pending: BTreeMap<String, PathBuf>,
    out: Output,
    events: Sender<Message>,
}

/// Serves commands from `input` until `quit` or end of input; returns the exit code.
pub fn serve(
    runtime: Runtime,
    cache: Option<ComponentCache>,
    watch: Option<PathBuf>,
    input: impl BufRead + Send + 'static,
    out: Output,
) -> u8 {
    let (events, inbox) = channel();
    spawn_reader(input, events.clone());
    let mut server = Server {
        runtime: Arc::new(runtime),
        cache: cache.map(Arc::new),
        strategies: BTreeMap::new(),
        compiling: BTreeMap::new(),
        loads: 0,
        running: None,
        pending: BTreeMap::new(),
        out,
        events: events.clone(),
    };
    if let Some(dir) = watch {
        spawn_watcher(dir, events);
    }
    server.say("ok profeta serve ready (type `help`)");
    server.serve(inbox);
    0
}

/// The component cache in `dir` (or the default place), or `None`, with a warning on `warn`,
/// when there is no place for it or it cannot be trusted (another user could have written to
/// it): the server then compiles every strategy it loads.
pub fn open_cache(dir: Option<PathBuf>, warn: &mut dyn std::io::Write) -> Option<ComponentCache> {
    let Some(dir) = dir.or_else(ComponentCache::default_dir) else {
        let _ = writeln!(
            warn,
            "profeta: warning: no component cache (set HOME or XDG_CACHE_HOME, or pass \
             --cache DIR): every strategy is compiled afresh"
        );
        return None;
    };
    match ComponentCache::open(&dir) {
        Ok(cache) => Some(cache),
        Err(e) => {
            let _ = writeln!(
                warn,
                "profeta: warning: not using the component cache {}: {e}; every strategy is \
                 compiled afresh",
                dir.display()
            );
            None
        }
    }
}

impl Server {
    fn say(&self, text: &str) {
        let mut out = self.out.lock().expect("output lock");
        let _ = writeln!(out, "{text}");
        let _ = out.flush();
    }

    fn serve(&mut self, inbox: Receiver<Message>) {
        while let Ok(message) = inbox.recv() {
            match message {
                Message::Command(line) => {
                    if !self.command(line.trim()) {
                        break;
                    }
                }
                Message::BadLine(why) => self.say(&format!("error {why}")),
                Message::Eof => break,
                Message::Changed(name, path) if self.running.is_some() => {
                    self.pending.insert(name, path);
                }
                Message::Changed(name, path) => self.load(&name, &path, "reload"),
                Message::MatchEnded => self.match_ended(),
                Message::Compiled(compiled) => self.compiled(*compiled),
            }
        }
        self.stop_match();
    }

    /// Runs one command; false means quit.
    fn command(&mut self, line: &str) -> bool {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            [] => {}
            ["load", name, _, ..] => self.load(name, Path::new(rest(line, 2)), "load"),
            ["unload", name] => {
                let compiling = self.compiling.remove(*name).is_some();
                match self.strategies.remove(*name).is_some() || compiling {
                    true => self.say(&format!("ok unload {name}")),
                    false => self.say(&format!("error unload: no strategy named `{name}`")),
                }
            }
            ["start", name, _, ..] => self.start(name, Path::new(rest(line, 2))),
            ["match", blue, yellow, rest @ ..] if rest.len() <= 2 => {
                self.start_match(blue, yellow, rest)
            }
            ["stop"] => match &self.running {
                Some(r) => {
                    r.stop.store(true, Ordering::Relaxed);
                    self.say(&format!("ok stopping the match of {}", r.name));
                }
                None => self.say("error stop: no match is running"),
            },
            ["status"] => self.status(),
            ["help"] => self.say(&format!("ok commands: {}", COMMANDS.join("; "))),
            ["quit"] => return false,
            [verb, ..] if usage(verb).is_some() => {
                self.say(&format!("error usage: {}", usage(verb).expect("checked")));
            }
            [verb, ..] => self.say(&format!("error unknown command `{verb}` (try `help`)")),
        }
        true
    }

    /// Reads the component at `path` and compiles it as `name` on a thread of its own (in a
    /// bounded worker process): the server goes on answering, and the answer comes when the
    /// compile ends ([`Server::compiled`]).
    fn load(&mut self, name: &str, path: &Path, verb: &'static str) {
        let started = Instant::now();
        let bytes = match self.runtime.read_component(path) {
            Ok(bytes) => bytes,
            Err(e) => return self.say(&format!("error {verb} {name}: {e}")),
        };
        self.loads += 1;
        let generation = self.loads;
        self.compiling.insert(name.to_string(), (generation, path.to_path_buf()));
        let (runtime, cache, events) =
            (self.runtime.clone(), self.cache.clone(), self.events.clone());
        let (name, path) = (name.to_string(), path.to_path_buf());
        std::thread::spawn(move || {
            let compiled = match &cache {
                Some(cache) => runtime.compile_cached(cache, &name, &bytes),
                None => runtime.compile(&name, &bytes).map(|c| (c, Source::Compiled)),
            };
            // Instantiate once now, so a component that does not load is refused here, not
            // at the start of a match.
            let result = compiled.and_then(|(component, source)| {
                runtime.instantiate(&name, &component).map(|_| (component, source))
            });
            let hash = blake3::hash(&bytes).to_hex()[..12].to_string();
            let result = result.map_err(|e| e.to_string());
            let done = Compiled { name, generation, verb, path, hash, started, result };
            let _ = events.send(Message::Compiled(Box::new(done)));
        });
    }

    /// A compile ended: the strategy is loaded, or the error said. An answer to a load that
    /// a later load or an `unload` of the same name overtook is dropped.
    fn compiled(&mut self, done: Compiled) {
        let Compiled { name, generation, verb, path, hash, started, result } = done;
        if self.compiling.get(&name).is_none_or(|(latest, _)| *latest != generation) {
            return;
        }
        self.compiling.remove(&name);
        let (component, source) = match result {
            Ok(loaded) => loaded,
            Err(e) => return self.say(&format!("error {verb} {name}: {e}")),
        };
        let how = match source {
            Source::Cache => "from the cache",
            Source::Compiled => "compiled",
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        self.say(&format!("ok {verb} {name} {hash} ({how}, {ms:.2} ms)"));
        self.strategies.insert(name, Loaded { path, component, hash });
    }

    fn start(&mut self, name: &str, scenario_path: &Path) {
        if let Some(r) = &self.running {
            return self.say(&format!(
                "error start: the match of {} is still running (`stop` it)",
                r.name
            ));
        }
        let Some(loaded) = self.strategies.get(name) else {
            return self.say(&format!("error start: {}", self.missing(name)));
        };
        let started = Instant::now();
        let file = match ScenarioFile::read(scenario_path) {
            Ok(file) => file,
            Err(e) => return self.say(&format!("error start: {e}")),
        };
        let mut guest = match self.runtime.instantiate(name, &loaded.component) {
            Ok(guest) => guest,
            Err(e) => return self.say(&format!("error start: {e}")),
        };
        let shown = scenario_path.display().to_string();
        let quotas = self.runtime.limits().quotas.clone();
        let (mut agent, scenario) = match run::prepare(&guest, &file, &shown, quotas) {
            Ok(prepared) => prepared,
            Err(e) => return self.say(&format!("error start: {e}")),
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        self.say(&format!("ok start {name} on {} (ready in {ms:.2} ms)", scenario.name));
        let stop = Arc::new(AtomicBool::new(false));
        let record_bytes = Some(self.runtime.limits().record_bytes);
        let options = Options { stop: Some(stop.clone()), record_bytes, ..Options::default() };
        let (out, strategy) = (self.out.clone(), name.to_string());
        self.spawn(name.to_string(), stop, move || {
            let report = run::run(&mut agent, &mut guest, &scenario, &options);
            let text = report.render(&strategy, &scenario);
            let mut out = out.lock().expect("output lock");
            text.lines().for_each(|line| {
                let _ = writeln!(out, "| {line}");
            });
            let _ = out.flush();
        });
    }

    /// `match BLUE YELLOW [CONFIG [SEED]]`: both strategies instantiated fresh from their
    /// compiled components, then a whole match on the simulated table in the background.
    fn start_match(&mut self, blue: &str, yellow: &str, rest: &[&str]) {
        if let Some(r) = &self.running {
            let name = &r.name;
            return self
                .say(&format!("error match: the match of {name} is still running (`stop` it)"));
        }
        let started = Instant::now();
        let config = rest.first().copied().unwrap_or("1:1");
        let mut settings = match config.parse() {
            // Only the score and the faults are reported: no replay to record.
            Ok(config) => {
                crate::arena::Settings { replay: false, ..crate::arena::Settings::new(config) }
            }
            Err(e) => return self.say(&format!("error match: {e}")),
        };
        if let Some(seed) = rest.get(1) {
            match seed.parse() {
                Ok(seed) => settings.seed = seed,
                Err(_) => {
                    return self.say(&format!("error match: seed `{seed}` is not a whole number"));
                }
            }
        }
        let enter = |name: &str, team| -> Result<crate::arena::Contender, String> {
            let loaded = self.strategies.get(name).ok_or_else(|| self.missing(name))?;
            let seed = crate::arena::strategy_seed(settings.seed, team);
            let guest = self
                .runtime
                .instantiate_seeded(name, &loaded.component, seed)
                .map_err(|e| e.to_string())?;
            crate::arena::Contender::new(guest, self.runtime.limits().quotas.clone())
        };
        let (mut b, mut y) = match (enter(blue, Team::Blue), enter(yellow, Team::Yellow)) {
            (Ok(b), Ok(y)) => (b, y),
            (Err(e), _) | (_, Err(e)) => return self.say(&format!("error match: {e}")),
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let title = format!("{blue} vs {yellow}");
        self.say(&format!("ok match {title} on {config} (ready in {ms:.2} ms)"));
        let stop = Arc::new(AtomicBool::new(false));
        settings.stop = Some(stop.clone());
        let out = self.out.clone();
        self.spawn(title, stop, move || {
            let text = match crate::arena::play(&mut b, &mut y, &settings) {
                Ok(outcomes) => {
                    crate::matches::summary(&outcomes, [b.guest.name(), y.guest.name()], &settings)
                }
                Err(e) => format!("error: {e}\n"),
            };
            let mut out = out.lock().expect("output lock");
            text.lines().for_each(|line| {
                let _ = writeln!(out, "| {line}");
            });
            let _ = out.flush();
        });
    }

    /// Runs `play` on a match thread, the server told when it ends however it ends.
    fn spawn(&mut self, name: String, stop: Arc<AtomicBool>, play: impl FnOnce() + Send + 'static) {
        let (out, events, what) = (self.out.clone(), self.events.clone(), name.clone());
        // A big stack: the engine walks terms recursively (their depth is bounded by quota).
        let thread = std::thread::Builder::new().stack_size(64 << 20).spawn(move || {
            // Tells the server the match is over however the thread ends, even by a panic.
            let _ended = Ended(events);
            if std::panic::catch_unwind(std::panic::AssertUnwindSafe(play)).is_err() {
                let mut out = out.lock().expect("output lock");
                let _ =
                    writeln!(out, "error match {what}: the host failed (a bug; please report it)");
            }
        });
        match thread {
            Ok(thread) => self.running = Some(Running { name, stop, thread }),
            Err(e) => self.say(&format!("error start: cannot start a match thread: {e}")),
        }
    }

    /// The match thread is over: the server says so itself, once it no longer counts the match
    /// as running, so a command sent after `ok match .. ended` never finds it still running.
    fn match_ended(&mut self) {
        if let Some(r) = self.running.take() {
            let _ = r.thread.join();
            self.say(&format!("ok match {} ended", r.name));
        }
        for (name, path) in std::mem::take(&mut self.pending) {
            self.load(&name, &path, "reload");
        }
    }

    fn stop_match(&mut self) {
        if let Some(r) = self.running.take() {
            r.stop.store(true, Ordering::Relaxed);
            let _ = r.thread.join();
            self.say(&format!("ok match {} ended", r.name));
        }
    }

    /// Why there is no strategy `name` to play.
    fn missing(&self, name: &str) -> String {
        match self.compiling.contains_key(name) {
            true => format!("`{name}` is still compiling (wait for `ok load {name}`)"),
            false => format!("no strategy named `{name}` (`load` it first)"),
        }
    }

    fn status(&self) {
        let running = self.running.as_ref().map_or("none", |r| r.name.as_str());
        self.say(&format!(
            "ok status: {} strategy(ies), running: {running}",
            self.strategies.len()
        ));
        for (name, s) in &self.strategies {
            self.say(&format!("ok   {name} {} {}", s.hash, s.path.display()));
        }
        for (name, (_, path)) in &self.compiling {
            self.say(&format!("ok   {name} compiling {}", path.display()));
        }
    }
}

/// Sends [`Message::MatchEnded`] when dropped.
struct Ended(Sender<Message>);

impl Drop for Ended {
    fn drop(&mut self) {
        let _ = self.0.send(Message::MatchEnded);
    }
}

/// The usage line of the command named exactly `verb`.
fn usage(verb: &str) -> Option<&'static str> {
    COMMANDS.iter().copied().find(|c| c.split_whitespace().next() == Some(verb))
}

/// The commands, for `help` and usage errors.
const COMMANDS: &[&str] = &[
    "load NAME PATH",
    "unload NAME",
    "start NAME SCENARIO",
    "match BLUE YELLOW [SIDE:CENTRE [SEED]]",
    "stop",
    "status",
    "help",
    "quit",
];

/// What follows the first `words` words of `line`, trimmed: a path, which may hold spaces.
fn rest(line: &str, words: usize) -> &str {
    let mut rest = line.trim_start();
    for _ in 0..words {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        rest = rest[end..].trim_start();
    }
    rest.trim_end()
}

/// The longest command line read; longer ones are refused whole.
pub const MAX_LINE: usize = 64 << 10;

fn spawn_reader(mut input: impl BufRead + Send + 'static, events: Sender<Message>) {
    std::thread::spawn(move || {
        let mut line = Vec::new();
        loop {
            line.clear();
            let message = match read_line(&mut input, &mut line) {
                Ok(0) | Err(_) => break,
                // The newline is not the line's (a line cut short has none left at its end).
                Ok(n) if n - usize::from(line.last() == Some(&b'\n')) > MAX_LINE => {
                    Message::BadLine(format!("a line of more than {MAX_LINE} bytes"))
                }
                Ok(_) => match std::str::from_utf8(&line) {
                    Ok(text) => Message::Command(text.trim_end_matches(['\n', '\r']).into()),
                    Err(_) => Message::BadLine("a line that is not UTF-8".into()),
                },
            };
            if events.send(message).is_err() {
                return;
            }
        }
        let _ = events.send(Message::Eof);
    });
}

/// Reads one line into `line`, keeping at most [`MAX_LINE`] + 1 bytes of it; returns how many
/// bytes the line had (0 at the end of input).
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> std::io::Result<usize> {
    let mut total = 0;
    loop {
        let (done, used) = {
            let available = input.fill_buf()?;
            if available.is_empty() {
                return Ok(total);
            }
            let (part, done) = match available.iter().position(|&b| b == b'\n') {
                Some(i) => (&available[..=i], true),
                None => (available, false),
            };
            let room = (MAX_LINE + 1).saturating_sub(line.len());
            line.extend_from_slice(&part[..part.len().min(room)]);
            (done, part.len())
        };
        input.consume(used);
        total += used;
        if done {
            return Ok(total);
        }
    }
}

/// How often a watched directory is scanned.
const WATCH_EVERY: Duration = Duration::from_millis(200);

/// Reports each `*.wasm` in `dir` once at start and again whenever its size or modification
/// time changes, once the change has held still for one scan (so a file being written is not
/// loaded half-way). Polling keeps this portable and free of platform watcher quirks.
fn spawn_watcher(dir: PathBuf, events: Sender<Message>) {
    std::thread::spawn(move || {
        type Stamp = (u64, Option<SystemTime>);
        let mut previous: BTreeMap<PathBuf, Stamp> = BTreeMap::new();
        let mut reported: BTreeMap<PathBuf, Stamp> = BTreeMap::new();
        loop {
            let now: BTreeMap<PathBuf, Stamp> = scan(&dir).into_iter().collect();
            for (path, stamp) in &now {
                let settled = previous.get(path) == Some(stamp);
                if settled && reported.get(path) != Some(stamp) {
                    reported.insert(path.clone(), *stamp);
                    let path = path.clone();
                    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
                    if events.send(Message::Changed(name.unwrap_or_default(), path)).is_err() {
                        return;
                    }
                }
            }
            previous = now;
            std::thread::sleep(WATCH_EVERY);
        }
    });
}

/// The `*.wasm` files of `dir` with their size and modification time, sorted by path.
fn scan(dir: &Path) -> Vec<(PathBuf, (u64, Option<SystemTime>))> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut files: Vec<_> = entries
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "wasm"))
        .filter_map(|e| {
            let meta = e.metadata().ok()?;
            Some((e.path(), (meta.len(), meta.modified().ok())))
        })
        .collect();
    files.sort();
    files
}
