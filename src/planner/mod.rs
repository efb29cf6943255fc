//! The offline planner: candidate generation (METHOD.md section 6), Algorithm 2 (motion
//! direction, section 7), Algorithm 1 (selection, section 8), the regulated point
//! (section 9) and the planning failures (section 10).

pub mod path;

use crate::error::Error;
use crate::geometry::{line_angle, u, Direction, Pose, Vec2};
use crate::parameters::Parameter;
use crate::parameters::{validate, MEASURED_POSE};
use crate::reference::{Reference, TimeLaw};
use crate::regulator::Config;
use crate::virtual_point::VirtualPoint;
use path::{Curve, Family, Singularity};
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

/// Planner options; `Default` gives the paper's values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Options {
    pub direction_mode: DirectionMode,
    pub target: Target,
    pub time_law: TimeLaw,
    /// Step of the cubics' start-angle grid over [0, pi] (rad).
    pub phi_step: f64,
    /// Fraction of the free coordinate's travel left where the slope error is taken.
    pub lookahead: f64,
    /// Longest admissible path over the straight distance.
    pub length_factor: f64,
    /// Robot limits the plan must respect (m/s, rad/s); 0: no limit.
    pub v_max: f64,
    pub omega_max: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            direction_mode: DirectionMode::Auto,
            target: Target::Axle,
            time_law: TimeLaw::Quintic,
            phi_step: 10f64.to_radians(),
            lookahead: 0.1,
            length_factor: 2.0,
            v_max: 0.0,
            omega_max: 0.0,
        }
    }
}

/// A limit where 0 means none.
pub fn limit(value: f64) -> Option<f64> {
    (value > 0.0).then_some(value)
}

/// What Algorithms 1 and 2 made of a computable candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// Algorithm 2 gives the other direction than this pass's.
    WrongDirection,
    /// Longer than length_factor times the straight distance.
    TooLong,
    Admissible,
}

/// Which candidate: its family, the cubic's start angle and the pass it was planned in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    pub family: Family,
    /// The cubic's start angle (rad); `None` for parabolas.
    pub phi: Option<f64>,
    /// The pass (motion direction s).
    pub pass: Direction,
}

/// A candidate that could be computed, with what the planner measured of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assessed {
    pub spec: Spec,
    pub curve: Curve,
    pub length: f64,
    /// Algorithm 1's cost E (rad).
    pub slope_error: f64,
    pub verdict: Verdict,
}

impl Assessed {
    /// The start tangent angle: the cubic's phi, or for a parabola the angle of its start
    /// tangent line, in [0, pi] (rad).
    pub fn start_angle(&self) -> f64 {
        self.spec.phi.unwrap_or_else(|| self.curve.start_angle())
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

/// The planner's result: every candidate, and the chosen one run in time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub candidates: Vec<Candidate>,
    /// Index of the chosen candidate in `candidates`.
    pub selected: usize,
    pub chosen: Assessed,
    pub reference: Reference,
}

/// Start distance under which the controlled point counts as on its goal (m).
const ON_GOAL: f64 = 1e-6;
/// Slope errors closer than this tie (rad).
const TIE: f64 = 1e-9;
/// RK4 steps of the nominal run that checks the limits.
const NOMINAL_STEPS: usize = 1000;

/// The cubics' start-angle grid: 0, delta, 2 delta, ... up to pi.
fn phi_grid(step: f64) -> impl Iterator<Item = f64> {
    let count = (std::f64::consts::PI / step + 1e-9).floor() as usize;
    (0..=count).map(move |k| k as f64 * step)
}

/// Algorithm 2: the direction that ends with the heading on theta_f (METHOD.md 7).
fn direction_at_goal(curve: &Curve, theta_f: f64) -> Direction {
    if curve.derivative(1.0).dot(u(theta_f)) > 0.0 {
        Direction::Forward
    } else {
        Direction::Backward
    }
}

/// Evaluates one candidate of a pass.
fn assess(spec: Spec, start: Vec2, theta_f: f64, options: &Options) -> Candidate {
    let curve = match Curve::new(spec.family, start, theta_f, spec.phi.unwrap_or(0.0)) {
        Ok(curve) => curve,
        Err(why) => return Candidate::Singular { spec, why },
    };
    let length = curve.length();
    let verdict = if direction_at_goal(&curve, theta_f) != spec.pass {
        Verdict::WrongDirection
    } else if length > options.length_factor * start.norm() {
        Verdict::TooLong
    } else {
        Verdict::Admissible
    };
    let slope_error = line_angle(curve.derivative(1.0 - options.lookahead), u(theta_f));
    Candidate::Assessed(Assessed { spec, curve, length, slope_error, verdict })
}

/// The controlled point's goal z_f for direction s (METHOD.md section 9).
pub fn point_goal(goal: &Pose, l: f64, direction: Direction, target: Target) -> Vec2 {
    match target {
        Target::VirtualPoint => goal.position(),
        Target::Axle => goal.position() + u(goal.theta) * (direction.sign() * l),
    }
}

/// Plans from `start` at time `t0` to `config.goal` for a controlled point at distance
/// `config.l`, arriving `config.tau` seconds after `t0`.
pub fn plan(start: Pose, config: &Config, t0: f64) -> Result<Plan, Error> {
    validate(MEASURED_POSE, &start)?;
    config.validate()?;
    Parameter::StartTime.check(t0)?;
    let (goal, l, options) = (config.goal, config.l, &config.planner);

    let passes: &[Direction] = match options.direction_mode {
        DirectionMode::Auto => &[Direction::Forward, Direction::Backward],
        DirectionMode::Forward => &[Direction::Forward],
        DirectionMode::Backward => &[Direction::Backward],
    };
    let mut candidates = Vec::with_capacity(80);
    let mut closest = f64::INFINITY;
    for &pass in passes {
        let vp = VirtualPoint { l, direction: pass };
        let rel = vp.point(&start) - point_goal(&goal, l, pass, options.target);
        closest = closest.min(rel.norm());
        if rel.norm() < ON_GOAL {
            continue;
        }
        let mut add = |family, phi| candidates.push(assess(Spec { family, phi, pass }, rel, goal.theta, options));
        add(Family::Qy, None);
        add(Family::Qx, None);
        for phi in phi_grid(options.phi_step) {
            add(Family::Cy, Some(phi));
            add(Family::Cx, Some(phi));
        }
    }
    if candidates.is_empty() {
        return Err(Error::StartOnGoal { distance: closest });
    }

    let (selected, chosen) = select(&candidates).ok_or_else(|| no_candidate(&candidates, &start, config))?;
    let direction = chosen.spec.pass;
    let reference = Reference {
        curve: chosen.curve,
        goal: point_goal(&goal, l, direction, options.target),
        t0,
        tau: config.tau,
        law: options.time_law,
    };
    check_limits(&reference, &VirtualPoint { l, direction }, start.theta, options)?;
    Ok(Plan { candidates, selected, chosen, reference })
}

/// Algorithm 1: least slope error, ties to the shorter path.
fn select(candidates: &[Candidate]) -> Option<(usize, Assessed)> {
    let mut best: Option<(usize, Assessed)> = None;
    for (i, c) in candidates.iter().enumerate() {
        let Candidate::Assessed(a) = c else { continue };
        if a.verdict != Verdict::Admissible {
            continue;
        }
        let better = match &best {
            None => true,
            Some((_, b)) => {
                a.slope_error < b.slope_error - TIE || (a.slope_error <= b.slope_error + TIE && a.length < b.length)
            }
        };
        if better {
            best = Some((i, *a));
        }
    }
    best
}

/// The error when nothing is admissible: a lateral start is the method's known limit.
fn no_candidate(candidates: &[Candidate], start: &Pose, config: &Config) -> Error {
    let goal = config.goal;
    let offset = start.position() - goal.position();
    let along = offset.dot(u(goal.theta));
    if along.abs() <= 2.0 * config.l {
        return Error::PureLateralOffset { along, across: offset.cross(u(goal.theta)).abs() };
    }
    let count = |verdict| candidates.iter().filter(|c| c.assessed().map(|a| a.verdict) == verdict).count();
    Error::NoAdmissibleCandidate {
        singular: count(None),
        wrong_direction: count(Some(Verdict::WrongDirection)),
        too_long: count(Some(Verdict::TooLong)),
        length_factor: config.planner.length_factor,
    }
}

/// Refuses a plan the robot cannot follow within v_max / omega_max: the peak commands of
/// the nominal motion scale with 1 / tau, so the shortest feasible tau follows directly.
fn check_limits(reference: &Reference, vp: &VirtualPoint, theta0: f64, options: &Options) -> Result<(), Error> {
    let (v_max, omega_max) = (limit(options.v_max), limit(options.omega_max));
    if v_max.is_none() && omega_max.is_none() {
        return Ok(());
    }
    let (mut v_peak, mut omega_peak) = (0.0f64, 0.0f64);
    reference.nominal(vp, theta0, NOMINAL_STEPS, |_, _, w| {
        v_peak = v_peak.max(w.v.abs());
        omega_peak = omega_peak.max(w.omega.abs());
    });
    let ratio = |peak: f64, limit: Option<f64>| limit.map_or(0.0, |m| peak / m);
    let worst = ratio(v_peak, v_max).max(ratio(omega_peak, omega_max));
    if worst > 1.0 {
        return Err(Error::TauTooShort { tau: reference.tau, minimum_tau: reference.tau * worst, v_peak, omega_peak });
    }
    Ok(())
}
