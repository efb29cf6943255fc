//! PoseRegulator.fmu: plans when initialization ends, from the pose inputs as they stand
//! then, with tau counted from the experiment's start time (tau = 0: as early as the
//! limits allow, the output `arrival` says when); plans again at the first
//! communication point if the pose inputs differ there, and once more at the second if
//! the pose jumped by more than 1 m in the first step (a master that sets inputs only
//! before each step, or feeds its connectors' initial zeros first, gets the same run as
//! one that sets them during initialization); a pose that allows no plan keeps the plan
//! there is, and without one the outputs hold still until the first step, which is then
//! the error. Afterwards every communication point gives commands from the pose estimate
//! (the inputs themselves unless `pose_*` say otherwise; direct feedthrough), within the
//! limits, replanning from it when `replan_period` or `replan_error` says so or the
//! identified turning point moves (`identify`, on by default, the others off; `Regulator::replan_due`,
//! adopted by the step), and each step advances the tracker's integral state and the
//! estimate (METHOD.md sections 4 to 9, docs/real_vehicles.md; the baselines of section 13,
//! `controller` 3 and 4, have none, and 4 plans nothing). The goal and tau are tunable: a
//! change between steps plans from the estimate at the next communication point to arrive
//! at t0 + tau (`Regulator::retarget`), or is the error naming why no plan fits. Waypoints
//! and obstacles are String parameters (`posereg::parameters::course`); the output
//! `clearance` is the robot's circle's distance to the nearest obstacle at the estimate. Its parameters and
//! inputs are the core's descriptors (`posereg::parameters`).

use fmi2_export::{export_fmi2, Experiment, Failure, Log, Model, Outcome, Phase, Variable};
use posereg::numerics::geometry::wrap;
use posereg::parameters::codes::describe;
use posereg::parameters::table::{MEASURED_POSE, REGULATOR};
use posereg::planning::obstacles::nearest;
use posereg::runtime::regulator::{Attempt, Tracking, MAX_CORRECTION};
use posereg::{
    Assessed, Command, Config, Direction, Enumeration, Estimator, EstimatorSpec, Family, Pose, Regulator, PAPER_START,
};
use posereg_fmi::{variables, Causality, UNITS};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The outputs that describe the plan: they change only when it is made.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
struct Chosen {
    direction: i32,
    family: i32,
    phi: f64,
    frame_angle: f64,
    path_length: f64,
    /// The planned arrival time (s, absolute): t0 + tau of the reference.
    arrival: f64,
}

impl Chosen {
    fn of(regulator: &Regulator) -> Chosen {
        let path = regulator.path();
        Chosen {
            direction: path.map_or(0, |p| p.spec.pass.code()),
            family: path.map_or(0, |p| p.spec.family.code()),
            phi: path.map_or(0.0, Assessed::start_angle),
            frame_angle: path.map_or(0.0, |p| p.spec.frame),
            path_length: path.map_or(0.0, |p| p.length),
            arrival: regulator.arrival().unwrap_or(0.0),
        }
    }
}

/// The outputs at the current communication point.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Outputs {
    command: Command,
    /// `None` before a plan exists: the reference and z are then on the robot.
    tracking: Option<Tracking>,
    chosen: Chosen,
    /// The pose tracked with (the inputs themselves unless `pose_*` say otherwise) and
    /// the estimated disturbances (d1 m/s, d2 rad/s).
    estimate: Pose,
    disturbance: (f64, f64),
    /// The estimated error e of the omega gain (control::ekf::GAIN_PRIOR).
    gain_error: f64,
    /// The identification's fits: turning-point offset (m) and omega gain.
    identified: (f64, f64),
}

impl Outputs {
    /// The outputs at `time` from `estimate` with its `disturbance` and omega gain error,
    /// written in place (the macro step's hot path: no copy of the whole).
    fn track(
        &mut self,
        regulator: &Regulator,
        chosen: Chosen,
        time: f64,
        estimate: Pose,
        (disturbance, gain_error): ((f64, f64), f64),
    ) {
        let tracking = match &mut self.tracking {
            Some(tracking) => {
                regulator.track_into(tracking, time, &estimate, Some(disturbance));
                tracking
            }
            // the first point with a plan
            none => none.insert(regulator.track_estimated(time, &estimate, Some(disturbance))),
        };
        self.command = regulator.command(tracking);
        (self.chosen, self.estimate, self.disturbance, self.gain_error) = (chosen, estimate, disturbance, gain_error);
        self.identified = regulator.identified();
    }
}

/// A plan, the pose it was made from and the outputs that describe it.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Planned {
    regulator: Regulator,
    from: Pose,
    chosen: Chosen,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PoseRegulator {
    config: Config,
    pose: Pose,
    /// Made when initialization ends, remade at the first communication point if the
    /// pose inputs differ there.
    planned: Option<Planned>,
    /// The experiment's start time: tau counts from it.
    start_time: f64,
    /// The estimate of the pose from the inputs (`control::estimator`), restarted with
    /// every plan from scratch.
    estimator: Estimator,
    /// A replan decided at this communication point, which the step adopts (not part of
    /// the FMU state: a restored state recalculates it).
    #[serde(skip)]
    pending: Option<Box<(Attempt, Planned)>>,
    /// Steps taken (counted up to 2): the plan follows the pose inputs until the first
    /// step, and once more at the second communication point after a jump (`Late`).
    steps: u8,
    /// The goal or tau was tuned: the calculation that follows plans to it from the
    /// estimate at its communication point (`Regulator::retarget`). Set and cleared
    /// within one calculation of the layer, so never part of an FMU state.
    #[serde(skip)]
    goal_tuned: bool,
    out: Outputs,
}

impl Default for PoseRegulator {
    /// The pose inputs start at the Unicycle's default start, so that the defaults alone
    /// plan (`fmpy simulate PoseRegulator.fmu`).
    fn default() -> Self {
        PoseRegulator {
            config: Config::default(),
            pose: PAPER_START,
            planned: None,
            start_time: 0.0,
            estimator: Estimator::new(EstimatorSpec::default(), 0.0, PAPER_START),
            pending: None,
            steps: 0,
            goal_tuned: false,
            out: Outputs::default(),
        }
    }
}

/// Why a call failed: the core's error, or a step without a plan.
#[derive(Debug)]
pub enum Problem {
    Core(posereg::Error),
    Planning(posereg::Error),
    NotPlanned,
}

impl From<posereg::Error> for Problem {
    fn from(e: posereg::Error) -> Self {
        Problem::Core(e)
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Core(e) => write!(f, "{e}"),
            Problem::Planning(e) => write!(f, "cannot plan: {e}"),
            Problem::NotPlanned => write!(f, "no plan exists (initialization did not end with one)"),
        }
    }
}

impl PoseRegulator {
    fn plan(&self, start_time: f64) -> Result<Regulator, Problem> {
        let (regulator, _) = posereg::start(&self.config, self.pose, start_time).map_err(Problem::Planning)?;
        Ok(regulator)
    }

    /// Plans from the current pose and logs the plan and why it was made; the estimate
    /// starts again from the pose at `time`.
    fn replan(&mut self, why: &str, time: f64, log: &mut Log) -> Result<(), Problem> {
        let regulator = self.plan(self.start_time)?;
        self.estimator = Estimator::new(self.config.estimator, time, self.pose);
        let (x, y, theta, t0) = (self.pose.x, self.pose.y, self.pose.theta, self.start_time);
        match regulator.path() {
            Some(path) => log.event(format_args!(
                "planned {why} from ({x}, {y}, {theta} rad), t0 = {t0} s: {} path, phi = {:.1} deg, {:?}, {:.3} m, \
                 arrival at {} s",
                path.spec.family.label(),
                path.start_angle().to_degrees(),
                path.spec.pass,
                path.length,
                regulator.arrival().unwrap_or(t0 + self.config.tau)
            )),
            None => log.event(format_args!(
                "started {why} from ({x}, {y}, {theta} rad), t0 = {t0} s: the stabiliser steers to the goal \
                 without a plan"
            )),
        }
        self.planned = Some(Planned { chosen: Chosen::of(&regulator), regulator, from: self.pose });
        Ok(())
    }

    /// The replan due at `time` from the estimated pose (`replan_period`,
    /// `replan_error`; `Regulator::replan_due`), with the plan it leaves: adopted by the
    /// step, as the inputs may still be set again at this communication point.
    fn replan_due(&self, time: f64, estimate: Pose) -> Option<Box<(Attempt, Planned)>> {
        let planned = self.planned.as_ref()?;
        let attempt = planned.regulator.replan_due(&self.config, time, &estimate)?;
        let mut regulator = planned.regulator.clone();
        regulator.adopt(&attempt);
        let next = Planned { chosen: Chosen::of(&regulator), regulator, from: planned.from };
        Some(Box::new((attempt, next)))
    }

    /// Plans to the tuned goal and arrival (t0 + tau) from `estimate` at `time`, and logs
    /// it; a change no plan fits is the error, naming it (the plan stays as it was).
    fn retarget(&mut self, time: f64, estimate: Pose, log: &mut Log) -> Result<(), Problem> {
        let Some(planned) = self.planned.as_mut() else { return Ok(()) }; // the first plan takes the goal
        let plan = planned.regulator.retarget(&self.config, time, &estimate).map_err(posereg::Error::from)?;
        planned.chosen = Chosen::of(&planned.regulator);
        let (goal, arrival) = (self.config.goal, self.start_time + self.config.tau);
        let (x, y, theta) = (goal.x, goal.y, goal.theta);
        match plan {
            Some(plan) => log.event(format_args!(
                "planned for the goal change at t = {time} s to ({x}, {y}, {theta} rad), arrival at {arrival} s: {} \
                 path, phi = {:.1} deg, {:.3} m",
                plan.chosen.spec.family.label(),
                plan.chosen.start_angle().to_degrees(),
                plan.chosen.length
            )),
            None => log.event(format_args!(
                "the goal changed at t = {time} s to ({x}, {y}, {theta} rad): the stabiliser steers to it"
            )),
        }
        Ok(())
    }

    /// Logs a replan the step adopts; one that found no path kept the plan (an event,
    /// not an error).
    fn log_replan(attempt: &Attempt, estimate: Pose, log: &mut Log) {
        let Attempt { t, cause, error, offset, plan, run_in } = attempt;
        let (x, y, theta) = (estimate.x, estimate.y, estimate.theta);
        match plan {
            Ok(plan) => log.event(format_args!(
                "replanned ({cause:?}, |e| = {error:.3e} m) at t = {t} s from ({x}, {y}, {theta} rad), the turning \
                 point {offset} m behind: {} path, phi = {:.1} deg, {:.3} m{}",
                plan.chosen.spec.family.label(),
                plan.chosen.start_angle().to_degrees(),
                plan.chosen.length,
                run_in.as_ref().map_or(String::new(), |r| format!(
                    ", to a straight run-in from ({}, {}) at t = {} s",
                    r.from.x, r.from.y, r.plan.reference.t0
                )),
            )),
            Err(e) => log.event(format_args!(
                "no replan ({cause:?}, |e| = {error:.3e} m) at t = {t} s from ({x}, {y}, {theta} rad): {e}; keeping \
                 the plan"
            )),
        }
    }

    /// Before a plan exists: no motion, the reference on the robot.
    fn placeholder(&self) -> Outputs {
        Outputs { estimate: self.pose, identified: (0.0, 1.0), ..Outputs::default() }
    }

    /// The `clearance` output: of the robot's circle at the estimate, NO_OBSTACLE without
    /// obstacles (computed when read: with none, nothing is computed at all).
    fn clearance(&self) -> f64 {
        let course = &self.config.course;
        nearest(self.out.estimate.position(), &course.obstacles, course.robot_radius).map_or(NO_OBSTACLE, |(_, c)| c)
    }

    /// A position output: from the tracking, or the robot's position before a plan.
    fn position(&self, pick: fn(&Tracking) -> f64, unplanned: fn(&Pose) -> f64) -> f64 {
        self.out.tracking.as_ref().map_or_else(|| unplanned(&self.pose), pick)
    }
}

type V = Variable<PoseRegulator>;

/// The `clearance` output with no obstacle (m): FMI outputs are finite, and the admitted
/// positions and radii (within 1e6 m) keep every real clearance under 3e6 m, so this
/// value says "none" unmistakably.
const NO_OBSTACLE: f64 = 1e9;

impl Model for PoseRegulator {
    type Error = Problem;
    const NAME: &'static str = "PoseRegulator";
    const DESCRIPTION: &'static str = "Pose regulation in a chosen time (Becerra, Colunga, Romero 2018): \
        offline parabolic/cubic path planner and PIC or super-twisting tracking of a virtual point, with two \
        baselines for comparison (a Kanayama reference-robot tracker and an Aicardi polar stabiliser)";
    const DEFAULT_EXPERIMENT: Experiment = posereg_fmi::EXPERIMENT;
    const UNITS: &'static [fmi2_export::UnitSpec] = UNITS;
    const ABOUT: fmi2_export::About = posereg_fmi::ABOUT;
    const EVENTS: &'static str = "Log events: initialization, planning, state changes";

    fn variables() -> Vec<Variable<Self>> {
        let mut table: Vec<V> =
            variables(REGULATOR, Causality::Parameter, |m: &Self| &m.config, |m| &mut m.config).collect();
        table.extend(variables(MEASURED_POSE, Causality::Input, |m: &Self| &m.pose, |m| &mut m.pose));
        table.extend([
            V::output("v", "Linear velocity command").real_output("m/s", |m: &Self| m.out.command.v).feedthrough(),
            V::output("omega", "Angular velocity command")
                .real_output("rad/s", |m: &Self| m.out.command.omega)
                .feedthrough(),
            V::output("omega_left", "Left wheel speed of the commands (wheel_radius, track)")
                .real_output("rad/s", |m: &Self| m.config.wheels.speeds(m.out.command).left)
                .feedthrough(),
            V::output("omega_right", "Right wheel speed of the commands (wheel_radius, track)")
                .real_output("rad/s", |m: &Self| m.config.wheels.speeds(m.out.command).right)
                .feedthrough(),
            V::output("x_ref", "Reference z_d, x (3: the reference robot's axle; 4: the goal)")
                .real_output("m", |m: &Self| m.position(|t| t.z_d.x, |p| p.x)),
            V::output("y_ref", "Reference z_d, y (3: the reference robot's axle; 4: the goal)")
                .real_output("m", |m: &Self| m.position(|t| t.z_d.y, |p| p.y)),
            V::output("z1", "Controlled point z, x (3, 4: the axle centre)")
                .real_output("m", |m: &Self| m.position(|t| t.z.x, |p| p.x))
                .feedthrough(),
            V::output("z2", "Controlled point z, y (3, 4: the axle centre)")
                .real_output("m", |m: &Self| m.position(|t| t.z.y, |p| p.y))
                .feedthrough(),
            V::output("e1", "Position error z - z_d, x, clipped to 1 m (4: axle centre - goal, not clipped)")
                .real_output("m", |m: &Self| m.out.tracking.as_ref().map_or(0.0, |t| t.sample.e.x))
                .feedthrough(),
            V::output("e2", "Position error z - z_d, y, clipped to 1 m (4: axle centre - goal, not clipped)")
                .real_output("m", |m: &Self| m.out.tracking.as_ref().map_or(0.0, |t| t.sample.e.y))
                .feedthrough(),
            V::output("theta_error", "Wrapped heading error theta - theta_goal")
                // computed when read: it is rarely connected
                .real_output("rad", |m: &Self| wrap(m.pose.theta - m.config.goal.theta))
                .display_unit("deg")
                .feedthrough(),
            V::output(
                "direction",
                format!("Motion direction: {}, 0 not planned (yet, or 4 plans nothing)", describe(Direction::CHOICES)),
            )
            .integer_output(|m: &Self| m.out.chosen.direction)
            .discrete(),
            V::output(
                "family",
                format!("Chosen path: {}, 0 not planned (yet, or 4 plans nothing)", describe(Family::CHOICES)),
            )
            .integer_output(|m: &Self| m.out.chosen.family)
            .discrete(),
            V::output("phi", "Start tangent angle of the chosen path (world axes)")
                .real_output("rad", |m: &Self| m.out.chosen.phi)
                .display_unit("deg")
                .discrete(),
            V::output("frame_angle", "Turn alpha of the frame the chosen path was built in (0: the paper's)")
                .real_output("rad", |m: &Self| m.out.chosen.frame_angle)
                .display_unit("deg")
                .discrete(),
            V::output("path_length", "Length of the chosen path")
                .real_output("m", |m: &Self| m.out.chosen.path_length)
                .discrete(),
            V::output("arrival", "Planned arrival time t0 + tau (with tau = 0 the limits' earliest), 0 not planned")
                .real_output("s", |m: &Self| m.out.chosen.arrival)
                .discrete(),
            V::output("x_est", "Estimated x of the axle centre, tracked with (x itself when pose_* are 0)")
                .real_output("m", |m: &Self| m.out.estimate.x)
                .feedthrough(),
            V::output("y_est", "Estimated y of the axle centre, tracked with (y itself when pose_* are 0)")
                .real_output("m", |m: &Self| m.out.estimate.y)
                .feedthrough(),
            V::output("theta_est", "Estimated heading, tracked with (theta itself when pose_* are 0)")
                .real_output("rad", |m: &Self| m.out.estimate.theta)
                .display_unit("deg")
                .feedthrough(),
            V::output("d1_est", "Estimated disturbance on v (0 when pose_* are 0)")
                .real_output("m/s", |m: &Self| m.out.disturbance.0)
                .feedthrough(),
            V::output("d2_est", "Estimated disturbance on omega (0 when pose_* are 0)")
                .real_output("rad/s", |m: &Self| m.out.disturbance.1)
                .feedthrough(),
            V::output(
                "omega_gain_error_est",
                "Estimated error e of the omega gain the estimate turns with, (g + e) omega + d2_est: g is \
                 omega_gain_est once used (15 % off 1), else 1 (0 when pose_* are 0)",
            )
            .real_output("1", |m: &Self| m.out.gain_error)
            .feedthrough(),
            V::output(
                "turn_offset_est",
                "Identified offset of the axle centre ahead of the point the vehicle turns about (tracked with once \
                 above 1 cm; 0 when identify is 0)",
            )
            .real_output("m", |m: &Self| m.out.identified.0),
            V::output(
                "omega_gain_est",
                "Identified gain from the omega command to the turn rate (omega divided by it once 15 % off 1; 1 \
                 when identify is 0)",
            )
            .real_output("1", |m: &Self| m.out.identified.1),
            V::output(
                "clearance",
                format!(
                    "Distance from the robot's circle (robot_radius about the axle centre) at the estimated pose to \
                     the nearest obstacle, negative where they overlap; {NO_OBSTACLE:e} m with no obstacle"
                ),
            )
            .real_output("m", |m: &Self| m.clearance())
            .feedthrough(),
        ]);
        table
    }

    fn exit_initialization(&mut self, start_time: f64, log: &mut Log) -> Outcome<Problem> {
        self.start_time = start_time;
        match self.replan("when initialization ended", start_time, log) {
            Ok(()) => Ok(()),
            // masters that set no inputs during initialization, or their buffers' initial
            // zeros (the toolbox's container): the first communication point decides
            Err(e) => {
                log.event(format_args!(
                    "the pose inputs at the end of initialization allow no plan ({e}): planning at the first \
                     communication point"
                ));
                Ok(())
            }
        }
    }

    fn calculate(&mut self, time: f64, phase: Phase, log: &mut Log) -> Outcome<Problem> {
        match phase {
            Phase::Simulation => {
                let why = match (&self.planned, self.steps) {
                    (None, 0) => Some("at the first communication point"),
                    (Some(p), 0) if p.from != self.pose => {
                        Some("again at the first communication point (the pose inputs changed)")
                    }
                    // a master that gave its connectors' initial values at the first step
                    // (fmpy's simulate_ssp gives 0): the plant's pose arrives one step late
                    (Some(p), 1) if (p.from.position() - self.pose.position()).norm() > MAX_CORRECTION => Some(
                        "again at the second communication point: the pose jumped by more than 1 m in the first \
                         step, so the first pose input was not the plant's",
                    ),
                    _ => None,
                };
                // a pose that allows no plan: fmpy's simulate_ssp gives 0 at the first point,
                // which may be the goal, and reads the second point's outputs before it sets
                // the inputs; the toolbox's container reads outputs before its first inputs.
                // Logged as an event: such masters stop at an fmi2Warning.
                if let Some(Err(e)) = why.map(|why| self.replan(why, time, log)) {
                    match &self.planned {
                        Some(p) => log.event(format_args!(
                            "the pose inputs at t = {time} s allow no plan ({e}): keeping the plan made from \
                             ({}, {}, {} rad)",
                            p.from.x, p.from.y, p.from.theta
                        )),
                        None => log.event(format_args!(
                            "outputs hold still until the pose inputs allow a plan, which the first step needs: {e}"
                        )),
                    }
                }
                self.estimator.observe(time, self.pose);
                let estimate = self.estimator.estimate();
                // a plan made at this point (`why`) already has the tuned goal
                if std::mem::take(&mut self.goal_tuned) && why.is_none() {
                    self.retarget(time, estimate, log)?;
                }
                self.pending = why.is_none().then(|| self.replan_due(time, estimate)).flatten();
                match self.pending.as_deref().map(|(_, next)| next).or(self.planned.as_ref()) {
                    Some(planned) => {
                        let estimated = (self.estimator.disturbance(), self.estimator.gain_error());
                        self.out.track(&planned.regulator, planned.chosen, time, estimate, estimated)
                    }
                    None => self.out = self.placeholder(),
                }
            }
            Phase::Initialization => match self.plan(time) {
                Ok(trial) => self.out.track(&trial, Chosen::of(&trial), time, self.pose, ((0.0, 0.0), 0.0)),
                Err(e) => {
                    log.warning(format_args!("outputs hold still until the pose inputs allow a plan: {e}"));
                    self.out = self.placeholder();
                }
            },
        }
        if let Some(t) = self.out.tracking.as_ref().filter(|t| t.clipped) {
            log.warning(format_args!(
                "at t = {time} s the controlled point is {:.3e} m from the reference: the correction is clipped \
                 to {MAX_CORRECTION} m and the integral state holds (a pose input far off the plan?)",
                (t.z - t.z_d).norm()
            ));
        }
        Ok(())
    }

    /// The goal (x_goal, y_goal, theta_goal) or tau changed between steps: the
    /// calculation that follows plans to it (`retarget`), as the native loop's goal change.
    fn tuned(&mut self, time: f64, changed: &[&'static str], log: &mut Log) -> Outcome<Problem> {
        log.event(format_args!("{} set at t = {time} s: planning to the new goal", changed.join(", ")));
        self.goal_tuned = true;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64, log: &mut Log) -> Outcome<Problem> {
        // the layer calculated the outputs at this communication point first
        if self.planned.is_none() {
            // the layer's calculate found no plan at this point: say why
            return Err(self.plan(self.start_time).err().map_or(Failure::fatal(Problem::NotPlanned), Failure::from));
        }
        if let Some((attempt, next)) = self.pending.take().map(|p| *p) {
            Self::log_replan(&attempt, self.out.estimate, log);
            self.planned = Some(next);
        }
        let (Some(planned), Some(tracking)) = (self.planned.as_mut(), self.out.tracking.as_ref()) else {
            return Err(Failure::fatal(Problem::NotPlanned));
        };
        planned.regulator.advance(tracking, h);
        if let Some(measured) = self.estimator.sampled() {
            planned.regulator.identify(&measured);
        }
        self.estimator.predict(self.out.command, h, planned.regulator.turning());
        self.steps = self.steps.saturating_add(1).min(2);
        Ok(())
    }
}

export_fmi2!(PoseRegulator);
