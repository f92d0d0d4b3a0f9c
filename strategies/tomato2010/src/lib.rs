//! Tomatoes on the simulated Eurobot 2010 table, written in AgentSpeak with `agentspeak!`, by a
//! robot that gives way to the opponent.
//!
//! # The tour
//!
//! The robot gets around as `corn2010` does (`docs/table.md` has the grid): along the free
//! corridors between the grid columns (x = 375 + 450 k) and the lane across the top
//! (y = 1350). Every tomato stands in a column beside a corridor and is picked from there,
//! facing it, 15 to 20 mm from the robot's edge. The tour ([`ITEMS`], in order) takes the eight
//! tomatoes beside the start corridor and the third one, unloads at the bin, then works up the
//! corridor by the bin, where it also takes the white ears on either side, and ends with the
//! two tomatoes of the corridor next to it. It unloads whenever the tank is full, and fetches
//! an item only if there is time left to bring it to the bin ([`worth_the_trip`]); the tank
//! count is the robot's own `tank(N)` perception.
//!
//! # Giving way
//!
//! Every `go_to` runs in a `!drive` goal that notes where it is going (`heading_for(X, Y)`).
//! While it runs, the host keeps reasoning: each `+pose` and `+opponent` event checks, with a
//! Rust guard ([`opponent_ahead`]), whether the opponent stands close ahead on the way; if so
//! that event's own intention issues `stop`. The stop supersedes the `go_to`, whose action
//! fails with `superseded`, so `-!drive` runs: it waits, polling with `stop` (a motion command
//! that ends at once when the robot is still), until the way is clear, then drives on; after
//! waiting its `patience` it drives on anyway. Head on in the lane one robot has to leave it,
//! and two copies of this strategy can only tell which by their colours: yellow gives way in
//! the nearest corridor behind it (from the start corridor, in its start area) until the
//! other has passed. A blocked `go_to` backs off and tries again, twice at most.

/// What the robot picks: a tomato, or an ear of corn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `pick_tomato`.
    Tomato,
    /// `pick_corn` (a fake ear fails it, and the camera warns of fakes beforehand).
    Corn,
}

/// One stop of the tour: an element, where it stands, and where the robot stands to pick it
/// (centre, in mm) facing it (heading, in degrees).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Item {
    /// `t0`..`t13`, `c0`..`c17`.
    pub id: &'static str,
    /// What it is.
    pub kind: Kind,
    /// The element's centre, in mm.
    pub at: (i32, i32),
    /// Where the robot's centre stands to pick it, in mm.
    pub from: (i32, i32),
    /// The heading that faces the element from there, in degrees.
    pub heading: i32,
}

const fn tomato(id: &'static str, at: (i32, i32), from: (i32, i32), heading: i32) -> Item {
    Item { id, kind: Kind::Tomato, at, from, heading }
}

const fn corn(id: &'static str, at: (i32, i32), from: (i32, i32), heading: i32) -> Item {
    Item { id, kind: Kind::Corn, at, from, heading }
}

/// The tour, in order. Its initial beliefs (`item(..)` in [`strategy`]) list the same
/// stops; a test checks they agree.
pub const ITEMS: [Item; 20] = [
    // The start corridor, from the top down, then the third corridor from the top down.
    tomato("t1", (150, 1128), (365, 1128), 180),
    tomato("t3", (600, 878), (385, 878), 0),
    tomato("t0", (150, 628), (365, 628), 180),
    tomato("t2", (600, 378), (385, 378), 0),
    tomato("t7", (1500, 878), (1285, 878), 0),
    tomato("t5", (1050, 628), (1265, 628), 180),
    tomato("t6", (1500, 378), (1285, 378), 0),
    tomato("t4", (1050, 128), (1265, 170), -169),
    // The corridor by the bin, from the bottom up, tomatoes and ears on both sides.
    corn("c12", (2400, 128), (2615, 170), -169),
    tomato("t10", (2400, 378), (2615, 378), 180),
    corn("c15", (2850, 378), (2635, 378), 0),
    corn("c13", (2400, 628), (2615, 628), 180),
    tomato("t12", (2850, 628), (2635, 628), 0),
    tomato("t11", (2400, 878), (2615, 878), 180),
    corn("c16", (2850, 878), (2635, 878), 0),
    corn("c14", (2400, 1128), (2615, 1128), 180),
    tomato("t13", (2850, 1128), (2635, 1128), 0),
    corn("c17", (2850, 1378), (2635, 1378), 0),
    // The fifth corridor.
    tomato("t9", (1950, 628), (2165, 628), 180),
    tomato("t8", (1950, 128), (2165, 170), -169),
];

pub use table_routes::{
    BEHIND_LANE_Y, BIN, LANE_Y, NEAR_MM, SAME_CORRIDOR_MM, START_EXIT, behind_from, close_to,
    route_ms, waypoints,
};

/// How far ahead, centre to centre, the opponent makes the robot give way, in mm: two robot
/// radii and 300 mm to brake from full speed.
pub const AHEAD_MM: f64 = 600.0;
/// How far off the way to the target the opponent still counts as ahead, in degrees.
pub const AHEAD_HALF_ANGLE: f64 = 50.0;

/// Time kept in hand, in ms: reasoning between actions, a little giving way, and `time_left`
/// rounded up to whole seconds.
pub const MARGIN_MS: f64 = 3000.0;

/// Whether, at (`px`, `py`) with `seconds` left, the robot can still pick from (`x`, `y`) and
/// bring it to the bin before the end.
pub fn worth_the_trip(px: f64, py: f64, x: f64, y: f64, seconds: f64) -> bool {
    table_routes::trip_fits((px, py), (x, y), seconds, MARGIN_MS)
}

/// Whether the opponent at (`ox`, `oy`) stands in the way of the robot at (`px`, `py`) driving
/// to (`x`, `y`): close, roughly towards the target, and not well beyond it.
pub fn opponent_ahead(px: f64, py: f64, x: f64, y: f64, ox: f64, oy: f64) -> bool {
    let (tx, ty) = (x - px, y - py);
    let (dx, dy) = (ox - px, oy - py);
    let (to_target, to_opponent) = (tx.hypot(ty), dx.hypot(dy));
    if to_target < 30.0 || to_opponent > AHEAD_MM || to_opponent > to_target + 350.0 {
        return false;
    }
    let cos = (tx * dx + ty * dy) / (to_target * to_opponent.max(1.0));
    cos >= AHEAD_HALF_ANGLE.to_radians().cos()
}

profeta_sdk::declare! {
    // Perception (docs/robot.md).
    belief team(t);
    belief pose(x, y, d);
    belief opponent(x, y);
    belief seen(kind, element, x, y);
    belief tank(n);
    belief time_left(s);
    // The strategy's own beliefs.
    belief item(e, kind, x, y, d);
    belief patience(t, n);
    belief black(c);
    belief done(e);
    belief retried(e);
    belief heading_for(x, y);
    belief yielding;
    belief insisting;
    belief lay_by(x, wx, wy);
    goal play;
    goal harvest;
    goal fetch(e);
    goal pick(kind);
    goal empty_tank;
    goal travel(x, y);
    goal route(x, y, k);
    goal leg(x, y);
    goal drive(x, y, k);
    goal halt;
    goal wait_clear(n);
    goal back_off;
    goal note_fakes;
    goal give_way(x, wx, wy);
    goal wait_lane(x, n);
    // The robot's actuators.
    action go_to(x, y);
    action rotate_to(d);
    action stop;
    action pick_tomato;
    action pick_corn;
    action unload;
    guard in_the_way(px: f64, py: f64, x: f64, y: f64, ox: f64, oy: f64) => opponent_ahead;
    guard near(px: f64, py: f64, ox: f64, oy: f64) => close_to;
    guard away_from(px: f64, ox: f64, lx: f64) => behind_from;
    guard affordable(px: f64, py: f64, x: f64, y: f64, s: f64) => worth_the_trip;
}

/// The strategy.
pub fn strategy() -> profeta_sdk::Strategy {
    profeta_sdk::agentspeak! {
        item(t1, tomato, 365, 1128, 180).
        item(t3, tomato, 385, 878, 0).
        item(t0, tomato, 365, 628, 180).
        item(t2, tomato, 385, 378, 0).
        item(t7, tomato, 1285, 878, 0).
        item(t5, tomato, 1265, 628, 180).
        item(t6, tomato, 1285, 378, 0).
        item(t4, tomato, 1265, 170, -169).
        item(c12, corn, 2615, 170, -169).
        item(t10, tomato, 2615, 378, 180).
        item(c15, corn, 2635, 378, 0).
        item(c13, corn, 2615, 628, 180).
        item(t12, tomato, 2635, 628, 0).
        item(t11, tomato, 2615, 878, 180).
        item(c16, corn, 2635, 878, 0).
        item(c14, corn, 2615, 1128, 180).
        item(t13, tomato, 2635, 1128, 0).
        item(c17, corn, 2635, 1378, 0).
        item(t9, tomato, 2165, 628, 180).
        item(t8, tomato, 2165, 170, -169).
        // How many 10 ms polls the robot waits for the way to clear before it drives on.
        patience(blue, 100).
        patience(yellow, 250).
        // The corridors' ends on the lane, and where to wait in each to let the other robot
        // pass along it. The start corridor leads to the opponent's bin, where it is likely
        // going, so from there the robot backs into its start area instead.
        lay_by(375, 250, 1750).
        lay_by(825, 825, 1000).
        lay_by(1275, 1275, 1000).
        lay_by(1725, 1725, 1000).
        lay_by(2175, 2175, 1000).
        lay_by(2625, 2625, 1000).
        !play.

        +!play <- !note_fakes; !harvest.

        // The next stop of the tour, while the tank has room and there is time to bring it back.
        +!harvest : item(E, K, X, Y, _) & not done(E) & not black(E) & tank(N) & N < 8
                & pose(PX, PY, _) & time_left(S) & affordable(PX, PY, X, Y, S)
            <- !fetch(E); !note_fakes; !harvest.
        +!harvest : tank(N) & N > 0 <- !empty_tank; !harvest.
        +!harvest <- true.

        +!fetch(E) : item(E, K, X, Y, D) <- !travel(X, Y); !note_fakes; rotate_to(D); !pick(K); +done(E).
        // Not picked (pushed away, or the robot was interrupted): once more, then leave it.
        -!fetch(E) : retried(E) <- +done(E).
        -!fetch(E) : black(E) <- +done(E).
        -!fetch(E) : item(E, corn, _, _, _) <- +done(E).
        -!fetch(E) <- +retried(E); !fetch(E).
        +!pick(tomato) <- pick_tomato.
        +!pick(corn) <- pick_corn.

        +!empty_tank <- !travel(2625, 180); unload.
        -!empty_tank <- true.

        // Routes: along a corridor, or up to the lane, across and down; each leg a !leg.
        +!travel(X, Y) <- !route(X, Y, 0).
        +!route(X, Y, _) : pose(PX, PY, _) & PY < 1500 & PX - X < 150 & X - PX < 150
            <- !leg(X, Y).
        +!route(X, Y, K) : K < 3 & pose(PX, PY, _) & PY < 1500
            <- !leg(PX, 1350); !leg(X, 1350); !route(X, Y, K + 1).
        +!route(X, Y, K) : K < 3 <- !leg(375, 1450); !route(X, Y, K + 1).
        +!route(_, _, _) <- true.

        +!leg(X, Y) <- !drive(X, Y, 0).
        +!drive(X, Y, _) <- +heading_for(X, Y); go_to(X, Y); -heading_for(X, Y); -insisting; -yielding.
        // Our own stop superseded the go_to. Head on in the lane, one of the two robots has to
        // leave it, and in a mirror match only the colours can say which: yellow gives way in
        // the nearest corridor behind it, then drives back up and on.
        -!drive(X, Y, K) : yielding & team(yellow) & pose(PX, PY, _) & PY > 1250 & PY < 1450
                & opponent(OX, _) & lay_by(LX, WX, WY) & away_from(PX, OX, LX)
            <- -heading_for(X, Y); !give_way(LX, WX, WY); -yielding; !drive(LX, 1350, K);
               !drive(X, Y, K).
        // Otherwise wait for the way to clear, then drive on.
        -!drive(X, Y, K) : yielding <- !wait_clear(0); -heading_for(X, Y); !drive(X, Y, K).
        // Blocked or too slow: back off, try again.
        -!drive(X, Y, K) : K < 2 <- -heading_for(X, Y); !back_off; !drive(X, Y, K + 1).
        -!drive(X, Y, _) <- -heading_for(X, Y); -insisting.

        // Giving way, in the intention of the perception event, while a go_to runs.
        +pose(PX, PY, _) : heading_for(X, Y) & not yielding & not insisting & opponent(OX, OY)
                & in_the_way(PX, PY, X, Y, OX, OY)
            <- +yielding; !halt.
        +opponent(OX, OY) : heading_for(X, Y) & not yielding & not insisting & pose(PX, PY, _)
                & in_the_way(PX, PY, X, Y, OX, OY)
            <- +yielding; !halt.
        +!halt : heading_for(_, _) <- stop.
        +!halt <- -yielding.
        -!halt <- true.

        +!wait_clear(N) : heading_for(X, Y) & pose(PX, PY, _) & opponent(OX, OY)
                & in_the_way(PX, PY, X, Y, OX, OY) & team(T) & patience(T, P) & N < P
            <- stop; !wait_clear(N + 1).
        +!wait_clear(_) : heading_for(X, Y) & pose(PX, PY, _) & opponent(OX, OY)
                & in_the_way(PX, PY, X, Y, OX, OY)
            <- -yielding; +insisting.
        +!wait_clear(_) <- -yielding.
        -!wait_clear(_) <- -yielding.

        // Down the corridor to where the opponent passes clear above (or back into the start
        // area), and wait there while it is near the corridor's end.
        +!give_way(LX, WX, WY) : pose(_, PY, _) <- go_to(LX, PY); go_to(WX, WY); !wait_lane(LX, 0).
        -!give_way(_, _, _) <- true.
        +!wait_lane(LX, N) : N < 400 & LY = 1350 & opponent(OX, OY) & near(LX, LY, OX, OY)
            <- stop; !wait_lane(LX, N + 1).
        +!wait_lane(_, _) <- true.
        -!wait_lane(_, _) <- true.

        // Back off 120 mm the way the robot came: it drives along a corridor or the lane.
        +!back_off : pose(X, Y, D) & D > -45 & D <= 45 <- go_to(X - 120, Y).
        +!back_off : pose(X, Y, D) & D > 45 & D <= 135 <- go_to(X, Y - 120).
        +!back_off : pose(X, Y, D) & D > -135 & D <= -45 <- go_to(X, Y + 120).
        +!back_off : pose(X, Y, _) <- go_to(X + 120, Y).
        -!back_off <- true.

        // The camera shows the fake ears: never drive to one. Looked at between actions, not
        // on `+seen` events: with sensor noise every element in view is perceived anew each
        // step, faster than the reasoning cycles could handle their events.
        +!note_fakes : seen(black_corn, C, _, _) & not black(C) <- +black(C); !note_fakes.
        +!note_fakes <- true.
    }
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    use super::*;
    use profeta_sdk::syntax::Term;

    #[test]
    fn the_tour_beliefs_are_the_item_table() {
        let compiled = strategy().compile();
        let items: Vec<String> = (compiled.program.beliefs.iter())
            .map(|b| b.to_string())
            .filter(|b| b.starts_with("item("))
            .collect();
        let table: Vec<String> = (ITEMS.iter())
            .map(|i| {
                let kind = match i.kind {
                    Kind::Tomato => "tomato",
                    Kind::Corn => "corn",
                };
                format!("item({},{kind},{},{},{})", i.id, i.from.0, i.from.1, i.heading)
            })
            .collect();
        assert_eq!(items, table);
    }

    #[test]
    fn every_item_is_in_reach_from_its_pick_point() {
        for i in ITEMS {
            let (dx, dy) = (f64::from(i.at.0 - i.from.0), f64::from(i.at.1 - i.from.1));
            let radius = match i.kind {
                Kind::Tomato => 50.0,
                Kind::Corn => 25.0,
            };
            let gap = dx.hypot(dy) - 150.0 - radius;
            assert!((0.0..=60.0).contains(&gap), "{}: gap {gap}", i.id);
            let bearing = dy.atan2(dx).to_degrees();
            let off = (bearing - f64::from(i.heading) + 540.0) % 360.0 - 180.0;
            assert!(off.abs() < 35.0, "{}: {off}° off", i.id);
        }
        let tomatoes = ITEMS.iter().filter(|i| i.kind == Kind::Tomato).count();
        assert_eq!(tomatoes, 14, "every tomato on the table");
    }

    #[test]
    fn the_opponent_is_in_the_way_only_close_ahead() {
        // Driving east along the lane.
        let ahead = |ox, oy| opponent_ahead(1000.0, 1350.0, 2600.0, 1350.0, ox, oy);
        assert!(ahead(1450.0, 1350.0));
        assert!(ahead(1400.0, 1600.0), "ahead and a little aside");
        assert!(!ahead(1800.0, 1350.0), "too far");
        assert!(!ahead(700.0, 1350.0), "behind");
        assert!(!ahead(1000.0, 1850.0), "beside");
        // At the top of the bin corridor, the idle opponent in its start area is beyond the
        // target.
        assert!(!opponent_ahead(2635.0, 1300.0, 2635.0, 1378.0, 2750.0, 1850.0));
        assert!(!opponent_ahead(2635.0, 1378.0, 2635.0, 1379.0, 2700.0, 1500.0), "arrived");
    }

    #[test]
    fn items_are_fetched_only_with_time_to_bring_them_back() {
        assert!(worth_the_trip(250.0, 1850.0, 365.0, 1128.0, 90.0));
        assert!(!worth_the_trip(2625.0, 180.0, 365.0, 1128.0, 20.0));
        assert!(worth_the_trip(2625.0, 180.0, 2615.0, 378.0, 10.0));
    }

    #[test]
    fn it_reacts_to_the_opponent_with_stop_and_resumes_in_minus_drive() {
        let compiled = strategy().compile();
        let source = compiled.to_source();
        assert!(source.contains("+opponent(OX,OY) : heading_for(X,Y) & not yielding"), "{source}");
        assert!(source.contains("+!halt : heading_for(_"), "{source}");
        assert!(source.contains("-!drive(X,Y,K) : yielding <- !wait_clear(0);"), "{source}");
        // The guards are Rust, the actions all the robot's.
        let id = (compiled.program.guards.iter())
            .position(|g| g.name == "in_the_way")
            .expect("declared and used");
        let args = [1000.0, 1350.0, 2600.0, 1350.0, 1450.0, 1350.0].map(Term::Float);
        assert!(compiled.guard(id as u32, &args));
        assert!(compiled.program.actions.iter().all(|a| !a.rust));
    }
}
