//! Unicycle.fmu: the perturbed unicycle of METHOD.md section 2 (constant and sinusoidal
//! disturbances, a world-frame push, optional saturation), stepped exactly by the core.

use fmi2_export::{export_fmi2, Experiment, Log, Model, Phase, Variable};
use posereg::{Command, Disturbance, Parameter, Pose, Vec2};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Unicycle {
    x0: f64,
    y0: f64,
    theta0: f64,
    d1: f64,
    d2: f64,
    d1_amp: f64,
    d1_freq: f64,
    d2_amp: f64,
    d2_freq: f64,
    v_max: f64,
    omega_max: f64,
    command: Command,
    push: Vec2,
    pose: Pose,
    /// Built from the parameters when initialization ends.
    plant: posereg::Unicycle,
}

impl Default for Unicycle {
    /// The paper's start and disturbances.
    fn default() -> Self {
        Unicycle {
            x0: 3.0,
            y0: 2.0,
            theta0: std::f64::consts::PI,
            d1: 0.1,
            d2: -0.1,
            d1_amp: 0.0,
            d1_freq: 0.0,
            d2_amp: 0.0,
            d2_freq: 0.0,
            v_max: 0.0,
            omega_max: 0.0,
            command: Command::default(),
            push: Vec2::ZERO,
            pose: Pose::new(3.0, 2.0, std::f64::consts::PI),
            plant: posereg::Unicycle::default(),
        }
    }
}

impl Unicycle {
    fn start_pose(&self) -> Result<Pose, posereg::Error> {
        Ok(Pose::new(
            Parameter::X0.check(self.x0)?,
            Parameter::Y0.check(self.y0)?,
            Parameter::Theta0.check(self.theta0)?,
        ))
    }

    fn plant(&self) -> Result<posereg::Unicycle, posereg::Error> {
        let plant = posereg::Unicycle {
            d1: Disturbance { offset: self.d1, amplitude: self.d1_amp, frequency: self.d1_freq },
            d2: Disturbance { offset: self.d2, amplitude: self.d2_amp, frequency: self.d2_freq },
            v_max: Parameter::VMax.limit(self.v_max)?,
            omega_max: Parameter::OmegaMax.limit(self.omega_max)?,
        };
        plant.validate()?;
        Ok(plant)
    }
}

type V = Variable<Unicycle>;

const NONNEGATIVE: (Option<f64>, Option<f64>) = (Some(0.0), None);

impl Model for Unicycle {
    const NAME: &'static str = "Unicycle";
    const DESCRIPTION: &'static str =
        "Perturbed unicycle: x' = (v + d1) cos theta + push_vx, y' = (v + d1) sin theta + push_vy, theta' = omega + d2";
    const DEFAULT_EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: 32.0, step_size: 0.01 };

    fn variables() -> Vec<Variable<Self>> {
        let (lo, hi) = NONNEGATIVE;
        vec![
            V::parameter("x0", "Initial x").real("m", |m| m.x0, |m, v| m.x0 = v),
            V::parameter("y0", "Initial y").real("m", |m| m.y0, |m, v| m.y0 = v),
            V::parameter("theta0", "Initial heading")
                .real("rad", |m| m.theta0, |m, v| m.theta0 = v)
                .display_unit("deg"),
            V::parameter("d1", "Constant disturbance on v").real("m/s", |m| m.d1, |m, v| m.d1 = v),
            V::parameter("d2", "Constant disturbance on omega").real("rad/s", |m| m.d2, |m, v| m.d2 = v),
            V::parameter("d1_amp", "Amplitude of the sinusoid added to d1")
                .real("m/s", |m| m.d1_amp, |m, v| m.d1_amp = v)
                .bounds(lo, hi),
            V::parameter("d1_freq", "Frequency of the sinusoid added to d1")
                .real("Hz", |m| m.d1_freq, |m, v| m.d1_freq = v)
                .bounds(lo, hi),
            V::parameter("d2_amp", "Amplitude of the sinusoid added to d2")
                .real("rad/s", |m| m.d2_amp, |m, v| m.d2_amp = v)
                .bounds(lo, hi),
            V::parameter("d2_freq", "Frequency of the sinusoid added to d2")
                .real("Hz", |m| m.d2_freq, |m, v| m.d2_freq = v)
                .bounds(lo, hi),
            V::parameter("v_max", "Saturation of |v|, 0 = none")
                .real("m/s", |m| m.v_max, |m, v| m.v_max = v)
                .bounds(lo, hi),
            V::parameter("omega_max", "Saturation of |omega|, 0 = none")
                .real("rad/s", |m| m.omega_max, |m, v| m.omega_max = v)
                .bounds(lo, hi),
            V::input("v", "Commanded linear velocity").real("m/s", |m| m.command.v, |m, v| m.command.v = v),
            V::input("omega", "Commanded angular velocity").real(
                "rad/s",
                |m| m.command.omega,
                |m, v| m.command.omega = v,
            ),
            V::input("push_vx", "World-frame push velocity, x").real("m/s", |m| m.push.x, |m, v| m.push.x = v),
            V::input("push_vy", "World-frame push velocity, y").real("m/s", |m| m.push.y, |m, v| m.push.y = v),
            V::output("x", "Position x of the axle centre").real_output("m", |m| m.pose.x),
            V::output("y", "Position y of the axle centre").real_output("m", |m| m.pose.y),
            V::output("theta", "Heading (continuous, not wrapped)")
                .real_output("rad", |m| m.pose.theta)
                .display_unit("deg"),
        ]
    }

    fn exit_initialization(&mut self, _start_time: f64, log: &mut Log) -> Result<(), String> {
        self.pose = self.start_pose().map_err(|e| e.to_string())?;
        self.plant = self.plant().map_err(|e| e.to_string())?;
        log.event(format!("starting at ({}, {}, {} rad) with {:?}", self.x0, self.y0, self.theta0, self.plant));
        Ok(())
    }

    fn calculate(&mut self, _time: f64, phase: Phase, _log: &mut Log) -> Result<(), String> {
        if phase == Phase::Initialization {
            // the outputs follow the start parameters until the run begins
            self.pose = Pose::new(self.x0, self.y0, self.theta0);
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        self.pose = self.plant.step(self.pose, time, h, self.command, self.push);
        Ok(())
    }
}

export_fmi2!(Unicycle);
