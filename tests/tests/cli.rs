//! The command line's contract: bad input gets one clear line on stderr and exit code 2.

use profeta_tests::{component, profeta, scenario};

fn one_error_line(out: &profeta_tests::Outcome) -> &str {
    assert_eq!(out.code, 2, "stdout:\n{}\nstderr:\n{}", out.stdout, out.stderr);
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", out.stderr);
    assert!(lines[0].starts_with("profeta: error: "), "{}", lines[0]);
    lines[0]
}

fn corn_scenario() -> String {
    scenario("figure6", "c0-only-white.json")
}

#[test]
fn help_explains_the_commands() {
    let out = profeta(&["--help"]);
    assert_eq!(out.code, 0);
    assert!(out.stdout.contains("AgentSpeak"), "{}", out.stdout);
    assert!(out.stdout.contains("run") && out.stdout.contains("plans"), "{}", out.stdout);
    let run_help = profeta(&["run", "--help"]);
    assert!(run_help.stdout.contains("--scenario"), "{}", run_help.stdout);
    assert!(run_help.stdout.contains("docs/scenarios.md"), "{}", run_help.stdout);
}

#[test]
fn a_missing_strategy_file() {
    let out = profeta(&["run", "no/such/strategy.wasm", "--scenario", &corn_scenario()]);
    let line = one_error_line(&out);
    assert!(line.contains("cannot read no/such/strategy.wasm"), "{line}");
}

#[test]
fn a_file_that_is_not_wasm() {
    let file = profeta_tests::root().join("Cargo.toml");
    let out = profeta(&["run", file.to_str().unwrap(), "--scenario", &corn_scenario()]);
    assert!(one_error_line(&out).contains("Cargo.toml is not a WebAssembly file"));
}

#[test]
fn a_core_module_is_not_a_component() {
    let dir = std::env::temp_dir().join(format!("profeta-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let module = dir.join("core.wasm");
    std::fs::write(&module, b"\0asm\x01\0\0\0").unwrap(); // an empty, valid core module
    let out = profeta(&["run", module.to_str().unwrap(), "--scenario", &corn_scenario()]);
    let line = one_error_line(&out);
    assert!(line.contains("core WebAssembly module, not a component"), "{line}");
    assert!(line.contains("wasm32-wasip2"), "{line}");
}

#[test]
fn a_component_for_another_wit_version() {
    let wasm = component("hostile-wrong-version");
    let out = profeta(&["run", wasm.to_str().unwrap(), "--scenario", &corn_scenario()]);
    let line = one_error_line(&out);
    assert!(
        line.contains(
            "hostile_wrong_version targets a different world than profeta:strategy@0.3.0"
        ),
        "{line}"
    );
    assert!(line.contains("profeta:strategy/log@0.1.0"), "{line}");
}

#[test]
fn a_scenario_that_does_not_parse() {
    let wasm = component("figure6");
    let dir = std::env::temp_dir().join(format!("profeta-cli-s-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("bad-json.json", "{ \"beliefs\": [", "does not parse: EOF while parsing"),
        ("unknown-field.json", "{ \"belief\": [] }", "unknown field `belief`"),
        (
            "bad-term.json",
            "{ \"beliefs\": [\"p(1,\"] }",
            "in beliefs, `p(1,`: expected a term: a variable, an atom, a number, a string, a \
             list or `f(args)`, found the end of the input at 1:5",
        ),
        ("not-ground.json", "{ \"goals\": [\"go(X)\"] }", "must be ground"),
    ];
    for (name, text, expected) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = profeta(&["run", wasm.to_str().unwrap(), "--scenario", path.to_str().unwrap()]);
        let line = one_error_line(&out);
        assert!(line.contains(expected), "{name}: {line}");
    }
    let missing = profeta(&["run", wasm.to_str().unwrap(), "--scenario", "nope.json"]);
    assert!(one_error_line(&missing).contains("cannot read scenario nope.json"));
}

#[test]
fn bad_arguments() {
    let out = profeta(&["run"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("<STRATEGY>"), "{}", out.stderr);
    let out = profeta(&["run", "x.wasm"]);
    assert!(one_error_line(&out).contains("cannot read x.wasm"), "{}", out.stderr);
    let out = profeta(&["fly"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("unrecognized subcommand 'fly'"), "{}", out.stderr);
}

#[test]
fn a_component_over_the_size_limit_is_refused_unread() {
    let corn = component("figure6");
    let size = std::fs::metadata(&corn).unwrap().len();
    let limit = format!("component-bytes={}", size - 1);
    let args = ["run", corn.to_str().unwrap(), "--scenario", &corn_scenario(), "--limit", &limit];
    let line = one_error_line(&profeta(&args)).to_string();
    let expected = format!("is {size} bytes, over the limit of {} bytes for a component", size - 1);
    assert!(line.contains("figure6.wasm") && line.contains(&expected), "{line}");
    let at_limit = format!("component-bytes={size}");
    let args =
        ["run", corn.to_str().unwrap(), "--scenario", &corn_scenario(), "--limit", &at_limit];
    assert_eq!(profeta(&args).code, 0, "a component at the limit loads");
}

/// Issue 19, finding 2: files that are not files. A device, a `.wasm` symlink to one, a FIFO
/// no writer opens, and a directory are each refused at once with one line naming what they
/// are, for a component, an AgentSpeak source, a scenario and a replay.
#[cfg(unix)]
#[test]
fn files_that_are_not_files_are_refused_at_once() {
    let dir = std::env::temp_dir().join(format!("profeta-special-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("zero.wasm");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let fifo = dir.join("x.wasm");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success(), "mkfifo {}", fifo.display());
    let fifo_json = dir.join("x.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo_json).status().expect("mkfifo");
    assert!(made.success());
    let folder = dir.join("folder.asl");
    std::fs::create_dir_all(&folder).unwrap();
    let (figure6, page) = (component("figure6"), dir.join("page.html"));
    let (link, fifo, fifo_json) = (path(&link), path(&fifo), path(&fifo_json));
    let device = "it is a character device, not a regular file";
    let cases: [(Vec<&str>, &str); 7] = [
        (vec!["check", "/dev/zero"], device),
        (vec!["check", link], device),
        (vec!["check", fifo], "it is a FIFO, not a regular file"),
        (vec!["run", fifo], "it is a FIFO, not a regular file"),
        (vec!["run", path(&folder)], "it is a directory, not a regular file"),
        (vec!["run", path(&figure6), "--scenario", fifo_json], "FIFO"),
        (vec!["replay", fifo_json, "-o", path(&page)], "FIFO"),
    ];
    for (args, why) in cases {
        let out = profeta(&args);
        let line = one_error_line(&out);
        assert!(line.contains("cannot read") && line.contains(why), "{args:?}: {line}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn path(p: &std::path::Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}
