//! The replay format: exact JSON, determinism, reading back, refusing what is not a replay of
//! this version, and the writer's keyframes, deltas and checks.

mod demo;

use profeta_replay::*;

fn tiny_header() -> Header {
    Header {
        table: Table {
            width: 3000.0,
            height: 2100.0,
            start_areas: vec![Area {
                team: "blue".into(),
                x: 0.0,
                y: 1600.0,
                width: 500.0,
                height: 500.0,
            }],
            bins: vec![Area { team: "blue".into(), x: 0.0, y: 0.0, width: 500.0, height: 350.0 }],
        },
        config: "1:1".into(),
        seed: 9,
        step_ms: 10,
        keyframe_every: 2,
        teams: vec![Team {
            id: "blue".into(),
            colour: "#2166c4".into(),
            strategy: "idle".into(),
            robot: RobotShape { width: 280.0, length: 320.0 },
        }],
        elements: vec![ElementInfo { id: "t0".into(), kind: ElementKind::Tomato, radius: 50.0 }],
    }
}

fn tomato(place: PlaceInput) -> ElementInput {
    ElementInput { x: 1050.0, y: 628.0, place }
}

fn robot(x: f64) -> RobotInput {
    RobotInput::new("blue", Pose { x, y: 1850.0, theta: -std::f64::consts::FRAC_PI_2 })
}

/// Three steps: a keyframe, a step where only the mind changes, a keyframe where nothing did.
fn tiny() -> Replay {
    let mut writer = ReplayWriter::new(tiny_header()).unwrap();
    let mut first = robot(250.0);
    first.beliefs = Some(vec!["at_start".into()]);
    first.intentions = Some(vec![Intention {
        id: 1,
        state: IntentionState::AwaitingAction,
        stack: vec![PlanInstance {
            plan: 0,
            source: "+!go <- go_to(1050,628).".into(),
            event: "+!go".into(),
            step: 0,
        }],
    }]);
    first.mind =
        vec![MindEvent::ActionIssued { id: 1, intention: 1, action: "go_to(1050,628)".into() }];
    let intentions = first.intentions.clone();
    writer
        .record(StepInput { robots: vec![first], elements: vec![tomato(PlaceInput::Table)] })
        .unwrap();

    let mut second = robot(250.0);
    second.intentions = intentions;
    second.mind = vec![
        MindEvent::BeliefRemoved { belief: "at_start".into() },
        MindEvent::ActionFailed {
            id: 1,
            action: "go_to(1050,628)".into(),
            reason: "blocked".into(),
        },
    ];
    second.scored = vec![ScoreChange { points: -10, reason: "penalty".into() }];
    writer
        .record(StepInput { robots: vec![second], elements: vec![tomato(PlaceInput::Table)] })
        .unwrap();

    // Not listed again: the same as the last step's, and written whole at the keyframe.
    let mut third = robot(250.0);
    third.intentions = None;
    third.beliefs = Some(vec![]);
    writer
        .record(StepInput { robots: vec![third], elements: vec![tomato(PlaceInput::InBin(0))] })
        .unwrap();
    writer.finish()
}

const TINY: &str = r##"{"format":"profeta-replay","version":1,
"header":{"table":{"width":3000.0,"height":2100.0,
"start_areas":[{"team":"blue","x":0.0,"y":1600.0,"width":500.0,"height":500.0}],
"bins":[{"team":"blue","x":0.0,"y":0.0,"width":500.0,"height":350.0}]},
"config":"1:1","seed":9,"step_ms":10,"keyframe_every":2,
"teams":[{"id":"blue","colour":"#2166c4","strategy":"idle","robot":{"width":280.0,"length":320.0}}],
"elements":[{"id":"t0","kind":"tomato","radius":50.0}]},
"steps":[
{"step":0,"keyframe":true,"robots":[{"team":"blue",
"pose":{"x":250.0,"y":1850.0,"theta":-1.5707963267948966},
"mind":[{"kind":"action_issued","id":1,"intention":1,"action":"go_to(1050,628)"}],
"score":0,"beliefs":["at_start"],
"intentions":[{"id":1,"state":"awaiting_action",
"stack":[{"plan":0,"source":"+!go <- go_to(1050,628).","event":"+!go","step":0}]}]}],
"elements":[{"id":"t0","x":1050.0,"y":628.0,"place":"table"}]},
{"step":1,"robots":[{"team":"blue",
"mind":[{"kind":"belief_removed","belief":"at_start"},
{"kind":"action_failed","id":1,"action":"go_to(1050,628)","reason":"blocked"}],
"scored":[{"points":-10,"reason":"penalty"}]}]},
{"step":2,"keyframe":true,"robots":[{"team":"blue",
"pose":{"x":250.0,"y":1850.0,"theta":-1.5707963267948966},
"score":-10,"beliefs":[],
"intentions":[{"id":1,"state":"awaiting_action",
"stack":[{"plan":0,"source":"+!go <- go_to(1050,628).","event":"+!go","step":0}]}]}],
"elements":[{"id":"t0","x":1050.0,"y":628.0,"place":{"in_bin":"blue"}}]}],
"end":{"steps":3,"score":{"blue":-10}}}"##;

#[test]
fn the_json_is_exactly_this() {
    assert_eq!(tiny().to_json(), TINY.replace('\n', ""));
}

#[test]
fn the_same_match_gives_the_same_bytes_and_reads_back() {
    let (a, b) = (demo::replay(), demo::replay());
    assert_eq!(a.to_json(), b.to_json());
    assert_eq!(a.to_html(), b.to_html());
    let back = Replay::from_json(&a.to_json()).unwrap();
    assert_eq!(back, a);
    assert_eq!(back.to_json(), a.to_json());
    assert_eq!(back.version(), VERSION);
}

#[test]
fn only_changes_and_keyframes_are_recorded() {
    let replay = demo::replay();
    assert_eq!(replay.end.steps, demo::STEPS);
    assert_eq!(
        replay.end.score.iter().collect::<Vec<_>>(),
        [(&"blue".into(), &250), (&"yellow".into(), &450)]
    );
    let keyframes: Vec<u64> = replay.steps.iter().filter(|s| s.keyframe).map(|s| s.step).collect();
    assert_eq!(keyframes, [0, 100, 200]);
    // Blue stops at 2.20 s, yellow at 2.60 s; yellow scores at 2.50 s; then nothing changes.
    let last = replay.steps.last().unwrap();
    assert_eq!(last.step, 260);
    assert!(replay.steps.iter().all(|s| s.step != 240 || s.robots.len() == 1));
    for step in &replay.steps {
        for robot in &step.robots {
            assert_eq!(step.keyframe, robot.beliefs.is_some(), "beliefs only in keyframes");
            assert_eq!(step.keyframe, robot.score.is_some(), "totals only in keyframes");
            if step.keyframe {
                assert!(robot.pose.is_some() && robot.intentions.is_some());
            }
        }
        assert!(step.keyframe || step.elements.len() <= 2, "only moving elements");
    }
    // The keyframe at 1.00 s holds blue's beliefs as they are then, newest first.
    let blue = &replay.steps.iter().find(|s| s.step == 100).unwrap().robots[0];
    assert_eq!(blue.team, "blue");
    assert_eq!(
        blue.beliefs.as_deref().unwrap(),
        ["corns_in_robot(1)", demo::HOSTILE_BELIEF, r#"white_corn("c3")"#, "side(blue)"]
    );
    assert_eq!(blue.score, Some(0));
    // Intentions are recorded when they change: blue's at 0.00, 0.01, 0.80, 1.20, 1.21, 2.20.
    let changes: Vec<u64> = replay
        .steps
        .iter()
        .filter(|s| {
            !s.keyframe && s.robots.iter().any(|r| r.team == "blue" && r.intentions.is_some())
        })
        .map(|s| s.step)
        .collect();
    assert_eq!(changes, [1, 80, 120, 121, 220]);
}

#[test]
fn what_is_not_a_replay_of_this_version_is_refused_clearly() {
    let json = tiny().to_json();
    let error = |text: &str| Replay::from_json(text).unwrap_err().to_string();

    assert_eq!(
        error(&json.replace(r#""format":"profeta-replay""#, r#""format":"other""#)),
        r#"not a profeta replay: its "format" is "other", expected "profeta-replay""#
    );
    assert_eq!(
        error(r#"{"steps":[]}"#),
        r#"not a profeta replay: no "format": "profeta-replay" field"#
    );
    assert_eq!(error("[1, 2]"), r#"not a profeta replay: no "format": "profeta-replay" field"#);
    assert_eq!(
        error(&json.replace(r#""version":1"#, r#""version":2"#)),
        "profeta replay version 2 is not supported: this build reads version 1 only"
    );
    assert_eq!(
        error(&json.replace(r#""version":1"#, r#""version":"1""#)),
        r#"profeta replay version "1" is not supported: this build reads version 1 only"#
    );
    assert_eq!(
        error(&json.replace(r#""version":1,"#, "")),
        r#"profeta replay without a "version": this build reads version 1"#
    );
    let unknown = error(&json.replace(r#""seed":9"#, r#""seed":9,"sede":9"#));
    assert!(unknown.starts_with("invalid profeta replay: unknown field `sede`"), "{unknown}");
    let truncated = error(&json[..json.len() - 2]);
    assert!(truncated.starts_with("invalid profeta replay: EOF while parsing"), "{truncated}");
    let nan = {
        let mut replay = tiny();
        replay.header.table.width = f64::NAN;
        error(&replay.to_json())
    };
    assert!(nan.starts_with("invalid profeta replay: invalid type: null, expected f64"), "{nan}");
}

#[test]
fn the_writer_refuses_inconsistent_input_and_lets_the_step_be_given_again() {
    let mut writer = ReplayWriter::new(tiny_header()).unwrap();
    assert!(writer.is_keyframe());
    let element = || vec![tomato(PlaceInput::Table)];
    let step =
        |robots: Vec<RobotInput>, elements: Vec<ElementInput>| StepInput { robots, elements };
    let error =
        |writer: &mut ReplayWriter, input: StepInput| writer.record(input).unwrap_err().to_string();

    assert_eq!(
        error(&mut writer, step(vec![robot(1.0)], element())),
        r#"replay step 0: a keyframe needs every robot's beliefs; "blue" gave none"#
    );
    let mut ok = robot(1.0);
    ok.beliefs = Some(vec![]);
    assert_eq!(
        error(&mut writer, step(vec![], element())),
        r#"replay step 0: team "blue" is missing"#
    );
    assert_eq!(
        error(&mut writer, step(vec![ok.clone(), ok.clone()], element())),
        r#"replay step 0: team "blue" given twice"#
    );
    let mut stranger = ok.clone();
    stranger.team = "red".into();
    assert_eq!(
        error(&mut writer, step(vec![stranger], element())),
        r#"replay step 0: unknown team "red""#
    );
    let mut lost = ok.clone();
    lost.pose.x = f64::INFINITY;
    assert!(
        error(&mut writer, step(vec![lost], element()))
            .starts_with(r#"replay step 0: the pose of "blue" is not finite"#)
    );
    assert_eq!(
        error(&mut writer, step(vec![ok.clone()], vec![])),
        "replay step 0: 0 elements given, the header declares 1"
    );
    assert_eq!(
        error(&mut writer, step(vec![ok.clone()], vec![tomato(PlaceInput::CarriedBy(1))])),
        r#"replay step 0: element "t0" is with team #1, which is not declared"#
    );
    let mut extra = element();
    extra.push(ElementInput { x: 0.0, y: 0.0, place: PlaceInput::Table });
    assert_eq!(
        error(&mut writer, step(vec![ok.clone()], extra)),
        "replay step 0: 2 elements given, the header declares 1"
    );
    let mut lost = element();
    lost[0].y = f64::NAN;
    assert!(
        error(&mut writer, step(vec![ok.clone()], lost))
            .starts_with(r#"replay step 0: the position of "t0" is not finite"#)
    );
    assert_eq!(writer.step(), 0, "nothing was recorded");

    writer.record(step(vec![ok.clone()], element())).unwrap();
    assert_eq!(writer.step(), 1);
    assert!(!writer.is_keyframe());
    writer.record(step(vec![robot(1.0)], element())).unwrap();
    let replay = writer.finish();
    assert_eq!(replay.steps.len(), 1, "step 1 changed nothing");
    assert_eq!(replay.end.steps, 2);
}

#[test]
fn the_writer_refuses_an_inconsistent_header() {
    let error = |change: fn(&mut Header)| {
        let mut header = tiny_header();
        change(&mut header);
        ReplayWriter::new(header).unwrap_err().to_string()
    };
    assert_eq!(error(|h| h.keyframe_every = 0), "replay header: keyframe_every must be at least 1");
    assert_eq!(error(|h| h.step_ms = 0), "replay header: step_ms must be at least 1");
    assert_eq!(error(|h| h.teams.clear()), "replay header: no teams");
    assert_eq!(
        error(|h| h.teams.push(h.teams[0].clone())),
        r#"replay header: team "blue" is declared twice"#
    );
    assert_eq!(
        error(|h| h.table.bins[0].team = "red".into()),
        r#"replay header: a bin belongs to unknown team "red""#
    );
    assert_eq!(
        error(|h| h.table.width = -1.0),
        "replay header: the table's width must be > 0, not -1"
    );
    assert_eq!(
        error(|h| h.elements.push(h.elements[0].clone())),
        r#"replay header: element "t0" is declared twice"#
    );
}
