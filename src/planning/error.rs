//! Why planning failed (METHOD.md section 10). Every message names the cause and what
//! to change.

use crate::planning::options::PLAN_SHARE;
use crate::robot::limits::Bound;
use std::fmt;

/// Why no plan could be made.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The controlled point already sits on its goal: there is no path to plan.
    StartOnGoal { distance: f64 },
    /// Candidates exist but none passes Algorithms 1 and 2.
    NoAdmissibleCandidate {
        singular: usize,
        wrong_direction: usize,
        too_long: usize,
        near_cusp: usize,
        length_factor: f64,
    },
    /// With the given limits no candidate can be followed in tau; `bound` is the limit
    /// that sets the best-fitting candidate's minimum_tau.
    TauTooShort { tau: f64, minimum_tau: f64, bound: Bound },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::StartOnGoal { distance } => write!(
                f,
                "the start is already on the goal (the controlled point is {distance:.3e} m from it): \
                 there is no path to plan; move the goal or the start"
            ),
            Error::NoAdmissibleCandidate { singular, wrong_direction, too_long, near_cusp, length_factor } => write!(
                f,
                "no admissible path: of the candidates, {singular} are singular, {wrong_direction} would end \
                 with the wrong heading for their motion direction, {near_cusp} turn too tightly for the robot \
                 and {too_long} are longer than length_factor = {length_factor} times the straight distance; \
                 raise length_factor or allow both directions (direction_mode = 0)"
            ),
            Error::TauTooShort { tau, minimum_tau, bound } => write!(
                f,
                "tau = {tau} s is too short for the robot's limits: every candidate path's planned motion \
                 exceeds {share} % of a limit (the best-fitting one's of {bound}); tau >= {minimum_tau:.3} s keeps \
                 it within {share} % of each, the headroom the tracker needs; or raise {bound}",
                share = PLAN_SHARE * 100.0,
                bound = bound.name()
            ),
        }
    }
}

impl std::error::Error for Error {}
