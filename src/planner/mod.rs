//! The offline planner: candidate generation (METHOD.md section 6, in the paper's frame
//! and in turned ones, 11.1), Algorithm 2 (motion direction, section 7), selection
//! (Algorithm 1, section 8, or the heading-exact cost, 11.2), the regulated point
//! (section 9) and the planning failures (section 10).

pub mod path;

use crate::codes::Enumeration;
use crate::error::Error;
use crate::geometry::{line_angle, u, wrap, Direction, Pose, Vec2};
use crate::math;
use crate::reference::{Reference, Shape, TimeLaw};
use crate::regulator::Config;
use crate::virtual_point::VirtualPoint;
use path::{Bends, Curve, Family, Singularity};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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
    /// Robot limits the plan must respect (m/s, rad/s); 0: no limit.
    pub v_max: f64,
    pub omega_max: f64,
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
            v_max: 0.0,
            omega_max: 0.0,
        }
    }
}

/// A limit where 0 means none.
pub fn limit(value: f64) -> Option<f64> {
    (value > 0.0).then_some(value)
}

/// What the planner made of a computable candidate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    /// Algorithm 2 gives another direction than the pass's (or the forced one).
    WrongDirection,
    /// Longer than length_factor times the straight distance.
    TooLong,
    /// l times its peak curvature exceeds NEAR_CUSP: the heading flip it asks for is
    /// more than the robot can follow (METHOD.md 11.2).
    NearCusp,
    /// Its nominal peak commands exceed v_max or omega_max; it fits from this tau on.
    OverLimits {
        minimum_tau: f64,
    },
    Admissible,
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

    /// "C_y 70 deg in the 75 deg frame, backward": the family, the cubic's start angle,
    /// the frame's turn (unless the paper's) and the direction.
    pub fn describe(&self) -> String {
        let spec = &self.spec;
        let phi = spec.phi.map(|p| format!(" {:.0} deg", p.to_degrees())).unwrap_or_default();
        let frame = match spec.frame {
            0.0 => String::new(),
            alpha => format!(" in the {:.0} deg frame", alpha.to_degrees()),
        };
        format!("{}{phi}{frame}, {}", spec.family.label(), spec.pass.label())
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

/// Start distance under which the shaped point counts as on its goal (m).
const ON_GOAL: f64 = 1e-6;
/// Costs closer than this tie; ties go to the shorter path.
const TIE: f64 = 1e-9;
/// Steps of the nominal motion that checks the limits: the peaks are within 1 % of a
/// 4000-step run's (tests/limits.rs).
pub const NOMINAL_STEPS: usize = 200;
/// The frames: the paper's and the world axes turned by 15, 30, ..., 75 deg. Turning
/// by 90 deg more only swaps the families (Q_x with Q_y, C_x with C_y): the frames
/// 90, ..., 165 deg of METHOD.md 11.1 would repeat these curves.
const FRAMES: usize = 6;
/// The frames' turn step (rad).
const FRAME_STEP: f64 = PI / 12.0;
/// l |kappa| above which a heading-exact candidate counts as a near-cusp (METHOD.md
/// 11.2: those are in the hundreds; up to some tens the exact solution is still
/// followed, and at starts 0.3 m away only such tight paths leave along the heading).
pub const NEAR_CUSP: f64 = 30.0;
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

/// The cubics' start-angle grid: 0, delta, 2 delta, ... up to pi.
fn phi_grid(step: f64) -> impl Iterator<Item = f64> {
    let count = (PI / step + 1e-9).floor() as usize;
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

/// The controlled point's goal z_f for direction s (METHOD.md section 9).
pub fn point_goal(goal: &Pose, l: f64, direction: Direction, target: Target) -> Vec2 {
    match target {
        Target::VirtualPoint => goal.position(),
        Target::Axle => goal.position() + u(goal.theta) * (direction.sign() * l),
    }
}

/// What one planning run needs of its inputs.
struct Task<'a> {
    start: Pose,
    config: &'a Config,
    t0: f64,
    limited: bool,
}

impl Task<'_> {
    fn options(&self) -> &Options {
        &self.config.planner
    }

    /// Whether the paper's planner shapes the path of the virtual point (PIC, STC); for
    /// the baselines both planners shape the axle centre's, which the tracker's
    /// reference robot follows.
    fn shapes_virtual_point(&self) -> bool {
        self.config.controller.steers_virtual_point()
    }

    fn reference(&self, curve: Curve, pass: Direction) -> Reference {
        let (goal, l, options) = (&self.config.goal, self.config.l, self.options());
        let (goal, shape) = match (options.kind, self.shapes_virtual_point()) {
            (_, false) => (goal.position(), Shape::ReferenceRobot),
            (PlannerKind::Paper, true) => (point_goal(goal, l, pass, options.target), Shape::ControlledPoint),
            (PlannerKind::HeadingExact, true) => (goal.position(), Shape::Axle { l }),
        };
        Reference { curve, goal, shape, direction: pass, t0: self.t0, tau: self.config.tau, law: options.time_law }
    }

    /// Evaluates one candidate whose shaped point starts at `rel` from its goal.
    fn assess(&self, spec: Spec, rel: Vec2) -> Candidate {
        let (config, options) = (self.config, self.options());
        let theta_f = config.goal.theta;
        let curve = match Curve::new(spec.family, rel, theta_f, spec.phi.unwrap_or(0.0), spec.frame) {
            Ok(curve) => curve,
            Err(why) => return Candidate::Singular { spec, why },
        };
        let spec = match options.kind {
            PlannerKind::Paper => spec,
            PlannerKind::HeadingExact => Spec { pass: direction_at_goal(&curve, theta_f), ..spec },
        };
        let length = curve.length();
        let slope_error = line_angle(curve.derivative(1.0 - options.lookahead), u(theta_f));
        let exact = options.kind == PlannerKind::HeadingExact;
        let mismatch = exact.then(|| wrap(spec.pass.heading_along(curve.derivative(0.0)) - self.start.theta).abs());
        let bends = exact.then(|| curve.bends());
        let bent = config.l * bends.map_or(0.0, |b| b.peak_curvature);
        let cost = match mismatch {
            None => slope_error,
            Some(mismatch) => {
                MISMATCH_WEIGHT * mismatch
                    + RESIDUAL_WEIGHT * residual_heading(mismatch, length, config.l)
                    + CURVATURE_WEIGHT * bent
                    + LATE_TURN_WEIGHT * bends.map_or(0.0, |b| b.late_turn)
                    + LENGTH_WEIGHT * (length / rel.norm() - 1.0)
            }
        };
        let forced = match options.direction_mode {
            DirectionMode::Auto => None,
            DirectionMode::Forward => Some(Direction::Forward),
            DirectionMode::Backward => Some(Direction::Backward),
        };
        let verdict = if direction_at_goal(&curve, theta_f) != spec.pass || forced.is_some_and(|d| d != spec.pass) {
            Verdict::WrongDirection
        } else if length > options.length_factor * rel.norm() {
            Verdict::TooLong
        } else if bent > NEAR_CUSP {
            Verdict::NearCusp
        } else {
            self.limits(curve, spec.pass)
        };
        Candidate::Assessed(Assessed { spec, curve, length, slope_error, mismatch, bends, cost, verdict })
    }

    /// Admissible, or over the limits with the shortest tau that fits (the peaks scale
    /// with 1 / tau).
    fn limits(&self, curve: Curve, pass: Direction) -> Verdict {
        if !self.limited {
            return Verdict::Admissible;
        }
        let options = self.options();
        let vp = VirtualPoint { l: self.config.l, direction: pass };
        let (v_peak, omega_peak) = self.reference(curve, pass).peaks(&vp, self.start.theta, NOMINAL_STEPS);
        let ratio = |peak: f64, limit: Option<f64>| limit.map_or(0.0, |m| peak / m);
        let worst = ratio(v_peak, limit(options.v_max)).max(ratio(omega_peak, limit(options.omega_max)));
        if worst > 1.0 {
            Verdict::OverLimits { minimum_tau: self.config.tau * worst }
        } else {
            Verdict::Admissible
        }
    }

    /// Every candidate of one frame, for the passes of the planner.
    fn frame(&self, frame: f64, candidates: &mut Vec<Candidate>, closest: &mut f64) {
        let (config, options) = (self.config, self.options());
        let (start, goal, l) = (self.start, config.goal, config.l);
        let passes: &[Direction] = match (options.kind, options.direction_mode) {
            (PlannerKind::HeadingExact, _) | (_, DirectionMode::Forward) => &[Direction::Forward],
            (_, DirectionMode::Auto) => &[Direction::Forward, Direction::Backward],
            (_, DirectionMode::Backward) => &[Direction::Backward],
        };
        for &pass in passes {
            let rel = match options.kind {
                PlannerKind::Paper if self.shapes_virtual_point() => {
                    VirtualPoint { l, direction: pass }.point(&start) - point_goal(&goal, l, pass, options.target)
                }
                _ => start.position() - goal.position(),
            };
            *closest = closest.min(rel.norm());
            if rel.norm() < ON_GOAL {
                continue;
            }
            let mut add = |family, phi| candidates.push(self.assess(Spec { family, phi, pass, frame }, rel));
            add(Family::Qy, None);
            add(Family::Qx, None);
            let mut phis: Vec<f64> = phi_grid(options.phi_step).collect();
            if options.kind == PlannerKind::HeadingExact {
                // the cubic that leaves along the robot's heading: zero start mismatch
                let along = (start.theta - frame).rem_euclid(PI);
                if phis.iter().all(|p| (p - along).abs() > 1e-9) {
                    phis.push(along);
                }
            }
            for phi in phis {
                add(Family::Cy, Some(phi));
                add(Family::Cx, Some(phi));
            }
        }
    }
}

/// Plans from `start` at time `t0` to `config.goal`, arriving `config.tau` seconds after
/// `t0`. The paper's planner tries its own frame first and turned frames only when
/// nothing there is admissible; the heading-exact planner always uses all six.
pub fn plan(start: Pose, config: &Config, t0: f64) -> Result<Plan, Error> {
    config.validate_start(&start, t0)?;
    let options = &config.planner;
    let limited = limit(options.v_max).is_some() || limit(options.omega_max).is_some();
    let task = Task { start, config, t0, limited };
    let mut candidates = Vec::with_capacity(match options.kind {
        PlannerKind::Paper => 80,
        PlannerKind::HeadingExact => FRAMES * 42,
    });
    let mut closest = f64::INFINITY;
    let turned = |k: usize| k as f64 * FRAME_STEP;
    let first = match options.kind {
        PlannerKind::Paper => 1,
        PlannerKind::HeadingExact => FRAMES,
    };
    for k in 0..first {
        task.frame(turned(k), &mut candidates, &mut closest);
    }
    if candidates.is_empty() {
        return Err(Error::StartOnGoal { distance: closest });
    }
    if select(&candidates).is_none() {
        for k in first..FRAMES {
            task.frame(turned(k), &mut candidates, &mut closest);
        }
    }
    let (selected, chosen) = select(&candidates).ok_or_else(|| no_candidate(&candidates, config))?;
    let reference = task.reference(chosen.curve, chosen.spec.pass);
    Ok(Plan { candidates, selected, chosen, reference })
}

/// The least cost among the admissible candidates, ties to the shorter path, and
/// among equal curves to the first (the same curve can come from two frames).
fn select(candidates: &[Candidate]) -> Option<(usize, Assessed)> {
    let mut best: Option<(usize, Assessed)> = None;
    for (i, c) in candidates.iter().enumerate() {
        let Candidate::Assessed(a) = c else { continue };
        if a.verdict != Verdict::Admissible {
            continue;
        }
        let better = match &best {
            None => true,
            Some((_, b)) => a.cost < b.cost - TIE || (a.cost <= b.cost + TIE && a.length < b.length - TIE),
        };
        if better {
            best = Some((i, *a));
        }
    }
    best
}

/// The error when nothing is admissible: limits that no candidate meets name the
/// shortest tau that some candidate would.
fn no_candidate(candidates: &[Candidate], config: &Config) -> Error {
    let assessed = || candidates.iter().filter_map(Candidate::assessed);
    let over = assessed()
        .filter_map(|a| match a.verdict {
            Verdict::OverLimits { minimum_tau } => Some(minimum_tau),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    if over.is_finite() {
        return Error::TauTooShort { tau: config.tau, minimum_tau: over };
    }
    let count = |verdict| assessed().filter(|a| a.verdict == verdict).count();
    Error::NoAdmissibleCandidate {
        singular: candidates.len() - assessed().count(),
        wrong_direction: count(Verdict::WrongDirection),
        too_long: count(Verdict::TooLong),
        near_cusp: count(Verdict::NearCusp),
        length_factor: config.planner.length_factor,
    }
}
