//! The perturbed unicycle of METHOD.md section 2, with an optional world-frame push,
//! saturation of the commands and actuators (`actuators`: the velocities it moves with
//! follow the commands through a rate-limited lag).

use crate::numerics::geometry::{Pose, Vec2};
use crate::numerics::math;
use crate::numerics::ode::rk4;
use crate::robot::actuators::Actuators;
use crate::robot::command::{limit, Command};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A matched disturbance d(t) = offset + amplitude sin(2 pi frequency t).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    pub offset: f64,
    pub amplitude: f64,
    /// Hz
    pub frequency: f64,
}

impl Disturbance {
    pub const fn constant(offset: f64) -> Self {
        Disturbance { offset, amplitude: 0.0, frequency: 0.0 }
    }
    pub fn at(&self, t: f64) -> f64 {
        // the phase reduced to one cycle first: exact, and libm's sine is slow on huge arguments
        self.offset + self.amplitude * math::sin(TAU * (self.frequency * t).fract())
    }
    fn is_constant(&self) -> bool {
        self.amplitude == 0.0 || self.frequency == 0.0
    }
}

/// The paper's start (3 m, 2 m, 180 deg): the default of the Unicycle FMU, of
/// PoseRegulator's pose inputs and of the native closed loop.
pub const PAPER_START: Pose = Pose::new(3.0, 2.0, std::f64::consts::PI);

/// The plant's parameters. A limit of 0 means no saturation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Unicycle {
    /// On the linear velocity (m/s).
    pub d1: Disturbance,
    /// On the angular velocity (rad/s).
    pub d2: Disturbance,
    pub v_max: f64,
    pub omega_max: f64,
    pub actuators: Actuators,
}

/// The plant's state: the pose and the velocities the actuators deliver (without the
/// disturbances), which equal the saturated commands when the actuators have no dynamics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    pub pose: Pose,
    pub velocity: Command,
}

impl Motion {
    pub fn at_rest(pose: Pose) -> Motion {
        Motion { pose, velocity: Command::default() }
    }
}

/// Longest substep of the integrator used under time-varying disturbances or actuator
/// dynamics (s): 1 ms, at most a 50th of the fastest disturbance's period and a 20th of
/// the shortest lag's time constant.
const MAX_SUBSTEP: f64 = 1e-3;
const SUBSTEPS_PER_PERIOD: f64 = 50.0;
const SUBSTEPS_PER_LAG: f64 = 20.0;
/// The most substeps one step takes, which bounds its cost whatever h: a longer step
/// (over 50 s at 1 ms) takes longer substeps, and RK4's error then grows like
/// (2 pi f h / MAX_SUBSTEPS)^4. With actuator dynamics the step is cut where a ramp
/// ends, at most 2 more substeps.
const MAX_SUBSTEPS: f64 = 5e4;

impl Unicycle {
    /// The paper's disturbances d1 = 0.1 m/s, d2 = -0.1 rad/s, ideal actuators without
    /// saturation: the default of the Unicycle FMU and of the native closed loop.
    pub const PAPER: Unicycle = Unicycle {
        d1: Disturbance::constant(0.1),
        d2: Disturbance::constant(-0.1),
        v_max: 0.0,
        omega_max: 0.0,
        actuators: Actuators::IDEAL,
    };

    /// The set points of the actuators: the commands clamped to v_max and omega_max,
    /// then scaled to the wheels' top speed.
    pub fn saturate(&self, w: Command) -> Command {
        let clamp = |x: f64, max: f64| limit(max).map_or(x, |m| x.clamp(-m, m));
        self.actuators.saturate(Command { v: clamp(w.v, self.v_max), omega: clamp(w.omega, self.omega_max) })
    }

    /// The motion after holding command `w` and push velocity `push` (world frame) from
    /// time `t` for `h` seconds. Without actuator dynamics: exact (a circular arc) for
    /// constant disturbances, RK4 substeps otherwise (see MAX_SUBSTEP). With them, the
    /// delivered velocities are exact (`actuators`) and the pose takes RK4 substeps,
    /// cut where a ramp ends so that every substep's rates are smooth.
    pub fn step(&self, mut motion: Motion, t: f64, h: f64, w: Command, push: Vec2) -> Motion {
        self.advance(&mut motion, t, h, w, push);
        motion
    }

    /// `step` in place: the FMU's macro step writes its motion there, where a returned
    /// value is built on the stack and copied (the copy's loads wait for the stores).
    pub fn advance(&self, motion: &mut Motion, t: f64, h: f64, w: Command, push: Vec2) {
        *motion = self.stepped(motion, t, h, w, push);
    }

    #[inline(always)]
    fn stepped(&self, motion: &Motion, t: f64, h: f64, w: Command, push: Vec2) -> Motion {
        let w = self.saturate(w);
        if !self.actuators.has_dynamics() {
            let pose = if self.d1.is_constant() && self.d2.is_constant() {
                arc(motion.pose, w.v + self.d1.offset, w.omega + self.d2.offset, h, push)
            } else {
                self.substeps(motion.pose, t, h, self.substeps_in(h, h), |_| w, push)
            };
            return Motion { pose, velocity: w };
        }
        let response = self.actuators.response(motion.velocity, w);
        let velocity = |s: f64| Command { v: response[0].at(s - t), omega: response[1].at(s - t) };
        let [a, b] = response.map(|r| r.ramp_end);
        let cuts = [a.min(b), a.max(b)].into_iter().filter(|&s| s > 0.0 && s < h).chain([h]);
        let (mut from, mut pose) = (0.0, motion.pose);
        for to in cuts {
            if to > from {
                pose = self.substeps(pose, t + from, to - from, self.substeps_in(to - from, h), velocity, push);
                from = to;
            }
        }
        Motion { pose, velocity: velocity(t + h) }
    }

    /// The substeps for `span` seconds of a step of `h`: of at most MAX_SUBSTEP (or
    /// shorter for fast disturbances and lags), at most MAX_SUBSTEPS a step.
    fn substeps_in(&self, span: f64, h: f64) -> usize {
        let varying = |d: &Disturbance| if d.is_constant() { 0.0 } else { d.frequency };
        let frequency = varying(&self.d1).max(varying(&self.d2));
        let lags = [self.actuators.lag_v, self.actuators.lag_omega].into_iter().filter_map(limit);
        let lag = lags.fold(f64::INFINITY, f64::min);
        let substep = MAX_SUBSTEP.min(1.0 / (SUBSTEPS_PER_PERIOD * frequency)).min(lag / SUBSTEPS_PER_LAG);
        // for the whole step, ceil(h / substep) clamped to MAX_SUBSTEPS; the pieces of a
        // cut step share that budget
        (span / substep.max(h / MAX_SUBSTEPS)).ceil().clamp(1.0, MAX_SUBSTEPS) as usize
    }

    /// `n` RK4 substeps over [t, t + span] with the velocities `velocity(t)` and the
    /// disturbances added.
    fn substeps(&self, pose: Pose, t: f64, span: f64, n: usize, velocity: impl Fn(f64) -> Command, push: Vec2) -> Pose {
        let dt = span / n as f64;
        let rate = |t: f64, p: [f64; 3]| -> [f64; 3] {
            let w = velocity(t);
            let v = w.v + self.d1.at(t);
            let (s, c) = math::sin_cos(p[2]);
            [v * c + push.x, v * s + push.y, w.omega + self.d2.at(t)]
        };
        let p = (0..n).fold([pose.x, pose.y, pose.theta], |p, i| rk4(rate, t + i as f64 * dt, p, dt));
        Pose::new(p[0], p[1], p[2])
    }
}

/// The exact motion under constant body velocities (v, omega) and a constant push.
pub fn arc(pose: Pose, v: f64, omega: f64, h: f64, push: Vec2) -> Pose {
    let half = 0.5 * omega * h;
    let mid = pose.theta + half;
    let ds = v * h * math::sinc(half);
    let (s, c) = math::sin_cos(mid);
    Pose::new(pose.x + ds * c + push.x * h, pose.y + ds * s + push.y * h, pose.theta + omega * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_matches_fine_integration() {
        let plant = Unicycle {
            d1: Disturbance { offset: 0.1, amplitude: 1e-300, frequency: 1e-300 },
            d2: Disturbance::constant(-0.3),
            ..Default::default()
        };
        // amplitude*frequency so small the integrator path is taken but d is constant
        let start = Pose::new(1.0, -2.0, 0.4);
        let w = Command { v: 0.7, omega: 1.1 };
        let push = Vec2::new(0.05, -0.02);
        let exact = arc(start, 0.8, 0.8, 0.5, push);
        let rk4 = plant.step(Motion::at_rest(start), 0.0, 0.5, w, push).pose;
        assert!((exact.x - rk4.x).abs() < 1e-12 && (exact.y - rk4.y).abs() < 1e-12);
        assert!((exact.theta - rk4.theta).abs() < 1e-12);
    }

    #[test]
    fn straight_line_when_not_turning() {
        let p = arc(Pose::new(0.0, 0.0, 0.0), 2.0, 0.0, 1.5, Vec2::ZERO);
        assert_eq!(p, Pose::new(3.0, 0.0, 0.0));
    }

    #[test]
    fn full_circle_returns_to_start() {
        let r = 0.5;
        let omega = 1.0;
        let p = arc(Pose::new(1.0, 1.0, 0.3), r * omega, omega, TAU, Vec2::ZERO);
        assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn saturation_clamps_both_ways() {
        let plant = Unicycle { v_max: 1.0, omega_max: 0.5, ..Default::default() };
        assert_eq!(plant.saturate(Command { v: -3.0, omega: 2.0 }), Command { v: -1.0, omega: 0.5 });
        assert_eq!(plant.saturate(Command { v: 0.2, omega: -0.1 }), Command { v: 0.2, omega: -0.1 });
    }

    /// Straight runs from rest at 10 ms steps with command `w`: the delivered velocities
    /// and the poses at every step.
    fn run(plant: &Unicycle, w: Command, steps: usize) -> Vec<Motion> {
        let h = 0.01;
        let mut motion = Motion::at_rest(Pose::new(0.0, 0.0, 0.0));
        let mut all = vec![motion];
        for k in 0..steps {
            motion = plant.step(motion, k as f64 * h, h, w, Vec2::ZERO);
            all.push(motion);
        }
        all
    }

    fn lagged(lag_v: f64, lag_omega: f64, accel_max: f64, alpha_max: f64) -> Unicycle {
        let actuators = Actuators { lag_v, lag_omega, accel_max, alpha_max, ..Actuators::IDEAL };
        Unicycle { actuators, ..Default::default() }
    }

    #[test]
    fn a_lag_follows_one_minus_exp_and_the_pose_its_integral() {
        let lag = 0.3;
        let motions = run(&lagged(lag, 0.0, 0.0, 0.0), Command { v: 0.8, omega: 0.0 }, 200);
        for (k, m) in motions.iter().enumerate() {
            let t = k as f64 * 0.01;
            let rise = 1.0 - (-t / lag).exp();
            assert!((m.velocity.v - 0.8 * rise).abs() < 1e-12, "t = {t}: {}", m.velocity.v);
            // x = v (t - T (1 - exp(-t/T))), integrated by the substeps
            assert!((m.pose.x - 0.8 * (t - lag * rise)).abs() < 1e-12, "t = {t}: {}", m.pose.x);
        }
    }

    #[test]
    fn acceleration_limits_bound_the_rates() {
        let (a, alpha) = (0.5, 2.0);
        for plant in [lagged(0.0, 0.0, a, alpha), lagged(0.2, 0.05, a, alpha)] {
            let motions = run(&plant, Command { v: -1.0, omega: 3.0 }, 600);
            let rates = motions.windows(2).map(|m| {
                ((m[1].velocity.v - m[0].velocity.v) / 0.01, (m[1].velocity.omega - m[0].velocity.omega) / 0.01)
            });
            let (dv, domega) =
                rates.fold((0.0f64, 0.0f64), |(v, o), (dv, domega)| (v.max(dv.abs()), o.max(domega.abs())));
            assert!(dv <= a * (1.0 + 1e-9) && dv > 0.99 * a, "{dv}");
            assert!(domega <= alpha * (1.0 + 1e-9) && domega > 0.99 * alpha, "{domega}");
            let end = motions.last().unwrap().velocity;
            assert!((end.v + 1.0).abs() < 1e-9 && (end.omega - 3.0).abs() < 1e-9, "{end:?}");
        }
    }

    #[test]
    fn wheel_saturation_keeps_the_wheels_within_and_the_turn() {
        let actuators = Actuators { wheel_speed_max: 6.0, ..Actuators::IDEAL };
        let plant = Unicycle { actuators, ..Default::default() };
        for w in [Command { v: 1.5, omega: 0.8 }, Command { v: -0.4, omega: -4.0 }, Command { v: 0.0, omega: 9.0 }] {
            let delivered = plant.step(Motion::default(), 0.0, 0.01, w, Vec2::ZERO).velocity;
            let s = actuators.wheels.speeds(delivered);
            assert!(s.left.abs().max(s.right.abs()) <= 6.0 * (1.0 + 1e-12), "{s:?}");
            assert_eq!((delivered.v.signum(), delivered.omega.signum()), (w.v.signum(), w.omega.signum()));
        }
    }

    #[test]
    fn ideal_actuators_take_the_ideal_paths_bit_for_bit() {
        // wheels and limits that do not bind change nothing, to the bit
        let mut plant = Unicycle::PAPER;
        plant.actuators.wheels = crate::robot::wheels::Wheels { radius: 0.2, track: 0.7 };
        let start = Motion { pose: Pose::new(1.0, -2.0, 0.4), velocity: Command { v: 5.0, omega: -5.0 } };
        let w = Command { v: 0.7, omega: 1.1 };
        let push = Vec2::new(0.05, -0.02);
        let end = plant.step(start, 3.0, 0.01, w, push);
        assert_eq!(end.pose, arc(start.pose, 0.8, 1.0, 0.01, push));
        assert_eq!(end.velocity, w);
        // time-varying disturbances: the RK4 substeps of the rates without actuators
        plant.d1 = Disturbance { offset: 0.1, amplitude: 0.05, frequency: 0.3 };
        let end = plant.step(start, 3.0, 0.01, w, push);
        let rate = |t: f64, p: [f64; 3]| {
            let v = w.v + plant.d1.at(t);
            let (s, c) = math::sin_cos(p[2]);
            [v * c + push.x, v * s + push.y, w.omega + plant.d2.at(t)]
        };
        let dt = 0.01 / 10.0;
        let p = (0..10).fold([1.0, -2.0, 0.4], |p, i| rk4(rate, 3.0 + i as f64 * dt, p, dt));
        assert_eq!(end.pose, Pose::new(p[0], p[1], p[2]));
    }

    #[test]
    fn actuated_steps_are_accurate_at_any_length() {
        // one 2 s step against 40 000 short ones (one substep each, 20 times finer), with
        // every dynamics at once and a sinusoid: 2.2e-12 m apart when written
        let mut plant = lagged(0.15, 0.08, 0.6, 3.0);
        plant.d1 = Disturbance { offset: 0.05, amplitude: 0.1, frequency: 0.5 };
        plant.actuators.wheel_speed_max = 12.0;
        let start = Motion { pose: Pose::new(0.5, 0.2, 0.1), velocity: Command { v: 0.3, omega: -1.0 } };
        let w = Command { v: 1.0, omega: 2.0 };
        let long = plant.step(start, 1.0, 2.0, w, Vec2::ZERO);
        let fine = (0..40_000).fold(start, |m, k| plant.step(m, 1.0 + k as f64 * 5e-5, 5e-5, w, Vec2::ZERO));
        let d = (long.pose.position() - fine.pose.position()).norm();
        assert!(d < 1e-10 && (long.pose.theta - fine.pose.theta).abs() < 1e-10, "{d:e}");
        assert!((long.velocity.v - fine.velocity.v).abs() < 1e-12);
    }
}
