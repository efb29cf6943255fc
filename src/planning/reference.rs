//! The reference z_d(t) and its exact derivative (METHOD.md section 5): the controlled
//! point's own path, z_d = z_f + P(s((t - t0)/tau)) (the paper's planner), or the
//! heading-exact reference z_d = p_f + P + l T of a path P of the axle centre
//! (METHOD.md section 11), or the axle path z_d = p_f + P of the tracker's reference
//! robot (METHOD.md 13).

use crate::numerics::geometry::{Direction, Vec2};
use crate::numerics::ode::rk4_from;
use crate::numerics::peak::peak;
use crate::planning::path::Curve;
use crate::robot::command::Command;
use crate::robot::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};

/// How the path parameter sigma advances with normalised time r = (t - t0)/tau.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeLaw {
    /// s(r) = 10 r^3 - 15 r^4 + 6 r^5: rest to rest, zero acceleration at both ends.
    #[default]
    Quintic,
    /// s(r) = r.
    Linear,
}

impl TimeLaw {
    /// (s(r), s'(r)) for r in [0, 1].
    pub fn eval(self, r: f64) -> (f64, f64) {
        match self {
            TimeLaw::Quintic => {
                let r2 = r * r;
                (r2 * r * (10.0 + r * (-15.0 + 6.0 * r)), 30.0 * r2 * (1.0 - r) * (1.0 - r))
            }
            TimeLaw::Linear => (r, 1.0),
        }
    }
}

/// How sigma advances with r: the chosen law from rest (a plan), or, after a replan
/// mid-run, a law that continues the running reference's speed.
///
/// Why a law of its own: a replan at t starts a new path from the robot, which is
/// moving; the chosen laws start at rest, and restarting the quintic would drop the
/// reference speed to 0 (a jump in v of the whole feedforward). Re-using the old law's
/// progress fraction on the new path keeps the speed only where the new curve's
/// parametrisation happens to match the old one's. `Continued` matches it exactly: its
/// start rate s'(0) = a is the old reference's path speed times the remaining time over
/// the new path's |P'(0)|, and it ends at rest with zero acceleration at the arrival time
/// like the quintic: 1 - s(r) = (1 - r)^3 (1 + (3 - a) r), the quartic with these four
/// conditions. Its rate s'(r) = (1 - r)^2 (a + 4 (3 - a) r) stays >= 0 for a in [0, 4]:
/// the start rate is clamped there (a > 4 asks to shed more speed than the path left
/// allows; `Regulator::replan_if_due` replans nowhere near that).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Law {
    Fresh(TimeLaw),
    Continued { rate: f64 },
}

/// The largest start rate of `Law::Continued` that keeps sigma monotone.
pub const MAX_START_RATE: f64 = 4.0;

impl Law {
    /// The law that starts with the shaped point moving at `speed` (m/s) along a path
    /// with |P'(0)| = `start_speed`, arriving `tau` seconds later.
    pub fn continued(speed: f64, start_speed: f64, tau: f64) -> Law {
        Law::Continued { rate: (speed * tau / start_speed).clamp(0.0, MAX_START_RATE) }
    }

    /// (s(r), s'(r)) for r in [0, 1].
    pub fn eval(self, r: f64) -> (f64, f64) {
        match self {
            Law::Fresh(law) => law.eval(r),
            Law::Continued { rate } => {
                let (q, b) = (1.0 - r, 3.0 - rate);
                (1.0 - q * q * q * (1.0 + b * r), q * q * (rate + 4.0 * b * r))
            }
        }
    }
}

impl From<TimeLaw> for Law {
    fn from(law: TimeLaw) -> Law {
        Law::Fresh(law)
    }
}

/// Which point the planned curve shapes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// The controlled point itself (the paper).
    ControlledPoint,
    /// The axle centre; the controlled point at distance `l` along the direction of
    /// travel T follows z_d = P + l T, whose heading along the path is exact.
    Axle { l: f64 },
    /// The axle centre of the tracker's reference robot, z_d = P, heading along T
    /// (METHOD.md 13).
    ReferenceRobot,
}

/// A planned path run in time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    pub curve: Curve,
    /// The shaped point's goal, origin of the curve's coordinates: z_f, or the goal
    /// position p_f for the axle.
    pub goal: Vec2,
    pub shape: Shape,
    /// The motion direction s along the path.
    pub direction: Direction,
    /// Start time t0 (s).
    pub t0: f64,
    /// Arrival time after t0 (s).
    pub tau: f64,
    pub law: Law,
}

impl Reference {
    /// The reference relative to the goal at path parameter sigma, and its derivative
    /// d/dsigma (for the axle: P' + l kappa |P'| n(angle of P'), METHOD.md 11).
    pub fn shaped(&self, sigma: f64) -> (Vec2, Vec2) {
        let (p, dp) = (self.curve.point(sigma), self.curve.derivative(sigma));
        match self.shape {
            Shape::ControlledPoint | Shape::ReferenceRobot => (p, dp),
            Shape::Axle { l } => {
                let speed = dp.norm();
                let along = dp * (1.0 / speed);
                let kappa = self.curve.curvature_along(sigma, dp, speed);
                let turn = Vec2::new(-along.y, along.x) * (l * kappa * speed); // n of dp's angle
                (p + along * l, dp + turn)
            }
        }
    }

    /// (sigma, dsigma/dt) at t: at rest at 0 before t0 and at 1 after t0 + tau.
    fn progress(&self, t: f64) -> (f64, f64) {
        let r = (t - self.t0) / self.tau;
        match r {
            _ if r <= 0.0 => (0.0, 0.0),
            _ if r >= 1.0 => (1.0, 0.0),
            _ => {
                let (sigma, rate) = self.law.eval(r);
                (sigma, rate / self.tau)
            }
        }
    }

    /// The shaped point's speed along its path at t, |P'| sigma' (m/s): what a replan's
    /// `Law::Continued` starts with.
    pub fn path_speed(&self, t: f64) -> f64 {
        let (sigma, rate) = self.progress(t);
        self.curve.derivative(sigma).norm() * rate
    }

    /// (z_d(t), z_d'(t)); before t0 the start at rest, after t0 + tau the goal at rest.
    pub fn at(&self, t: f64) -> (Vec2, Vec2) {
        let (sigma, rate) = self.progress(t);
        let (z, dz) = self.shaped(sigma);
        (self.goal + z, dz * rate)
    }

    /// (theta_r(t), omega_r(t)): the heading of travel along the curve P in the motion
    /// direction (the angle of T, + pi backward) and its rate kappa |P'| sigma'; the
    /// heading of the reference robot, and of the heading-exact solution (METHOD.md 11, 13).
    pub fn heading(&self, t: f64) -> (f64, f64) {
        let (sigma, rate) = self.progress(t);
        let dp = self.curve.derivative(sigma);
        (self.direction.heading_along(dp), self.curve.curvature(sigma) * dp.norm() * rate)
    }

    /// The peak |v| and |omega| of the nominal motion: for the axle shapes the exact
    /// solution (v = |P'| sigma', omega = kappa v: steps / 4 samples refined around their
    /// local maxima), for the controlled point the zero dynamics from heading `theta0` (RK4,
    /// `steps` steps). Both scale with 1 / tau.
    pub fn peaks(&self, vp: &VirtualPoint, theta0: f64, steps: usize) -> (f64, f64) {
        let (mut v_peak, mut omega_peak) = (0.0f64, 0.0f64);
        match self.shape {
            Shape::Axle { .. } | Shape::ReferenceRobot => {
                // closed forms of the time fraction r, sampled and refined (`peak`)
                let v = |r: f64| {
                    let (sigma, rate) = self.law.eval(r);
                    (sigma, self.curve.derivative(sigma).norm() * rate / self.tau)
                };
                let samples = (steps / 4).max(8);
                v_peak = peak(|r| v(r).1, samples);
                omega_peak = peak(
                    |r| {
                        let (sigma, v) = v(r);
                        (self.curve.curvature(sigma) * v).abs()
                    },
                    samples,
                );
            }
            Shape::ControlledPoint => {
                self.nominal(vp, theta0, steps, |_, _, w| {
                    v_peak = v_peak.max(w.v.abs());
                    omega_peak = omega_peak.max(w.omega.abs());
                });
            }
        }
        (v_peak, omega_peak)
    }

    /// The motion of a robot whose controlled point follows this reference exactly, with
    /// no disturbance: the heading obeys the zero dynamics theta' = (M^-1 z_d')_omega
    /// (METHOD.md section 3). RK4 with `steps` steps over [t0, t0 + tau]; `visit` sees
    /// (t, theta, commands) at every step's start and at the end. Returns the final heading.
    pub fn nominal(
        &self,
        vp: &VirtualPoint,
        theta0: f64,
        steps: usize,
        mut visit: impl FnMut(f64, f64, Command),
    ) -> f64 {
        let h = self.tau / steps as f64;
        let command = |t: f64, theta: f64| vp.inverse(theta, self.at(t).1);
        let mut theta = theta0;
        for k in 0..steps {
            let t = self.t0 + k as f64 * h;
            let w = command(t, theta);
            visit(t, theta, w);
            theta = rk4_from(|t, [theta]| [command(t, theta).omega], t, [theta], [w.omega], h)[0];
        }
        let end = self.t0 + self.tau;
        visit(end, theta, command(end, theta));
        theta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_is_rest_to_rest() {
        assert_eq!(TimeLaw::Quintic.eval(0.0), (0.0, 0.0));
        let (s, ds) = TimeLaw::Quintic.eval(1.0);
        assert!((s - 1.0).abs() < 1e-15 && ds.abs() < 1e-15);
        let (s, ds) = TimeLaw::Quintic.eval(0.5);
        assert!((s - 0.5).abs() < 1e-15 && (ds - 1.875).abs() < 1e-15);
    }

    #[test]
    fn continued_law_starts_at_its_rate_and_ends_at_rest() {
        for rate in [0.0, 1.0, 2.5, MAX_START_RATE] {
            let law = Law::Continued { rate };
            assert_eq!(law.eval(0.0), (0.0, rate));
            let (s, ds) = law.eval(1.0);
            assert!(s == 1.0 && ds == 0.0);
            let h = 1e-6;
            for r in [0.1, 0.5, 0.9] {
                let fd = (law.eval(r + h).0 - law.eval(r - h).0) / (2.0 * h);
                assert!((fd - law.eval(r).1).abs() < 1e-8 && law.eval(r).1 >= 0.0, "rate {rate} r {r}");
            }
        }
        assert_eq!(Law::continued(1.0, 0.5, 10.0), Law::Continued { rate: MAX_START_RATE });
    }

    #[test]
    fn derivative_matches_difference_quotient() {
        let curve = Curve::new(crate::planning::path::Family::Cy, Vec2::new(3.0, 2.0), 0.5, 0.3, 0.4).unwrap();
        for (law, shape) in [(TimeLaw::Quintic, Shape::ControlledPoint), (TimeLaw::Linear, Shape::Axle { l: 0.1 })] {
            let r = Reference {
                curve,
                goal: Vec2::new(1.0, -1.0),
                shape,
                direction: Direction::Forward,
                t0: 2.0,
                tau: 30.0,
                law: law.into(),
            };
            for t in [3.0, 10.0, 25.0, 31.5] {
                let h = 1e-6;
                let fd = (r.at(t + h).0 - r.at(t - h).0) * (0.5 / h);
                let exact = r.at(t).1;
                assert!((fd - exact).norm() < 1e-8, "{law:?} t={t}: {fd:?} vs {exact:?}");
            }
        }
    }
}
