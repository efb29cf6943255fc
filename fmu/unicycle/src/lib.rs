//! Unicycle.fmu: the perturbed unicycle of METHOD.md section 2 (constant and sinusoidal
//! disturbances, a world-frame push, optional saturation and actuators: rate-limited
//! lags and a wheel-speed limit), stepped by the core (exactly without actuator dynamics).
//! Its parameters are the core's descriptors (`posereg::parameters`).

use fmi2_export::{export_fmi2, Experiment, Log, Model, Outcome, Phase, Variable};
use posereg::parameters::check::validate;
use posereg::parameters::table::{PLANT, START_POSE};
use posereg::{Command, Motion, Pose, Vec2, PAPER_START};
use posereg_fmi::{variables, Causality, UNITS};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Unicycle {
    start: Pose,
    plant: posereg::Unicycle,
    command: Command,
    push: Vec2,
    /// The pose and the velocities the actuators deliver; at rest when the run begins.
    motion: Motion,
}

impl Default for Unicycle {
    /// The paper's start and disturbances.
    fn default() -> Self {
        Unicycle {
            start: PAPER_START,
            plant: posereg::Unicycle::PAPER,
            command: Command::default(),
            push: Vec2::ZERO,
            motion: Motion::at_rest(PAPER_START),
        }
    }
}

type V = Variable<Unicycle>;

impl Model for Unicycle {
    type Error = posereg::Error;
    const NAME: &'static str = "Unicycle";
    const DESCRIPTION: &'static str =
        "Perturbed unicycle: x' = (v + d1) cos theta + push_vx, y' = (v + d1) sin theta + push_vy, theta' = omega + d2, \
         with v, omega the commands or, with actuators, their rate-limited lags after a wheel-speed limit";
    const DEFAULT_EXPERIMENT: Experiment = posereg_fmi::EXPERIMENT;
    const UNITS: &'static [fmi2_export::UnitSpec] = UNITS;
    const ABOUT: fmi2_export::About = posereg_fmi::ABOUT;
    const EVENTS: &'static str = "Log events: initialization, state changes";

    fn variables() -> Vec<Variable<Self>> {
        let mut table: Vec<V> =
            variables(START_POSE, Causality::Parameter, |m: &Self| &m.start, |m| &mut m.start).collect();
        table.extend(variables(PLANT, Causality::Parameter, |m: &Self| &m.plant, |m| &mut m.plant));
        table.extend([
            V::input("v", "Commanded linear velocity").real("m/s", |m: &Self| m.command.v, |m, v| m.command.v = v),
            V::input("omega", "Commanded angular velocity").real(
                "rad/s",
                |m: &Self| m.command.omega,
                |m, v| m.command.omega = v,
            ),
            V::input("push_vx", "World-frame push velocity, x").real("m/s", |m: &Self| m.push.x, |m, v| m.push.x = v),
            V::input("push_vy", "World-frame push velocity, y").real("m/s", |m: &Self| m.push.y, |m, v| m.push.y = v),
            V::output("x", "Position x of the axle centre").real_output("m", |m: &Self| m.motion.pose.x),
            V::output("y", "Position y of the axle centre").real_output("m", |m: &Self| m.motion.pose.y),
            V::output("theta", "Heading (continuous, not wrapped)")
                .real_output("rad", |m: &Self| m.motion.pose.theta)
                .display_unit("deg"),
            V::output("v_actual", "Linear velocity the actuators deliver (without d1)")
                .real_output("m/s", |m: &Self| m.motion.velocity.v),
            V::output("omega_actual", "Angular velocity the actuators deliver (without d2)")
                .real_output("rad/s", |m: &Self| m.motion.velocity.omega),
        ]);
        table
    }

    fn exit_initialization(&mut self, _start_time: f64, log: &mut Log) -> Outcome<posereg::Error> {
        validate(PLANT, &self.plant)?;
        self.motion = Motion::at_rest(self.start);
        log.event(format_args!("starting at {:?} with {:?}", self.start, self.plant));
        Ok(())
    }

    fn calculate(&mut self, _time: f64, phase: Phase, _log: &mut Log) -> Outcome<posereg::Error> {
        if phase == Phase::Initialization {
            // the outputs follow the start parameters until the run begins
            self.motion = Motion::at_rest(self.start);
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, h: f64, _log: &mut Log) -> Outcome<posereg::Error> {
        self.plant.advance(&mut self.motion, time, h, self.command, self.push);
        Ok(())
    }
}

export_fmi2!(Unicycle);
