//! The candidates as the planner assessed them, and the heading-exact cost that
//! ranks them (METHOD.md 11.2).

use crate::numerics::geometry::Direction;
use crate::numerics::math;
use crate::planning::path::{Bends, Curve, Family, Singularity};
use crate::robot::limits::Bound;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What the planner made of a computable candidate, in the order it decides: direction,
/// length, cusp, obstacles, limits. (Variants are serialized by index in the FMU state:
/// new ones go last.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    /// Algorithm 2 gives another direction than the pass's (or the forced one).
    WrongDirection,
    /// Longer than length_factor times the straight distance.
    TooLong,
    /// l times its peak curvature exceeds NEAR_CUSP: the heading flip it asks for is
    /// more than the robot can follow (METHOD.md 11.2).
    NearCusp,
    /// Its nominal motion exceeds PLAN_SHARE of a limit (`bound` the one that needs the
    /// longest tau); it fits from this tau on.
    OverLimits {
        minimum_tau: f64,
        bound: Bound,
    },
    Admissible,
    /// Its path brings the robot's circle within the margin of obstacle `obstacle` (an
    /// index into the obstacles planned among; `obstacles::Surroundings::collision`).
    Collides {
        obstacle: usize,
    },
}

/// Which candidate: its family, the cubic's start angle in its frame, the motion
/// direction, and the frame's turn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    pub family: Family,
    /// The cubic's start angle in its frame (rad); `None` for parabolas.
    pub phi: Option<f64>,
    /// The motion direction s (the pass, for the paper's planner).
    pub pass: Direction,
    /// The frame's turn alpha (rad); 0 is the paper's frame.
    pub frame: f64,
}

/// A candidate that could be computed, with what the planner measured of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assessed {
    pub spec: Spec,
    pub curve: Curve,
    pub length: f64,
    /// Algorithm 1's slope error E (rad).
    pub slope_error: f64,
    /// Angle between the robot's direction of travel s u(theta0) and the path's at the
    /// start (rad); measured by the heading-exact planner only.
    pub mismatch: Option<f64>,
    /// How the path bends; measured by the heading-exact planner only.
    pub bends: Option<Bends>,
    /// What the selection minimises: E for the paper's planner, the heading-exact cost
    /// otherwise.
    pub cost: f64,
    pub verdict: Verdict,
}

impl Assessed {
    /// The start tangent angle in world axes: the cubic's phi, or for a parabola the
    /// angle of its start tangent line, in [0, pi) (rad).
    pub fn start_angle(&self) -> f64 {
        self.spec.phi.map_or_else(|| self.curve.start_angle(), |phi| (phi + self.spec.frame).rem_euclid(PI))
    }
}

/// One candidate as the planner saw it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Candidate {
    /// Its computation is singular: never evaluated.
    Singular {
        spec: Spec,
        why: Singularity,
    },
    Assessed(Assessed),
}

impl Candidate {
    pub fn spec(&self) -> &Spec {
        match self {
            Candidate::Singular { spec, .. } | Candidate::Assessed(Assessed { spec, .. }) => spec,
        }
    }
    pub fn assessed(&self) -> Option<&Assessed> {
        match self {
            Candidate::Assessed(a) => Some(a),
            Candidate::Singular { .. } => None,
        }
    }
}

/// Weights of the heading-exact cost, angles in rad:
/// MISMATCH_WEIGHT mismatch (the start transient)
/// + RESIDUAL_WEIGHT `residual_heading` (what the mismatch leaves at the goal)
/// + CURVATURE_WEIGHT l max|kappa|
/// + LATE_TURN_WEIGHT late turn (a bend in the last quarter rotates the velocity
///   disturbances in the tracker's frame when little path is left to recover: the
///   worst runs of the accuracy suite were such, STC under d1)
/// + LENGTH_WEIGHT (L / D - 1).
///
/// Chosen on the accuracy suite's 2000 pairs (`cargo xtask accuracy`) and checked on the
/// 2000 after them.
pub const MISMATCH_WEIGHT: f64 = 0.3;
pub const RESIDUAL_WEIGHT: f64 = 50.0;
pub const CURVATURE_WEIGHT: f64 = 0.2;
pub const LATE_TURN_WEIGHT: f64 = 0.3;
pub const LENGTH_WEIGHT: f64 = 0.2;

/// The heading offset left at the goal from a start mismatch d0 (rad) over a path of
/// length L: the exact solution attracts with tan(d/2) decaying like exp(-s / l) per
/// metre s of axle path (METHOD.md 11.2), so d_end = 2 atan(tan(d0 / 2) exp(-L / l)).
pub fn residual_heading(mismatch: f64, length: f64, l: f64) -> f64 {
    2.0 * math::atan(math::tan(mismatch / 2.0) * math::exp(-length / l))
}

/// The heading-exact cost of a path of `length` over a straight `distance` with start
/// `mismatch` (rad) and `bends`, for a controlled point at `l`.
pub fn heading_exact_cost(mismatch: f64, length: f64, distance: f64, l: f64, bends: &Bends) -> f64 {
    MISMATCH_WEIGHT * mismatch
        + RESIDUAL_WEIGHT * residual_heading(mismatch, length, l)
        + CURVATURE_WEIGHT * (l * bends.peak_curvature)
        + LATE_TURN_WEIGHT * bends.late_turn
        + LENGTH_WEIGHT * (length / distance - 1.0)
}
