//! A deterministic native closed loop: the regulator sampled every `step` seconds,
//! the plant integrated over each step with the commands held, in the same order an
//! FMI master runs the two FMUs (plant pose -> regulator -> commands -> both step).

use crate::control::estimator::Estimator;
use crate::numerics::geometry::{wrap, Pose, Vec2};
use crate::planning::candidate::Assessed;
use crate::planning::error::Error;
use crate::planning::planner::Plan;
use crate::robot::command::Command;
use crate::robot::plant::{Motion, Unicycle, PAPER_START};
use crate::robot::sensor::{Sampler, Sensor};
use crate::runtime::config::Config;
use crate::runtime::regulator::{Cause, Regulator};
use serde::{Deserialize, Serialize};

/// A world-frame push velocity added to the position rates over [start, start + duration).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Push {
    pub start: f64,
    pub duration: f64,
    pub velocity: Vec2,
}

impl Push {
    /// Whether the push acts over the step starting at `t` of length `h`; the half-step
    /// margin makes sampled times like 9.999999 count as 10.
    pub fn active(&self, t: f64, h: f64) -> bool {
        t >= self.start - h / 2.0 && t < self.start + self.duration - h / 2.0
    }
}

/// A new goal and arrival from `t` (s) on: tau counted from the run's start time
/// (`Regulator::retarget`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalChange {
    pub t: f64,
    pub goal: Pose,
    pub tau: f64,
}

/// One closed-loop run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    pub start: Pose,
    /// The regulator's parameters, the goal among them.
    pub config: Config,
    pub plant: Unicycle,
    /// What measures the pose the regulator gets (`robot::sensor`; the default is exact).
    #[serde(default)]
    pub sensor: Sensor,
    pub pushes: Vec<Push>,
    /// Goal changes in time order, each made at the first sample at or after its time.
    #[serde(default)]
    pub goal_changes: Vec<GoalChange>,
    /// t0 (s): the plan is made and tau counted from here.
    pub start_time: f64,
    /// The run ends at t0 + n step_size with n = round((stop_time - t0) / step_size).
    pub stop_time: f64,
    /// Control and communication step (s).
    pub step_size: f64,
}

impl Default for Scenario {
    /// The paper's first scenario with goal (0, 0, 0): start (3, 2, 180 deg),
    /// d = (0.1 m/s, -0.1 rad/s), 32 s at 10 ms.
    fn default() -> Self {
        Scenario {
            start: PAPER_START,
            config: Config::default(),
            plant: Unicycle::PAPER,
            sensor: Sensor::default(),
            pushes: Vec::new(),
            goal_changes: Vec::new(),
            start_time: 0.0,
            stop_time: 32.0,
            step_size: 0.01,
        }
    }
}

/// The loop's state at one sampling instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub t: f64,
    /// The robot's pose.
    pub pose: Pose,
    /// The pose the regulator tracked with: the estimate from the sensor's readings.
    pub estimate: Pose,
    pub z: Vec2,
    pub z_d: Vec2,
    pub e: Vec2,
    pub command: Command,
}

/// How far a pose is from the goal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseErrors {
    /// Distance of the regulated point (z or the axle centre, per target) from the goal (m).
    pub position: f64,
    /// Distance of the axle centre from the goal (m).
    pub axle: f64,
    /// Wrapped heading error theta - theta_goal (rad).
    pub heading: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// At the end of the run.
    pub end: PoseErrors,
    /// At the sample nearest the planned arrival t0 + tau (`Regulator::arrival`).
    pub at_tau: PoseErrors,
    /// Mean of |e|^2 over the samples in [t0, t0 + tau] (m^2); for the stabiliser, which
    /// tracks nothing, of the distance to the goal.
    pub mse: f64,
    /// Largest |e| over the run (m).
    pub max_error: f64,
    /// The chosen path; `None` for the stabiliser.
    pub path: Option<Assessed>,
    /// How many replans were made (`Outcome::replans`); left out of the JSON when none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub replans: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// A replan the loop attempted at `t`: the new path, or `None` when none was admissible
/// and the plan was kept.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replan {
    pub t: f64,
    pub cause: Cause,
    pub path: Option<Assessed>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The first leg's plan (the only one without waypoints); `None` for the
    /// stabiliser, which plans nothing.
    pub plan: Option<Plan>,
    /// The plans of the route's later legs, in order (`planning::route`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub later_legs: Vec<Plan>,
    pub trajectory: Vec<Record>,
    pub summary: Summary,
    /// Every replan attempted (`Regulator::replan_if_due`) and goal change made
    /// (`Cause::Goal`), in time order.
    pub replans: Vec<Replan>,
}

impl Scenario {
    /// The number of steps, round((stop_time - t0) / step_size).
    pub fn steps(&self) -> f64 {
        ((self.stop_time - self.start_time) / self.step_size).round()
    }

    fn push_at(&self, t: f64) -> Vec2 {
        self.pushes.iter().filter(|p| p.active(t, self.step_size)).fold(Vec2::ZERO, |sum, p| sum + p.velocity)
    }
}

/// Runs the scenario: plans at t0 from the start pose (unless the controller needs no
/// plan), then closes the loop through the sensor and the estimate, replanning when it
/// is due and planning to each new goal at its change (an error if none fits). The
/// values are taken as they are: `parameters::simulate` checks them first (a scenario of
/// at least one step, every value within its rule).
pub fn run(scenario: &Scenario) -> Result<Outcome, Error> {
    let steps = scenario.steps() as usize;
    let mut sampler = Sampler::new(scenario.start_time);
    // the plan and the estimate start from what the sensor shows at t0, as in an FMI master
    let first = sampler.read(&scenario.sensor, scenario.start_time, scenario.start).pose;
    let (mut regulator, mut plans) = Regulator::start(&scenario.config, first, scenario.start_time)?;
    let later_legs = plans.split_off(plans.len().min(1));
    let plan = plans.pop();
    let h = scenario.step_size;
    // the goal changes' config; one copy per run
    let mut config = scenario.config.clone();
    let mut changes = scenario.goal_changes.iter().peekable();
    // the robot starts at rest (what the actuators deliver is part of the plant's state)
    let mut motion = Motion::at_rest(scenario.start);
    let mut trajectory = Vec::with_capacity(steps + 1);
    let mut replans = Vec::new();
    let mut estimator = Estimator::new(scenario.config.estimator, scenario.start_time, first);
    for k in 0..=steps {
        let t = scenario.start_time + k as f64 * h;
        let reading = sampler.read(&scenario.sensor, t, motion.pose);
        estimator.observe(t, reading.pose);
        let estimate = estimator.estimate();
        // the half-step margin makes sampled times like 9.999999 s count as 10 s
        while let Some(change) = changes.next_if(|c| t >= c.t - h / 2.0) {
            (config.goal, config.tau) = (change.goal, change.tau);
            let plan = regulator.retarget(&config, t, &estimate)?;
            replans.push(Replan { t, cause: Cause::Goal, path: plan.map(|p| p.chosen) });
        }
        if let Some(attempt) = regulator.replan_if_due(&config, t, &estimate) {
            replans.push(Replan { t, cause: attempt.cause, path: attempt.plan.ok().map(|p| p.chosen) });
        }
        let tracking = regulator.track_estimated(t, &estimate, Some(estimator.disturbance()));
        let command = regulator.command(&tracking);
        let e = tracking.sample.e;
        let pose = motion.pose;
        trajectory.push(Record { t, pose, estimate, z: tracking.z, z_d: tracking.z_d, e, command });
        if k < steps {
            sampler.commit(&scenario.sensor, t, motion.pose, reading);
            motion = scenario.plant.step(motion, t, h, command, scenario.push_at(t));
            regulator.advance(&tracking, h);
            if let Some(measured) = estimator.sampled() {
                regulator.identify(&measured);
            }
            estimator.predict(command, h, regulator.turning());
        }
    }
    let summary = Summary { replans: replans.len(), ..summarize(scenario, &config, &regulator, &trajectory) };
    Ok(Outcome { plan, later_legs, trajectory, summary, replans })
}

/// The run's summary towards the goal and arrival of `config` (the last goal change's).
fn summarize(scenario: &Scenario, config: &Config, regulator: &Regulator, trajectory: &[Record]) -> Summary {
    let goal = config.goal;
    let errors = |r: &Record| PoseErrors {
        position: (regulator.regulated_point(&r.pose) - goal.position()).norm(),
        axle: (r.pose.position() - goal.position()).norm(),
        heading: wrap(r.pose.theta - goal.theta),
    };
    let arrival = regulator.arrival().unwrap_or(scenario.start_time + config.tau);
    let at_tau = trajectory
        .iter()
        .min_by(|a, b| (a.t - arrival).abs().total_cmp(&(b.t - arrival).abs()))
        .expect("a run has samples");
    let during: Vec<f64> =
        trajectory.iter().filter(|r| r.t <= arrival + scenario.step_size / 2.0).map(|r| r.e.norm_squared()).collect();
    Summary {
        end: errors(trajectory.last().expect("a run has samples")),
        at_tau: errors(at_tau),
        mse: during.iter().sum::<f64>() / during.len() as f64,
        max_error: trajectory.iter().map(|r| r.e.norm()).fold(0.0, f64::max),
        path: regulator.path().copied(),
        replans: 0,
    }
}
