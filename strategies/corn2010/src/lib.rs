//! Corn on the simulated Eurobot 2010 table: the paper's Figure 6 strategy
//! (`strategies/figure6`, for scripted scenarios) ported to the robot's own vocabulary
//! (`docs/robot.md`), still written with the operator builder.
//!
//! # How the robot gets around
//!
//! The ears stand on a checkerboard (`docs/table.md`): along a column they are 250 mm apart
//! with a tomato between each two, so the 300 mm robot cannot slip between the rows. It drives
//! instead along the six free corridors between the grid columns (x = 375 + 450 k, 350 mm
//! wide between tomatoes), and from one corridor to another along a lane across the top of the
//! grid (y = [`LANE_Y`], between the highest ears and the raised zone's wall). Every ear is
//! picked from a point in a corridor beside it, facing it ([`EARS`]): 215 mm from its centre,
//! so 40 mm from the robot's edge, inside the 60 mm reach. The bin is at the bottom of the
//! rightmost corridor ([`BIN`]).
//!
//! # Figure 6 on the table
//!
//! The structure is the paper's: `!go` grabs the ears along the start corridor, then
//! `!deposit_corns` unloads if the robot holds more than one ear (it always does here: three to
//! five of those six are white), and otherwise, or after unloading, fetches a second batch (the
//! corridor by the bin and the centre corridor) before depositing again; the second part of
//! the game sweeps the ears left while there is time to bring them back. `reach_corn(C)` and
//! `reach_deposit_zone` are sub-goals that drive; `pick_corn` and `unload` are the robot's.
//!
//! There is no `detect_configuration`: the camera tells white ears from black ones, and
//! `!note_fakes`, at the start and whenever the robot arrives somewhere, remembers every fake
//! ear in view (`seen(black_corn, C, ..)`) so the robot never drives to it. A fake it only sees
//! once it faces it makes `pick_corn` fail with `nothing_to_pick`; `-!grab_corn` carries on
//! with the next ear. A blocked `go_to` makes the route back off and try again,
//! twice at most, waiting first while the opponent is near; head on in the lane, yellow
//! gives way in the nearest corridor (two copies of this strategy meet there at the mirror
//! line at the same moment, and only the colour tells them apart). An ear whose pick still
//! fails is tried once more in the sweep, then left.

use profeta_sdk::prelude::*;

/// One ear of corn: its id (as perception names it), its centre, and where the robot stands
/// to pick it (centre, in mm) facing it (heading, in degrees).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ear {
    /// `c0`..`c17`.
    pub id: &'static str,
    /// The ear's centre, in mm.
    pub at: (i32, i32),
    /// Where the robot's centre stands to pick it, in mm.
    pub from: (i32, i32),
    /// The heading that faces the ear from there, in degrees.
    pub heading: i32,
}

const fn ear(id: &'static str, at: (i32, i32), from: (i32, i32), heading: i32) -> Ear {
    Ear { id, at, from, heading }
}

/// Every ear, in id order (the grid's column then row), with its pick point. Ears of the
/// front row are picked from y = 170, as far down as the robot goes, at a slant.
pub const EARS: [Ear; 18] = [
    ear("c0", (150, 378), (365, 378), 180),
    ear("c1", (150, 878), (365, 878), 180),
    ear("c2", (150, 1378), (365, 1378), 180),
    ear("c3", (600, 128), (385, 170), -11),
    ear("c4", (600, 628), (385, 628), 0),
    ear("c5", (600, 1128), (385, 1128), 0),
    ear("c6", (1050, 378), (1265, 378), 180),
    ear("c7", (1050, 878), (1265, 878), 180),
    ear("c8", (1500, 128), (1715, 170), -169),
    ear("c9", (1500, 628), (1715, 628), 180),
    ear("c10", (1950, 378), (1735, 378), 0),
    ear("c11", (1950, 878), (1735, 878), 0),
    ear("c12", (2400, 128), (2615, 170), -169),
    ear("c13", (2400, 628), (2615, 628), 180),
    ear("c14", (2400, 1128), (2615, 1128), 180),
    ear("c15", (2850, 378), (2635, 378), 0),
    ear("c16", (2850, 878), (2635, 878), 0),
    ear("c17", (2850, 1378), (2635, 1378), 0),
];

/// The first part: the ears on both sides of the start corridor, from the top down.
pub const FIRST_BATCH: [&str; 6] = ["c2", "c5", "c1", "c4", "c0", "c3"];

/// The second batch, fetched after the first deposit: up the corridor by the bin, then down
/// the centre corridor.
pub const SECOND_BATCH: [&str; 10] =
    ["c12", "c15", "c13", "c16", "c14", "c17", "c11", "c9", "c10", "c8"];

pub use table_routes::{
    BEHIND_LANE_Y, BIN, LANE_Y, NEAR_MM, PICK_MS, SAME_CORRIDOR_MM, START_EXIT, UNLOAD_MS,
    behind_from, close_to, route_ms, waypoints,
};

/// The corridors' x, left to right.
pub const CORRIDORS: [i32; 6] = [375, 825, 1275, 1725, 2175, 2625];

/// Where a robot waits in a corridor for the other to pass along the lane: its top edge
/// 200 mm below the other's bottom edge, and clear of the ears on both sides.
pub const LAY_BY_Y: i32 = 1000;

/// Where a robot gives way from the start corridor instead: back in its start area. The
/// start corridor leads to the opponent's bin, where the opponent is likely going.
pub const START_LAY_BY: (i32, i32) = (250, 1750);

/// What the estimate keeps in hand, in ms: the reasoning between actions, and `time_left`
/// being rounded up to whole seconds.
pub const MARGIN_MS: f64 = 2500.0;

/// Whether, standing at (`px`, `py`) with `seconds` left, the robot can still pick the ear
/// picked from (`x`, `y`) and bring it to the bin before the end.
pub fn worth_the_trip(px: f64, py: f64, x: f64, y: f64, seconds: f64) -> bool {
    table_routes::trip_fits((px, py), (x, y), seconds, MARGIN_MS)
}

profeta_sdk::declare! {
    // Perception (docs/robot.md).
    belief team(t);
    belief pose(x, y, d);
    belief opponent(x, y);
    belief seen(kind, element, x, y);
    belief time_left(s);
    // The strategy's own beliefs.
    belief ear_at(c, x, y, d);
    belief corns_in_robot(n);
    belief black(c);
    belief picked(c);
    belief given_up(c);
    belief abandoned(c);
    belief no_more_corns;
    belief lay_by(x, wx, wy);
    goal go;
    goal grab_corn(c);
    goal reach_corn(c);
    goal deposit_corns;
    goal reach_deposit_zone;
    goal sweep;
    goal travel(x, y);
    goal route(x, y, k);
    goal back_off;
    goal note_fakes;
    goal give_way(x, wx, wy);
    goal wait_lane(x, n);
    goal wait_near(n);
    // The robot's actuators.
    action go_to(x, y);
    action rotate_to(d);
    action pick_corn;
    action unload;
    action stop;
    guard near(px: f64, py: f64, ox: f64, oy: f64) => close_to;
    guard away_from(px: f64, ox: f64, lx: f64) => behind_from;
    guard affordable(px: f64, py: f64, x: f64, y: f64, s: f64) => worth_the_trip;
}

/// The strategy: Figure 6 on the simulated table, with its second part.
pub fn strategy() -> Strategy {
    let (c, n, s, k) = (var("C"), var("N"), var("S"), var("K"));
    let (x, y, d) = (var("X"), var("Y"), var("D"));
    let (px, py, pd) = (var("PX"), var("PY"), var("PD"));
    let (ex, ey) = (var("EX"), var("EY"));
    let (ox, oy, lx, ly) = (var("OX"), var("OY"), var("LX"), var("LY"));
    let (wx, wy) = (var("WX"), var("WY"));
    let grab = |id: &str| !grab_corn(atom(id));
    let [f0, f1, f2, f3, f4, f5] = FIRST_BATCH.map(grab);
    let [s0, s1, s2, s3, s4, s5, s6, s7, s8, s9] = SECOND_BATCH.map(grab);
    let (lane, bin) = (LANE_Y, BIN);
    // An ear worth fetching now: known, not fake, not in the tank, with time to bring it back.
    let fetchable = |c| {
        ear_at(c, x, y, d)
            & corns_in_robot(n)
            & n.lt(8)
            & pose(px, py, pd)
            & time_left(s)
            & affordable(px, py, x, y, s)
    };
    let mut strategy = Strategy::new().belief(corns_in_robot(0));
    for e in EARS {
        strategy = strategy.belief(ear_at(atom(e.id), e.from.0, e.from.1, e.heading));
    }
    for x in CORRIDORS {
        let (wx, wy) = if x == START_EXIT.0 { START_LAY_BY } else { (x, LAY_BY_Y) };
        strategy = strategy.belief(lay_by(x, wx, wy));
    }
    strategy.goal(go()).plans([
        // Figure 6: the ears near the start, then deposit.
        !go() >> (!note_fakes(), f0, f1, f2, f3, f4, f5, !deposit_corns()),
        (!grab_corn(c) | black(c)) >> (),
        (!grab_corn(c) | not(picked(c)) & fetchable(c))
            >> (!reach_corn(c), pick_corn(), picked(c), -corns_in_robot(n), corns_in_robot(n + 1)),
        // Picked already, the tank full, or no time left to bring it back.
        !grab_corn(c) >> (),
        // The pick failed: a fake seen only once faced, or the robot is not where it should be.
        (-!grab_corn(c) | black(c)) >> (),
        (-!grab_corn(c) | given_up(c)) >> (abandoned(c),),
        -!grab_corn(c) >> (given_up(c),),
        (!reach_corn(c) | ear_at(c, x, y, d))
            >> (!travel(x, y), !note_fakes(), rotate_to(d), !note_fakes()),
        (!deposit_corns() | corns_in_robot(n) & n.gt(1))
            >> (
                !reach_deposit_zone(),
                unload(),
                -corns_in_robot(n),
                corns_in_robot(0),
                !deposit_corns(),
            ),
        (!deposit_corns() | corns_in_robot(n) & n.le(1) & no_more_corns()) >> (!sweep(),),
        (!deposit_corns() | corns_in_robot(n) & n.le(1))
            >> (s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, no_more_corns(), !deposit_corns()),
        // The unload failed (the robot never reached the bin): try again while there is time.
        (-!deposit_corns() | time_left(s) & s.gt(3)) >> (!deposit_corns(),),
        -!deposit_corns() >> (),
        // The second part: every ear left that can still be brought back, then unload.
        // (`fetchable` first: it binds C, which `not` needs.)
        (!sweep() | fetchable(c) & not(picked(c)) & not(black(c)) & not(abandoned(c)))
            >> (!grab_corn(c), !sweep()),
        (!sweep() | corns_in_robot(n) & n.gt(0))
            >> (!reach_deposit_zone(), unload(), -corns_in_robot(n), corns_in_robot(0), !sweep()),
        !sweep() >> (),
        (-!sweep() | time_left(s) & s.gt(3)) >> (!sweep(),),
        -!sweep() >> (),
        !reach_deposit_zone() >> (!travel(bin.0, bin.1),),
        // Routes: along a corridor, or up to the lane, across and down (`waypoints()` in Rust
        // estimates the same legs' time).
        !travel(x, y) >> (!route(x, y, 0),),
        (!route(x, y, k)
            | pose(px, py, pd)
                & py.lt(BEHIND_LANE_Y)
                & (px - x).lt(SAME_CORRIDOR_MM)
                & (x - px).lt(SAME_CORRIDOR_MM))
            >> (go_to(x, y),),
        // Down a corridor, face down it first: the camera then shows the fakes on both sides.
        (!route(x, y, k) | pose(px, py, pd) & py.lt(BEHIND_LANE_Y) & y.lt(lane))
            >> (go_to(px, lane), go_to(x, lane), rotate_to(-90), !note_fakes(), go_to(x, y)),
        (!route(x, y, k) | pose(px, py, pd) & py.lt(BEHIND_LANE_Y))
            >> (go_to(px, lane), go_to(x, lane), go_to(x, y)),
        !route(x, y, k) >> (go_to(START_EXIT.0, START_EXIT.1), !route(x, y, k)),
        // Blocked by the opponent on the lane, head on: one of the two must leave the lane, and
        // a mirror match has no other way to choose than the colours. Yellow gives way in the
        // nearest corridor behind it; blue backs off and waits for the way to clear.
        (-!route(x, y, k)
            | k.lt(3)
                & team(atom("yellow"))
                & pose(px, py, pd)
                & py.gt(LANE_Y - 100)
                & py.lt(LANE_Y + 100)
                & opponent(ox, oy)
                & near(px, py, ox, oy)
                & lay_by(lx, wx, wy)
                & away_from(px, ox, lx))
            >> (!give_way(lx, wx, wy), !route(x, y, k + 1)),
        (-!route(x, y, k) | k.lt(3) & pose(px, py, pd) & opponent(ox, oy) & near(px, py, ox, oy))
            >> (!back_off(), !wait_near(0), !route(x, y, k + 1)),
        // Blocked by something else (a tomato wedged against an ear): back off, try again.
        (-!route(x, y, k) | k.lt(2)) >> (!back_off(), !route(x, y, k + 1)),
        -!route(x, y, k) >> (),
        // Leave the lane for the corridor, down to where the opponent passes clear above (or
        // back into the start area), and wait there while it is near the corridor's end.
        (!give_way(lx, wx, wy) | pose(px, py, pd))
            >> (go_to(lx, py), go_to(wx, wy), !wait_lane(lx, 0)),
        -!give_way(lx, wx, wy) >> (),
        (!wait_lane(lx, n)
            | n.lt(400) & ly.unify(LANE_Y) & opponent(ox, oy) & near(lx, ly, ox, oy))
            >> (stop(), !wait_lane(lx, n + 1)),
        !wait_lane(lx, n) >> (),
        -!wait_lane(lx, n) >> (),
        // Polls with `stop` (it ends at once when the robot stands still) while the opponent
        // is near, 1.5 s at most.
        (!wait_near(n) | n.lt(150) & pose(px, py, pd) & opponent(ox, oy) & near(px, py, ox, oy))
            >> (stop(), !wait_near(n + 1)),
        !wait_near(n) >> (),
        -!wait_near(n) >> (),
        // Back off 120 mm the way the robot came: its heading is along a corridor or the lane.
        (!back_off() | pose(px, py, d) & d.gt(-45) & d.le(45)) >> (go_to(px - 120, py),),
        (!back_off() | pose(px, py, d) & d.gt(45) & d.le(135)) >> (go_to(px, py - 120),),
        (!back_off() | pose(px, py, d) & d.gt(-135) & d.le(-45)) >> (go_to(px, py + 120),),
        (!back_off() | pose(px, py, d)) >> (go_to(px + 120, py),),
        -!back_off() >> (),
        // The camera replaces detect_configuration: remember every fake ear it shows. Looked
        // at between actions rather than on `+seen` events: with sensor noise every element in
        // view is perceived anew each step, and a plan for `+seen` would queue their events
        // faster than the reasoning cycles handle them.
        (!note_fakes() | seen(atom("black_corn"), c, ex, ey) & not(black(c)))
            >> (black(c), !note_fakes()),
        !note_fakes() >> (),
    ])
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's grid (`docs/table.md`): column i, row j.
    fn grid(i: i32, j: i32) -> (i32, i32) {
        (150 + 450 * i, 128 + 250 * j)
    }

    #[test]
    fn the_ears_stand_on_the_tables_corn_points() {
        let points = [
            (0, 1),
            (0, 3),
            (0, 5),
            (1, 0),
            (1, 2),
            (1, 4),
            (2, 1),
            (2, 3),
            (3, 0),
            (3, 2),
            (4, 1),
            (4, 3),
            (5, 0),
            (5, 2),
            (5, 4),
            (6, 1),
            (6, 3),
            (6, 5),
        ];
        for (n, (e, (i, j))) in EARS.iter().zip(points).enumerate() {
            assert_eq!(e.id, format!("c{n}"));
            assert_eq!(e.at, grid(i, j), "{}", e.id);
        }
    }

    #[test]
    fn every_ear_is_in_reach_from_its_pick_point() {
        for e in EARS {
            let (dx, dy) = (f64::from(e.at.0 - e.from.0), f64::from(e.at.1 - e.from.1));
            // Robot radius 150, ear radius 25, reach 60 mm beyond the robot's edge.
            let gap = dx.hypot(dy) - 150.0 - 25.0;
            assert!((0.0..=60.0).contains(&gap), "{}: gap {gap}", e.id);
            let bearing = dy.atan2(dx).to_degrees();
            let off = (bearing - f64::from(e.heading) + 540.0) % 360.0 - 180.0;
            assert!(off.abs() < 35.0, "{}: {off}° off the heading", e.id);
            // The pick point is in a corridor, and the robot stays above the front edge.
            let corridor = (e.from.0 - 375).rem_euclid(450);
            assert!(corridor <= 10 || corridor >= 440, "{}", e.id);
            assert!(e.from.1 >= 150, "{}", e.id);
        }
    }

    #[test]
    fn both_batches_name_every_ear_once_but_the_centre_corridors_two() {
        let mut named: Vec<&str> = FIRST_BATCH.iter().chain(&SECOND_BATCH).copied().collect();
        named.sort();
        named.dedup();
        assert_eq!(named.len(), 16);
        let missing: Vec<&str> = EARS.iter().map(|e| e.id).filter(|c| !named.contains(c)).collect();
        assert_eq!(missing, ["c6", "c7"], "left to the sweep");
    }

    #[test]
    fn an_ear_is_worth_the_trip_only_with_time_to_bring_it_back() {
        // From the bin to the far centre ear and back takes about 25 s.
        let (c6x, c6y) = (1265.0, 378.0);
        assert!(worth_the_trip(2625.0, 180.0, c6x, c6y, 30.0));
        assert!(!worth_the_trip(2625.0, 180.0, c6x, c6y, 20.0));
        // The ear picked at the bin itself costs a few seconds.
        assert!(worth_the_trip(2625.0, 180.0, 2615.0, 170.0, 8.0));
    }

    #[test]
    fn the_program_keeps_figure_6s_shape() {
        let source = strategy().compile().to_source();
        let first = "+!go <- !note_fakes; !grab_corn(c2); !grab_corn(c5); !grab_corn(c1); !grab_corn(c4); \
                     !grab_corn(c0); !grab_corn(c3); !deposit_corns.";
        assert!(source.contains(first), "{source}");
        assert!(source.contains(
            "+!deposit_corns : corns_in_robot(N) & N > 1 <- !reach_deposit_zone; unload; \
             -corns_in_robot(N); +corns_in_robot(0); !deposit_corns."
        ));
        assert!(
            source.contains(
                "+!deposit_corns : corns_in_robot(N) & N <= 1 & no_more_corns <- !sweep."
            )
        );
        let look =
            "+!note_fakes : seen(black_corn,C,EX,EY) & not black(C) <- +black(C); !note_fakes.";
        assert!(source.contains(look), "{source}");
        assert!(!source.contains("+seen("), "no plan reacts to every camera frame");
        let compiled = strategy().compile();
        let mut actions: Vec<&str> =
            compiled.program.actions.iter().map(|a| a.name.as_str()).collect();
        actions.sort();
        assert_eq!(actions, ["go_to", "pick_corn", "rotate_to", "stop", "unload"]);
        assert!(compiled.program.actions.iter().all(|a| !a.rust), "all are the robot's");
    }
}
