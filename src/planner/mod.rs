//! The offline planner: candidate generation (METHOD.md section 6), Algorithm 2 (motion
//! direction, section 7), Algorithm 1 (selection, section 8), the regulated point
//! (section 9) and the planning failures (section 10).

pub mod path;

use crate::error::{Error, Parameter};
use crate::geometry::{line_angle, u, Direction, Pose, Vec2};
use crate::reference::{Reference, TimeLaw};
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
    /// Robot limits the plan must respect (m/s, rad/s); `None`: no check.
    pub v_max: Option<f64>,
    pub omega_max: Option<f64>,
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
            v_max: None,
            omega_max: None,
        }
    }
}

impl Options {
    pub fn validate(&self) -> Result<(), Error> {
        Parameter::PhiStep.check(self.phi_step)?;
        Parameter::Lookahead.check(self.lookahead)?;
        Parameter::LengthFactor.check(self.length_factor)?;
        Parameter::VMax.check_limit(self.v_max)?;
        Parameter::OmegaMax.check_limit(self.omega_max)?;
        Ok(())
    }
}

/// What became of a candidate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    Singular(Singularity),
    /// Algorithm 2 gives the other direction than this pass's.
    WrongDirection,
    /// Longer than length_factor times the straight distance.
    TooLong,
    Admissible,
}

/// One candidate as the planner saw it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub family: Family,
    /// The cubic's start angle (rad); `None` for parabolas.
    pub phi: Option<f64>,
    /// The pass (motion direction s) it was planned in.
    pub pass: Direction,
    pub verdict: Verdict,
    /// `None` when singular.
    pub curve: Option<Curve>,
    pub length: Option<f64>,
    /// Algorithm 1's cost E (rad).
    pub slope_error: Option<f64>,
}

/// The planner's result: every candidate, and the chosen one as a reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub candidates: Vec<Candidate>,
    /// Index of the chosen candidate in `candidates`.
    pub selected: usize,
    pub reference: Reference,
    pub direction: Direction,
    /// The start tangent angle of the chosen path: the cubic's phi, or for a parabola
    /// the angle of its start tangent line, in [0, pi] (rad).
    pub phi: f64,
    pub length: f64,
}

impl Plan {
    pub fn chosen(&self) -> &Candidate {
        &self.candidates[self.selected]
    }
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
fn assess(
    family: Family,
    phi: Option<f64>,
    pass: Direction,
    start: Vec2,
    theta_f: f64,
    options: &Options,
) -> Candidate {
    let mut c =
        Candidate { family, phi, pass, verdict: Verdict::Admissible, curve: None, length: None, slope_error: None };
    let curve = match Curve::new(family, start, theta_f, phi.unwrap_or(0.0)) {
        Ok(curve) => curve,
        Err(s) => {
            c.verdict = Verdict::Singular(s);
            return c;
        }
    };
    let length = curve.length();
    c.curve = Some(curve);
    c.length = Some(length);
    c.slope_error = Some(line_angle(curve.derivative(1.0 - options.lookahead), u(theta_f)));
    c.verdict = if direction_at_goal(&curve, theta_f) != pass {
        Verdict::WrongDirection
    } else if length > options.length_factor * start.norm() {
        Verdict::TooLong
    } else {
        Verdict::Admissible
    };
    c
}

/// The controlled point's goal z_f for direction s (METHOD.md section 9).
pub fn point_goal(goal: &Pose, l: f64, direction: Direction, target: Target) -> Vec2 {
    match target {
        Target::VirtualPoint => goal.position(),
        Target::Axle => goal.position() + u(goal.theta) * (direction.sign() * l),
    }
}

fn check_pose(pose: &Pose, names: [Parameter; 3]) -> Result<(), Error> {
    for (p, v) in names.into_iter().zip([pose.x, pose.y, pose.theta]) {
        p.check(v)?;
    }
    Ok(())
}

/// Plans from `start` to `goal` for a controlled point at distance `l`, arriving `tau`
/// seconds after `t0`.
pub fn plan(start: Pose, goal: Pose, l: f64, tau: f64, t0: f64, options: &Options) -> Result<Plan, Error> {
    check_pose(&start, [Parameter::X, Parameter::Y, Parameter::Theta])?;
    check_pose(&goal, [Parameter::XGoal, Parameter::YGoal, Parameter::ThetaGoal])?;
    Parameter::L.check(l)?;
    Parameter::Tau.check(tau)?;
    Parameter::StartTime.check(t0)?;
    options.validate()?;

    let passes: &[Direction] = match options.direction_mode {
        DirectionMode::Auto => &[Direction::Forward, Direction::Backward],
        DirectionMode::Forward => &[Direction::Forward],
        DirectionMode::Backward => &[Direction::Backward],
    };
    let theta_f = goal.theta;
    let mut candidates = Vec::with_capacity(80);
    let mut closest = f64::INFINITY;
    for &pass in passes {
        let vp = VirtualPoint { l, direction: pass };
        let rel = vp.point(&start) - point_goal(&goal, l, pass, options.target);
        closest = closest.min(rel.norm());
        if rel.norm() < ON_GOAL {
            continue;
        }
        let mut add = |family, phi| candidates.push(assess(family, phi, pass, rel, theta_f, options));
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

    let selected = select(&candidates).ok_or_else(|| no_candidate(&candidates, &start, &goal, l, options))?;
    let chosen = candidates[selected];
    let curve = chosen.curve.expect("admissible candidates have a curve");
    let direction = chosen.pass;
    let reference =
        Reference { curve, goal: point_goal(&goal, l, direction, options.target), t0, tau, law: options.time_law };
    check_limits(&reference, &VirtualPoint { l, direction }, start.theta, options)?;
    Ok(Plan {
        phi: chosen.phi.unwrap_or_else(|| curve.start_angle()),
        length: chosen.length.expect("admissible candidates have a length"),
        candidates,
        selected,
        reference,
        direction,
    })
}

/// Algorithm 1: least slope error, ties to the shorter path.
fn select(candidates: &[Candidate]) -> Option<usize> {
    let mut best: Option<(usize, f64, f64)> = None;
    for (i, c) in candidates.iter().enumerate() {
        let (Verdict::Admissible, Some(e), Some(len)) = (c.verdict, c.slope_error, c.length) else { continue };
        let better = match best {
            None => true,
            Some((_, be, bl)) => e < be - TIE || (e <= be + TIE && len < bl),
        };
        if better {
            best = Some((i, e, len));
        }
    }
    best.map(|(i, _, _)| i)
}

/// The error when nothing is admissible: a lateral start is the method's known limit.
fn no_candidate(candidates: &[Candidate], start: &Pose, goal: &Pose, l: f64, options: &Options) -> Error {
    let count = |f: fn(&Verdict) -> bool| candidates.iter().filter(|c| f(&c.verdict)).count();
    let offset = start.position() - goal.position();
    let along = offset.dot(u(goal.theta));
    if along.abs() <= 2.0 * l {
        return Error::PureLateralOffset { along, across: offset.cross(u(goal.theta)).abs() };
    }
    Error::NoAdmissibleCandidate {
        singular: count(|v| matches!(v, Verdict::Singular(_))),
        wrong_direction: count(|v| *v == Verdict::WrongDirection),
        too_long: count(|v| *v == Verdict::TooLong),
        length_factor: options.length_factor,
    }
}

/// Refuses a plan the robot cannot follow within v_max / omega_max: the peak commands of
/// the nominal motion scale with 1 / tau, so the shortest feasible tau follows directly.
fn check_limits(reference: &Reference, vp: &VirtualPoint, theta0: f64, options: &Options) -> Result<(), Error> {
    if options.v_max.is_none() && options.omega_max.is_none() {
        return Ok(());
    }
    let (mut v_peak, mut omega_peak) = (0.0f64, 0.0f64);
    reference.nominal(vp, theta0, NOMINAL_STEPS, |_, _, w| {
        v_peak = v_peak.max(w.v.abs());
        omega_peak = omega_peak.max(w.omega.abs());
    });
    let ratio = |peak: f64, limit: Option<f64>| limit.map_or(0.0, |m| peak / m);
    let worst = ratio(v_peak, options.v_max).max(ratio(omega_peak, options.omega_max));
    if worst > 1.0 {
        return Err(Error::TauTooShort { tau: reference.tau, minimum_tau: reference.tau * worst, v_peak, omega_peak });
    }
    Ok(())
}
