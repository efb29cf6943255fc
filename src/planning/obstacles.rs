//! The robot's circle (radius `robot_radius` about the axle centre) against round
//! obstacles: the clearance of a position, and the check of a candidate path that the
//! planner drops colliding candidates with (docs/future_work.md, Obstacles).

use crate::numerics::geometry::{Pose, Vec2};
use crate::numerics::math;
use crate::planning::course::{Course, Obstacle};
use crate::planning::path::Curve;

/// The clearance (m) a planned axle path keeps from every obstacle beyond the robot's
/// circle, at the least (`margin`): the closed loop deviates from its plan. Measured
/// (the paper's gains, d = (0.1, -0.1), 300 random start/goal pairs each, 1 to 5 m, no
/// obstacle): the axle's largest distance from where the plan puts it at the same time
/// is 4.1 cm for PIC (the start transient while xi learns d) with a start mismatch
/// under 10 deg, 5.4 cm at 50 to 60 deg and 8.9 cm at 90 to 100 deg; STC's about half.
pub const MARGIN: f64 = 0.1;

/// The margin of a heading-exact path that starts with `mismatch` (rad) for a controlled
/// point at `l` (m): MARGIN, and for the start transient's swing, which grows from 4 to
/// 9 cm as the mismatch grows to 90 deg (`MARGIN`'s measurements), l (1 - cos mismatch) / 2
/// more; so about 6 cm over the measured deviation at every mismatch.
pub fn margin(mismatch: f64, l: f64) -> f64 {
    MARGIN + 0.5 * l * (1.0 - math::sin_cos(mismatch).1)
}

/// The least step (m of path) of the path check: where the path passes within a few mm
/// of its required clearance the check samples it every RESOLUTION, so the clearance it
/// guarantees is the required one less RESOLUTION / 2.
pub const RESOLUTION: f64 = 2e-3;

/// The most samples the check takes of one path; a path that needs more (its bound on
/// |P'| is not finite) counts as colliding.
const MAX_SAMPLES: usize = 1 << 16;

/// The clearance of a single obstacle: the distance between its circle and the robot's
/// of `robot_radius` at `position` (m), negative where they overlap. (The root of the
/// squared distance: correctly rounded everywhere, and several times cheaper than
/// `hypot`, which the path check would spend most of its time in; the distances here
/// are far from overflowing.)
fn gap(position: Vec2, obstacle: &Obstacle, robot_radius: f64) -> f64 {
    (position - obstacle.centre).norm_squared().sqrt() - obstacle.radius - robot_radius
}

/// The nearest obstacle to the robot's circle at `position`: its index and clearance.
pub fn nearest(position: Vec2, obstacles: &[Obstacle], robot_radius: f64) -> Option<(usize, f64)> {
    obstacles.iter().map(|o| gap(position, o, robot_radius)).enumerate().min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The obstacle (index) that the robot's circle at `pose` overlaps, if any.
pub fn over(pose: &Pose, obstacles: &[Obstacle], robot_radius: f64) -> Option<usize> {
    nearest(pose.position(), obstacles, robot_radius).filter(|n| n.1 <= 0.0).map(|n| n.0)
}

/// The distance (m) from the robot's circle at `position` (its axle centre) to the
/// nearest obstacle: negative where they overlap, +inf with no obstacle.
pub fn clearance(position: Vec2, obstacles: &[Obstacle], robot_radius: f64) -> f64 {
    nearest(position, obstacles, robot_radius).map_or(f64::INFINITY, |(_, c)| c)
}

/// The clearance of the robot's circle swept along the straight segment from `a` to `b`
/// (m): the least over the obstacles of the distance from the segment to the centre,
/// less the radii; +inf with no obstacle.
pub fn segment_clearance(a: Vec2, b: Vec2, obstacles: &[Obstacle], robot_radius: f64) -> f64 {
    let along = b - a;
    let length2 = along.norm_squared();
    let closest = |c: Vec2| match length2 > 0.0 {
        true => a + along * ((c - a).dot(along) / length2).clamp(0.0, 1.0),
        false => a,
    };
    obstacles.iter().map(|o| gap(closest(o.centre), o, robot_radius)).fold(f64::INFINITY, f64::min)
}

/// The obstacles a plan keeps clear of, and the robot's radius (m); values taken as they
/// are (`detour::plan_among` checks them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surroundings<'a> {
    pub obstacles: &'a [Obstacle],
    pub robot_radius: f64,
}

impl Surroundings<'_> {
    /// No obstacle: every path is free.
    pub const NONE: Surroundings<'static> = Surroundings { obstacles: &[], robot_radius: 0.0 };

    /// The obstacles of `course` and its robot's radius.
    pub fn of(course: &Course) -> Surroundings<'_> {
        Surroundings { obstacles: &course.obstacles, robot_radius: course.robot_radius }
    }

    /// The first obstacle (index) that the path `origin + curve(sigma)` brings within its
    /// required clearance, for a robot whose axle centre is within `inflation` (m) of
    /// the curve (0 for an axle path, l for the paper's controlled point); `None` when
    /// the path is free.
    ///
    /// Required of obstacle i: `margin`, or less where the path's start or end is closer
    /// to it than that (a robot that starts or stops beside an obstacle; the tracking
    /// error is small there), never below 0. The check steps along sigma by the slack
    /// over the required clearances (at least RESOLUTION of path) divided by the exact
    /// bound on |P'| (`Curve::peak_speed`): no point between two samples can be nearer
    /// to an obstacle than the slack allows, however thin the obstacle.
    pub fn collision(&self, curve: &Curve, origin: Vec2, inflation: f64, margin: f64) -> Option<usize> {
        if self.obstacles.is_empty() {
            return None;
        }
        let radius = self.robot_radius + inflation;
        let at = |sigma: f64| origin + curve.point(sigma);
        let (start, end) = (at(0.0), at(1.0));
        let required: Vec<f64> =
            self.obstacles.iter().map(|o| gap(start, o, radius).min(gap(end, o, radius)).clamp(0.0, margin)).collect();
        // the least slack over the required clearances at sigma, and its obstacle
        let slack = |sigma: f64| {
            let p = at(sigma);
            self.obstacles
                .iter()
                .zip(&required)
                .map(|(o, r)| gap(p, o, radius) - r)
                .enumerate()
                .fold((0, f64::INFINITY), |best, next| if next.1 < best.1 { next } else { best })
        };
        let speed = curve.peak_speed();
        let mut sigma = 0.0;
        for _ in 0..MAX_SAMPLES {
            let (nearest, slack) = slack(sigma);
            // a slack that is not a number (a path that is not finite) collides
            if slack.is_nan() || slack < 0.0 {
                return Some(nearest);
            }
            if sigma >= 1.0 {
                return None;
            }
            sigma = (sigma + slack.max(RESOLUTION) / speed).min(1.0);
        }
        Some(slack(sigma).0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::path::Family;

    #[test]
    fn clearance_is_the_gap_between_circles() {
        let obstacles = [
            Obstacle { centre: Vec2::new(2.0, 0.0), radius: 0.5 },
            Obstacle { centre: Vec2::new(0.0, -1.0), radius: 0.2 },
        ];
        assert_eq!(clearance(Vec2::ZERO, &[], 0.3), f64::INFINITY);
        assert!((clearance(Vec2::ZERO, &obstacles, 0.3) - 0.5).abs() < 1e-15);
        assert_eq!(nearest(Vec2::ZERO, &obstacles, 0.3).map(|n| n.0), Some(1));
        assert!(clearance(Vec2::new(1.5, 0.0), &obstacles, 0.3) < 0.0);
        let (a, b) = (Vec2::new(2.0, 2.0), Vec2::new(2.0, -2.0));
        assert!((segment_clearance(a, b, &obstacles, 0.3) + 0.8).abs() < 1e-15, "through the first");
        assert!((segment_clearance(a, a, &obstacles, 0.3) - 1.2).abs() < 1e-15, "a point");
        assert!((segment_clearance(a, Vec2::new(2.0, 1.0), &obstacles, 0.3) - 0.2).abs() < 1e-15, "beside");
    }

    #[test]
    fn peak_speed_bounds_the_speed() {
        for (family, phi) in [(Family::Qy, 0.0), (Family::Cy, 1.2), (Family::Cx, 0.4), (Family::Cy, 2.9)] {
            let curve = Curve::new(family, Vec2::new(3.0, 2.0), 0.7, phi, 0.2).unwrap();
            let sampled = (0..=10_000).map(|k| curve.derivative(k as f64 / 1e4).norm()).fold(0.0, f64::max);
            let bound = curve.peak_speed();
            assert!(
                bound >= sampled * (1.0 - 1e-12) && bound <= sampled * (1.0 + 1e-6),
                "{family:?}: {bound} vs {sampled}"
            );
        }
    }

    #[test]
    fn a_thin_obstacle_across_a_straight_path_is_found() {
        // the straight line from (-3, 0) to the goal at (0, 0), an obstacle of 1 mm on it
        let curve = Curve::new(Family::Qy, Vec2::new(-3.0, 0.0), 0.0, 0.0, 0.0).unwrap();
        let thin = [Obstacle { centre: Vec2::new(-1.234, 0.0), radius: 1e-3 }];
        let among = Surroundings { obstacles: &thin, robot_radius: 0.0 };
        assert_eq!(among.collision(&curve, Vec2::ZERO, 0.0, MARGIN), Some(0));
        // beside it by more than the margin: free; by less: not
        let beside = |y: f64| [Obstacle { centre: Vec2::new(-1.234, y), radius: 1e-3 }];
        let free = beside(MARGIN + 2e-3);
        assert_eq!(Surroundings { obstacles: &free, ..among }.collision(&curve, Vec2::ZERO, 0.0, MARGIN), None);
        let close = beside(MARGIN - 1e-3);
        assert_eq!(Surroundings { obstacles: &close, ..among }.collision(&curve, Vec2::ZERO, 0.0, MARGIN), Some(0));
        assert_eq!(Surroundings::NONE.collision(&curve, Vec2::ZERO, 0.0, MARGIN), None);
    }
}
