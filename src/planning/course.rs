//! What the run must pass and avoid on its way to the goal (the paper's future work:
//! waypoints with times, obstacles; docs/future_work.md): the poses to reach at their
//! times before the goal, and the round obstacles the robot's circle must not touch.

use crate::numerics::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};

/// A pose to reach at an absolute time `t` (s), at rest, before the goal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    pub pose: Pose,
    pub t: f64,
}

/// A round obstacle: centre (m) and radius (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    pub centre: Vec2,
    pub radius: f64,
}

/// The waypoints in time order, the obstacles, and the radius of the circle about the
/// axle centre that must keep clear of them; `Default`: none, a point robot.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Course {
    pub waypoints: Vec<Waypoint>,
    pub obstacles: Vec<Obstacle>,
    pub robot_radius: f64,
}
