//! Why planning failed (METHOD.md section 10). Every message names the cause and what
//! to change.

use crate::planning::course::Obstacle;
use crate::planning::obstacles::MARGIN;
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
    /// A waypoint (numbered from 1) whose time or pose cannot start a leg.
    Waypoint { index: usize, t: f64, fault: Fault },
    /// Leg `leg` (from 1) of a route of `legs` found no plan: it runs from the start or
    /// waypoint `leg - 1` to waypoint `leg` or, the last, to the goal.
    Leg { leg: usize, legs: usize, error: Box<Error> },
    /// A new goal's arrival (s) leaves less than `least` seconds after `from`, the time
    /// its leg starts (the goal change, or the last waypoint).
    ArrivalTooSoon { arrival: f64, from: f64, least: f64 },
    /// A goal change at `t` (s) found no plan (`Regulator::retarget`).
    GoalChange { t: f64, error: Box<Error> },
    /// Every candidate that passes the other checks collides with an obstacle; `index`
    /// (into the obstacles, from 0) is the one the otherwise best candidate meets.
    Blocked { index: usize, obstacle: Obstacle },
    /// The robot's circle at the start pose overlaps obstacle `index`.
    OverStart { index: usize, obstacle: Obstacle },
    /// The robot's circle at the run's start is within `least` (m) of obstacle `index`,
    /// at `clearance` (m): the start transient would swing it into the obstacle
    /// (`detour::START_GAP`).
    NearStart { index: usize, obstacle: Obstacle, clearance: f64, least: f64 },
    /// The robot's circle at the goal pose overlaps obstacle `index`.
    OverGoal { index: usize, obstacle: Obstacle },
    /// Neither a direct path nor any via-pose tried is free; `index` blocks the best
    /// direct candidate.
    NoFreePath { index: usize, obstacle: Obstacle },
    /// Only free routes the controllers end off the goal were found around obstacle
    /// `index` (which blocks the best direct candidate): each with a leg from a via-pose
    /// that pivots within `pivot` (m) of the axle (`detour`'s SHARP).
    UnsteadyRoute { index: usize, obstacle: Obstacle, pivot: f64 },
    /// An obstacle whose centre or radius is not finite, or whose radius is not > 0.
    InvalidObstacle { index: usize, obstacle: Obstacle },
    /// A robot radius that is not finite or is negative (m).
    InvalidRobotRadius { radius: f64 },
}

/// What is wrong with a waypoint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// Its pose or time is not a finite number.
    NotFinite,
    /// Not after the previous waypoint's time (s).
    NotIncreasing { previous: f64 },
    /// Not after the start time t0 (s).
    NotAfterStart { t0: f64 },
    /// Not before the arrival t0 + tau (s).
    NotBeforeArrival { arrival: f64 },
}

/// "the start" or "waypoint k", "waypoint k" or "the goal": the ends of leg `leg` of `legs`.
fn ends(leg: usize, legs: usize) -> (String, String) {
    let from = if leg == 1 { "the start".to_string() } else { format!("waypoint {}", leg - 1) };
    let to = if leg == legs { "the goal".to_string() } else { format!("waypoint {leg}") };
    (from, to)
}

/// Obstacle `index` as the messages name it: counted from 1, as in the `obstacles` list,
/// with its centre and radius (m).
struct Named<'a>(usize, &'a Obstacle);

impl fmt::Display for Named<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Named(index, Obstacle { centre, radius }) = *self;
        write!(f, "obstacle {} ({}, {}, {radius})", index + 1, centre.x, centre.y)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::Waypoint { index, t, fault } => {
                write!(f, "waypoint {index} (t = {t} s): ")?;
                match fault {
                    Fault::NotFinite => write!(f, "its pose and time must be finite numbers"),
                    Fault::NotIncreasing { previous } => {
                        write!(f, "times must increase (waypoint {} is at {previous} s)", index - 1)
                    }
                    Fault::NotAfterStart { t0 } => write!(f, "its time must be after the start time {t0} s"),
                    Fault::NotBeforeArrival { arrival } => {
                        write!(f, "its time must be before the arrival t0 + tau = {arrival} s; raise tau")
                    }
                }
            }
            Error::Leg { leg, legs, ref error } => {
                let (from, to) = ends(leg, legs);
                write!(f, "leg {leg}, from {from} to {to}: {error}")
            }
            Error::ArrivalTooSoon { arrival, from, least } => write!(
                f,
                "the arrival t0 + tau = {arrival} s leaves {:.3} s after {from} s, where the path to the new goal \
                 starts (the change, or the last waypoint): a new path needs at least {least:.3} s (FINAL_WINDOW tau) \
                 to be tracked to its end; give a later arrival",
                arrival - from
            ),
            Error::GoalChange { t, ref error } => write!(f, "the goal change at t = {t} s: {error}"),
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
            Error::Blocked { index, ref obstacle } => write!(
                f,
                "{} blocks every candidate path: each one that fits otherwise brings the robot's circle \
                 within the margin of it ({MARGIN} m, more after a start mismatch)",
                Named(index, obstacle)
            ),
            Error::OverStart { index, ref obstacle } => write!(
                f,
                "{} is over the start: the robot's circle there overlaps it; move the obstacle or the start",
                Named(index, obstacle)
            ),
            Error::NearStart { index, ref obstacle, clearance, least } => write!(
                f,
                "{} is {:.0} mm from the robot's circle at the start, under the {:.0} mm the start's transient \
                 needs; move the obstacle or the start",
                Named(index, obstacle),
                clearance * 1e3,
                least * 1e3
            ),
            Error::OverGoal { index, ref obstacle } => write!(
                f,
                "{} is over the goal: the robot's circle there overlaps it; move the obstacle or the goal",
                Named(index, obstacle)
            ),
            Error::NoFreePath { index, ref obstacle } => write!(
                f,
                "no free path: {} blocks every candidate and every via-pose tried (the robot's circle must keep \
                 at least {MARGIN} m from each obstacle); move it, or the start or the goal",
                Named(index, obstacle)
            ),
            Error::UnsteadyRoute { index, ref obstacle, pivot } => write!(
                f,
                "no steady route: {} blocks every candidate, and every free route found around it has a leg \
                 from a via-pose that pivots within {:.0} mm of the axle, which the trackers follow badly; move \
                 it, or the start or the goal",
                Named(index, obstacle),
                pivot * 1e3
            ),
            Error::InvalidObstacle { index, ref obstacle } => write!(
                f,
                "{} is not a circle: its centre and radius must be finite and its radius > 0 m",
                Named(index, obstacle)
            ),
            Error::InvalidRobotRadius { radius } => {
                write!(f, "robot_radius = {radius} m is not a radius: it must be finite and >= 0")
            }
        }
    }
}

impl std::error::Error for Error {}
