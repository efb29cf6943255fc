//! What the planner is asked: its options (the FMU's planner parameters) and the
//! request of one planning run.

use crate::numerics::geometry::{u, Direction, Pose, Vec2};
use crate::planning::reference::TimeLaw;
use crate::robot::limits::Limits;
use crate::robot::wheels::Wheels;
use serde::{Deserialize, Serialize};

/// Which motion directions the planner may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DirectionMode {
    /// Algorithm 2 picks, over both passes.
    #[default]
    Auto,
    Forward,
    Backward,
}

/// Which point ends on the goal position.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Target {
    /// The controlled point z (the paper's experiments).
    VirtualPoint,
    /// The wheel-axle centre.
    #[default]
    Axle,
}

/// Which planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlannerKind {
    /// The paper's Algorithm 1: the path of the controlled point, least slope error.
    Paper,
    /// METHOD.md section 11: the path of the axle centre with the heading-exact
    /// reference, least start mismatch, curvature and length.
    #[default]
    HeadingExact,
}

/// The share of each limit a plan may use: the tracker needs headroom above the
/// nominal motion to correct errors and reject disturbances (the paper's d takes 0.1 m/s
/// and 0.1 rad/s), and commands held at a limit stop the integral states.
pub const PLAN_SHARE: f64 = 0.8;

/// Planner options; `Default` gives the paper's values with the heading-exact planner.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Options {
    pub kind: PlannerKind,
    pub direction_mode: DirectionMode,
    pub target: Target,
    pub time_law: TimeLaw,
    /// Step of the cubics' start-angle grid over [0, pi] (rad).
    pub phi_step: f64,
    /// Fraction of the free coordinate's travel left where the slope error is taken.
    pub lookahead: f64,
    /// Longest admissible path over the straight distance.
    pub length_factor: f64,
    /// The robot's limits: the planned motion keeps within PLAN_SHARE of each (the
    /// planner's check), the regulator's commands within them.
    pub limits: Limits,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            kind: PlannerKind::HeadingExact,
            direction_mode: DirectionMode::Auto,
            target: Target::Axle,
            time_law: TimeLaw::Quintic,
            phi_step: 10f64.to_radians(),
            lookahead: 0.1,
            length_factor: 2.0,
            limits: Limits::default(),
        }
    }
}

/// Who runs along the plan: the controlled point of PIC and STC, or the reference
/// robot of the tracker baseline (METHOD.md 13), whose axle centre follows the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Follower {
    VirtualPoint,
    ReferenceRobot,
}

/// One planning run: from `start` at time `t0` (s) to `goal`, arriving `tau` seconds
/// after `t0` (0: as early as the limits allow, with the shaped time law), for a
/// controlled point at `l` (m) from the axle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Request {
    pub start: Pose,
    pub goal: Pose,
    pub l: f64,
    pub tau: f64,
    pub t0: f64,
    pub options: Options,
    pub follower: Follower,
    /// The wheels of the wheel-speed limit.
    pub wheels: Wheels,
}

/// The controlled point's goal z_f for direction s (METHOD.md section 9).
pub fn point_goal(goal: &Pose, l: f64, direction: Direction, target: Target) -> Vec2 {
    match target {
        Target::VirtualPoint => goal.position(),
        Target::Axle => goal.position() + u(goal.theta) * (direction.sign() * l),
    }
}
