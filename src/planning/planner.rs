//! The offline planner: candidate generation (METHOD.md section 6, in the paper's frame
//! and in turned ones, 11.1), Algorithm 2 (motion direction, section 7), selection
//! (Algorithm 1, section 8, or the heading-exact cost, 11.2) and the planning failures
//! (section 10).

use crate::numerics::geometry::{line_angle, u, wrap, Direction, Vec2};
use crate::planning::candidate::{heading_exact_cost, Assessed, Candidate, Spec, Verdict};
use crate::planning::error::Error;
use crate::planning::obstacles::{margin, Surroundings, MARGIN};
use crate::planning::options::{point_goal, DirectionMode, Follower, Options, PlannerKind, Request, PLAN_SHARE};
use crate::planning::path::{Curve, Family};
use crate::planning::profile::Profile;
use crate::planning::reference::{Continuation, Law, Reference, Shape, TimeLaw};
use crate::robot::command::limit;
use crate::robot::limits::Bound;
use crate::robot::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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
/// A start mismatch below this (rad) leaves along the heading (`plan_along`).
pub const ALONG: f64 = 1e-9;
/// Costs closer than this tie; ties go to the shorter path.
const TIE: f64 = 1e-9;
/// Steps of the nominal motion that checks the limits: the peaks are within 1 % of a
/// 4000-step run's (tests/limits.rs).
pub const NOMINAL_STEPS: usize = 200;
/// The frames: the paper's and the world axes turned by 15, 30, ..., 75 deg. Turning
/// by 90 deg more only swaps the families (Q_x with Q_y, C_x with C_y): the frames
/// 90, ..., 165 deg of METHOD.md 11.1 would repeat these curves.
const FRAMES: usize = 6;
/// How many grid steps of phi either side of the previous one a replan's fallback
/// assesses: at most 2 quadratics and 2 x (2 REPLAN_REACH + 2) cubics, whatever phi_step.
pub const REPLAN_REACH: usize = 3;
/// The frames' turn step (rad).
const FRAME_STEP: f64 = PI / 12.0;
/// l |kappa| above which a heading-exact candidate counts as a near-cusp (METHOD.md
/// 11.2: those are in the hundreds; up to some tens the exact solution is still
/// followed, and at starts 0.3 m away only such tight paths leave along the heading).
pub const NEAR_CUSP: f64 = 30.0;

/// The arrival time a plan with tau = 0 takes is its profile's T_opt rounded up to a
/// multiple of this (s), the least tau the parameters admit: the planned tau is then an
/// admissible tau, which planned again chooses the same candidate (it was the least
/// cost among more), and its reference is the same.
pub const ARRIVAL_STEP: f64 = 1e-3;

/// The tau of a plan with tau = 0 whose profile takes `duration` (s).
fn earliest(duration: f64) -> f64 {
    ((duration / ARRIVAL_STEP).ceil() * ARRIVAL_STEP).max(duration)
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

/// What one planning run needs of its inputs.
struct Task<'a> {
    request: Request,
    limited: bool,
    /// The motion a replan's reference continues (`Law::Continued`); `None` for a plan
    /// from rest with the chosen time law.
    from: Option<Continuation>,
    /// Whether the heading-exact planner prefers the candidates that leave along the
    /// start heading (`plan_along`).
    along: bool,
    /// The obstacles the paths must keep clear of (`Surroundings::NONE`: none).
    among: Surroundings<'a>,
}

impl Task<'_> {
    fn options(&self) -> &Options {
        &self.request.options
    }

    /// Whether the paper's planner shapes the path of the virtual point (PIC, STC); for
    /// the tracker baseline both planners shape the axle centre's, which its reference
    /// robot follows.
    fn shapes_virtual_point(&self) -> bool {
        self.request.follower == Follower::VirtualPoint
    }

    /// The origin of the curves of pass `pass` (the shaped point's goal) and what they shape.
    fn shaped(&self, pass: Direction) -> (Vec2, Shape) {
        let (goal, l, options) = (&self.request.goal, self.request.l, self.options());
        match (options.kind, self.shapes_virtual_point()) {
            (_, false) => (goal.position(), Shape::ReferenceRobot),
            (PlannerKind::Paper, true) => (point_goal(goal, l, pass, options.target), Shape::ControlledPoint),
            (PlannerKind::HeadingExact, true) => (goal.position(), Shape::Axle { l }),
        }
    }

    /// The obstacle the candidate's path collides with (`Surroundings::collision`): the
    /// axle centre's path itself, or within l of the controlled point's; the margin
    /// grows with the heading-exact start `mismatch` (`obstacles::margin`).
    fn collision(&self, curve: &Curve, pass: Direction, mismatch: Option<f64>) -> Option<usize> {
        if self.among.obstacles.is_empty() {
            return None;
        }
        let (origin, shape) = self.shaped(pass);
        let l = self.request.l;
        let inflation = match shape {
            Shape::ControlledPoint => l,
            Shape::Axle { .. } | Shape::ReferenceRobot => 0.0,
        };
        self.among.collision(curve, origin, inflation, mismatch.map_or(MARGIN, |m| margin(m, l)))
    }

    fn reference(&self, curve: Curve, pass: Direction) -> Reference {
        let (goal, shape) = self.shaped(pass);
        let options = self.options();
        let (t0, tau) = (self.request.t0, self.request.tau);
        let (law, tau) = match (&self.from, options.time_law.polynomial()) {
            (Some(from), _) => (Law::continuing(from, &curve, tau), tau),
            (None, Some(law)) => (Law::Fresh(law), tau),
            (None, None) => {
                let profile = self.profile(&curve);
                let tau = if tau == 0.0 { earliest(profile.duration) } else { tau };
                (Law::Shaped(Box::new(profile)), tau)
            }
        };
        Reference { curve, goal, shape, direction: pass, t0, tau, law }
    }

    /// The time-optimal profile of the axle path `curve` within PLAN_SHARE of the limits.
    fn profile(&self, curve: &Curve) -> Profile {
        Profile::new(curve, &self.options().limits, &self.request.wheels, PLAN_SHARE)
    }

    /// Evaluates one candidate whose shaped point starts at `rel` from its goal.
    fn assess(&self, spec: Spec, rel: Vec2) -> Candidate {
        let (request, options) = (&self.request, self.options());
        let theta_f = request.goal.theta;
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
        let mismatch = exact.then(|| wrap(spec.pass.heading_along(curve.derivative(0.0)) - request.start.theta).abs());
        let bends = exact.then(|| curve.bends());
        let bent = request.l * bends.map_or(0.0, |b| b.peak_curvature);
        let cost = match (mismatch, &bends) {
            (Some(mismatch), Some(bends)) => heading_exact_cost(mismatch, length, rel.norm(), request.l, bends),
            _ => slope_error,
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
        } else if let Some(obstacle) = self.collision(&curve, spec.pass, mismatch) {
            Verdict::Collides { obstacle }
        } else {
            self.limits(curve, spec.pass)
        };
        Candidate::Assessed(Assessed { spec, curve, length, slope_error, mismatch, bends, cost, verdict })
    }

    /// Admissible, or over the limits with the shortest tau that fits and the limit
    /// that sets it: the speed peaks scale with 1 / tau, the rate peaks with 1 / tau^2
    /// (so a rate over its share by `ratio` fits at tau sqrt(ratio)).
    ///
    /// With the shaped law (a plan from rest) the profile's duration T_opt is the
    /// shortest tau, which tau = 0 takes: the profile stretched to any longer tau stays
    /// within the limits (`profile`), so no peaks are computed.
    fn limits(&self, curve: Curve, pass: Direction) -> Verdict {
        if !self.limited {
            return Verdict::Admissible;
        }
        if self.from.is_none() && self.options().time_law == TimeLaw::Shaped {
            let Profile { duration, bound, .. } = self.profile(&curve);
            let tau = self.request.tau;
            return match tau == 0.0 || duration <= tau {
                true => Verdict::Admissible,
                false => Verdict::OverLimits { minimum_tau: duration, bound },
            };
        }
        let limits = self.options().limits;
        let vp = VirtualPoint { l: self.request.l, direction: pass };
        let (theta0, wheels) = (self.request.start.theta, &self.request.wheels);
        let peaks = self.reference(curve, pass).peaks(&vp, theta0, NOMINAL_STEPS, wheels);
        let over = |bound: Bound, peak: f64| limit(limits.of(bound)).map_or(0.0, |m| peak / (PLAN_SHARE * m));
        let (worst, bound) = [
            (over(Bound::V, peaks.v), Bound::V),
            (over(Bound::Omega, peaks.omega), Bound::Omega),
            (over(Bound::A, peaks.a).sqrt(), Bound::A),
            (over(Bound::Alpha, peaks.alpha).sqrt(), Bound::Alpha),
            (over(Bound::Wheel, peaks.wheel), Bound::Wheel),
        ]
        .into_iter()
        .fold((0.0, Bound::V), |best, next| if next.0 > best.0 { next } else { best });
        if worst > 1.0 {
            Verdict::OverLimits { minimum_tau: self.request.tau * worst, bound }
        } else {
            Verdict::Admissible
        }
    }

    /// Where the shaped point starts relative to its goal, for motion direction `pass`.
    fn start_offset(&self, pass: Direction) -> Vec2 {
        let Request { start, goal, l, options, .. } = self.request;
        match options.kind {
            PlannerKind::Paper if self.shapes_virtual_point() => {
                VirtualPoint { l, direction: pass }.point(&start) - point_goal(&goal, l, pass, options.target)
            }
            _ => start.position() - goal.position(),
        }
    }

    /// For the heading-exact planner, adds to `phis` the cubic's start angle that leaves
    /// along the robot's heading in `frame` (zero start mismatch), unless it is there.
    fn add_along(&self, frame: f64, phis: &mut Vec<f64>) {
        if self.options().kind == PlannerKind::HeadingExact {
            let along = (self.request.start.theta - frame).rem_euclid(PI);
            if phis.iter().all(|p| (p - along).abs() > 1e-9) {
                phis.push(along);
            }
        }
    }

    /// The warm start of a replan: the previous candidate's family in its frame and
    /// pass, from the new start; for a cubic at the previous phi and one grid step
    /// either side (wrapped into [0, pi)), and along the heading.
    fn neighbourhood(&self, previous: &Spec) -> Vec<Candidate> {
        let rel = self.start_offset(previous.pass);
        if rel.norm() < ON_GOAL {
            return Vec::new();
        }
        let spec = |phi| Spec { phi, ..*previous };
        let Some(phi) = previous.phi else { return vec![self.assess(spec(None), rel)] };
        let step = self.options().phi_step;
        let mut phis: Vec<f64> = [phi - step, phi, phi + step].iter().map(|p| p.rem_euclid(PI)).collect();
        self.add_along(previous.frame, &mut phis);
        phis.into_iter().map(|phi| self.assess(spec(Some(phi)), rel)).collect()
    }

    /// Every candidate of one frame, for the passes of the planner.
    /// With `near`, only the cubics whose phi is within REPLAN_REACH grid steps of it
    /// (a replan's fallback: its cost bounded whatever the grid).
    fn frame(&self, frame: f64, near: Option<f64>, candidates: &mut Vec<Candidate>, closest: &mut f64) {
        let options = self.request.options;
        let passes: &[Direction] = match (options.kind, options.direction_mode) {
            (PlannerKind::HeadingExact, _) | (_, DirectionMode::Forward) => &[Direction::Forward],
            (_, DirectionMode::Auto) => &[Direction::Forward, Direction::Backward],
            (_, DirectionMode::Backward) => &[Direction::Backward],
        };
        for &pass in passes {
            let rel = self.start_offset(pass);
            *closest = closest.min(rel.norm());
            if rel.norm() < ON_GOAL {
                continue;
            }
            let mut add = |family, phi| candidates.push(self.assess(Spec { family, phi, pass, frame }, rel));
            add(Family::Qy, None);
            add(Family::Qx, None);
            let reach = REPLAN_REACH as f64 * options.phi_step + 1e-9;
            let close = |phi: f64| near.is_none_or(|c| (phi - c).rem_euclid(PI).min((c - phi).rem_euclid(PI)) <= reach);
            let mut phis: Vec<f64> = phi_grid(options.phi_step).filter(|&phi| close(phi)).collect();
            self.add_along(frame, &mut phis);
            for phi in phis {
                add(Family::Cy, Some(phi));
                add(Family::Cx, Some(phi));
            }
        }
    }
}

/// Plans the request. The paper's planner tries its own frame first and turned frames
/// only when nothing there is admissible; the heading-exact planner always uses all six.
/// With the shaped time law and tau = 0 every candidate fits the limits; the plan's tau
/// is then the chosen one's T_opt, rounded up to ARRIVAL_STEP (`earliest`): the choice is
/// by the usual cost, which ranks how well the path can be followed, not by arrival.
/// The request's values are taken as they are: `parameters::plan` checks them first.
pub fn plan(request: &Request) -> Result<Plan, Error> {
    Task::new(request, None, Surroundings::NONE).plan()
}

/// As `plan`, dropping the candidates whose path collides with an obstacle of `among`
/// (`Verdict::Collides`): the direct search, with no via-pose (`detour::plan_among`
/// adds those). When nothing is admissible because candidates collide, the error is
/// `Error::Blocked`, naming the obstacle of the candidate that would otherwise be best.
pub fn plan_clear_of(request: &Request, among: &Surroundings) -> Result<Plan, Error> {
    Task::new(request, None, *among).plan()
}

/// Plans the request with the full search of `plan`, its reference continuing the
/// running motion `from` (`Law::Continued`) instead of starting at rest: a new goal
/// mid-run (`Regulator::retarget`), where the warm start of `replan` has no previous
/// candidate to start from.
/// As `plan_along`, it prefers a path that leaves along the heading: the robot is moving
/// along it.
pub fn plan_continuing(request: &Request, from: &Continuation) -> Result<Plan, Error> {
    plan_continuing_clear_of(request, from, &Surroundings::NONE)
}

/// As `plan_continuing`, dropping the candidates that collide (`plan_clear_of`): a goal
/// changed among obstacles. With no via-pose: the new path continues the running
/// motion, which a via-pose, reached at rest, would have to stop first.
pub fn plan_continuing_clear_of(request: &Request, from: &Continuation, among: &Surroundings) -> Result<Plan, Error> {
    Task { along: true, ..Task::new(request, Some(*from), *among) }.plan()
}

/// Plans the request as `plan` does, choosing among the admissible candidates that
/// leave along the start heading (zero start mismatch, METHOD.md 11.2) when there are
/// any: a leg from a waypoint (`planning::route`), where the robot stands at rest after
/// the leg before. A mismatch there would step the reference z_d = p + l T by l times
/// it, and the commands with it; the first leg, with no commands before it, is `plan`'s.
pub fn plan_along(request: &Request) -> Result<Plan, Error> {
    Task { along: true, ..Task::new(request, None, Surroundings::NONE) }.plan()
}

/// As `plan_along`, dropping the candidates that collide (`plan_clear_of`): a leg from a
/// via-pose (`detour`) or a waypoint among obstacles.
pub fn plan_along_clear_of(request: &Request, among: &Surroundings) -> Result<Plan, Error> {
    Task { along: true, ..Task::new(request, None, *among) }.plan()
}

/// Replans mid-run: from the request's start (the measured pose) at its t0 (now), with
/// tau the time left to the arrival, continuing the running reference's motion `from`
/// (`Reference::continuation`) in `Law::Continued`. Warm-started: the previous
/// candidate's neighbourhood (`Task::neighbourhood`: its family, frame and pass, phi
/// near the previous phi and along the heading) is assessed first and its best
/// admissible candidate accepted; when none is admissible, the previous frame's
/// candidates near it (the quadratics, the cubics within REPLAN_REACH grid steps of the
/// previous phi, or of the heading's for a quadratic). Never the whole search: a replan
/// corrects a drift from a plan that was admissible, and the full search with the
/// limits checked costs ms, more than a step may take; when nothing near the current
/// plan fits, the caller keeps it (and, where its replans keep failing, turns the
/// fallback frame: `replan_turned`).
pub fn replan(request: &Request, previous: &Assessed, from: &Continuation) -> Result<Plan, Error> {
    replan_clear_of(request, previous, from, &Surroundings::NONE)
}

/// As `replan`, dropping the candidates that collide with an obstacle of `among`.
pub fn replan_clear_of(
    request: &Request,
    previous: &Assessed,
    from: &Continuation,
    among: &Surroundings,
) -> Result<Plan, Error> {
    replan_turned(request, previous, from, among, 0)
}

/// As `replan_clear_of`, the fallback after the neighbourhood the frame `turns` frames on
/// from the previous candidate's, of the FRAMES cyclically (its candidates near the
/// heading): a caller whose replans keep failing tries another frame each time, at the
/// cost of one, and the FRAMES of the full search in as many attempts.
pub fn replan_turned(
    request: &Request,
    previous: &Assessed,
    from: &Continuation,
    among: &Surroundings,
    turns: usize,
) -> Result<Plan, Error> {
    replan_near(request, &previous.spec, from, among, turns % FRAMES)
}

/// Plans the straight leg from the request's start to its goal, which lie on the line of
/// the start's heading (the run-in, `runtime::legs::RunIn`), from rest: the cubic
/// that leaves along the heading is the line, in the frame that turns the line farthest
/// from the frame's axes (where the curves' singularities are), assessed with its
/// neighbourhood as a replan's warm start (`replan_near`): a few candidates, never the
/// whole search.
pub fn plan_line(request: &Request, among: &Surroundings) -> Result<Plan, Error> {
    // the distance of the line's angle in a frame from the frame's nearer axis
    let off_axes = |frame: f64| {
        let angle = (request.start.theta - frame).rem_euclid(PI / 2.0);
        angle.min(PI / 2.0 - angle)
    };
    let frame =
        (0..FRAMES).map(|k| k as f64 * FRAME_STEP).fold(0.0, |a, b| if off_axes(b) > off_axes(a) { b } else { a });
    let phi = Some((request.start.theta - frame).rem_euclid(PI));
    let spec = Spec { family: Family::Cy, phi, pass: Direction::Forward, frame };
    replan_near(request, &spec, &Continuation { speed: 0.0, acceleration: 0.0 }, among, 0)
}

/// A warm-started replan from the candidate `spec` (`replan`).
/// `turns`: the fallback frame, that many FRAME_STEPs on from the spec's (below FRAMES).
fn replan_near(
    request: &Request,
    spec: &Spec,
    from: &Continuation,
    among: &Surroundings,
    turns: usize,
) -> Result<Plan, Error> {
    let task = Task::new(request, Some(*from), *among);
    let mut candidates = task.neighbourhood(spec);
    let mut closest = f64::INFINITY;
    if select(&candidates).is_none() {
        let frame = match turns {
            0 => spec.frame,
            _ => (((spec.frame / FRAME_STEP).round() as usize + turns) % FRAMES) as f64 * FRAME_STEP,
        };
        let along = (request.start.theta - frame).rem_euclid(PI);
        let near = spec.phi.filter(|_| turns == 0).unwrap_or(along);
        task.frame(frame, Some(near), &mut candidates, &mut closest);
    }
    if candidates.is_empty() {
        return Err(Error::StartOnGoal { distance: closest });
    }
    task.conclude(candidates)
}

impl<'a> Task<'a> {
    fn new(request: &Request, from: Option<Continuation>, among: Surroundings<'a>) -> Task<'a> {
        let options = &request.options;
        let limited = options.limits.any();
        Task { request: *request, limited, from, along: false, among }
    }

    fn plan(&self) -> Result<Plan, Error> {
        let options = self.options();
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
            self.frame(turned(k), None, &mut candidates, &mut closest);
        }
        if candidates.is_empty() {
            return Err(Error::StartOnGoal { distance: closest });
        }
        if select(&candidates).is_none() {
            for k in first..FRAMES {
                self.frame(turned(k), None, &mut candidates, &mut closest);
            }
        }
        self.conclude(candidates)
    }

    /// The plan of the best admissible candidate, or the error that says why none is.
    fn conclude(&self, candidates: Vec<Candidate>) -> Result<Plan, Error> {
        let along = |a: &Assessed| a.mismatch.is_some_and(|m| m < ALONG);
        let (selected, chosen) = (self.along.then(|| select_where(&candidates, along)).flatten())
            .or_else(|| select(&candidates))
            .ok_or_else(|| self.no_candidate(&candidates))?;
        let reference = self.reference(chosen.curve, chosen.spec.pass);
        Ok(Plan { candidates, selected, chosen, reference })
    }
}

/// The least cost among the admissible candidates, ties to the shorter path, and
/// among equal curves to the first (the same curve can come from two frames).
fn select(candidates: &[Candidate]) -> Option<(usize, Assessed)> {
    select_where(candidates, |_| true)
}

/// As `select`, among the candidates `keep` keeps.
fn select_where(candidates: &[Candidate], keep: impl Fn(&Assessed) -> bool) -> Option<(usize, Assessed)> {
    best(candidates, |a| a.verdict == Verdict::Admissible && keep(a))
}

/// The least cost among the candidates `keep` keeps, ties as `select`'s.
fn best(candidates: &[Candidate], keep: impl Fn(&Assessed) -> bool) -> Option<(usize, Assessed)> {
    let mut best: Option<(usize, Assessed)> = None;
    for (i, c) in candidates.iter().enumerate() {
        let Candidate::Assessed(a) = c else { continue };
        if !keep(a) {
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

impl Task<'_> {
    /// The error when nothing is admissible: limits that no candidate meets name the
    /// shortest tau that some candidate would (those candidates are free of obstacles);
    /// else candidates that collide name the obstacle of the best of them.
    fn no_candidate(&self, candidates: &[Candidate]) -> Error {
        let (length_factor, tau) = (self.options().length_factor, self.request.tau);
        let error = no_candidate(candidates, length_factor, tau);
        let blocked = || {
            let (_, a) = best(candidates, |a| matches!(a.verdict, Verdict::Collides { .. }))?;
            let Verdict::Collides { obstacle } = a.verdict else { return None };
            let &found = self.among.obstacles.get(obstacle)?;
            Some(Error::Blocked { index: obstacle, obstacle: found })
        };
        match error {
            Error::NoAdmissibleCandidate { .. } => blocked().unwrap_or(error),
            _ => error,
        }
    }
}

/// The error when nothing is admissible: limits that no candidate meets name the
/// shortest tau that some candidate would.
fn no_candidate(candidates: &[Candidate], length_factor: f64, tau: f64) -> Error {
    let assessed = || candidates.iter().filter_map(Candidate::assessed);
    let over = assessed()
        .filter_map(|a| match a.verdict {
            Verdict::OverLimits { minimum_tau, bound } => Some((minimum_tau, bound)),
            _ => None,
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((minimum_tau, bound)) = over {
        return Error::TauTooShort { tau, minimum_tau, bound };
    }
    let count = |verdict| assessed().filter(|a| a.verdict == verdict).count();
    Error::NoAdmissibleCandidate {
        singular: candidates.len() - assessed().count(),
        wrong_direction: count(Verdict::WrongDirection),
        too_long: count(Verdict::TooLong),
        near_cusp: count(Verdict::NearCusp),
        length_factor,
    }
}
