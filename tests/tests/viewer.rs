//! The viewer in a real browser: headless Chromium loads replay pages at a time given in the
//! fragment (`#t=1.50`), and we read what it shows from the DOM it dumps. First the
//! hand-made demo replay of the replay crate, then the page of a real match.
//!
//! Set `PROFETA_REPLAY_SCREENSHOT=/tmp/replay.png` to also save a 1200x800 screenshot.

#[path = "../../host/replay/tests/demo/mod.rs"]
mod demo;

use std::path::Path;
use std::time::Instant;

use profeta_tests::browser::{Scratch, by_id, items, run_chromium, text};

#[test]
fn the_viewer_shows_the_state_at_the_time_in_the_fragment() {
    let scratch = Scratch::new();
    let page = scratch.0.join("replay.html");
    std::fs::write(&page, demo::replay().to_html()).unwrap();
    let url = format!("file://{}#t=1.50", page.display());

    let started = Instant::now();
    let output = run_chromium(&scratch.0, &url, &["--dump-dom"]);
    eprintln!("chromium --dump-dom took {:.2} s", started.elapsed().as_secs_f64());
    let dom = String::from_utf8(output.stdout).unwrap();
    std::fs::write(scratch.0.join("dom.html"), &dom).unwrap();
    assert!(dom.contains("<canvas"), "no page in chromium's output:\n{dom}");

    assert_eq!(text(by_id(&dom, "time")), "t = 1.50 s");
    assert!(dom.contains("<title>profeta replay: blue corn2010 vs yellow tomatoes</title>"));

    // Beliefs at 1.50 s, sorted. `at_start` went at 0.20 s (before the 1.00 s keyframe),
    // `corns_in_robot(1)` at 1.20 s (it is in the keyframe), `late` comes at 2.00 s.
    let beliefs = by_id(&dom, "beliefs-blue");
    assert!(beliefs.starts_with(r#"<ul class="beliefs" id="beliefs-blue" data-team="blue">"#));
    let shown: Vec<String> = items(beliefs).iter().map(|(_, inner)| text(inner)).collect();
    let mut expected =
        vec![r#"corn_in_bin("c3")"#, demo::HOSTILE_BELIEF, "side(blue)", r#"white_corn("c3")"#];
    expected.sort();
    assert_eq!(shown, expected);
    let yellow: Vec<String> =
        items(by_id(&dom, "beliefs-yellow")).iter().map(|(_, inner)| text(inner)).collect();
    assert_eq!(yellow, ["opponent_at(600,1128)", "side(yellow)"]);

    // Blue's intentions: 1 ended at 1.20 s; 2 waits on its go_to, its running plan on top.
    let intentions = by_id(&dom, "intentions-blue");
    assert_eq!(intentions.matches(r#"class="stack""#).count(), 1, "{intentions}");
    assert!(!intentions.contains("intention-blue-1"));
    let stack = by_id(intentions, "intention-blue-2");
    assert!(stack.contains(r#"data-state="awaiting_action""#), "{stack}");
    let frames = items(stack);
    assert_eq!(frames.len(), 2, "{stack}");
    assert!(frames[0].0.contains(r#"data-plan="4""#) && frames[0].0.contains(r#"data-step="0""#));
    assert!(text(frames[0].1).contains(demo::PATROL), "{}", frames[0].1);
    assert!(frames[0].1.contains(r#"<mark class="current">go_to(X,Y)</mark>"#), "{}", frames[0].1);
    assert!(text(frames[1].1).contains(demo::EXPLORE), "{}", frames[1].1);
    assert!(by_id(&dom, "intentions-yellow").ends_with("></div>"), "yellow has no intentions");

    assert_eq!(text(by_id(&dom, "score-blue")), "250");
    assert_eq!(text(by_id(&dom, "score-yellow")), "150");

    // Last actions, newest first, with their outcome at 1.50 s.
    let actions: Vec<(String, String)> = items(by_id(&dom, "actions-blue"))
        .iter()
        .map(|(open, inner)| (open.to_string(), text(inner)))
        .collect();
    assert_eq!(actions.len(), 5);
    assert!(actions[0].0.contains("action pending"), "{actions:?}");
    assert_eq!(actions[0].1, "1.21go_to(1200,1000)pending");
    assert_eq!(actions[1].1, "1.20open_tankdone");
    let yellow_actions: Vec<String> =
        items(by_id(&dom, "actions-yellow")).iter().map(|(_, inner)| text(inner)).collect();
    assert!(
        yellow_actions.contains(&"0.60go_to(2750,175)failed: blocked by the opponent".to_string()),
        "{yellow_actions:?}"
    );

    if let Some(png) = std::env::var_os("PROFETA_REPLAY_SCREENSHOT") {
        let shot = format!("--screenshot={}", Path::new(&png).display());
        run_chromium(&scratch.0, &url, &[&shot, "--window-size=1200,800"]);
        eprintln!("screenshot in {}", Path::new(&png).display());
    }
}

/// The page `profeta match --html` writes for probe-wall against itself, at `t` seconds.
fn match_page_at(scratch: &Scratch, t: &str) -> String {
    let wall = profeta_tests::component("probe-wall");
    let page = scratch.0.join("match.html");
    let (wall, html) = (wall.to_str().unwrap(), page.to_str().unwrap());
    let out = profeta_tests::profeta(&["match", "--blue", wall, "--yellow", wall, "--html", html]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let url = format!("file://{}#t={t}", page.display());
    let dom = String::from_utf8(run_chromium(&scratch.0, &url, &["--dump-dom"]).stdout).unwrap();
    assert_eq!(text(by_id(&dom, "time")), format!("t = {t} s"));
    dom
}

#[test]
fn the_page_of_a_match_shows_each_robots_mind() {
    let scratch = Scratch::new();
    // At 2 s blue is pushing the back wall: its go_to is still under way, and the reactive
    // plan has noted the wall (probe-wall's plans).
    let dom = match_page_at(&scratch, "2.00");
    assert!(dom.contains("<title>profeta replay: blue probe_wall vs yellow probe_wall</title>"));
    let beliefs: Vec<String> =
        items(by_id(&dom, "beliefs-blue")).iter().map(|(_, inner)| text(inner)).collect();
    for belief in ["blocked", "contact", "near_wall", "team(blue)", "tank(0)"] {
        assert!(beliefs.contains(&belief.to_string()), "{belief} not in {beliefs:?}");
    }
    assert!(beliefs.iter().any(|b| b.starts_with("pose(249,1950,")), "{beliefs:?}");
    assert!(!beliefs.contains(&"recovered".to_string()), "{beliefs:?}");
    let yellow: Vec<String> =
        items(by_id(&dom, "beliefs-yellow")).iter().map(|(_, inner)| text(inner)).collect();
    assert!(yellow.contains(&"team(yellow)".to_string()), "{yellow:?}");
    let stack = by_id(by_id(&dom, "intentions-blue"), "intention-blue-1");
    assert!(stack.contains(r#"data-state="awaiting_action""#), "{stack}");
    assert!(text(stack).contains("+!explore <- go_to(250,2400)."), "{stack}");
    let actions: Vec<String> =
        items(by_id(&dom, "actions-blue")).iter().map(|(_, inner)| text(inner)).collect();
    assert_eq!(actions[0], "0.00go_to(250,2400)pending");

    // At 3 s the wall has made the go_to fail and the -!explore plan is backing off.
    let dom = match_page_at(&scratch, "3.00");
    let beliefs: Vec<String> =
        items(by_id(&dom, "beliefs-blue")).iter().map(|(_, inner)| text(inner)).collect();
    assert!(beliefs.contains(&"recovered".to_string()), "{beliefs:?}");
    let actions: Vec<String> =
        items(by_id(&dom, "actions-blue")).iter().map(|(_, inner)| text(inner)).collect();
    assert_eq!(actions[..2], ["2.23go_to(250,1700)pending", "0.00go_to(250,2400)failed: blocked"]);
}
