//! `profeta tournament`: every pair on both sides, the table, the JSON, shards and their merge.
//!
//! Matches are cut short with `--steps` (a debug host plays a full 90 s match in about two
//! seconds): corn2010 first scores after about 24 s on the configurations used here.

use std::path::{Path, PathBuf};

use profeta_tests::{Outcome, component, profeta, search_component};
use serde_json::Value;

/// A scratch directory for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("profeta-tournament-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `profeta tournament` over `strategies` with `extra` arguments, the JSON to `json`.
fn tournament(strategies: &[&str], json: &Path, extra: &[&str]) -> Outcome {
    let paths: Vec<String> =
        strategies.iter().map(|s| component(s).display().to_string()).collect();
    let mut args = vec!["tournament"];
    args.extend(paths.iter().map(String::as_str));
    args.extend(["--json", json.to_str().unwrap()]);
    args.extend(extra);
    profeta(&args)
}

fn read(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// The grams `name` scored in match `m`.
fn grams_of(m: &Value, name: &str) -> u64 {
    let side = if m["blue"] == name { "blue" } else { "yellow" };
    m["score"][side].as_u64().unwrap()
}

#[test]
fn corn2010_beats_idle_on_both_sides_and_the_table_agrees_with_the_json() {
    let json = scratch("corn-idle").join("results.json");
    let out =
        tournament(&["corn2010", "idle"], &json, &["--configs", "1:1,1:3", "--steps", "2600"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let results = read(&json);
    let matches = results["matches"].as_array().unwrap();
    assert_eq!(matches.len(), 4, "2 configurations x 2 sides");
    for (i, m) in matches.iter().enumerate() {
        assert_eq!(m["index"], i);
        assert!(grams_of(m, "corn2010") > 0 && grams_of(m, "idle") == 0, "match {i}: {m}");
        assert_eq!(m["faults"], serde_json::json!({ "blue": null, "yellow": null }));
    }
    let sides: Vec<(&Value, &Value)> = matches.iter().map(|m| (&m["blue"], &m["config"])).collect();
    assert_eq!(sides[0], (&"corn2010".into(), &"1:1".into()));
    assert_eq!(sides[1], (&"idle".into(), &"1:1".into()), "each pair plays both sides");
    // Exact sensors: the same configuration from the other side is the mirror image.
    assert_eq!(grams_of(&matches[0], "corn2010"), grams_of(&matches[1], "corn2010"));

    let table = results["table"].as_array().unwrap();
    assert_eq!(table[0]["name"], "corn2010", "the winner heads the table");
    assert_eq!((table[0]["wins"].as_u64(), table[1]["losses"].as_u64()), (Some(4), Some(4)));
    assert!(table[0]["rating"].as_f64() > table[1]["rating"].as_f64());
    let corn_grams: u64 = matches.iter().map(|m| grams_of(m, "corn2010")).sum();
    assert_eq!(table[0]["mean_score"].as_f64().unwrap(), corn_grams as f64 / 4.0);
    for row in table {
        let printed = printed_row(&out.stdout, row["name"].as_str().unwrap());
        let number = |k: &str| row[k].as_u64().unwrap().to_string();
        let real = |k: &str| format!("{:.1}", row[k].as_f64().unwrap());
        let expected = [
            number("matches"),
            number("wins"),
            number("draws"),
            number("losses"),
            real("mean_score"),
            number("faults"),
            real("rating"),
            "±".into(),
            real("uncertainty"),
        ];
        assert_eq!(printed, expected, "{}", out.stdout);
    }
}

/// The numbers of `name`'s row in the printed table.
fn printed_row(stdout: &str, name: &str) -> Vec<String> {
    let line = stdout
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("no row for {name} in:\n{stdout}"));
    line.split_whitespace().skip(1).map(String::from).collect()
}

/// A quick tournament of three, one of which faults in every match it plays.
const THREE: [&str; 3] = ["corn2010", "idle", "probe-crash"];
const QUICK: [&str; 4] = ["--configs", "1:1,4:2", "--steps", "400"];

#[test]
fn results_do_not_depend_on_threads_or_shards() {
    let dir = scratch("shards");
    let (one, two) = (dir.join("one-thread.json"), dir.join("two-threads.json"));
    let serial = tournament(&THREE, &one, &[&QUICK[..], &["--jobs", "1"]].concat());
    let parallel = tournament(&THREE, &two, &[&QUICK[..], &["--jobs", "2"]].concat());
    assert_eq!(serial.code, 1, "probe-crash faults: {}", serial.stderr);
    assert_eq!((parallel.code, &parallel.stdout), (1, &serial.stdout));
    let whole = std::fs::read(&one).unwrap();
    assert!(whole == std::fs::read(&two).unwrap(), "the JSON depends on the thread count");

    let mut shards = Vec::new();
    for i in 1..=3 {
        let shard = dir.join(format!("shard-{i}.json"));
        let out =
            tournament(&THREE, &shard, &[&QUICK[..], &["--shard", &format!("{i}/3")]].concat());
        assert!(
            out.stdout.starts_with(&format!("shard {i}/3: played 4 of 12 matches")),
            "{}",
            out.stdout
        );
        let indexes: Vec<u64> = read(&shard)["matches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["index"].as_u64().unwrap())
            .collect();
        assert!(indexes.iter().all(|m| m % 3 == i - 1), "shard {i}/3 played {indexes:?}");
        shards.push(shard.display().to_string());
    }
    let merged = dir.join("merged.json");
    let mut args = vec!["tournament", "merge", "--json", merged.to_str().unwrap()];
    args.extend(shards.iter().rev().map(String::as_str));
    let out = profeta(&args);
    assert_eq!((out.code, &out.stdout), (1, &serial.stdout), "{}", out.stderr);
    assert!(
        std::fs::read(&merged).unwrap() == whole,
        "merged shards differ from the unsharded run"
    );
}

#[test]
fn a_strategy_that_faults_stops_but_its_matches_count() {
    let json = scratch("faults").join("results.json");
    let out = tournament(&THREE, &json, &QUICK);
    assert_eq!(out.code, 1, "{}", out.stderr);
    let results = read(&json);
    let mut faults = 0;
    for m in results["matches"].as_array().unwrap() {
        for side in ["blue", "yellow"] {
            let fault = &m["faults"][side];
            if m[side] == "probe_crash" {
                assert!(fault["message"].as_str().unwrap().contains("panicked"), "{m}");
                assert!(
                    fault["at_ms"].as_u64().unwrap() > 0,
                    "it faults once it has left its start area"
                );
                faults += 1;
            } else {
                assert!(fault.is_null(), "{m}");
            }
        }
    }
    assert_eq!(faults, 8, "probe-crash plays 2 opponents x 2 sides x 2 configurations");
    let table = results["table"].as_array().unwrap();
    let row = table.iter().find(|r| r["name"] == "probe_crash").unwrap();
    assert_eq!((row["matches"].as_u64(), row["faults"].as_u64()), (Some(8), Some(8)));
}

#[test]
fn runaway_searches_fault_in_every_match_and_the_tournament_goes_on() {
    let json = scratch("runaway").join("results.json");
    let runaways = ["match_same", "match_deep", "match_nest", "match_double"];
    let mut args = vec!["tournament".to_string()];
    args.extend(runaways.iter().map(|r| search_component(r).display().to_string()));
    args.push(component("corn2010").display().to_string());
    let limits = ["work-per-cycle=1000000", "rule-depth=1000", "term-depth=20", "term-nodes=1000"];
    limits.iter().for_each(|l| args.extend(["--limit".to_string(), l.to_string()]));
    args.extend(["--configs", "1:1", "--steps", "2600", "--json"].map(String::from));
    args.push(json.display().to_string());
    let out = profeta(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.code, 1, "{}", out.stderr);
    let results = read(&json);
    let matches = results["matches"].as_array().unwrap();
    assert_eq!(matches.len(), 20, "5 strategies, every pair on both sides");
    let causes = [
        ("match_same", "1000000 units of work in one cycle"),
        ("match_deep", "1000 rule calls nested"),
        ("match_nest", "20 levels of nesting in one term"),
        ("match_double", "1000 nodes in one term"),
    ];
    for m in matches {
        for side in ["blue", "yellow"] {
            let fault = &m["faults"][side];
            match causes.iter().find(|(name, _)| m[side] == *name) {
                Some((name, cause)) => {
                    let message = fault["message"].as_str().unwrap_or_default();
                    let expected = format!("strategy `{name}` exceeded its limit of {cause}");
                    assert!(message.starts_with(&expected), "{m}");
                }
                None => assert!(fault.is_null(), "corn2010 plays on: {m}"),
            }
        }
    }
    let corn = matches.iter().filter(|m| grams_of(m, "corn2010") > 0).count();
    assert_eq!(corn, 8, "corn2010 scores in each of its matches");
}

#[test]
fn merge_refuses_other_tournaments_and_missing_or_duplicate_matches() {
    let dir = scratch("merge");
    let shard = |name: &str, spec: &str, steps: &str| {
        let path = dir.join(name);
        let extra = ["--configs", "1:1", "--steps", steps, "--shard", spec];
        let out = tournament(&["corn2010", "idle"], &path, &extra);
        assert_eq!(out.code, 0, "{}", out.stderr);
        path.display().to_string()
    };
    let (first, second) = (shard("1.json", "1/2", "50"), shard("2.json", "2/2", "50"));
    let longer = shard("2-longer.json", "2/2", "60");
    let merge = |files: &[&str]| {
        let out = profeta(&[&["tournament", "merge"][..], files].concat());
        assert_eq!((out.code, out.stdout.as_str()), (2, ""), "{}", out.stderr);
        assert_eq!(out.stderr.lines().count(), 1, "{}", out.stderr);
        out.stderr
    };
    let other = merge(&[&first, &longer]);
    assert!(other.contains("are shards of different tournaments: match settings"), "{other}");
    let missing = merge(&[&first]);
    assert!(missing.contains("1 of 2 matches are missing (1): shard 2/2 not given"), "{missing}");
    let twice = merge(&[&first, &second, &first]);
    assert!(twice.contains("match 0 is in both"), "{twice}");
    let not_results = merge(&[component("idle").to_str().unwrap()]);
    assert!(not_results.contains("is not a tournament results file"), "{not_results}");
    let ok = profeta(&["tournament", "merge", &first, &second]);
    assert_eq!(ok.code, 0, "{}", ok.stderr);
}

#[test]
fn bad_input_is_one_clear_line_before_any_match() {
    let dir = scratch("bad");
    let json = dir.join("results.json");
    let (corn, idle) = (component("corn2010"), component("idle"));
    let (corn, idle) = (corn.to_str().unwrap(), idle.to_str().unwrap());
    let not_wasm = dir.join("notes.wasm");
    std::fs::write(&not_wasm, "not a component").unwrap();
    let panics = component("hostile-load-panic");
    let cases: [(Vec<&str>, &str); 9] = [
        (vec![idle, idle], "are both named `idle`: rename one"),
        (vec![corn, idle, "--shard", "0/2", "--json", "s.json"], "I must be 1 to 2"),
        (vec![corn, idle, "--shard", "3/2", "--json", "s.json"], "I must be 1 to 2"),
        (vec![corn, idle, "--shard", "1/2"], "--shard needs --json FILE"),
        (vec![corn, not_wasm.to_str().unwrap()], "notes.wasm"),
        (vec![corn, "/no/such/strategy.wasm"], "/no/such/strategy.wasm"),
        (vec![corn, panics.to_str().unwrap()], "hostile_load_panic"),
        (vec![corn], "at least two strategies"),
        (vec![corn, idle, "--seeds", "2,2"], "seed 2 is listed twice"),
    ];
    for (args, expected) in cases {
        let out = profeta(&[&["tournament"][..], &args].concat());
        assert_eq!(out.code, 2, "{args:?}: {}", out.stderr);
        assert!(out.stderr.contains(expected), "{args:?}: {}", out.stderr);
        assert!(out.stdout.is_empty(), "{args:?} played: {}", out.stdout);
    }
    let out = profeta(&[
        "tournament",
        corn,
        not_wasm.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.stderr.starts_with("profeta: error: ") && out.stderr.lines().count() == 1,
        "{}",
        out.stderr
    );
    assert!(!json.exists(), "nothing is written when a strategy does not load");
}

#[test]
fn help_explains_shards_and_the_merge() {
    let out = profeta(&["tournament", "--help"]);
    assert_eq!(out.code, 0);
    for word in ["--shard <I/N>", "--seeds <N|LIST>", "--steps", "merge", "docs/tournament.md"] {
        assert!(out.stdout.contains(word), "no {word} in:\n{}", out.stdout);
    }
    let merge = profeta(&["tournament", "merge", "--help"]);
    assert!(merge.stdout.contains("missing or duplicate matches"), "{}", merge.stdout);
}

/// A component that takes long to compile (about 9 s of CPU) holds up only its own matches:
/// the others are played meanwhile (corn2010 and idle compile in about 1 s, even in a debug
/// worker), then its compile stops at the CPU limit and the tournament ends with one line
/// naming it and the limit, writing no results.
#[test]
fn a_compile_bomb_is_stopped_at_its_limit_and_named() {
    let dir = scratch("bomb");
    let (bomb, json) = (dir.join("bomb.wasm"), dir.join("results.json"));
    std::fs::write(&bomb, profeta_tests::compile_bomb(100, 150)).unwrap();
    let (corn, idle) = (component("corn2010"), component("idle"));
    let args = [
        "tournament",
        corn.to_str().unwrap(),
        idle.to_str().unwrap(),
        bomb.to_str().unwrap(),
        "--configs",
        "4:2",
        "--steps",
        "300",
        "--limit",
        "compile-seconds=3",
        "--json",
        json.to_str().unwrap(),
    ];
    let out = profeta(&args);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert_eq!(
        out.stderr,
        format!(
            "profeta: error: {}: compiling bomb stopped: it used more than its 3 s of CPU time \
             (`--limit compile-seconds`)\n",
            bomb.display()
        )
    );
    assert!(out.stdout.is_empty() && !json.exists(), "no results written");
}
