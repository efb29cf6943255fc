//! The pose regulator: a plan made at the start, then a tracker driving the controlled
//! point along it (or a baseline of METHOD.md 13: the tracker's reference robot along
//! it, or the stabiliser, which plans nothing), optionally replanned from the measured
//! pose mid-run (`Replanning`). The FMU and the native simulator both run exactly this.

use crate::control::controller::Controller;
use crate::control::identification::{Displacement, Identification, Identifier, Turning, MIN_OFFSET};
use crate::control::sample::Sample;
use crate::numerics::geometry::{frame, wrap, Direction, Pose, Vec2};
use crate::planning::candidate::Assessed;
use crate::planning::error::Error;
use crate::planning::obstacles::{over, Surroundings};
use crate::planning::options::{DirectionMode, PlannerKind, Target};
use crate::planning::planner::{plan_along_clear_of, plan_continuing_clear_of, replan_turned, Plan};
use crate::planning::reference::{Reference, Shape};
use crate::planning::route::plan_course;
use crate::robot::command::Command;
use crate::robot::limits::{Limited, Limits};
use crate::robot::virtual_point::VirtualPoint;
use crate::robot::wheels::Wheels;
use crate::runtime::config::{Config, Replanning, ERROR_SPACING, FINAL_DISTANCE, FINAL_WINDOW};
use crate::runtime::legs::{forced, leg_at, run_in, split, Leg, RunIn};
use crate::runtime::settling::{
    Settling, Shift, Terminal, PARK_RANGE, PARK_REACH, PARK_TURN, SHIFT_AFTER, SHIFT_LEAST, SHIFT_MOST, TERMINAL_RATE,
    TERMINAL_REACH,
};
use serde::{Deserialize, Serialize};

/// What triggered a replan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cause {
    /// `Replanning::period` elapsed since the last plan.
    Period,
    /// The tracking error exceeded `Replanning::error`.
    Error,
    /// The identified turning point moved by more than MIN_OFFSET from the one the plan
    /// was made for.
    Identified,
    /// The goal or its arrival time changed (`Regulator::retarget`).
    Goal,
}

/// A replan the regulator attempted: why, the tracking error |z - z_d| (m) it started
/// from, and the new plan (its candidates those the replan assessed) or why none was
/// made (the current plan was kept).
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    /// When (s).
    pub t: f64,
    pub cause: Cause,
    pub error: f64,
    /// The turning-point offset c (m) the plan is for (`Identifier`).
    pub offset: f64,
    pub plan: Result<Plan, Error>,
    /// The straight run-in the plan leads to, when the attempt splits it off the last
    /// leg (`RunIn`); the plan then ends at its start.
    pub run_in: Option<RunIn>,
}

/// Tracking errors beyond this (m) are clipped to it in the commands, and the integral
/// states hold while they last: a pose sample far off the plan (a glitch, a jump) must
/// not wind the integrals up for the rest of the run. (The paper's push peaks at 12 cm.)
pub const MAX_CORRECTION: f64 = 1.0;
/// A squared error under which |e| is surely below MAX_CORRECTION.
const NEAR_LIMIT: f64 = 0.98 * MAX_CORRECTION * MAX_CORRECTION;

/// The tracking quantities at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tracking {
    /// The pose tracked with, as given (not moved to the turning point).
    pub pose: Pose,
    /// The controlled point z (m).
    pub z: Vec2,
    /// The reference z_d (m).
    pub z_d: Vec2,
    /// What the tracker sees: e = z - z_d, clipped to MAX_CORRECTION.
    pub sample: Sample,
    /// |z - z_d| exceeded MAX_CORRECTION.
    pub clipped: bool,
    /// The errors the terminal law corrects, when it is due (`Settling`), or the
    /// parking's (`Regulator::parking`).
    pub terminal: Option<Settling>,
    /// The controlled point's motion direction on the leg tracked: a route's next leg
    /// may take the other (`Regulator::advance` switches to it).
    pub direction: Direction,
    /// The command for this state, within the limits (`Regulator::command`), computed
    /// once: the step's advance needs it again (the rate limits, the identification).
    pub sent: Command,
    /// A limit changed the command (the integral states hold over the step).
    pub limit_active: bool,
}

/// What the controller steers by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Guide {
    /// The route's legs in time order (`planning::route`; one without waypoints).
    Route(Vec<Leg>),
    /// The goal pose itself: the stabiliser plans nothing.
    Goal(Pose),
}

/// A regulator with its plan (if its controller follows one) and its controller state.
///
/// With `Config::identify` on it identifies the vehicle (`control::identification`)
/// from the poses it tracks with and the commands it sends, and uses an estimate only
/// once it is significant (`Identifier::offset`, `Identifier::gain`): then
/// - the offset c: it replans (`Cause::Identified`, as `replan_if_due` replans) from the
///   turning point, the pose moved c back along the heading, to the goal moved the same
///   way, so the reported point still ends on the goal; from then on it tracks the
///   turning point. The plan then is a unicycle's plan again, with the virtual point at
///   l ahead of the point the vehicle really turns about. It replans again whenever the
///   estimate moves by MIN_OFFSET from the c planned for (not in the final window, as
///   any replan; not for the paper's planner's controlled-point paths nor for the
///   stabiliser, which keep c = 0). The first such replan of the last leg also splits
///   it: a plan to a straight run-in, and the run-in to the goal (`RunIn`); every leg is
///   tracked for the offset it was planned for (`Leg::offset`);
/// - the gain g: every omega command is divided by g before the limits.
///
/// On a vehicle whose offset is used, or was when the route's run-in was planned, the
/// terminal law (`Settling`) does not act: turning on the spot moves a skid steer by
/// centimetres (docs/real_vehicles.md 5 to 7); after the arrival such a vehicle parks
/// instead (`Regulator::parking`).
///
/// Below the thresholds nothing is used and no operation differs from a regulator
/// without identification: an ideal unicycle's runs stay the same to the bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Regulator {
    guide: Guide,
    /// The controlled point the controller's state is for: the direction of the leg
    /// last advanced on.
    point: VirtualPoint,
    controller: Controller,
    target: Target,
    limits: Limits,
    /// The wheels of the wheel-speed limit.
    wheels: Wheels,
    /// The last command and the step after it (s), which the rate limits start from;
    /// `None` until the first step (and always without limits).
    previous: Option<(Command, f64)>,
    /// When the last plan was made or a replan attempted (s).
    planned_at: f64,
    /// The replans failed since the last that made a plan: the next one's fallback frame
    /// is that many frames on (`planner::replan_turned`).
    failed: usize,
    /// Where the terminal law settles, when it applies (PIC or STC, a sensor whose
    /// position is noisy).
    terminal: Option<Terminal>,
    /// The vehicle's identification; `None` with `Config::identify` off, for the
    /// baselines (the Kanayama tracker and the stabiliser reproduce their literature), and
    /// with the paper's planner: it reproduces the paper's method, and its controlled-point paths
    /// are never replanned from a turning point. (Its time-varying-disturbance scenario
    /// also showed the gain fit's closed-loop bias: the tracker's compensation of d2(t)
    /// correlates the omega sent with the turn rate, and read as a gain.)
    identifier: Option<Identifier>,
    /// The identification fits the sensor's samples (`identify`), not the poses tracked
    /// with: with a filtered estimate (`Config::estimator` not exact) those move as the
    /// filter's model predicts between samples, the unicycle before the fits are used.
    sampled: bool,
    /// The terminal law's sideways shift, once decided (`Shift`).
    shift: Option<Shift>,
    /// The run's start time t0 (s): a new goal's tau counts from it (`retarget`).
    start_time: f64,
}

impl Regulator {
    /// The regulator for `plan`, which `planner::plan` made with the same `config`; the
    /// stabiliser ignores it (`Regulator::start` makes none for it).
    pub fn new(config: &Config, plan: &Plan) -> Regulator {
        Regulator::build(config, std::slice::from_ref(plan), &[config.goal], plan.reference.t0)
    }

    /// Plans from `start` at `t0` when the controller follows a path, through the
    /// waypoints of `config.course` and around its obstacles (`planning::route::plan_course`),
    /// and builds the regulator; the plans of the legs (none for the stabiliser, one
    /// without waypoints and via-poses). The values are taken as they are:
    /// `parameters::start` checks them first.
    pub fn start(config: &Config, start: Pose, t0: f64) -> Result<(Regulator, Vec<Plan>), Error> {
        if !config.controller.plans() {
            return Ok((Regulator::build(config, &[], &[], t0), Vec::new()));
        }
        let (goals, plans): (Vec<Pose>, Vec<Plan>) =
            plan_course(&config.request(start, t0), &config.course)?.into_iter().unzip();
        Ok((Regulator::build(config, &plans, &goals, t0), plans))
    }

    /// The regulator following `plans`, the legs of a route to the goal through the
    /// waypoints of `config.course` and via-poses around its obstacles, each ending on
    /// its pose of `goals` (the last, or the only one, on the goal).
    fn build(config: &Config, plans: &[Plan], goals: &[Pose], t0: f64) -> Regulator {
        let plans = if config.controller.plans() { plans } else { &[] };
        let legs = plans.iter().zip(goals).map(|(p, &goal)| Leg::of(p, goal, p.reference.tau, 0.0)).collect();
        let first = plans.first();
        Regulator {
            guide: if plans.is_empty() { Guide::Goal(config.goal) } else { Guide::Route(legs) },
            point: VirtualPoint { l: config.l, direction: first.map_or(Direction::Forward, |p| p.chosen.spec.pass) },
            controller: Controller::new(config.tracker_gains()),
            // the heading-exact reference and the baselines put the axle centre on the goal
            target: match (config.planner.kind, config.controller.steers_virtual_point()) {
                (PlannerKind::Paper, true) => config.planner.target,
                _ => Target::Axle,
            },
            limits: config.planner.limits,
            wheels: config.wheels,
            previous: None,
            planned_at: first.map_or(0.0, |p| p.reference.t0),
            failed: 0,
            terminal: {
                let sigma = config.estimator.sigma_xy;
                let reach = TERMINAL_REACH * sigma;
                let applies = config.controller.steers_virtual_point() && reach > 0.0;
                let (least, most) = (SHIFT_LEAST * sigma, SHIFT_MOST * sigma);
                applies.then_some(Terminal { goal: config.goal, reach, least, most })
            },
            identifier: (config.identify == Identification::On
                && config.planner.kind == PlannerKind::HeadingExact
                && config.controller.steers_virtual_point())
            .then(|| {
                if config.estimator.is_exact() {
                    Identifier::default()
                } else {
                    Identifier::sampled(config.estimator.sigma_theta)
                }
            }),
            sampled: !config.estimator.is_exact(),
            shift: None,
            start_time: t0,
        }
    }

    /// Replans from `pose` at `t` when it is due: `config.replan.period` elapsed since the
    /// last plan, or the tracking error |z - z_d| exceeds `config.replan.error` (at least
    /// ERROR_SPACING after the last attempt); never in the final window (FINAL_WINDOW,
    /// FINAL_DISTANCE), nor for the stabiliser, nor for the paper's planner's paths of
    /// the controlled point (`Shape::ControlledPoint`): their final heading is left to
    /// the zero dynamics from the pose planned from, which a replan mid-run changes (in
    /// the native loop the heading ended up to 14 deg off); the heading-exact planner's
    /// and the tracker's paths carry the heading in their tangent. `None` when no replan
    /// was due, else the attempt.
    ///
    /// The new plan (`planner::replan_clear_of`: `config.course`'s obstacles are kept
    /// clear of) runs from the pose at t to the same goal at the same arrival time, in
    /// the same motion direction (a flip mid-run would be a cusp),
    /// continuing the reference's speed and acceleration (`reference::Law::Continued`). Its path starts
    /// where the robot is, so the tracking error drops to about 0 (exactly 0 with the
    /// heading-exact planner's zero-mismatch cubic) and the commands change only by the
    /// error correction they no longer need. The controller's integral states are kept:
    /// PIC's xi estimates the disturbance, which a new path does not change. A failed
    /// replan (no admissible candidate) keeps the current plan: the run goes on, the
    /// error is the caller's to log.
    pub fn replan_if_due(&mut self, config: &Config, t: f64, pose: &Pose) -> Option<Attempt> {
        let attempt = self.replan_due(config, t, pose)?;
        self.adopt(&attempt);
        Some(attempt)
    }

    /// The replan `replan_if_due` would make, without making it: an FMU decides at a
    /// communication point, whose inputs a master may still set again, and adopts it
    /// when it steps.
    #[inline]
    pub fn replan_due(&self, config: &Config, t: f64, pose: &Pose) -> Option<Attempt> {
        // the common case first, cheap enough to inline into every communication point
        let planned_for = self.offset_at(t);
        let identified =
            self.identifier.as_ref().map(|i| i.turning().offset).filter(|c| (c - planned_for).abs() > MIN_OFFSET);
        if config.replan.is_off() && identified.is_none() {
            return None;
        }
        self.replan_attempt(config, t, pose, identified)
    }

    /// `replan_due` past its common case; `identified`: the turning-point offset c (m)
    /// when it moved by more than MIN_OFFSET from the one planned for.
    fn replan_attempt(&self, config: &Config, t: f64, pose: &Pose, identified: Option<f64>) -> Option<Attempt> {
        let Guide::Route(legs) = &self.guide else { return None };
        let k = leg_at(legs, t);
        let leg = &legs[k];
        let Leg { reference, path, goal, tau, .. } = leg;
        if reference.shape == Shape::ControlledPoint {
            return None;
        }
        // a leg's own arrival and goal: never across a waypoint
        let arrival = reference.t0 + reference.tau;
        let near = (pose.position() - goal.position()).norm() < FINAL_DISTANCE * config.l;
        if arrival - t < FINAL_WINDOW * tau || near {
            return None;
        }
        let Replanning { period, error } = config.replan;
        let since = t - self.planned_at;
        let identified_due = identified.is_some() && since >= ERROR_SPACING && !leg.run_in;
        // the relative margin makes sampled times like 0.9999999 s count as 1 s
        let period_due = period > 0.0 && since >= period * (1.0 - 1e-9);
        let error_may_be_due = error > 0.0 && since >= ERROR_SPACING;
        // the tracking error only where a replan can be due: not at every point of a
        // replan period
        if !(identified_due || period_due || error_may_be_due) {
            return None;
        }
        let tracking = self.track(t, pose);
        let e = (tracking.z - tracking.z_d).norm();
        let cause = if identified_due {
            Cause::Identified
        } else if period_due {
            Cause::Period
        } else if e > error {
            Cause::Error
        } else {
            return None;
        };
        let offset = identified.filter(|_| cause == Cause::Identified).unwrap_or(leg.offset);
        let start = pose.moved_back(offset);
        let (motion, among) = (reference.continuation(t), Surroundings::of(&config.course));
        // the first use of an offset on the last leg ends it with a straight run-in
        let split = cause == Cause::Identified && k + 1 == legs.len() && !leg.run_in && offset != 0.0;
        let mut request = config.request(start, t);
        let (plan, run_in) = match split.then(|| run_in(&request, leg, offset, &motion, &among, self.failed)).flatten()
        {
            Some(Ok((plan, run_in))) => (Ok(plan), Some(run_in)),
            Some(Err(error)) => (Err(error), None),
            None => {
                request.goal = goal.moved_back(offset);
                request.tau = arrival - t;
                request.options.direction_mode = forced(path.spec.pass);
                (replan_turned(&request, path, &motion, &among, self.failed), None)
            }
        };
        Some(Attempt { t, cause, error: e, offset, plan, run_in })
    }

    /// Takes the attempt's plan, if it made one, and its run-in; the next attempt counts
    /// from it either way.
    pub fn adopt(&mut self, attempt: &Attempt) {
        self.planned_at = attempt.t;
        self.failed = if attempt.plan.is_ok() { 0 } else { self.failed.saturating_add(1) };
        if let (Ok(plan), Guide::Route(legs)) = (&attempt.plan, &mut self.guide) {
            let k = leg_at(legs, attempt.t);
            let Leg { goal, tau, run_in, .. } = legs[k];
            match &attempt.run_in {
                Some(run_in) => split(legs, k, plan, run_in, attempt.offset),
                None => legs[k] = Leg { run_in, ..Leg::of(plan, goal, tau, attempt.offset) },
            }
        }
    }

    /// The turning-point offset c (m) the leg running at `t` was planned for.
    #[inline]
    fn offset_at(&self, t: f64) -> f64 {
        match &self.guide {
            Guide::Route(legs) => legs[leg_at(legs, t)].offset,
            Guide::Goal(_) => 0.0,
        }
    }

    /// Plans to the goal and arrival of `config` (its goal; tau counted from the run's
    /// start time, so the arrival is t0 + tau in absolute time) from `pose` at `t`, and
    /// follows the new plan; `None` for the stabiliser, which steers to the new goal.
    /// While the last leg runs (always without waypoints), the new path starts at the
    /// pose and continues the reference's motion (`planner::plan_continuing`,
    /// `Law::Continued`): in the running direction while the reference moves (the other
    /// would reverse v at once), in either when no path fits that way or the reference
    /// is at rest (after the arrival). Before it, the route's waypoints stay as planned
    /// (the robot stops at each) and only the last leg, not begun yet, is planned again,
    /// from the last waypoint at rest. The new path keeps clear of `config.course`'s
    /// obstacles (`planner::plan_continuing_clear_of`), with no via-pose: it continues
    /// the running motion, which a via-pose, reached at rest, would stop; where every
    /// candidate collides the change is refused naming the obstacle (`Error::Blocked`),
    /// as is a new goal over one (`Error::OverGoal`). An arrival less than FINAL_WINDOW
    /// tau after the new path's start is refused, as any planning failure, with
    /// `Error::GoalChange` naming the change; the regulator is then unchanged.
    pub fn retarget(&mut self, config: &Config, t: f64, pose: &Pose) -> Result<Option<Plan>, Error> {
        let changed = |error| Error::GoalChange { t, error: Box::new(error) };
        let among = Surroundings::of(&config.course);
        if let Some(index) = over(&config.goal, among.obstacles, among.robot_radius) {
            return Err(changed(Error::OverGoal { index, obstacle: among.obstacles[index] }));
        }
        let Guide::Route(legs) = &mut self.guide else {
            self.guide = Guide::Goal(config.goal);
            return Ok(None);
        };
        // a run-in not begun goes with the goal it led to: the leg before it ends the route again
        let now = leg_at(legs, t);
        let dropped = legs.len() > 1 && legs[legs.len() - 1].run_in && now + 1 < legs.len();
        let (last, arrival) = (legs.len() - 1 - usize::from(dropped), self.start_time + config.tau);
        let offset = legs[last].offset;
        let goal = config.goal.moved_back(offset);
        let running = now == last;
        // the last leg starts at the change, or at the last waypoint
        let (start, from) = match running {
            true => (pose.moved_back(offset), t),
            false => (legs[last - 1].goal.moved_back(offset), legs[last].reference.t0),
        };
        let least = FINAL_WINDOW * config.tau;
        if arrival.is_nan() || arrival - from < least {
            return Err(changed(Error::ArrivalTooSoon { arrival, from, least }));
        }
        let mut request = config.request(start, from);
        (request.goal, request.tau) = (goal, arrival - from);
        let plan = match running {
            true => {
                let reference = &legs[last].reference;
                let motion = reference.continuation(t);
                let mut ahead = request;
                ahead.options.direction_mode = forced(reference.direction);
                let moving = motion.speed > 0.0 && request.options.direction_mode == DirectionMode::Auto;
                let kept = moving.then(|| plan_continuing_clear_of(&ahead, &motion, &among).ok()).flatten();
                kept.map_or_else(|| plan_continuing_clear_of(&request, &motion, &among), Ok).map_err(changed)?
            }
            false => plan_along_clear_of(&request, &among)
                .map_err(|e| changed(Error::Leg { leg: last + 1, legs: last + 1, error: e.into() }))?,
        };
        // the leg's duration from its start: the final window's share (a leg before a run-in
        // ends it earlier by the run-in's duration, and starts when the leg it was split from did)
        legs.truncate(last + 1);
        let leg = &mut legs[last];
        let begin = if running { leg.reference.t0 + leg.reference.tau - leg.tau } else { from };
        *leg = Leg::of(&plan, config.goal, arrival - begin, offset);
        // on an identified vehicle the new goal is reached by a run-in too, when it fits
        let motion = leg.reference.continuation(t);
        let split_off = (running && offset != 0.0).then(|| run_in(&request, leg, offset, &motion, &among, 0)).flatten();
        let plan = match split_off {
            Some(Ok((approach, straight))) => {
                split(legs, last, &approach, &straight, offset);
                approach
            }
            _ => plan,
        };
        if let Some(terminal) = self.terminal.as_mut() {
            terminal.goal = config.goal;
        }
        self.shift = None;
        (self.planned_at, self.failed) = (t, 0);
        Ok(Some(plan))
    }

    /// The tracking quantities at `t`: for PIC and STC of the controlled point and
    /// z_d, for the tracker of the axle centre and the reference robot's, for the
    /// stabiliser of the axle centre and the goal (whose distance, part of its law, is
    /// never clipped).
    pub fn track(&self, t: f64, pose: &Pose) -> Tracking {
        self.track_estimated(t, pose, None)
    }

    /// As `track`, from a pose estimate with its estimated disturbances (d1 m/s, d2
    /// rad/s), which the terminal law cancels (`Settling`); without them it holds the
    /// tracker's own estimate, which for STC (q, integrating sign(e) at k2) is coarser
    /// than a filter's.
    pub fn track_estimated(&self, t: f64, given: &Pose, disturbance: Option<(f64, f64)>) -> Tracking {
        self.tracking(t, given, disturbance)
    }

    /// `track_estimated` written over `out`: built there field by field, where a returned
    /// value is built on the stack and copied (the macro step's hot path; the copy's loads
    /// wait for the stores just made).
    #[inline(never)]
    pub fn track_into(&self, out: &mut Tracking, t: f64, given: &Pose, disturbance: Option<(f64, f64)>) {
        *out = self.tracking(t, given, disturbance);
    }

    #[inline(always)]
    fn tracking(&self, t: f64, given: &Pose, disturbance: Option<(f64, f64)>) -> Tracking {
        // the leg running at t, found once: its offset moves the pose, its reference gives z_d
        let leg = match &self.guide {
            Guide::Route(legs) => Ok(&legs[leg_at(legs, t)]),
            Guide::Goal(goal) => Err(goal),
        };
        // moving back keeps the heading: its axes serve both
        let axes = frame(given.theta);
        let pose = &given.moved_back_along(leg.map_or(0.0, |leg| leg.offset), axes.0);
        let mut point = self.point;
        let (z, z_d, z_d_dot, (heading, turn_rate)) = match leg {
            Ok(Leg { reference, path, .. }) => {
                point.direction = path.spec.pass;
                let (z_d, z_d_dot) = reference.at(t);
                match self.controller.gains().kind().steers_virtual_point() {
                    // PIC and STC steer by z_d' alone: no reference heading to compute
                    true => (point.point_along(pose, axes.0), z_d, z_d_dot, (0.0, 0.0)),
                    false => (pose.position(), z_d, z_d_dot, reference.heading(t)),
                }
            }
            Err(goal) => (pose.position(), goal.position(), Vec2::ZERO, (goal.theta, 0.0)),
        };
        let e = z - z_d;
        // |e| only where it may exceed the limit: under 0.98 m^2 the root is below 1 m
        let far = e.norm_squared() > NEAR_LIMIT && matches!(self.guide, Guide::Route(_));
        let distance = if far { e.norm() } else { 0.0 };
        let clipped = far && distance > MAX_CORRECTION;
        let e = if clipped { e * (MAX_CORRECTION / distance) } else { e };
        let sample = Sample { theta: pose.theta, e, z_d_dot, heading, turn_rate, axes };
        let direction = point.direction;
        let terminal = self.settling(t, given, pose, &sample, direction, disturbance);
        let Limited { command, active } = self.limited(terminal.as_ref(), direction, &sample);
        Tracking { pose: *given, z, z_d, sample, clipped, terminal, direction, sent: command, limit_active: active }
    }

    /// The terminal law's errors at `t` from `pose`, when it is due (`Settling`).
    fn settling(
        &self,
        t: f64,
        given: &Pose,
        pose: &Pose,
        sample: &Sample,
        direction: Direction,
        disturbance: Option<(f64, f64)>,
    ) -> Option<Settling> {
        // the final goal only: after the last leg's arrival
        let last = self.last_leg()?;
        // a skid steer parks instead (`Regulator`'s doc)
        let parks = self.parks(last);
        if !parks && self.terminal.is_none() {
            return None;
        }
        let arrival = last.reference.t0 + last.reference.tau;
        if t < arrival {
            return None;
        }
        if parks {
            return self.parking(given, sample.axes.0, &last.goal);
        }
        let Terminal { goal, reach, least, most } = self.terminal?;
        let offset = self.regulated_point(pose) - goal.position();
        let goal_axes = frame(goal.theta);
        // decided once, at the first point near the goal SHIFT_AFTER after the arrival
        // (amplitude 0: none); near is then measured from the shift's reference
        let decided = self.shift.is_some();
        let shift = self.shift.or_else(|| {
            let lateral = goal_axes.1.dot(offset);
            let due = t >= arrival + SHIFT_AFTER && self.target == Target::Axle;
            let lateral = if lateral.abs() > least { lateral } else { 0.0 };
            due.then(|| Shift::removing(lateral, t, most))
        });
        let (reference_along, reference_heading, feed) = shift.map_or((0.0, 0.0, Command::default()), |s| s.at(t));
        let from_reference = offset - goal_axes.0 * reference_along;
        // a pose that is not finite is not near
        let near = match decided {
            true => from_reference.norm() < reach,
            false => offset.norm() < reach,
        };
        if !near {
            return None;
        }
        let hold = match disturbance {
            Some((d1, d2)) => Command { v: -d1 + feed.v, omega: -d2 + feed.omega },
            None => {
                let own = self.output(direction, &Sample { e: Vec2::ZERO, z_d_dot: Vec2::ZERO, ..*sample });
                Command { v: own.v + feed.v, omega: own.omega + feed.omega }
            }
        };
        let along = sample.axes.0.dot(from_reference);
        Some(Settling { along, heading: wrap(wrap(pose.theta - goal.theta) - reference_heading), hold, shift })
    }

    /// The errors a parking vehicle (`Regulator::parks`) corrects at `given` (the pose as
    /// reported, `heading` its u(theta), which the tracker has computed already) after
    /// the arrival on `goal`, as the terminal law does with no command
    /// held: its along error beyond PARK_REACH and its heading error beyond PARK_TURN,
    /// its lateral offset left; none of them, `Settling::PARKED`. `None` (tracked)
    /// beyond PARK_RANGE, or TERMINAL_REACH sigma_xy if farther: pushed away, or not
    /// there yet.
    fn parking(&self, given: &Pose, heading: Vec2, goal: &Pose) -> Option<Settling> {
        let offset = given.position() - goal.position();
        let range = self.terminal.map_or(PARK_RANGE, |t| t.reach.max(PARK_RANGE));
        // a pose that is not finite is not near
        let near = offset.norm_squared() <= range * range;
        if !near {
            return None;
        }
        let along = heading.dot(offset);
        let heading = wrap(given.theta - goal.theta);
        Some(Settling {
            along: if along.abs() > PARK_REACH { along } else { 0.0 },
            heading: if heading.abs() > PARK_TURN { heading } else { 0.0 },
            ..Settling::PARKED
        })
    }

    /// Commands for the tracking state, within the limits (`Tracking::sent`, computed
    /// when it was tracked); does not change the regulator. The rate limits take the last
    /// step's h, as the next is not known yet (a master's steps rarely change); at the
    /// first point only the speed limits apply.
    #[inline]
    pub fn command(&self, tracking: &Tracking) -> Command {
        tracking.sent
    }

    /// The command for a state's terminal law, direction and sample (`Tracking`), within
    /// the limits.
    fn limited(&self, terminal: Option<&Settling>, direction: Direction, sample: &Sample) -> Limited {
        let mut w = match terminal {
            None => self.output(direction, sample),
            Some(&Settling { along, heading, hold, .. }) => {
                Command { v: hold.v - TERMINAL_RATE * along, omega: hold.omega - TERMINAL_RATE * heading }
            }
        };
        // a gain used is at least MIN_GAIN_CHANGE off 1 (`Identifier::gain`)
        if let Some(g) = self.identifier.as_ref().map(|i| i.turning().gain).filter(|&g| g != 1.0) {
            w.omega /= g;
        }
        match self.limits.any() {
            true => self.limits.apply(w, self.previous, &self.wheels),
            false => Limited { command: w, active: false },
        }
    }

    /// Advances the controller over a step of `h` seconds that starts at `tracking`; the
    /// integral states hold while the error is clipped or a limit is active (conditional
    /// integration: a limited command no longer follows the states, so integrating would
    /// only wind them up, and holding them needs no gain of its own as back-calculation
    /// would). Records the command and h for the next rate limit.
    ///
    /// On the first sample of a leg in the other direction it first switches the
    /// controlled point and the controller's state to it (`Controller::redirected`).
    pub fn advance(&mut self, tracking: &Tracking, h: f64) {
        if tracking.direction != self.point.direction {
            (self.controller, self.point) = self.switched(tracking.direction, &tracking.sample);
        }
        let mut limited = false;
        // what was sent matters only to the limits and the identification
        if self.limits.any() {
            (limited, self.previous) = (tracking.limit_active, Some((tracking.sent, h)));
        }
        // as the integral states, the fits hold while the pose is far off the plan
        match (self.identifier.as_mut().filter(|_| !self.sampled), tracking.clipped) {
            (Some(identifier), false) => {
                identifier.observe(tracking.pose, tracking.sample.axes.0, tracking.sent.omega, h)
            }
            (Some(identifier), true) => identifier.interrupt(),
            (None, _) => {}
        }
        match tracking.terminal {
            None if !tracking.clipped && !limited => self.controller.advance(&self.point, &tracking.sample, h),
            Some(Settling { shift: Some(shift), .. }) => self.shift = Some(shift),
            _ => {}
        }
    }

    /// Fits the motion measured between two samples the estimator used
    /// (`Estimator::sampled`), with a sensor that is not exact; the samples the filter's
    /// gate refused are left out, and no motion spans a reset.
    pub fn identify(&mut self, measured: &Displacement) {
        if let Some(identifier) = self.identifier.as_mut().filter(|_| self.sampled) {
            identifier.fit(measured);
        }
    }

    /// The controller's commands for `sample` with the controlled point in `direction`:
    /// with its own state, or on the first sample of a leg in the other direction
    /// (before `advance` switches to it) as they will be there.
    fn output(&self, direction: Direction, sample: &Sample) -> Command {
        if direction == self.point.direction {
            return self.controller.output(&self.point, sample);
        }
        let (controller, point) = self.switched(direction, sample);
        controller.output(&point, sample)
    }

    /// The controller and its controlled point for the other `direction`.
    fn switched(&self, direction: Direction, sample: &Sample) -> (Controller, VirtualPoint) {
        let point = VirtualPoint { direction, ..self.point };
        (self.controller.redirected(&self.point, &point, sample), point)
    }

    /// The planned arrival (s, absolute): the last leg's, which replans keep and a goal
    /// change moves (`Config::tau` after the start time, or with tau = 0 the earliest the
    /// limits allow); `None` for the stabiliser.
    pub fn arrival(&self) -> Option<f64> {
        self.reference().map(|r| r.t0 + r.tau)
    }

    /// Whether the vehicle parks after the arrival (`Regulator::parking`) on `last`, the
    /// route's last leg: its identified offset is used, or was when that leg was split
    /// off for the run-in (at rest the fit
    /// can fall below its thresholds). Not on a gain alone: a unicycle whose actuators
    /// lag reads one, and where a real disturbance acts the commands at rest must cancel it.
    fn parks(&self, last: &Leg) -> bool {
        self.turning().offset != 0.0 || last.run_in
    }

    /// The route's last leg, which ends on the goal; `None` for the stabiliser.
    fn last_leg(&self) -> Option<&Leg> {
        match &self.guide {
            Guide::Route(legs) => legs.last(),
            Guide::Goal(_) => None,
        }
    }

    /// The chosen path of the last leg (the only one without waypoints); `None` for the
    /// stabiliser.
    pub fn path(&self) -> Option<&Assessed> {
        self.last_leg().map(|leg| &leg.path)
    }
    /// The reference of the last leg (the only one without waypoints).
    pub fn reference(&self) -> Option<&Reference> {
        self.last_leg().map(|leg| &leg.reference)
    }
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
    pub fn virtual_point(&self) -> &VirtualPoint {
        &self.point
    }

    /// The identification's fits as they stand (`Identifier::estimates`): the
    /// turning-point offset c (m) and the omega gain g; (0, 1) with it off.
    pub fn identified(&self) -> (f64, f64) {
        self.identifier.as_ref().map_or((0.0, 1.0), |i| i.estimates())
    }

    /// The vehicle as identified and used (`Identifier::turning`), which the estimator
    /// predicts with; the unicycle with identification off.
    #[inline]
    pub fn turning(&self) -> Turning {
        self.identifier.as_ref().map_or(Turning::UNICYCLE, |i| i.turning())
    }

    /// The point that must end on the goal position: z, or the axle centre.
    pub fn regulated_point(&self, pose: &Pose) -> Vec2 {
        match self.target {
            Target::VirtualPoint => self.point.point(pose),
            Target::Axle => pose.position(),
        }
    }
}
