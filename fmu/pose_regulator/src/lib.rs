//! PoseRegulator.fmu: plans when initialization ends, from the pose inputs as they stand
//! then, with tau counted from the experiment's start time; afterwards every
//! communication point gives commands from the current pose (direct feedthrough) and
//! each step advances the tracker's integral state (METHOD.md sections 4 to 9).

use fmi2_export::{export_fmi2, Experiment, Log, Model, Phase, Variable};
use posereg::geometry::wrap;
use posereg::{Config, ControllerKind, DirectionMode, GainSet, Options, Parameter, Pose, Regulator, Target, TimeLaw};
use serde::{Deserialize, Serialize};

/// The outputs, kept between reads.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Outputs {
    v: f64,
    omega: f64,
    x_ref: f64,
    y_ref: f64,
    z1: f64,
    z2: f64,
    e1: f64,
    e2: f64,
    theta_error: f64,
    direction: i32,
    family: i32,
    phi: f64,
    path_length: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PoseRegulator {
    controller: ControllerKind,
    gains: GainSet,
    l: f64,
    tau: f64,
    goal: Pose,
    direction_mode: DirectionMode,
    target: Target,
    time_law: TimeLaw,
    phi_step: f64,
    lookahead: f64,
    length_factor: f64,
    v_max: f64,
    omega_max: f64,
    pose: Pose,
    /// Planned when initialization ends.
    regulator: Option<Regulator>,
    out: Outputs,
}

impl Default for PoseRegulator {
    /// The paper's parameters; goal (0, 0, 0).
    fn default() -> Self {
        let config = Config::default();
        PoseRegulator {
            controller: ControllerKind::Pic,
            gains: GainSet::PAPER,
            l: config.l,
            tau: config.tau,
            goal: Pose::default(),
            direction_mode: config.planner.direction_mode,
            target: config.planner.target,
            time_law: config.planner.time_law,
            phi_step: config.planner.phi_step,
            lookahead: config.planner.lookahead,
            length_factor: config.planner.length_factor,
            v_max: 0.0,
            omega_max: 0.0,
            pose: Pose::default(),
            regulator: None,
            out: Outputs::default(),
        }
    }
}

impl PoseRegulator {
    fn config(&self) -> Result<Config, posereg::Error> {
        Ok(Config {
            l: self.l,
            tau: self.tau,
            gains: self.gains.select(self.controller),
            planner: Options {
                direction_mode: self.direction_mode,
                target: self.target,
                time_law: self.time_law,
                phi_step: self.phi_step,
                lookahead: self.lookahead,
                length_factor: self.length_factor,
                v_max: Parameter::VMax.limit(self.v_max)?,
                omega_max: Parameter::OmegaMax.limit(self.omega_max)?,
            },
        })
    }

    fn plan(&self, start_time: f64) -> Result<Regulator, posereg::Error> {
        Ok(Regulator::new(&self.config()?, self.pose, self.goal, start_time)?.0)
    }

    fn outputs(regulator: &Regulator, time: f64, pose: &Pose, goal: &Pose) -> Outputs {
        let tracking = regulator.track(time, pose);
        let command = regulator.command(&tracking);
        Outputs {
            v: command.v,
            omega: command.omega,
            x_ref: tracking.z_d.x,
            y_ref: tracking.z_d.y,
            z1: tracking.z.x,
            z2: tracking.z.y,
            e1: tracking.sample.e.x,
            e2: tracking.sample.e.y,
            theta_error: wrap(pose.theta - goal.theta),
            direction: regulator.direction().sign() as i32,
            family: regulator.family().code(),
            phi: regulator.phi(),
            path_length: regulator.path_length(),
        }
    }

    /// Before a plan exists: no motion, the reference on the robot.
    fn placeholder(&self) -> Outputs {
        let (x, y) = (self.pose.x, self.pose.y);
        Outputs {
            x_ref: x,
            y_ref: y,
            z1: x,
            z2: y,
            theta_error: wrap(self.pose.theta - self.goal.theta),
            ..Outputs::default()
        }
    }
}

/// Stores an enumeration decoded from its code, or the reason it is refused.
fn set_code<T>(slot: &mut T, decoded: Result<T, posereg::Error>) -> Result<(), String> {
    *slot = decoded.map_err(|e| e.to_string())?;
    Ok(())
}

type V = Variable<PoseRegulator>;

impl Model for PoseRegulator {
    const NAME: &'static str = "PoseRegulator";
    const DESCRIPTION: &'static str = "Pose regulation in a chosen time (Becerra, Colunga, Romero 2018): \
        offline parabolic/cubic path planner and PIC or super-twisting tracking of a virtual point";
    const DEFAULT_EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: 32.0, step_size: 0.01 };

    fn variables() -> Vec<Variable<Self>> {
        let gain = (Some(0.0), None);
        vec![
            V::parameter("controller", "Tracker: 1 PIC, 2 STC")
                .integer(|m| m.controller.code(), |m, v| set_code(&mut m.controller, ControllerKind::from_code(v)))
                .range(1, 2),
            V::parameter("kp", "PIC proportional gain")
                .real("1/s", |m| m.gains.kp, |m, v| m.gains.kp = v)
                .bounds(gain.0, gain.1),
            V::parameter("ki", "PIC integral gain")
                .real("1/s2", |m| m.gains.ki, |m, v| m.gains.ki = v)
                .bounds(gain.0, gain.1),
            V::parameter("k1", "STC gain k1 (m^1/2/s)")
                .real("", |m| m.gains.k1, |m, v| m.gains.k1 = v)
                .bounds(gain.0, gain.1),
            V::parameter("k2", "STC gain k2 (m/s2)")
                .real("", |m| m.gains.k2, |m, v| m.gains.k2 = v)
                .bounds(gain.0, gain.1),
            V::parameter("l", "Distance of the virtual point from the axle, > 0").real("m", |m| m.l, |m, v| m.l = v),
            V::parameter("tau", "Arrival time after the start time, > 0").real("s", |m| m.tau, |m, v| m.tau = v),
            V::parameter("x_goal", "Goal x").real("m", |m| m.goal.x, |m, v| m.goal.x = v),
            V::parameter("y_goal", "Goal y").real("m", |m| m.goal.y, |m, v| m.goal.y = v),
            V::parameter("theta_goal", "Goal heading")
                .real("rad", |m| m.goal.theta, |m, v| m.goal.theta = v)
                .display_unit("deg"),
            V::parameter("direction_mode", "0 Algorithm 2 picks, 1 forward only, 2 backward only")
                .integer(
                    |m| m.direction_mode.code(),
                    |m, v| set_code(&mut m.direction_mode, DirectionMode::from_code(v)),
                )
                .range(0, 2),
            V::parameter("target", "0 virtual point on the goal (paper), 1 axle centre on the goal")
                .integer(|m| m.target.code(), |m, v| set_code(&mut m.target, Target::from_code(v)))
                .range(0, 1),
            V::parameter("time_law", "0 quintic, 1 linear")
                .integer(|m| m.time_law.code(), |m, v| set_code(&mut m.time_law, TimeLaw::from_code(v)))
                .range(0, 1),
            V::parameter("phi_step", "Step of the cubics' start-angle grid, (0, 90 deg]")
                .real("rad", |m| m.phi_step, |m, v| m.phi_step = v)
                .display_unit("deg"),
            V::parameter("lookahead", "Fraction of the path left where the slope error is taken, (0, 1)")
                .real("1", |m| m.lookahead, |m, v| m.lookahead = v)
                .bounds(Some(0.0), Some(1.0)),
            V::parameter("length_factor", "Longest admissible path over the straight distance, >= 1")
                .real("1", |m| m.length_factor, |m, v| m.length_factor = v)
                .bounds(Some(1.0), None),
            V::parameter("v_max", "Linear speed limit checked when planning, 0 = none")
                .real("m/s", |m| m.v_max, |m, v| m.v_max = v)
                .bounds(gain.0, gain.1),
            V::parameter("omega_max", "Angular speed limit checked when planning, 0 = none")
                .real("rad/s", |m| m.omega_max, |m, v| m.omega_max = v)
                .bounds(gain.0, gain.1),
            V::input("x", "Measured x of the axle centre").real("m", |m| m.pose.x, |m, v| m.pose.x = v),
            V::input("y", "Measured y of the axle centre").real("m", |m| m.pose.y, |m, v| m.pose.y = v),
            V::input("theta", "Measured heading")
                .real("rad", |m| m.pose.theta, |m, v| m.pose.theta = v)
                .display_unit("deg"),
            V::output("v", "Linear velocity command").real_output("m/s", |m| m.out.v).feedthrough(),
            V::output("omega", "Angular velocity command").real_output("rad/s", |m| m.out.omega).feedthrough(),
            V::output("x_ref", "Reference z_d, x").real_output("m", |m| m.out.x_ref),
            V::output("y_ref", "Reference z_d, y").real_output("m", |m| m.out.y_ref),
            V::output("z1", "Controlled point z, x").real_output("m", |m| m.out.z1).feedthrough(),
            V::output("z2", "Controlled point z, y").real_output("m", |m| m.out.z2).feedthrough(),
            V::output("e1", "Tracking error z - z_d, x").real_output("m", |m| m.out.e1).feedthrough(),
            V::output("e2", "Tracking error z - z_d, y").real_output("m", |m| m.out.e2).feedthrough(),
            V::output("theta_error", "Wrapped heading error theta - theta_goal")
                .real_output("rad", |m| m.out.theta_error)
                .display_unit("deg")
                .feedthrough(),
            V::output("direction", "Motion direction: 1 forward, -1 backward, 0 not planned yet")
                .integer_output(|m| m.out.direction)
                .discrete(),
            V::output("family", "Chosen path: 1 Q_y, 2 Q_x, 3 C_y, 4 C_x, 0 not planned yet")
                .integer_output(|m| m.out.family)
                .discrete(),
            V::output("phi", "Start tangent angle of the chosen path")
                .real_output("rad", |m| m.out.phi)
                .display_unit("deg")
                .discrete(),
            V::output("path_length", "Length of the chosen path").real_output("m", |m| m.out.path_length).discrete(),
        ]
    }

    fn exit_initialization(&mut self, start_time: f64, log: &mut Log) -> Result<(), String> {
        let regulator = self.plan(start_time).map_err(|e| format!("cannot plan: {e}"))?;
        log.event(format!(
            "planned from ({}, {}, {} rad) at t = {start_time} s: {} path, phi = {:.1} deg, {:?}, {:.3} m, arrival at {} s",
            self.pose.x,
            self.pose.y,
            self.pose.theta,
            regulator.family().name(),
            regulator.phi().to_degrees(),
            regulator.direction(),
            regulator.path_length(),
            start_time + self.tau
        ));
        self.regulator = Some(regulator);
        Ok(())
    }

    fn calculate(&mut self, time: f64, phase: Phase, log: &mut Log) -> Result<(), String> {
        self.out = match (phase, &self.regulator) {
            (Phase::Simulation, Some(regulator)) => Self::outputs(regulator, time, &self.pose, &self.goal),
            (Phase::Simulation, None) => return Err("no plan exists".into()),
            (Phase::Initialization, _) => match self.plan(time) {
                Ok(trial) => Self::outputs(&trial, time, &self.pose, &self.goal),
                Err(e) => {
                    log.warning(format!("outputs hold still until the pose inputs allow a plan: {e}"));
                    self.placeholder()
                }
            },
        };
        Ok(())
    }

    fn do_step(&mut self, time: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let regulator = self.regulator.as_mut().ok_or("no plan exists")?;
        let tracking = regulator.track(time, &self.pose);
        regulator.advance(&tracking, h);
        Ok(())
    }
}

export_fmi2!(PoseRegulator);
