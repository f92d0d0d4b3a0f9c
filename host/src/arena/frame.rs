//! Each strategy's own frame: every robot sees the table as if it played blue. For yellow the
//! host mirrors positions, headings and element names about x = 1500 on the way in (perception)
//! and on the way out (actuator arguments), so one strategy plays both sides and a match
//! between mirrored sides is mirrored.

use nalgebra::{Isometry2, Point2};
use profeta_sim::field::mirror_element;
use profeta_sim::{ElementId, Team, mirror_heading, mirror_point};

/// The view of one team's robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OwnFrame {
    team: Team,
}

impl OwnFrame {
    /// The frame of `team`'s strategy.
    pub fn of(team: Team) -> OwnFrame {
        OwnFrame { team }
    }

    /// The team whose frame this is.
    pub fn team(self) -> Team {
        self.team
    }

    fn mirrored(self) -> bool {
        self.team == Team::Yellow
    }

    /// A field point as the strategy sees it, or a point the strategy names as a field point:
    /// the mirror is its own inverse.
    pub fn point(self, p: Point2<f64>) -> Point2<f64> {
        if self.mirrored() { mirror_point(&p) } else { p }
    }

    /// A heading in radians, either way.
    pub fn heading(self, theta: f64) -> f64 {
        if self.mirrored() { mirror_heading(theta) } else { theta }
    }

    /// A pose as the strategy sees it: position and heading in degrees.
    pub fn pose(self, pose: &Isometry2<f64>) -> (Point2<f64>, f64) {
        let at = self.point(Point2::from(pose.translation.vector));
        (at, self.heading(pose.rotation.angle()).to_degrees())
    }

    /// An element's name as the strategy sees it (`c0` is the ear nearest its own corner).
    pub fn element(self, id: ElementId) -> ElementId {
        if self.mirrored() { mirror_element(id) } else { id }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yellow_sees_its_start_pose_as_blue_does() {
        let blue = OwnFrame::of(Team::Blue).pose(&profeta_sim::field::start_pose(Team::Blue));
        let yellow = OwnFrame::of(Team::Yellow).pose(&profeta_sim::field::start_pose(Team::Yellow));
        assert_eq!(blue.0, yellow.0);
        assert!((blue.1 - yellow.1).abs() < 1e-9, "{} vs {}", blue.1, yellow.1);
        assert!((blue.1 + 90.0).abs() < 1e-9);
    }

    #[test]
    fn mirrored_names_and_points_go_back_and_forth() {
        let yellow = OwnFrame::of(Team::Yellow);
        let p = Point2::new(600.0, 128.0);
        assert_eq!(yellow.point(yellow.point(p)), p);
        assert_eq!(yellow.point(p), Point2::new(2400.0, 128.0));
        let c3 = ElementId(3);
        assert_ne!(yellow.element(c3), c3);
        assert_eq!(yellow.element(yellow.element(c3)), c3);
        assert_eq!(OwnFrame::of(Team::Blue).element(c3), c3);
    }
}
