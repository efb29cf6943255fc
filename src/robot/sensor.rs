//! A pose sensor (GPS + compass, motion capture): it samples the true pose every
//! `period` (or at every communication point), delivers each sample `latency` later,
//! adds a bias and seeded Gaussian noise, and misses a sample with probability
//! `dropout` (the last delivered value is then held).
//!
//! Sample k is taken at t_k = t0 + k period of the pose then (the latest input at or
//! before t_k), and is the output from t_k + latency until the next one; before
//! t0 + latency the output is sample 0, the first input. Its noise and dropout come from
//! random stream k of the seed, so a period that is a multiple of the step gives the same
//! samples whatever the step. With period 0 every communication point is a sample,
//! numbered in order.

use crate::numerics::geometry::Pose;
use crate::numerics::random::SplitMix64;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The sensor's parameters; all 0 is the ideal sensor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    /// Noise standard deviation per position axis (m).
    pub sigma_xy: f64,
    /// Noise standard deviation of the heading (rad).
    pub sigma_theta: f64,
    /// Time between samples (s); 0: a sample at every communication point.
    pub period: f64,
    /// Delay from a sample to its delivery (s).
    pub latency: f64,
    pub bias: Pose,
    /// Probability that a sample is missed.
    pub dropout: f64,
    pub seed: i32,
}

impl Default for Sensor {
    /// The ideal sensor (seed 1 for when noise is turned on).
    fn default() -> Self {
        Sensor {
            sigma_xy: 0.0,
            sigma_theta: 0.0,
            period: 0.0,
            latency: 0.0,
            bias: Pose::default(),
            dropout: 0.0,
            seed: 1,
        }
    }
}

/// Slots per latency: the history keeps at most one input per slot of latency / SLOTS
/// and one per sample interval, over less than latency + period, so at most
/// 2 x SLOTS + 2 poses whatever the step; it is exact while no slot sees two inputs, i.e.
/// for steps of at least latency / SLOTS.
pub const SLOTS: f64 = 1e3;

/// Relative tolerance of time comparisons: communication points are t0 + n h, sample
/// times t0 + k period, and the two may differ in the last bits where they coincide.
const TOLERANCE: f64 = 1e-9;

/// An input pose and when it came; `point` numbers the communication points.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Stamped {
    time: f64,
    pose: Pose,
    point: u64,
}

/// A delivered measurement and the sample it is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reading {
    pub sample: u64,
    pub pose: Pose,
}

/// What the sensor remembers between communication points: the inputs a later sample
/// may still measure, and the last delivered reading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sampler {
    start_time: f64,
    history: VecDeque<Stamped>,
    points: u64,
    held: Option<Reading>,
}

/// `a <= b` up to the tolerance of time comparisons.
pub fn not_after(a: f64, b: f64) -> bool {
    a <= b + TOLERANCE * b.abs().max(1.0)
}

/// The sample due at time t when sampling from t0 every `period` (> 0) with `latency`:
/// its number k and its time t0 + k period.
pub fn due_sample(t0: f64, period: f64, latency: f64, t: f64) -> (u64, f64) {
    let k = ((t - latency - t0) / period + TOLERANCE).floor().max(0.0);
    (k as u64, t0 + k * period)
}

/// The index of the grid cell (t0 + (i - 1) width, t0 + i width] that holds `t`.
fn cell(t: f64, t0: f64, width: f64) -> f64 {
    ((t - t0) / width - TOLERANCE).ceil()
}

impl Sensor {
    /// The noise (x, y, theta) and whether sample k is missed, from stream k.
    fn draw(&self, k: u64) -> (Pose, bool) {
        let mut rng = SplitMix64::stream(self.seed as u64, k);
        let missed = rng.uniform(0.0, 1.0) < self.dropout;
        let (x, y) = rng.gaussians();
        let (theta, _) = rng.gaussians();
        (Pose::new(self.sigma_xy * x, self.sigma_xy * y, self.sigma_theta * theta), missed)
    }

    /// Sample k as measured from the true pose.
    fn measure(&self, k: u64, pose: Pose) -> (Pose, bool) {
        let (noise, missed) = self.draw(k);
        let b = self.bias;
        (Pose::new(pose.x + b.x + noise.x, pose.y + b.y + noise.y, pose.theta + b.theta + noise.theta), missed)
    }

    /// The width of the history's slots: latency / SLOTS (0: no thinning).
    fn slot(&self) -> f64 {
        self.latency / SLOTS
    }
}

impl Sampler {
    pub fn new(start_time: f64) -> Self {
        Sampler { start_time, history: VecDeque::new(), points: 0, held: None }
    }

    /// The latest of the inputs (the history, then `now`) at or before time s; the first
    /// if none is.
    fn latest(&self, now: Stamped, s: f64) -> Stamped {
        let mut inputs = self.history.iter().copied().chain([now]);
        let first = inputs.next().unwrap_or(now);
        inputs.take_while(|e| not_after(e.time, s)).last().unwrap_or(first)
    }

    /// The sample due at time t and the input it measures, `now` the input at t.
    fn due(&self, sensor: &Sensor, t: f64, now: Stamped) -> (u64, Stamped) {
        if sensor.period > 0.0 {
            let (k, t_k) = due_sample(self.start_time, sensor.period, sensor.latency, t);
            (k, self.latest(now, t_k))
        } else {
            let input = self.latest(now, t - sensor.latency);
            (input.point, input)
        }
    }

    /// The reading at communication point t with true pose `pose`. It depends on what was
    /// committed before t only, so reading again after the input changes is consistent.
    pub fn read(&self, sensor: &Sensor, t: f64, pose: Pose) -> Reading {
        let (k, input) = self.due(sensor, t, Stamped { time: t, pose, point: self.points });
        match self.held {
            Some(held) if held.sample == k => held,
            _ => {
                let (measured, missed) = sensor.measure(k, input.pose);
                match (missed, self.held) {
                    (true, Some(held)) => held, // the first sample is always delivered
                    _ => Reading { sample: k, pose: measured },
                }
            }
        }
    }

    /// Ends communication point t, whose input was `pose` and reading `reading`: the
    /// input joins the history, which forgets what no later sample can measure.
    pub fn commit(&mut self, sensor: &Sensor, t: f64, pose: Pose, reading: Reading) {
        let now = Stamped { time: t, pose, point: self.points };
        let (_, oldest_needed) = self.due(sensor, t, now);
        let t0 = self.start_time;
        let same_cell = |a: f64, b: f64, width: f64| width > 0.0 && cell(a, t0, width) == cell(b, t0, width);
        // an input that no sample time and no slot boundary separates from the last
        // replaces it: only the latest input at or before each sample time is measured
        if let Some(last) = self.history.back() {
            if same_cell(last.time, t, sensor.period) || same_cell(last.time, t, sensor.slot()) {
                self.history.pop_back();
            }
        }
        self.history.push_back(now);
        while self.history.len() > 1 && self.history[1].time <= oldest_needed.time {
            self.history.pop_front();
        }
        self.points += 1;
        self.held = Some(reading);
    }

    /// How many input poses are kept (at most 2 x SLOTS + 2).
    pub fn stored(&self) -> usize {
        self.history.len()
    }
}
