//! `profeta serve`, driven in-process: commands go in through a pipe the test writes to, and
//! the answers are read back from a shared buffer, one expected line at a time.

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use profeta_host::sandbox::{ComponentCache, Limits, Runtime};
use profeta_host::serve::{Output, open_cache, serve};
use profeta_tests::{
    compile_bomb, compile_worker, component, profeta, root, scenario, search_component,
};

/// How long any one expected answer may take before the test fails. Generous: a `load`
/// compiles a component with Cranelift, which on a cold cache and a loaded 2-core machine has
/// taken more than 5 s in a debug build (a passing test never waits this long).
const TIMEOUT: Duration = Duration::from_secs(60);
/// How often the output is polled.
const POLL: Duration = Duration::from_millis(2);

/// The end of a pipe the server reads its commands from: end of input once the sender is gone.
struct Pipe {
    chunks: Receiver<Vec<u8>>,
    chunk: Vec<u8>,
    at: usize,
}

impl Read for Pipe {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.at == self.chunk.len() {
            match self.chunks.recv() {
                Ok(chunk) => (self.chunk, self.at) = (chunk, 0),
                Err(_) => return Ok(0),
            }
        }
        let n = buf.len().min(self.chunk.len() - self.at);
        buf[..n].copy_from_slice(&self.chunk[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

/// A temporary directory of its own for each test, removed at the end.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> TempDir {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "profeta-serve-{}-{test}-{n}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.subsec_nanos())
        ));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }

    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// A scenario that keeps `arms` busy until it is stopped: each `activate_arm` sees the
    /// object again, which starts the next round. (An idle strategy waiting for a far-off
    /// perception would not do: idle cycles are skipped.)
    fn long_scenario(&self) -> String {
        let path = self.join("long.json");
        let json = r#"{"name": "long", "perceptions": [{"cycle": 0, "add": ["object_seen(ball, 1, 1)"]}],
            "actions": [{"action": "activate_arm(T)", "remove": ["object_seen(T, X, Y)"], "add": ["object_seen(T, X, Y)"]}],
            "max_cycles": 18446744073709551615}"#;
        std::fs::write(&path, json).expect("write scenario");
        path.display().to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A server running `serve` on a thread of its own.
struct Server {
    input: Option<Sender<Vec<u8>>>,
    output: Arc<Mutex<Vec<u8>>>,
    /// Lines of output already looked at by `wait`.
    seen: usize,
    thread: Option<JoinHandle<u8>>,
}

impl Server {
    /// A server with a fresh runtime and the cache in `cache`, ready to take commands.
    fn start(cache: &Path, watch: Option<PathBuf>) -> Server {
        Server::start_with(Some(ComponentCache::open(cache).expect("cache")), watch)
    }

    /// [`Server::start`] with `cache` opened (or not) by the caller.
    fn start_with(cache: Option<ComponentCache>, watch: Option<PathBuf>) -> Server {
        let limits = Limits { compiler: compile_worker(), ..Limits::default() };
        Server::start_with_limits(cache, watch, limits)
    }

    /// [`Server::start_with`] under `limits`.
    fn start_with_limits(
        cache: Option<ComponentCache>,
        watch: Option<PathBuf>,
        limits: Limits,
    ) -> Server {
        let runtime = Runtime::new(limits).expect("runtime");
        let (input, chunks) = channel();
        let reader = BufReader::new(Pipe { chunks, chunk: Vec::new(), at: 0 });
        let output = Arc::new(Mutex::new(Vec::new()));
        let out: Output = output.clone();
        let thread = std::thread::spawn(move || serve(runtime, cache, watch, reader, out));
        let mut server = Server { input: Some(input), output, seen: 0, thread: Some(thread) };
        server.wait("the greeting", |l| l == "ok profeta serve ready (type `help`)");
        server
    }

    /// Everything written so far.
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.output.lock().expect("output lock")).into_owned()
    }

    /// The complete lines written so far.
    fn lines(&self) -> Vec<String> {
        let text = self.text();
        let complete = text.rfind('\n').map_or("", |end| &text[..end]);
        complete.lines().map(str::to_string).collect()
    }

    fn fail(&self, why: &str) -> ! {
        panic!("{why}; the server wrote:\n{}", self.text())
    }

    fn send(&self, command: &str) {
        self.send_bytes(format!("{command}\n").into_bytes());
    }

    /// Sends raw bytes, which need not be UTF-8 or end a line.
    fn send_bytes(&self, bytes: Vec<u8>) {
        let input = self.input.as_ref().expect("input still open");
        input.send(bytes).expect("server reads its input");
    }

    /// The lines after those already seen, up to and including the first that satisfies
    /// `done`; fails the test after [`TIMEOUT`].
    fn wait(&mut self, what: &str, done: impl Fn(&str) -> bool) -> Vec<String> {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let lines = self.lines();
            if let Some(i) = lines[self.seen..].iter().position(|l| done(l)) {
                let got = lines[self.seen..=self.seen + i].to_vec();
                self.seen += i + 1;
                return got;
            }
            if Instant::now() > deadline {
                self.fail(&format!("timed out waiting for {what}"));
            }
            std::thread::sleep(POLL);
        }
    }

    /// Sends `command` and returns the next line, which must be its whole answer.
    fn ask(&mut self, command: &str) -> String {
        self.send(command);
        let mut got = self.wait(&format!("an answer to `{command}`"), |_| true);
        got.pop().expect("one line")
    }

    /// Sends `command` and returns the lines up to the first that starts with `prefix`.
    fn ask_until(&mut self, command: &str, prefix: &str) -> Vec<String> {
        self.send(command);
        self.wait(&format!("`{prefix}...` after `{command}`"), |l| l.starts_with(prefix))
    }

    /// Sends `command`, whose one-line answer must start with `prefix`; returns it.
    fn expect(&mut self, command: &str, prefix: &str) -> String {
        let line = self.ask(command);
        if !line.starts_with(prefix) {
            self.fail(&format!("`{command}` answered `{line}`, not `{prefix}...`"));
        }
        line
    }

    /// Runs a match of `name` against `scenario` to its end: the executed actions and the
    /// summary line of its report.
    fn play(&mut self, name: &str, scenario: &str) -> (Vec<String>, String) {
        self.expect(&format!("start {name} {scenario}"), &format!("ok start {name} on "));
        let report = self.wait("the end of the match", |l| l == format!("ok match {name} ended"));
        let report = &report[..report.len() - 1];
        if let Some(odd) = report.iter().find(|l| !l.starts_with("| ")) {
            self.fail(&format!("`{odd}` in the report"));
        }
        let report: Vec<&str> = report.iter().map(|l| &l[2..]).collect();
        let actions = report.iter().filter(|l| !l.starts_with('[') && !l.starts_with("--"));
        let summary = report.iter().find(|l| l.starts_with("-- ") && !l.starts_with("-- beliefs"));
        let summary = summary.unwrap_or_else(|| self.fail("no summary in the report"));
        (actions.map(|l| l.to_string()).collect(), summary.to_string())
    }

    /// Ends the input, as a closed stdin would, and waits for `serve` to return.
    fn close(mut self) -> u8 {
        self.input = None;
        self.join()
    }

    /// Waits for `serve` to return, failing the test after [`TIMEOUT`].
    fn join(&mut self) -> u8 {
        let thread = self.thread.take().expect("not joined yet");
        let deadline = Instant::now() + TIMEOUT;
        while !thread.is_finished() {
            if Instant::now() > deadline {
                self.fail("serve did not return");
            }
            std::thread::sleep(POLL);
        }
        thread.join().unwrap_or_else(|_| self.fail("serve panicked"))
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        // End of input: the server stops any match and returns, even after a failed test.
        self.input = None;
    }
}

/// The hash of a `ok load|reload NAME HASH (HOW, X ms)` line, checking its shape.
fn loaded(line: &str, verb: &str, name: &str, how: &str) -> String {
    let shape = |ok: bool| assert!(ok, "`{line}` is not `ok {verb} {name} HASH ({how}, X ms)`");
    let rest = line.strip_prefix(&format!("ok {verb} {name} "));
    shape(rest.is_some());
    let (hash, rest) = rest.unwrap().split_once(' ').unwrap_or(("", ""));
    shape(hash.len() == 12 && hash.bytes().all(|b| b.is_ascii_hexdigit()));
    let ms = rest.strip_prefix(&format!("({how}, ")).and_then(|r| r.strip_suffix(" ms)"));
    shape(ms.is_some_and(|ms| ms.parse::<f64>().is_ok()));
    hash.to_string()
}

fn path(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

const CORN_C0: [&str; 13] = profeta_tests::CORN_C0_ONLY_WHITE;

const ARMS_BALL: [&str; 5] = [
    "retract_arm(cylinder)",
    "deploy_arm(ball)",
    "orientate_towards(1200,800)",
    "go_to(1200,800)",
    "activate_arm(ball)",
];

#[test]
fn a_component_is_compiled_once_then_comes_from_the_cache() {
    let temp = TempDir::new("cache");
    let corn = component("figure6");
    let mut server = Server::start(&temp.0, None);
    let first = server.ask(&format!("load corn {}", path(&corn)));
    let hash = loaded(&first, "load", "corn", "compiled");
    assert_eq!(server.ask("unload corn"), "ok unload corn");
    let again = server.ask(&format!("load corn {}", path(&corn)));
    assert_eq!(loaded(&again, "load", "corn", "from the cache"), hash);
    assert_eq!(server.close(), 0);

    // Another server (a new process, as far as the cache can tell): new runtime, new cache
    // handle on the same directory.
    let mut other = Server::start(&temp.0, None);
    let line = other.ask(&format!("load corn {}", path(&corn)));
    assert_eq!(loaded(&line, "load", "corn", "from the cache"), hash);
    assert_eq!(other.close(), 0);
}

#[test]
fn a_cache_others_could_write_to_is_not_used() {
    use std::os::unix::fs::PermissionsExt;
    let temp = TempDir::new("shared-cache");
    let shared = temp.join("shared");
    std::fs::create_dir_all(&shared).unwrap();
    std::fs::set_permissions(&shared, std::fs::Permissions::from_mode(0o777)).unwrap();
    let mut warning = Vec::new();
    let cache = open_cache(Some(shared.clone()), &mut warning);
    assert!(cache.is_none());
    let warning = String::from_utf8(warning).unwrap();
    assert_eq!(
        warning,
        format!(
            "profeta: warning: not using the component cache {0}: not a private directory \
             ({0}: group or others can write to it); every strategy is compiled afresh\n",
            shared.display()
        )
    );
    // The server still serves, compiling each time, and writes nothing there.
    let corn = component("figure6");
    let mut server = Server::start_with(cache, None);
    for _ in 0..2 {
        let line = server.ask(&format!("load corn {}", path(&corn)));
        loaded(&line, "load", "corn", "compiled");
    }
    assert_eq!(server.close(), 0);
    assert_eq!(std::fs::read_dir(&shared).unwrap().count(), 0, "nothing written to it");
}

/// A component that takes long to compile is compiled beside the server, in a worker process
/// under a CPU limit: meanwhile the server answers, and another strategy loads and plays.
#[test]
fn a_compile_bomb_holds_up_only_its_own_strategy() {
    let temp = TempDir::new("bomb");
    let bomb = temp.join("bomb.wasm");
    std::fs::write(&bomb, compile_bomb(100, 150)).expect("write the bomb");
    let limits = Limits { compiler: compile_worker(), compile_seconds: 3, ..Limits::default() };
    let mut server = Server::start_with_limits(None, None, limits);
    server.send(&format!("load bomb {}", path(&bomb)));
    let status = server.ask_until("status", "ok   bomb compiling");
    assert_eq!(status[0], "ok status: 0 strategy(ies), running: none");
    let line = server.ask("start bomb nowhere.json");
    assert_eq!(line, "error start: `bomb` is still compiling (wait for `ok load bomb`)");
    server.send(&format!("load corn {}", path(&component("figure6"))));
    let loaded_corn = server.wait("corn loaded", |l| l.starts_with("ok load corn "));
    assert_eq!(loaded_corn.len(), 1, "corn loads before the bomb is done: {loaded_corn:#?}");
    let (actions, _) = server.play("corn", &scenario("figure6", "c0-only-white.json"));
    assert_eq!(actions, CORN_C0);
    let end = server.wait("the bomb's end", |l| l.starts_with("error load bomb"));
    assert_eq!(
        end.last().unwrap(),
        "error load bomb: compiling bomb stopped: it used more than its 3 s of CPU time \
         (`--limit compile-seconds`)"
    );
    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(status[0], "ok status: 1 strategy(ies), running: none");
    assert_eq!(server.close(), 0);
}

#[test]
fn a_match_reports_its_actions_then_ends() {
    let temp = TempDir::new("match");
    let mut server = Server::start(&temp.0, None);
    server.expect(&format!("load corn {}", path(&component("figure6"))), "ok load corn ");
    let start = server.ask(&format!("start corn {}", scenario("figure6", "c0-only-white.json")));
    let ready =
        start.strip_prefix("ok start corn on c0 the only white ear near the start (ready in ");
    let ms = ready.and_then(|r| r.strip_suffix(" ms)"));
    assert!(ms.is_some_and(|ms| ms.parse::<f64>().is_ok()), "{start}");
    let report = server.wait("the end of the match", |l| l == "ok match corn ended");
    let report = &report[..report.len() - 1];
    assert!(report.iter().all(|l| l.starts_with("| ")), "{report:#?}");
    let actions: Vec<&str> = report
        .iter()
        .map(|l| &l[2..])
        .filter(|l| !l.starts_with('[') && !l.starts_with("--"))
        .collect();
    assert_eq!(actions, CORN_C0);
    let summary = &report[report.len() - 2];
    let prefix = "| -- corn on c0 the only white ear near the start: 13 action(s) in ";
    assert!(summary.starts_with(prefix) && summary.ends_with(" cycle(s), idle"), "{summary}");
    // Line for line what `profeta run` prints, under the name it was loaded as.
    let wasm = component("figure6");
    let c0 = scenario("figure6", "c0-only-white.json");
    let run = profeta(&["run", path(&wasm), "--scenario", &c0]);
    let expected: Vec<String> = run
        .stdout
        .lines()
        .map(|l| format!("| {}", l.replace("-- figure6 on ", "-- corn on ")))
        .collect();
    assert_eq!(report, expected);
    assert!(report.last().is_some_and(|l| l.starts_with("| -- beliefs: ")), "{report:#?}");
    assert!(report.last().is_some_and(|l| l.contains("corns_in_robot(0)")), "{report:#?}");
    // The server takes commands again.
    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(status[0], "ok status: 1 strategy(ies), running: none");
}

#[test]
fn a_runaway_search_faults_and_the_next_strategy_plays() {
    let temp = TempDir::new("runaway");
    let mut server = Server::start(&temp.0, None);
    server.expect(&format!("load search {}", path(&search_component("search"))), "ok load ");
    server.expect(&format!("load corn {}", path(&component("figure6"))), "ok load corn ");
    // Two terms of 2^60 nodes unified: the default work quota stops it in its first cycle.
    let (actions, summary) = server.play("search", &scenario("hostile", "search-same.json"));
    assert!(actions.is_empty(), "{actions:?}");
    let stopped = "stopped: strategy `search` exceeded its limit of 50000000 units of work in \
                   one cycle";
    assert!(summary.contains(stopped), "{summary}");
    let (actions, summary) = server.play("corn", &scenario("figure6", "c0-only-white.json"));
    assert_eq!(actions, CORN_C0);
    assert!(summary.ends_with(" cycle(s), idle"), "{summary}");
}

#[test]
fn a_strategy_is_swapped_between_matches() {
    let temp = TempDir::new("swap");
    let (corn, arms) = (component("figure6"), component("arms"));
    let mut server = Server::start(&temp.0, None);
    let first =
        loaded(&server.ask(&format!("load corn {}", path(&corn))), "load", "corn", "compiled");
    let (actions, _) = server.play("corn", &scenario("figure6", "c0-only-white.json"));
    assert_eq!(actions, CORN_C0);

    let line = server.ask(&format!("load corn {}", path(&arms)));
    let second = loaded(&line, "load", "corn", "compiled");
    assert_ne!(first, second);
    let (actions, summary) = server.play("corn", &scenario("arms", "ball-while-cylinder-arm.json"));
    assert_eq!(actions, ARMS_BALL);
    assert!(
        summary.starts_with("-- corn on ball seen while the cylinder arm is deployed: 5 action(s)")
    );

    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(
        status,
        [
            "ok status: 1 strategy(ies), running: none".to_string(),
            format!("ok   corn {second} {}", path(&arms)),
        ]
    );
    assert_eq!(server.ask("help").split("; ").count(), 8);
}

#[test]
fn two_strategies_are_swapped_in_for_a_match_on_the_table() {
    let temp = TempDir::new("table");
    let (wall, crash) = (component("probe-wall"), component("probe-crash"));
    let mut server = Server::start(&temp.0, None);
    loaded(&server.ask(&format!("load a {}", path(&wall))), "load", "a", "compiled");
    loaded(&server.ask(&format!("load b {}", path(&crash))), "load", "b", "compiled");
    let line = server.expect("match a b 4:2 7", "ok match a vs b on 4:2 (ready in ");
    let ms: f64 = line.split("ready in ").nth(1).unwrap().trim_end_matches(" ms)").parse().unwrap();
    assert!(ms.is_finite(), "{line}");
    // Stopped at once: the match ends between two steps.
    server.expect("stop", "ok stopping the match of a vs b");
    let report = server.wait("the end of the match", |l| l == "ok match a vs b ended");
    assert_eq!(report[0], "| match on 4:2 (seed 7):");

    // Swapped in again, fresh, for a whole match: b's robot faults mid-match and stops.
    server.expect("match b a 4:2", "ok match b vs a on 4:2");
    server.send("status");
    let deadline = Instant::now() + Duration::from_secs(120);
    while !server.lines().iter().any(|l| l == "ok match b vs a ended") {
        assert!(Instant::now() < deadline, "the match did not end:\n{}", server.text());
        std::thread::sleep(Duration::from_millis(50));
    }
    server.seen = server.lines().len();
    let text = server.text();
    assert!(text.contains("ok status: 2 strategy(ies), running: b vs a"), "{text}");
    assert!(text.contains("|   blue stopped at 1.13 s: strategy `b` trapped"), "{text}");
    assert!(text.contains("| draw, 0 g each"), "{text}");
    let line = server.ask("match a nobody");
    assert_eq!(line, "error match: no strategy named `nobody` (`load` it first)");
    assert!(server.ask("match a b 12:1").starts_with("error match: side card `12`"));
}

#[test]
fn mistakes_get_one_error_line_each() {
    let temp = TempDir::new("errors");
    let long = temp.long_scenario();
    let c0 = scenario("figure6", "c0-only-white.json");
    let mut server = Server::start(&temp.0, None);
    let line = server.expect(&format!("start nobody {c0}"), "error ");
    assert_eq!(line, "error start: no strategy named `nobody` (`load` it first)");
    assert_eq!(server.ask("stop"), "error stop: no match is running");
    assert_eq!(server.ask("frobnicate now"), "error unknown command `frobnicate` (try `help`)");
    assert_eq!(server.ask("load"), "error usage: load NAME PATH");
    assert_eq!(server.ask("load corn"), "error usage: load NAME PATH");
    assert_eq!(server.ask("start corn"), "error usage: start NAME SCENARIO");
    assert_eq!(server.ask("unload nobody"), "error unload: no strategy named `nobody`");
    let missing = temp.join("missing.wasm");
    let line = server.expect(&format!("load corn {}", path(&missing)), "error load corn: ");
    assert!(line.contains("cannot read"), "{line}");
    let not_wasm = root().join("Cargo.toml");
    let line = server.expect(&format!("load corn {}", path(&not_wasm)), "error load corn: ");
    assert!(line.contains("not a WebAssembly file"), "{line}");
    // Nothing was loaded by the failures.
    assert_eq!(server.ask("status"), "ok status: 0 strategy(ies), running: none");

    server.expect(&format!("load corn {}", path(&component("arms"))), "ok load corn ");
    let missing = temp.join("missing.json");
    server.expect(&format!("start corn {}", path(&missing)), "error start: cannot read scenario");
    server.expect(&format!("start corn {long}"), "ok start corn on long (ready in ");
    let line = server.ask(&format!("start corn {c0}"));
    assert_eq!(line, "error start: the match of corn is still running (`stop` it)");
    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(status[0], "ok status: 1 strategy(ies), running: corn");
    server.expect("load", "error usage: load NAME PATH");
    assert_eq!(server.ask("stop"), "ok stopping the match of corn");
    let report = server.wait("the end of the match", |l| l == "ok match corn ended");
    let summary = &report[report.len() - 3];
    assert!(summary.starts_with("| -- corn on long: "), "{summary}");
    assert!(summary.ends_with(" cycle(s), stopped from outside"), "{summary}");
    assert_eq!(server.ask("stop"), "error stop: no match is running");
    assert_eq!(server.close(), 0);
}

#[test]
fn a_watched_directory_is_reloaded_when_a_file_changes() {
    let (cache, watched) = (TempDir::new("watch-cache"), TempDir::new("watch"));
    let (corn, arms) = (component("figure6"), component("arms"));
    let target = watched.join("corn.wasm");
    let mut server = Server::start(&cache.0, Some(watched.0.clone()));
    std::fs::copy(&corn, &target).expect("copy");
    let reload = server.wait("the first load", |l| l.starts_with("ok reload corn "));
    assert_eq!(reload.len(), 1, "{reload:#?}");
    let first = loaded(&reload[0], "reload", "corn", "compiled");
    let (actions, _) = server.play("corn", &scenario("figure6", "c0-only-white.json"));
    assert_eq!(actions, CORN_C0);

    std::fs::copy(&arms, &target).expect("copy");
    let reload = server.wait("the reload", |l| l.starts_with("ok reload corn "));
    assert_eq!(reload.len(), 1, "{reload:#?}");
    let second = loaded(&reload[0], "reload", "corn", "compiled");
    assert_ne!(first, second);
    let (actions, _) = server.play("corn", &scenario("arms", "ball-while-cylinder-arm.json"));
    assert_eq!(actions, ARMS_BALL);
    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(status[1], format!("ok   corn {second} {}", path(&target)));
    assert_eq!(server.close(), 0);
}

#[test]
fn a_change_during_a_match_is_reloaded_after_it() {
    let (cache, watched) = (TempDir::new("watch-match-cache"), TempDir::new("watch-match"));
    let long = cache.long_scenario();
    let (corn, arms) = (component("figure6"), component("arms"));
    let target = watched.join("corn.wasm");
    // Already there when the server starts.
    std::fs::copy(&arms, &target).expect("copy");
    let mut server = Server::start(&cache.0, Some(watched.0.clone()));
    let reload = server.wait("the first load", |l| l.starts_with("ok reload corn "));
    let first = loaded(&reload[0], "reload", "corn", "compiled");

    server.expect(&format!("start corn {long}"), "ok start corn on long ");
    std::fs::copy(&corn, &target).expect("copy");
    // The watcher reports a change within two scans (200 ms apart); by then the strategy
    // must not have been replaced, and nothing written. (Were the report later, the reload
    // would still have to come after the match.)
    let deadline = Instant::now() + Duration::from_millis(500);
    while Instant::now() < deadline {
        if server.lines().len() > server.seen {
            server.fail("output during the match");
        }
        std::thread::sleep(POLL);
    }
    let status = server.ask_until("status", "ok   corn ");
    assert_eq!(status[0], "ok status: 1 strategy(ies), running: corn");
    assert_eq!(status[1], format!("ok   corn {first} {}", path(&target)));

    assert_eq!(server.ask("stop"), "ok stopping the match of corn");
    let report = server.wait("the reload after the match", |l| l.starts_with("ok "));
    let end = &report[report.len() - 3..];
    assert!(end[0].ends_with(" cycle(s), stopped from outside"), "{end:#?}");
    assert_eq!(end[2], "ok match corn ended");
    let reload = server.wait("the reload after the match", |_| true);
    let second = loaded(&reload[0], "reload", "corn", "compiled");
    assert_ne!(second, first);
    let (actions, _) = server.play("corn", &scenario("figure6", "c0-only-white.json"));
    assert_eq!(actions, CORN_C0);
    assert_eq!(server.close(), 0);
}

#[test]
fn quit_ends_the_server() {
    let temp = TempDir::new("quit");
    let mut server = Server::start(&temp.0, None);
    server.send("quit");
    assert_eq!(server.join(), 0);
    assert_eq!(server.lines().len(), 1, "{}", server.text());
}

#[test]
fn quit_stops_a_running_match() {
    let temp = TempDir::new("quit-match");
    let long = temp.long_scenario();
    let mut server = Server::start(&temp.0, None);
    server.expect(&format!("load corn {}", path(&component("arms"))), "ok load corn ");
    server.expect(&format!("start corn {long}"), "ok start corn on long ");
    server.send("quit");
    assert_eq!(server.join(), 0);
    let text = server.text();
    assert!(text.contains(" cycle(s), stopped from outside\n"), "{text}");
}

#[test]
fn end_of_input_ends_the_server() {
    let temp = TempDir::new("eof");
    let server = Server::start(&temp.0, None);
    assert_eq!(server.close(), 0);
}

#[test]
fn a_prefix_of_a_command_is_an_unknown_command() {
    let temp = TempDir::new("prefix");
    let mut server = Server::start(&temp.0, None);
    for verb in ["s", "sta", "l", "h"] {
        assert_eq!(server.ask(verb), format!("error unknown command `{verb}` (try `help`)"));
    }
}

/// Issue 19, finding 2: a FIFO named `x.wasm` in the watched directory is refused at once, and
/// the server goes on answering.
#[cfg(unix)]
#[test]
fn a_fifo_in_a_watched_directory_does_not_hang_the_server() {
    let (cache, watched) = (TempDir::new("fifo-cache"), TempDir::new("fifo-watch"));
    let fifo = watched.join("x.wasm");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success(), "mkfifo {}", fifo.display());
    let mut server = Server::start(&cache.0, Some(watched.0.clone()));
    let refused = server.wait("the FIFO refused", |l| l.starts_with("error reload x: "));
    let line = refused.last().expect("a line");
    assert!(line.ends_with("it is a FIFO, not a regular file"), "{line}");
    assert_eq!(server.ask("status"), "ok status: 0 strategy(ies), running: none");
    assert_eq!(server.close(), 0);
}

/// Issue 19, finding 7: a line that is not UTF-8, or too long, is answered with an error and
/// the commands after it still run; a path with spaces loads.
#[test]
fn bad_lines_are_skipped_and_paths_may_hold_spaces() {
    let temp = TempDir::new("bad lines");
    let mut server = Server::start(&temp.0, None);
    let status = "ok status: 0 strategy(ies), running: none";
    server.send_bytes(b"status \xff\xfe\n".to_vec());
    server.send("status");
    let got = server.wait("the status after a bad line", |l| l.starts_with("ok status: "));
    assert_eq!(got, ["error a line that is not UTF-8", status]);
    // A line of exactly MAX_LINE bytes is read (and is an unknown command).
    let mut longest = vec![b'x'; profeta_host::serve::MAX_LINE];
    longest.push(b'\n');
    server.send_bytes(longest);
    let unknown = server.wait("the longest line read", |l| l.starts_with("error "));
    assert!(unknown[0].starts_with("error unknown command `xxx"), "{unknown:#?}");
    let mut long = vec![b'x'; profeta_host::serve::MAX_LINE + 1];
    long.push(b'\n');
    server.send_bytes(long);
    server.send("status");
    let got = server.wait("the status after a long line", |l| l.starts_with("ok status: "));
    let too_long = format!("error a line of more than {} bytes", profeta_host::serve::MAX_LINE);
    assert_eq!(got, [too_long.as_str(), status]);

    let spaced = temp.join("my corn.wasm");
    std::fs::copy(component("figure6"), &spaced).expect("copy");
    server.expect(&format!("load corn {}", path(&spaced)), "ok load corn ");
    let status = server.ask_until("status", "ok   corn ");
    assert!(status[1].ends_with(&format!(" {}", path(&spaced))), "{status:#?}");
    assert_eq!(server.close(), 0);
}
