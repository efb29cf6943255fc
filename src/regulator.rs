//! The pose regulator: a plan made once, then a tracker driving the controlled point
//! along it. The FMU and the native simulator both run exactly this.

use crate::controller::{Controller, Gains, Sample};
use crate::error::{Error, Parameter};
use crate::geometry::{Direction, Pose, Vec2};
use crate::planner::path::Family;
use crate::planner::{self, Options, Plan, Target};
use crate::plant::Command;
use crate::reference::Reference;
use crate::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};

/// Everything the regulator is configured with; `Default` gives the paper's values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// l: distance of the controlled point from the axle (m).
    pub l: f64,
    /// tau: arrival time, counted from the start time (s).
    pub tau: f64,
    pub gains: Gains,
    pub planner: Options,
}

impl Default for Config {
    fn default() -> Self {
        Config { l: 0.1, tau: 30.0, gains: Gains::PAPER_PIC, planner: Options::default() }
    }
}

impl Config {
    /// Checks the gains; the planner checks the rest.
    pub fn validate_gains(&self) -> Result<(), Error> {
        let checks = match self.gains {
            Gains::Pic { kp, ki } => [(Parameter::Kp, kp), (Parameter::Ki, ki)],
            Gains::Stc { k1, k2 } => [(Parameter::K1, k1), (Parameter::K2, k2)],
        };
        for (p, v) in checks {
            p.check(v)?;
        }
        Ok(())
    }
}

/// The tracking quantities at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tracking {
    /// The controlled point z (m).
    pub z: Vec2,
    /// The reference z_d (m).
    pub z_d: Vec2,
    pub sample: Sample,
}

/// A planned regulator with its tracker state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Regulator {
    reference: Reference,
    point: VirtualPoint,
    controller: Controller,
    target: Target,
    family: Family,
    phi: f64,
    length: f64,
}

impl Regulator {
    /// Plans from `start` at time `t0` and returns the regulator with the plan.
    pub fn new(config: &Config, start: Pose, goal: Pose, t0: f64) -> Result<(Regulator, Plan), Error> {
        config.validate_gains()?;
        let plan = planner::plan(start, goal, config.l, config.tau, t0, &config.planner)?;
        let regulator = Regulator {
            reference: plan.reference,
            point: VirtualPoint { l: config.l, direction: plan.direction },
            controller: Controller::new(config.gains),
            target: config.planner.target,
            family: plan.chosen().family,
            phi: plan.phi,
            length: plan.length,
        };
        Ok((regulator, plan))
    }

    pub fn track(&self, t: f64, pose: &Pose) -> Tracking {
        let z = self.point.point(pose);
        let (z_d, z_d_dot) = self.reference.at(t);
        Tracking { z, z_d, sample: Sample { theta: pose.theta, e: z - z_d, z_d_dot } }
    }

    /// Commands for the tracking state; does not change the regulator.
    pub fn command(&self, tracking: &Tracking) -> Command {
        self.controller.output(&self.point, &tracking.sample)
    }

    /// Advances the tracker over a step of `h` seconds that starts at `tracking`.
    pub fn advance(&mut self, tracking: &Tracking, h: f64) {
        self.controller.advance(&self.point, &tracking.sample, h);
    }

    pub fn direction(&self) -> Direction {
        self.point.direction
    }
    pub fn family(&self) -> Family {
        self.family
    }
    pub fn phi(&self) -> f64 {
        self.phi
    }
    pub fn path_length(&self) -> f64 {
        self.length
    }
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
    pub fn virtual_point(&self) -> &VirtualPoint {
        &self.point
    }

    /// The point that must end on the goal position: z, or the axle centre.
    pub fn regulated_point(&self, pose: &Pose) -> Vec2 {
        match self.target {
            Target::VirtualPoint => self.point.point(pose),
            Target::Axle => pose.position(),
        }
    }
}
