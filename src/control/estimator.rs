//! The pose estimate the regulator tracks with when its pose inputs come from a real
//! sensor (robot::sensor): noisy, sampled every `period` with the value held between
//! samples (a missed sample holds the last value again, to the bit), and `latency` late.
//!
//! An extended Kalman filter on the unicycle with its disturbances as states
//! (control::ekf) is carried over every step with the command the regulator held. A
//! sample is used once, when it is new: when a new one is due by the sensor's schedule
//! and its value differs from the last one used. It measured the pose at its sample
//! time, t - latency or t0 + k period, which is behind the estimate: the filter keeps
//! its state at the last sample used (the anchor) and the steps since, updates the
//! anchor carried to the sample's instant and replays the steps from there to now.
//!
//! A sample the gate refuses (control::ekf) changes nothing; the third refused in a row
//! is taken as it is (the robot or the sensor jumped). Two suspect samples in a row
//! (admitted, but far for the filter's variances: a push) grow the pose's variances so
//! that the filter follows (control::ekf::SUSPECT). With the spec all 0 (an exact,
//! immediate measurement) the estimate is the measurement itself, to the bit, and
//! nothing else is kept.
//!
//! At each communication point t: `observe(t, input)`, then `estimate()` for the
//! regulator and `sampled()` for its identification (the motion between the samples
//! used, control::identification); the step: `predict(command, h, turning)`, with the
//! vehicle as identified.

use crate::control::ekf::{Belief, State, VARIANCE_FLOOR};
use crate::control::identification::{Displacement, Turning};
use crate::numerics::geometry::Pose;
use crate::robot::command::Command;
use crate::robot::sensor::{due_sample, not_after};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// What the estimator knows of the sensor. All 0 (the default) is the exact, immediate
/// measurement.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EstimatorSpec {
    /// Time between samples (s); 0: a sample at every communication point.
    pub period: f64,
    /// Delay from a sample to its delivery (s).
    pub latency: f64,
    /// Noise standard deviation per position axis (m); 0: exact.
    pub sigma_xy: f64,
    /// Noise standard deviation of the heading (rad); 0: exact.
    pub sigma_theta: f64,
}

impl EstimatorSpec {
    /// The measurement is the pose now, exactly: the estimator passes it through.
    pub fn is_exact(&self) -> bool {
        self.period == 0.0 && self.latency == 0.0 && self.sigma_xy == 0.0 && self.sigma_theta == 0.0
    }

    /// Negative and non-finite values as 0 (the parameter table refuses them first).
    fn admitted(self) -> EstimatorSpec {
        let admit = |x: f64| if x.is_finite() && x > 0.0 { x } else { 0.0 };
        EstimatorSpec {
            period: admit(self.period),
            latency: admit(self.latency),
            sigma_xy: admit(self.sigma_xy),
            sigma_theta: admit(self.sigma_theta),
        }
    }

    /// The measurement's variances (x, y, theta); an exact one's is VARIANCE_FLOOR,
    /// which the filter snaps to.
    fn variances(&self) -> [f64; 3] {
        let variance = |sigma: f64| (sigma * sigma).max(VARIANCE_FLOOR);
        [variance(self.sigma_xy), variance(self.sigma_xy), variance(self.sigma_theta)]
    }
}

/// The most steps kept: at 1 ms steps, the longest latency the sensor admits (1 s) and
/// a period of 24 ms. Beyond it
/// the oldest steps are folded into the anchor, and a sample older than the anchor is
/// used as if measured at the anchor's instant (an error of the motion in between);
/// a replay costs at most this many steps.
pub const MAX_STEPS: usize = 1024;

/// Samples the gate refuses in a row before the next is taken as it is (a jump of the
/// robot or the sensor, not an outlier).
const REFUSALS_BEFORE_RESET: u32 = 2;

/// A step the estimate was carried over: `h` seconds of `command` from `time`, on the
/// vehicle as identified then.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Step {
    time: f64,
    h: f64,
    command: Command,
    turning: Turning,
}

/// What an observation changes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Core {
    /// The filter at the instant of the last sample used, or later where no sample to
    /// come can measure before it: the steps start there.
    anchor: Belief,
    /// The anchor's mean carried over the steps: the estimate now.
    current: State,
    /// The last sample used: its number and value.
    sample: u64,
    value: Pose,
    /// The steps taken: the communication point now (the samples' numbers for period 0).
    points: u64,
    /// The samples the gate refused in a row.
    refused: u32,
    /// The motion measured from the last sample used to this point's (`Estimator::sampled`).
    trail: Trail,
}

/// The last sample the filter used and the command since its instant: what the
/// identification fits from, the motion measured (`control::identification`), not the
/// estimate that a model it is fitting predicts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Trail {
    /// The last sample used (none after a reset: the robot or the sensor jumped).
    from: Option<Pose>,
    /// The integral of the omega sent (rad) and the time (s) since its instant.
    commanded: f64,
    duration: f64,
    /// From `from` to the sample this point used, if it used one.
    measured: Option<Displacement>,
}

impl Trail {
    fn passed(&mut self, step: &Step) {
        self.commanded += step.command.omega * step.h;
        self.duration += step.h;
    }

    /// A new sample `z` used: the displacement from the last if it was an update, none
    /// after a reset.
    fn sampled(&mut self, z: Pose, updated: bool) {
        let (commanded, duration) = (self.commanded, self.duration);
        let measured = self.from.filter(|_| updated).map(|from| Displacement { from, to: z, commanded, duration });
        *self = Trail { from: Some(z), measured, ..Trail::default() };
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Filter {
    t0: f64,
    core: Core,
    steps: VecDeque<Step>,
    /// The observation at this communication point, committed by the step: the core
    /// it gives and how many steps it folds into the anchor. Observing again (a master
    /// that sets the inputs again) starts again from the committed state.
    observed: Option<(Core, usize)>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Mode {
    Exact(Pose),
    Filter(Box<Filter>),
}

/// The pose estimate: the measurement itself for an exact spec, a filter otherwise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimator {
    spec: EstimatorSpec,
    mode: Mode,
}

/// Equal to the bit: a missed sample repeats the value.
fn same_bits(a: Pose, b: Pose) -> bool {
    [(a.x, b.x), (a.y, b.y), (a.theta, b.theta)].iter().all(|(p, q)| p.to_bits() == q.to_bits())
}

fn is_finite(p: Pose) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()
}

impl Estimator {
    /// At `t0` with sample 0, `first`, the pose at t0 (what the sensor shows until its
    /// first delivery). Negative and non-finite spec values count as 0; a non-finite
    /// first pose as 0 (the gate then takes the samples after two).
    pub fn new(spec: EstimatorSpec, t0: f64, first: Pose) -> Estimator {
        let spec = spec.admitted();
        if spec.is_exact() {
            return Estimator { spec, mode: Mode::Exact(first) };
        }
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let start = Pose::new(finite(first.x), finite(first.y), finite(first.theta));
        let belief = Belief::new(t0, start, spec.variances());
        let trail = Trail { from: is_finite(first).then_some(first), ..Trail::default() };
        let core =
            Core { anchor: belief, current: belief.state, sample: 0, value: first, points: 0, refused: 0, trail };
        let filter = Filter { t0, core, steps: VecDeque::new(), observed: None };
        Estimator { spec, mode: Mode::Filter(Box::new(filter)) }
    }

    /// The spec as used: negative and non-finite values as 0.
    pub fn spec(&self) -> &EstimatorSpec {
        &self.spec
    }

    /// The input `measured` at communication point `t`, the time the estimate is at
    /// (t0, then t + h after each `predict`). Uses it if it is a new sample; calling
    /// again at the same point replaces the observation.
    #[inline]
    pub fn observe(&mut self, t: f64, measured: Pose) {
        match &mut self.mode {
            Mode::Exact(pose) => *pose = measured,
            Mode::Filter(filter) => filter.observe(&self.spec, t, measured),
        }
    }

    /// The pose now: x, y (m) and the heading (rad), continuous from the first
    /// measurement's.
    #[inline]
    pub fn estimate(&self) -> Pose {
        match &self.mode {
            Mode::Exact(pose) => *pose,
            Mode::Filter(filter) => filter.now().current.pose(),
        }
    }

    /// The estimated disturbances (d1 m/s, d2 rad/s); 0 for an exact spec.
    #[inline]
    pub fn disturbance(&self) -> (f64, f64) {
        match &self.mode {
            Mode::Exact(_) => (0.0, 0.0),
            Mode::Filter(filter) => filter.now().current.disturbance(),
        }
    }

    /// The estimated error of the omega gain the vehicle is taken to turn with (`predict`'s
    /// `turning`; control::ekf::GAIN_PRIOR); 0 for an exact spec.
    #[inline]
    pub fn gain_error(&self) -> f64 {
        match &self.mode {
            Mode::Exact(_) => 0.0,
            Mode::Filter(filter) => filter.now().current.gain_error(),
        }
    }

    /// Carries the estimate over a step of `h` seconds with `command` held on the vehicle
    /// `turning` (as identified: `Regulator::turning`; `Turning::UNICYCLE` the paper's
    /// robot), committing the observation. A non-finite command counts as 0; a step that
    /// is not positive and finite is not taken.
    #[inline]
    pub fn predict(&mut self, command: Command, h: f64, turning: Turning) {
        if let Mode::Filter(filter) = &mut self.mode {
            filter.predict(command, h, turning);
        }
    }

    /// The motion between the last two samples used, when this communication point's
    /// observation used the second: the identification's data (`Regulator::identify`).
    #[inline]
    pub fn sampled(&self) -> Option<Displacement> {
        match &self.mode {
            Mode::Exact(_) => None,
            Mode::Filter(filter) => filter.now().trail.measured,
        }
    }

    /// The steps kept for replay (at most MAX_STEPS).
    pub fn stored(&self) -> usize {
        match &self.mode {
            Mode::Exact(_) => 0,
            Mode::Filter(filter) => filter.steps.len(),
        }
    }
}

impl Filter {
    /// The state with this point's observation.
    fn now(&self) -> &Core {
        self.observed.as_ref().map_or(&self.core, |(core, _)| core)
    }

    fn observe(&mut self, spec: &EstimatorSpec, t: f64, z: Pose) {
        self.observed = None;
        let n = self.steps.len();
        let start = |j: usize| self.steps.get(j).map_or(self.core.current.time, |s| s.time);
        // the instant a sample taken at s measured, as the sensor takes it: the latest
        // communication point at or before s (the anchor's if none is)
        let instant = |s: f64| (1..=n).rev().find(|&j| not_after(start(j), s)).unwrap_or(0);
        let (sample, i) = if spec.period > 0.0 {
            let (k, t_k) = due_sample(self.t0, spec.period, spec.latency, t);
            (k, instant(t_k))
        } else {
            let i = instant(t - spec.latency);
            (self.core.points - (n - i) as u64, i)
        };
        let new = sample > self.core.sample && !same_bits(z, self.core.value) && is_finite(z);
        if i == 0 && !new {
            return;
        }
        // no sample to come measures before the instant of this one: the anchor moves there
        let mut core = self.core;
        for step in self.steps.range(..i) {
            core.anchor.propagate(step.command, step.h, step.turning);
            core.trail.passed(step);
        }
        if new {
            (core.sample, core.value) = (sample, z);
            let r = spec.variances();
            if core.anchor.update(z, r) {
                core.refused = 0;
                core.trail.sampled(z, true);
            } else if core.refused >= REFUSALS_BEFORE_RESET {
                core.anchor.reset(z, r);
                core.refused = 0;
                core.trail.sampled(z, false);
            } else {
                core.refused += 1;
            }
            core.current = self.steps.range(i..).fold(core.anchor.state, |mut state, step| {
                state.propagate(step.command, step.h, step.turning);
                state
            });
        }
        self.observed = Some((core, i));
    }

    fn predict(&mut self, command: Command, h: f64, turning: Turning) {
        if let Some((core, folded)) = self.observed.take() {
            self.core = core;
            self.steps.drain(..folded);
        }
        self.core.trail.measured = None;
        if !(h > 0.0 && h.is_finite()) {
            return;
        }
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let command = Command { v: finite(command.v), omega: finite(command.omega) };
        self.steps.push_back(Step { time: self.core.current.time, h, command, turning });
        self.core.current.propagate(command, h, turning);
        self.core.points += 1;
        if self.steps.len() > MAX_STEPS {
            if let Some(oldest) = self.steps.pop_front() {
                self.core.anchor.propagate(oldest.command, oldest.h, oldest.turning);
                self.core.trail.passed(&oldest);
            }
        }
    }
}
