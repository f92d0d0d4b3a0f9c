//! How `corn2010` and `tomato2010` get around the Eurobot 2010 table (`docs/table.md` has the
//! grid): along the six free corridors between the grid columns (x = 375 + 450 k) and, from
//! one corridor to another, along the lane across the top of the grid; out of the start area
//! through the top of the start corridor. Plain Rust, for the strategies' Rust guards: the
//! geometry, the time a route takes, and where to give way to the opponent. Positions are in
//! the strategy's own frame (it plays blue), in millimetres.

/// Where the robot unloads: the bottom of the rightmost corridor, above the bin (its edge is
/// 30 mm from the front edge; `unload` allows 60).
pub const BIN: (i32, i32) = (2625, 180);

/// The lane across the top of the grid: the robot's centre at this y clears the highest ears
/// (1153 mm) and the raised zone's wall (1578 mm) by 50 and 78 mm.
pub const LANE_Y: i32 = 1350;

/// Below this y the robot is in front of the lane; above it, it is still in its start area.
pub const BEHIND_LANE_Y: i32 = 1500;

/// Where the robot leaves the start area: the top of the start corridor.
pub const START_EXIT: (i32, i32) = (375, 1450);

/// Two x closer than this are in the same corridor (corridors are 450 mm apart).
pub const SAME_CORRIDOR_MM: i32 = 150;

/// The distance between two corridors, in mm.
pub const CORRIDOR_SPACING_MM: f64 = 450.0;

/// The opponent's centre closer than this to a point (mm) is in the way, or still near.
pub const NEAR_MM: f64 = 500.0;

/// How long a leg of a route takes beyond driving: turning to face it, speeding up and
/// braking, in ms (measured on the simulator: a 90° turn and a 250 mm leg take 1.7 s).
pub const LEG_MS: f64 = 1000.0;
/// The speed the robot averages along a leg, in mm/s (its top speed is 500).
pub const SPEED_MM_S: f64 = 450.0;
/// Turning to face an element and picking it, in ms.
pub const PICK_MS: f64 = 1300.0;
/// Unloading, in ms.
pub const UNLOAD_MS: f64 = 1000.0;

/// The waypoints of the route from `from` to `to`, in order: straight along a corridor, else
/// up to the lane, across and down; from the start area, first out of it.
pub fn waypoints(from: (f64, f64), to: (f64, f64)) -> Vec<(f64, f64)> {
    if from.1 >= f64::from(BEHIND_LANE_Y) {
        let exit = (f64::from(START_EXIT.0), f64::from(START_EXIT.1));
        let mut legs = vec![exit];
        legs.extend(waypoints(exit, to));
        return legs;
    }
    if (from.0 - to.0).abs() < f64::from(SAME_CORRIDOR_MM) {
        return vec![to];
    }
    let lane = f64::from(LANE_Y);
    vec![(from.0, lane), (to.0, lane), to]
}

/// How long driving the route from `from` to `to` takes, in ms.
pub fn route_ms(from: (f64, f64), to: (f64, f64)) -> f64 {
    let mut at = from;
    let mut total = 0.0;
    for next in waypoints(from, to) {
        total += LEG_MS + (next.0 - at.0).hypot(next.1 - at.1) / SPEED_MM_S * 1000.0;
        at = next;
    }
    total
}

/// Whether, standing at `at` with `seconds` left, the robot can still drive to `pick`, pick
/// there, bring it to the bin and unload, with `margin_ms` in hand.
pub fn trip_fits(at: (f64, f64), pick: (f64, f64), seconds: f64, margin_ms: f64) -> bool {
    let bin = (f64::from(BIN.0), f64::from(BIN.1));
    let need = route_ms(at, pick) + PICK_MS + route_ms(pick, bin) + UNLOAD_MS;
    need + margin_ms <= seconds * 1000.0
}

/// Whether the opponent at (`ox`, `oy`) is within [`NEAR_MM`] of (`px`, `py`).
pub fn close_to(px: f64, py: f64, ox: f64, oy: f64) -> bool {
    (ox - px).hypot(oy - py) < NEAR_MM
}

/// Whether corridor `lx` is the nearest one to `px` on the side away from the opponent's `ox`
/// (or under the robot): where to give way.
pub fn behind_from(px: f64, ox: f64, lx: f64) -> bool {
    let d = lx - px;
    let spacing = CORRIDOR_SPACING_MM;
    if ox > px { d <= 0.0 && d > -spacing } else { d >= 0.0 && d < spacing }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routes_go_along_a_corridor_or_over_the_lane() {
        assert_eq!(waypoints((365.0, 1378.0), (385.0, 170.0)), [(385.0, 170.0)]);
        assert_eq!(
            waypoints((385.0, 170.0), (2625.0, 180.0)),
            [(385.0, 1350.0), (2625.0, 1350.0), (2625.0, 180.0)]
        );
        // Out of the start area first.
        assert_eq!(waypoints((250.0, 1850.0), (365.0, 1378.0)), [(375.0, 1450.0), (365.0, 1378.0)]);
        let ms = route_ms((385.0, 170.0), (2625.0, 180.0));
        assert!((10_000.0..14_000.0).contains(&ms), "{ms}");
    }

    #[test]
    fn giving_way_picks_the_nearest_corridor_away_from_the_opponent() {
        // Between two corridors, the opponent to the right: the one on the left.
        assert!(behind_from(1000.0, 2000.0, 825.0));
        assert!(!behind_from(1000.0, 2000.0, 1275.0));
        // The opponent to the left: the one on the right; the corridor under the robot counts.
        assert!(behind_from(1000.0, 500.0, 1275.0));
        assert!(behind_from(1275.0, 500.0, 1275.0) && !behind_from(1275.0, 500.0, 1725.0));
        assert!(close_to(0.0, 0.0, 300.0, 300.0) && !close_to(0.0, 0.0, 400.0, 400.0));
    }
}
