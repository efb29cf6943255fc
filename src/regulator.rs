//! The pose regulator: a plan made once, then a tracker driving the controlled point
//! along it. The FMU and the native simulator both run exactly this.

use crate::controller::{Controller, ControllerKind, GainSet, Gains, Sample};
use crate::error::Error;
use crate::geometry::{Pose, Vec2};
use crate::parameters::{validate, REGULATOR};
use crate::planner::{Assessed, Options, Plan, PlannerKind, Target};
use crate::plant::Command;
use crate::reference::Reference;
use crate::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};

/// Everything PoseRegulator is configured with (the parameters of
/// `parameters::REGULATOR`); `Default` gives the paper's values and the goal (0, 0, 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub controller: ControllerKind,
    /// All four gains; the chosen controller uses its pair.
    pub gains: GainSet,
    /// l: distance of the controlled point from the axle (m).
    pub l: f64,
    /// tau: arrival time, counted from the start time (s).
    pub tau: f64,
    pub goal: Pose,
    pub planner: Options,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            controller: ControllerKind::Pic,
            gains: GainSet::PAPER,
            l: 0.1,
            tau: 30.0,
            goal: Pose::default(),
            planner: Options::default(),
        }
    }
}

impl Config {
    /// The chosen controller's gains.
    pub fn tracker_gains(&self) -> Gains {
        self.gains.select(self.controller)
    }

    /// Chooses the controller of `gains` and sets its pair.
    pub fn set_gains(&mut self, gains: Gains) {
        self.controller = gains.kind();
        self.gains = self.gains.with(gains);
    }

    /// Checks every parameter against its rule.
    pub fn validate(&self) -> Result<(), Error> {
        validate(REGULATOR, self)
    }
}

/// Tracking errors beyond this (m) are clipped to it in the commands, and the integral
/// states hold while they last: a pose sample far off the plan (a glitch, a jump) must
/// not wind the integrals up for the rest of the run. (The paper's push peaks at 12 cm.)
pub const MAX_CORRECTION: f64 = 1.0;

/// The tracking quantities at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tracking {
    /// The controlled point z (m).
    pub z: Vec2,
    /// The reference z_d (m).
    pub z_d: Vec2,
    /// What the tracker sees: e = z - z_d, clipped to MAX_CORRECTION.
    pub sample: Sample,
    /// |z - z_d| exceeded MAX_CORRECTION.
    pub clipped: bool,
}

/// A planned regulator with its tracker state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Regulator {
    reference: Reference,
    /// The chosen candidate.
    path: Assessed,
    point: VirtualPoint,
    controller: Controller,
    target: Target,
}

impl Regulator {
    /// The tracker for `plan`, which `planner::plan` made with the same `config`.
    pub fn new(config: &Config, plan: &Plan) -> Regulator {
        Regulator {
            reference: plan.reference,
            path: plan.chosen,
            point: VirtualPoint { l: config.l, direction: plan.chosen.spec.pass },
            controller: Controller::new(config.tracker_gains()),
            // the heading-exact reference puts the axle centre on the goal
            target: match config.planner.kind {
                PlannerKind::Paper => config.planner.target,
                PlannerKind::HeadingExact => Target::Axle,
            },
        }
    }

    pub fn track(&self, t: f64, pose: &Pose) -> Tracking {
        let z = self.point.point(pose);
        let (z_d, z_d_dot) = self.reference.at(t);
        let (e, distance) = (z - z_d, (z - z_d).norm());
        let clipped = distance > MAX_CORRECTION;
        let e = if clipped { e * (MAX_CORRECTION / distance) } else { e };
        Tracking { z, z_d, sample: Sample { theta: pose.theta, e, z_d_dot }, clipped }
    }

    /// Commands for the tracking state; does not change the regulator.
    pub fn command(&self, tracking: &Tracking) -> Command {
        self.controller.output(&self.point, &tracking.sample)
    }

    /// Advances the tracker over a step of `h` seconds that starts at `tracking`; the
    /// integral states hold while the error is clipped.
    pub fn advance(&mut self, tracking: &Tracking, h: f64) {
        if !tracking.clipped {
            self.controller.advance(&self.point, &tracking.sample, h);
        }
    }

    /// The chosen path.
    pub fn path(&self) -> &Assessed {
        &self.path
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
