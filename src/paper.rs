//! The paper's scenarios (METHOD.md section 12) as ready-made `Scenario`s.

use crate::controller::Gains;
use crate::geometry::{Pose, Vec2};
use crate::planner::Target;
use crate::plant::{Disturbance, Unicycle};
use crate::sim::{Push, Scenario};

/// The paper's start (3 m, 2 m, 180 deg), the default of the Unicycle FMU and of `Scenario`.
pub const START: Pose = Pose::new(3.0, 2.0, std::f64::consts::PI);

/// The paper's disturbances d1 = 0.1 m/s, d2 = -0.1 rad/s, without saturation.
pub const PLANT: Unicycle =
    Unicycle { d1: Disturbance::constant(0.1), d2: Disturbance::constant(-0.1), v_max: 0.0, omega_max: 0.0 };

/// "Same start, four goals": the goal headings (deg).
pub const FOUR_GOALS_DEG: [f64; 4] = [0.0, 150.0, 220.0, 315.0];

/// "One goal, four starts": the starts (x m, y m, theta deg).
pub const FOUR_STARTS: [(f64, f64, f64); 4] =
    [(-2.0, -2.0, 0.0), (2.5, -1.5, 90.0), (3.0, 1.0, 180.0), (-3.0, 1.0, -90.0)];

/// The paper's STC gains on the real robot.
pub const ROBOT_STC: Gains = Gains::Stc { k1: 0.57, k2: 0.05 };

/// Start (3, 2, 180 deg) to (0, 0, `theta_goal_deg`), tau = 30 s, d = (0.1, -0.1),
/// target virtual point as in the paper.
pub fn four_goals(theta_goal_deg: f64, gains: Gains) -> Scenario {
    let mut s = Scenario::default();
    s.config.goal = Pose::new(0.0, 0.0, theta_goal_deg.to_radians());
    s.config.set_gains(gains);
    s.config.planner.target = Target::VirtualPoint;
    s
}

/// Start (x, y, theta deg) to (0, 0, 90 deg), tau = 15 s, gains doubled, 1 ms step,
/// target virtual point.
pub fn four_starts((x, y, theta_deg): (f64, f64, f64), gains: Gains) -> Scenario {
    let mut s = four_goals(90.0, gains.scaled(2.0));
    s.start = Pose::new(x, y, theta_deg.to_radians());
    s.config.tau = 15.0;
    s.stop_time = 17.0;
    s.step_size = 1e-3;
    s
}

/// Goal (0, 0, 315 deg), d = (0.2 m/s, -0.2 rad/s), and a sideways push of 0.3 m/s
/// (world y) over [10 s, 11 s); the default target (axle centre).
pub fn real_robot(gains: Gains) -> Scenario {
    let mut s = Scenario::default();
    s.config.goal = Pose::new(0.0, 0.0, 315f64.to_radians());
    s.config.set_gains(gains);
    s.plant = Unicycle { d1: Disturbance::constant(0.2), d2: Disturbance::constant(-0.2), ..PLANT };
    s.pushes.push(Push { start: 10.0, duration: 1.0, velocity: Vec2::new(0.0, 0.3) });
    s
}
