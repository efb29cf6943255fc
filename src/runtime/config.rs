//! What the regulator is configured with (`Config`) and when it replans (`Replanning`).

use crate::control::controller::{ControllerKind, GainSet, Gains};
use crate::control::estimator::EstimatorSpec;
use crate::control::identification::Identification;
use crate::numerics::geometry::Pose;
use crate::planning::course::Course;
use crate::planning::options::{Follower, Options, Request};
use crate::robot::wheels::Wheels;
use serde::{Deserialize, Serialize};

/// Everything PoseRegulator is configured with; `Default` gives the paper's values and
/// the goal (0, 0, 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub controller: ControllerKind,
    /// Every controller's gains; the chosen one uses its own.
    pub gains: GainSet,
    /// l: distance of the controlled point from the axle (m).
    pub l: f64,
    /// tau: arrival time, counted from the start time (s); 0: as early as the limits
    /// allow (the shaped time law; the plan says when, `Regulator::arrival`).
    pub tau: f64,
    pub goal: Pose,
    pub planner: Options,
    /// The wheels the commands are also given for (as wheel speeds), and of the
    /// wheel-speed limit.
    pub wheels: Wheels,
    pub replan: Replanning,
    /// What the pose inputs are (noise, samples held, latency): the estimate the
    /// regulator tracks with (`control::estimator`); all 0, the inputs as they are.
    pub estimator: EstimatorSpec,
    /// Whether the regulator identifies the vehicle's turning point and omega gain and
    /// uses them once significant (`Regulator`'s doc); an ideal unicycle's run is the
    /// same either way.
    pub identify: Identification,
    /// Waypoints and obstacles on the way (`planning::course`); none by default.
    pub course: Course,
}

/// When the regulator replans from the measured pose (`Regulator::replan_if_due`);
/// `Default`: never.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Replanning {
    /// Time from one plan to the next (s); 0: never on time.
    pub period: f64,
    /// A tracking error |z - z_d| beyond this replans (m); 0: never on error.
    pub error: f64,
}

impl Replanning {
    pub(crate) fn is_off(&self) -> bool {
        self.period == 0.0 && self.error == 0.0
    }
}

/// No replan in the last FINAL_WINDOW tau before the arrival, nor with the axle within
/// FINAL_DISTANCE l of the goal: the end of the path must be tracked, not chased (a
/// fresh path has little time to settle the heading on), and a path planned that close
/// to the goal is near-singular (its candidates bend like 1 / distance).
pub const FINAL_WINDOW: f64 = 0.2;
pub const FINAL_DISTANCE: f64 = 5.0;
/// The least time (s) between an error-triggered replan and the attempt before it: a
/// failed attempt is not retried at every step while the error stays large.
pub const ERROR_SPACING: f64 = 0.5;

impl Default for Config {
    fn default() -> Self {
        Config {
            controller: ControllerKind::Pic,
            gains: GainSet::PAPER,
            l: 0.1,
            tau: 30.0,
            goal: Pose::default(),
            planner: Options::default(),
            wheels: Wheels::PIONEER_3DX,
            replan: Replanning::default(),
            estimator: EstimatorSpec::default(),
            identify: Identification::On,
            course: Course::default(),
        }
    }
}

impl Config {
    /// The chosen controller's gains.
    pub fn tracker_gains(&self) -> Gains {
        self.gains.select(self.controller)
    }

    /// Chooses the controller of `gains` and sets them.
    pub fn set_gains(&mut self, gains: Gains) {
        self.controller = gains.kind();
        self.gains = self.gains.with(gains);
    }

    /// The planning run from `start` at `t0` (s) to the goal.
    pub fn request(&self, start: Pose, t0: f64) -> Request {
        let follower = match self.controller.steers_virtual_point() {
            true => Follower::VirtualPoint,
            false => Follower::ReferenceRobot,
        };
        let wheels = self.wheels;
        Request { start, goal: self.goal, l: self.l, tau: self.tau, t0, options: self.planner, follower, wheels }
    }
}
