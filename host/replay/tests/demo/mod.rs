//! A small scripted match, recorded with the writer the way a match loop would: two robots
//! moving for three seconds, beliefs coming and going, intentions, actions, score changes.
//! Shared by the tests and `examples/demo.rs`.
//!
//! What blue believes, by time (the viewer tests look at 1.50 s, after the keyframe at 1.00 s):
//! - `side(blue)` and `said("</script>...")` from the start;
//! - `at_start` until 0.20 s;
//! - `corns_in_robot(1)` from 0.80 s to 1.20 s (so in the 1.00 s keyframe, but gone at 1.50 s);
//! - `corn_in_bin("c3")` from 1.20 s;
//! - `late` from 2.00 s.

#![allow(dead_code)]

use std::f64::consts::PI;

use profeta_replay::*;

/// The match lasts this many 10 ms steps.
pub const STEPS: u64 = 300;

/// A belief whose text would end the page's `<script>` if embedded naively.
pub const HOSTILE_BELIEF: &str = r#"said("</script><b>bold</b> & <!-- more")"#;

pub const GO: &str = r#"+!go <- !grab_corn("c3"); !deposit."#;
pub const GRAB: &str = "+!grab_corn(C) : white_corn(C) <- reach_corn(C); pick_corn.";
pub const DEPOSIT: &str =
    "+!deposit : corns_in_robot(N) & N > 0 <- go_to(250,175); open_tank; -corns_in_robot(N).";
pub const EXPLORE: &str = "+!explore <- !patrol(1200,1000); !explore.";
pub const PATROL: &str = "+!patrol(X,Y) <- go_to(X,Y); rotate_to(0).";
pub const TOMATOES: &str = "+!tomatoes <- go_to(2100,1378); pick_tomato; go_to(2750,175).";
pub const TOMATOES_FAILED: &str = "-!tomatoes <- go_to(2750,175); open_tank.";

/// The elements: id, kind, radius, where they start.
fn elements() -> Vec<(String, ElementKind, f64, f64, f64)> {
    let mut elements = Vec::new();
    // Corn on the 2010 grid, x = 150 + 450 i, y = 128 + 250 j; c4 and c6 are fake.
    let corn = [(0, 2), (0, 6), (1, 2), (1, 4), (2, 3), (3, 5), (4, 3), (5, 4), (6, 2)];
    for (n, (i, j)) in corn.into_iter().enumerate() {
        let kind = if n == 4 || n == 6 { ElementKind::CornBlack } else { ElementKind::CornWhite };
        let (x, y) = (150.0 + 450.0 * f64::from(i), 128.0 + 250.0 * f64::from(j));
        elements.push((format!("c{n}"), kind, 25.0, x, y));
    }
    let tomatoes = [(1050.0, 628.0), (1950.0, 878.0), (2100.0, 1378.0), (900.0, 1628.0)];
    for (n, (x, y)) in tomatoes.into_iter().enumerate() {
        elements.push((format!("t{n}"), ElementKind::Tomato, 50.0, x, y));
    }
    elements.push(("o0".into(), ElementKind::Orange, 50.0, 1400.0, 1950.0));
    elements.push(("o1".into(), ElementKind::Orange, 50.0, 1600.0, 1950.0));
    elements
}

pub fn header() -> Header {
    let area = |team: &str, x: f64, y: f64, height: f64| Area {
        team: team.into(),
        x,
        y,
        width: 500.0,
        height,
    };
    let team = |id: &str, colour: &str, strategy: &str| Team {
        id: id.into(),
        colour: colour.into(),
        strategy: strategy.into(),
        robot: RobotShape { width: 280.0, length: 320.0 },
    };
    Header {
        table: Table {
            width: 3000.0,
            height: 2100.0,
            start_areas: vec![
                area("blue", 0.0, 1600.0, 500.0),
                area("yellow", 2500.0, 1600.0, 500.0),
            ],
            bins: vec![area("blue", 0.0, 0.0, 350.0), area("yellow", 2500.0, 0.0, 350.0)],
        },
        config: "3:2".into(),
        seed: 42,
        step_ms: 10,
        keyframe_every: 100,
        teams: vec![team("blue", "#2166c4", "corn2010"), team("yellow", "#e2b100", "tomatoes")],
        elements: elements()
            .into_iter()
            .map(|(id, kind, radius, ..)| ElementInfo { id, kind, radius })
            .collect(),
    }
}

/// Position along a path of waypoints `(step, x, y)`, heading along the motion.
fn along(path: &[(u64, f64, f64)], step: u64, rest_theta: f64) -> Pose {
    let mut theta = rest_theta;
    for w in path.windows(2) {
        let ((s0, x0, y0), (s1, x1, y1)) = (w[0], w[1]);
        if step < s1 {
            if step < s0 {
                break;
            }
            let f = (step - s0) as f64 / (s1 - s0) as f64;
            theta = (y1 - y0).atan2(x1 - x0);
            return Pose { x: x0 + (x1 - x0) * f, y: y0 + (y1 - y0) * f, theta };
        }
        theta = (y1 - y0).atan2(x1 - x0);
    }
    let (_, x, y) = if step < path[0].0 { path[0] } else { *path.last().unwrap() };
    Pose { x, y, theta }
}

const BLUE_PATH: &[(u64, f64, f64)] = &[
    (1, 250.0, 1850.0),
    (80, 600.0, 1128.0),
    (120, 250.0, 175.0),
    (121, 250.0, 175.0),
    (220, 1200.0, 1000.0),
];
const YELLOW_PATH: &[(u64, f64, f64)] = &[
    (1, 2750.0, 1850.0),
    (30, 2450.0, 1700.0),
    (60, 2100.0, 1378.0),
    (100, 2400.0, 900.0),
    (130, 2600.0, 600.0),
    (145, 2750.0, 175.0),
    (260, 2300.0, 1200.0),
];

fn blue_pose(step: u64) -> Pose {
    if step == 0 {
        Pose { x: 250.0, y: 1850.0, theta: -PI / 2.0 }
    } else {
        along(BLUE_PATH, step, -PI / 2.0)
    }
}

fn yellow_pose(step: u64) -> Pose {
    if step == 0 {
        Pose { x: 2750.0, y: 1850.0, theta: -PI / 2.0 }
    } else {
        along(YELLOW_PATH, step, -PI / 2.0)
    }
}

fn frame(plan: u32, source: &str, event: &str, step: u32) -> PlanInstance {
    PlanInstance { plan, source: source.into(), event: event.into(), step }
}

fn intention(id: u64, state: IntentionState, stack: Vec<PlanInstance>) -> Intention {
    Intention { id, state, stack }
}

/// Blue's intentions at the end of `step`.
pub fn blue_intentions(step: u64) -> Vec<Intention> {
    use IntentionState::*;
    let go = |s| frame(0, GO, "+!go", s);
    match step {
        0 => vec![intention(1, Runnable, vec![go(0)])],
        1..80 => vec![intention(
            1,
            AwaitingAction,
            vec![go(0), frame(1, GRAB, r#"+!grab_corn("c3")"#, 0)],
        )],
        80..120 => {
            vec![intention(1, AwaitingAction, vec![go(1), frame(2, DEPOSIT, "+!deposit", 0)])]
        }
        120 => vec![],
        121..220 => vec![intention(
            2,
            AwaitingAction,
            vec![frame(3, EXPLORE, "+!explore", 0), frame(4, PATROL, "+!patrol(1200,1000)", 0)],
        )],
        _ => vec![intention(
            2,
            Runnable,
            vec![frame(3, EXPLORE, "+!explore", 0), frame(4, PATROL, "+!patrol(1200,1000)", 1)],
        )],
    }
}

fn yellow_intentions(step: u64) -> Vec<Intention> {
    use IntentionState::*;
    match step {
        0 => vec![intention(1, Runnable, vec![frame(0, TOMATOES, "+!tomatoes", 0)])],
        1..60 => vec![intention(1, AwaitingAction, vec![frame(0, TOMATOES, "+!tomatoes", 0)])],
        60..130 => vec![intention(1, AwaitingAction, vec![frame(0, TOMATOES, "+!tomatoes", 2)])],
        130..145 => {
            vec![intention(1, AwaitingAction, vec![frame(1, TOMATOES_FAILED, "-!tomatoes", 0)])]
        }
        _ => vec![],
    }
}

use MindEvent as M;

fn s(text: &str) -> String {
    text.to_string()
}

/// Blue's mind in `step`.
pub fn blue_mind(step: u64) -> Vec<MindEvent> {
    match step {
        0 => vec![
            M::BeliefAdded { belief: s("side(blue)") },
            M::BeliefAdded { belief: s("at_start") },
            M::BeliefAdded { belief: s(r#"white_corn("c3")"#) },
            M::BeliefAdded { belief: s(HOSTILE_BELIEF) },
            M::Event { event: s("+!go") },
            M::IntentionStarted { intention: 1 },
            M::PlanSelected { event: s("+!go"), plan: 0, source: s(GO), intention: 1 },
        ],
        1 => vec![
            M::PlanSelected {
                event: s(r#"+!grab_corn("c3")"#),
                plan: 1,
                source: s(GRAB),
                intention: 1,
            },
            M::ActionIssued { id: 1, intention: 1, action: s(r#"reach_corn("c3")"#) },
            M::IntentionSuspended { intention: 1, reason: s(r#"reach_corn("c3")"#) },
        ],
        20 => vec![M::BeliefRemoved { belief: s("at_start") }],
        80 => vec![
            M::ActionDone { id: 1, action: s(r#"reach_corn("c3")"#) },
            M::IntentionResumed { intention: 1 },
            M::ActionIssued { id: 2, intention: 1, action: s("pick_corn") },
            M::ActionDone { id: 2, action: s("pick_corn") },
            M::BeliefAdded { belief: s("corns_in_robot(1)") },
            M::PlanSelected { event: s("+!deposit"), plan: 2, source: s(DEPOSIT), intention: 1 },
            M::ActionIssued { id: 3, intention: 1, action: s("go_to(250,175)") },
            M::IntentionSuspended { intention: 1, reason: s("go_to(250,175)") },
        ],
        120 => vec![
            M::ActionDone { id: 3, action: s("go_to(250,175)") },
            M::IntentionResumed { intention: 1 },
            M::ActionIssued { id: 4, intention: 1, action: s("open_tank") },
            M::ActionDone { id: 4, action: s("open_tank") },
            M::BeliefRemoved { belief: s("corns_in_robot(1)") },
            M::BeliefAdded { belief: s(r#"corn_in_bin("c3")"#) },
            M::IntentionEnded { intention: 1 },
            M::Log { message: s("deposited c3") },
        ],
        121 => vec![
            M::Event { event: s("+!explore") },
            M::IntentionStarted { intention: 2 },
            M::PlanSelected { event: s("+!explore"), plan: 3, source: s(EXPLORE), intention: 2 },
            M::PlanSelected {
                event: s("+!patrol(1200,1000)"),
                plan: 4,
                source: s(PATROL),
                intention: 2,
            },
            M::ActionIssued { id: 5, intention: 2, action: s("go_to(1200,1000)") },
            M::IntentionSuspended { intention: 2, reason: s("go_to(1200,1000)") },
        ],
        200 => vec![M::BeliefAdded { belief: s("late") }],
        220 => vec![
            M::ActionDone { id: 5, action: s("go_to(1200,1000)") },
            M::IntentionResumed { intention: 2 },
        ],
        _ => vec![],
    }
}

fn yellow_mind(step: u64) -> Vec<MindEvent> {
    match step {
        0 => vec![
            M::BeliefAdded { belief: s("side(yellow)") },
            M::Event { event: s("+!tomatoes") },
            M::IntentionStarted { intention: 1 },
            M::PlanSelected { event: s("+!tomatoes"), plan: 0, source: s(TOMATOES), intention: 1 },
        ],
        1 => vec![
            M::ActionIssued { id: 1, intention: 1, action: s("go_to(2100,1378)") },
            M::IntentionSuspended { intention: 1, reason: s("go_to(2100,1378)") },
        ],
        60 => vec![
            M::ActionDone { id: 1, action: s("go_to(2100,1378)") },
            M::ActionIssued { id: 2, intention: 1, action: s("pick_tomato") },
            M::ActionDone { id: 2, action: s("pick_tomato") },
            M::BeliefAdded { belief: s("carrying(tomato)") },
            M::ActionIssued { id: 3, intention: 1, action: s("go_to(2750,175)") },
        ],
        90 => vec![M::BeliefAdded { belief: s("opponent_at(600,1128)") }],
        130 => vec![
            M::ActionFailed {
                id: 3,
                action: s("go_to(2750,175)"),
                reason: s("blocked by the opponent"),
            },
            M::GoalFailed {
                goal: s("tomatoes"),
                reason: s("go_to(2750,175) failed: blocked by the opponent"),
            },
            M::PlanSelected {
                event: s("-!tomatoes"),
                plan: 1,
                source: s(TOMATOES_FAILED),
                intention: 1,
            },
            M::ActionIssued { id: 4, intention: 1, action: s("go_to(2750,175)") },
        ],
        145 => vec![
            M::ActionDone { id: 4, action: s("go_to(2750,175)") },
            M::ActionIssued { id: 5, intention: 1, action: s("open_tank") },
            M::ActionDone { id: 5, action: s("open_tank") },
            M::BeliefRemoved { belief: s("carrying(tomato)") },
            M::IntentionDropped {
                intention: 1,
                reason: s("-!tomatoes ended: the goal stays failed"),
            },
            M::Warning { message: s("no plan for +!tomatoes after its failure plan") },
        ],
        _ => vec![],
    }
}

/// Where element `id` is at `step` (the header's teams: blue 0, yellow 1).
fn element_at(id: &str, start: (f64, f64), step: u64) -> ElementInput {
    let at = |x, y, place| ElementInput { x, y, place };
    let carried = |pose: Pose, team| at(pose.x, pose.y, PlaceInput::CarriedBy(team));
    match id {
        "c3" if step >= 120 => at(250.0, 175.0, PlaceInput::InBin(0)),
        "c3" if step >= 80 => carried(blue_pose(step), 0),
        "t2" if step >= 145 => at(2700.0, 150.0, PlaceInput::InBin(1)),
        "t2" if step >= 60 => carried(yellow_pose(step), 1),
        _ => at(start.0, start.1, PlaceInput::Table),
    }
}

/// Records the demo match.
pub fn replay() -> Replay {
    let header = header();
    let elements = elements();
    let mut writer = ReplayWriter::new(header).unwrap();
    let mut beliefs: [Vec<String>; 2] = [Vec::new(), Vec::new()];
    for step in 0..STEPS {
        assert_eq!(writer.step(), step);
        let minds = [blue_mind(step), yellow_mind(step)];
        for (held, mind) in beliefs.iter_mut().zip(&minds) {
            for event in mind {
                match event {
                    M::BeliefAdded { belief } => held.insert(0, belief.clone()),
                    M::BeliefRemoved { belief } => held.retain(|b| b != belief),
                    _ => {}
                }
            }
        }
        let mut blue = RobotInput::new("blue", blue_pose(step));
        blue.mind = minds[0].clone();
        blue.intentions = Some(blue_intentions(step));
        let mut yellow = RobotInput::new("yellow", yellow_pose(step));
        yellow.mind = minds[1].clone();
        yellow.intentions = Some(yellow_intentions(step));
        if step == 120 {
            blue.scored.push(ScoreChange { points: 250, reason: s("corn c3 in the bin") });
        }
        if step == 145 {
            yellow.scored.push(ScoreChange { points: 150, reason: s("tomato t2 in the bin") });
        }
        if step == 250 {
            yellow.scored.push(ScoreChange { points: 300, reason: s("orange o1 in the bin") });
        }
        if writer.is_keyframe() {
            blue.beliefs = Some(beliefs[0].clone());
            yellow.beliefs = Some(beliefs[1].clone());
        }
        let elements =
            elements.iter().map(|(id, _, _, x, y)| element_at(id, (*x, *y), step)).collect();
        // Yellow first: the writer puts teams in the header's order.
        writer.record(StepInput { robots: vec![yellow, blue], elements }).unwrap();
    }
    writer.finish()
}
