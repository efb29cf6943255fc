//! The reference z_d(t) and its exact derivative (METHOD.md section 5): the controlled
//! point's own path, z_d = z_f + P(s((t - t0)/tau)) (the paper's planner), or the
//! heading-exact reference z_d = p_f + P + l T of a path P of the axle centre
//! (METHOD.md section 11), or the axle path z_d = p_f + P of the tracker's reference
//! robot (METHOD.md 13).

use crate::numerics::geometry::{Direction, Vec2};
use crate::numerics::math;
use crate::numerics::ode::rk4_from;
use crate::numerics::peak::peak;
use crate::planning::path::Curve;
use crate::planning::profile::Profile;
use crate::robot::command::Command;
use crate::robot::virtual_point::VirtualPoint;
use crate::robot::wheels::Wheels;
use serde::{Deserialize, Serialize};

/// How the path parameter sigma advances with normalised time r = (t - t0)/tau: the
/// planner's option.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeLaw {
    /// s(r) = 10 r^3 - 15 r^4 + 6 r^5: rest to rest, zero acceleration at both ends.
    #[default]
    Quintic,
    /// s(r) = r.
    Linear,
    /// The time-optimal motion within the limits, stretched to tau (`profile`): for the
    /// axle paths of the heading-exact planner and of the tracker's reference robot.
    Shaped,
}

impl TimeLaw {
    /// The law's closed form, `None` for the shaped law, which depends on the path.
    pub fn polynomial(self) -> Option<Polynomial> {
        match self {
            TimeLaw::Quintic => Some(Polynomial::Quintic),
            TimeLaw::Linear => Some(Polynomial::Linear),
            TimeLaw::Shaped => None,
        }
    }
}

/// The time laws in closed form, the same for every path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Polynomial {
    Quintic,
    Linear,
}

impl Polynomial {
    /// (s(r), s'(r)) for r in [0, 1].
    pub fn eval(self, r: f64) -> (f64, f64) {
        match self {
            Polynomial::Quintic => {
                let r2 = r * r;
                (r2 * r * (10.0 + r * (-15.0 + 6.0 * r)), 30.0 * r2 * (1.0 - r) * (1.0 - r))
            }
            Polynomial::Linear => (r, 1.0),
        }
    }
}

/// The motion along its path a replan continues: the shaped point's speed |P'| sigma'
/// (m/s) and its rate of change (m/s^2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Continuation {
    pub speed: f64,
    pub acceleration: f64,
}

/// How sigma advances with r: the chosen law from rest (a plan), or, after a replan
/// mid-run, a law that continues the running reference's motion.
///
/// Why a law of its own: a replan at t starts a new path from the robot, which is
/// moving; the chosen laws start at rest, and restarting the quintic would drop the
/// reference speed to 0 (a jump in v of the whole feedforward). Re-using the old law's
/// progress fraction on the new path keeps the speed only where the new curve's
/// parametrisation happens to match the old one's. `Continued` matches the motion
/// instead: it is the quintic with s(0) = 0, s'(0) = a, s''(0) = b and, like the
/// quintic from rest, s(1) = 1, s'(1) = s''(1) = 0 (at rest at the arrival time, no
/// acceleration step there), written 1 - s(r) = (1 - r)^3 (1 + beta r + gamma r^2)
/// with beta = 3 - a, gamma = (12 - 6 a - b) / 2; a and b make the path speed and its
/// rate at the start those of the old reference (`Law::continuing`). So speed and
/// acceleration are continuous across a replan, and a replan along the old path itself
/// (the same curve, whose sigma is then affine in the old one) gives back the rest of
/// the old law exactly, however often it is replanned: the old law's remainder is the
/// quintic of the same six conditions.
///
/// `Shaped` is the time-optimal profile of the path from rest (`profile`), stretched to
/// tau; a replan continues it with `Continued` as any other.
///
/// `Decaying` is 1 - s(r) = (1 - r)^a: a start rate a beyond the quintics' reach
/// (`Law::speed_only`), the speed kept and falling to rest at the arrival.
///
/// Serialized tagged: the FMU state's format (postcard) is not self-describing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Law {
    Fresh(Polynomial),
    Continued { beta: f64, gamma: f64 },
    Shaped(Box<Profile>),
    Decaying { a: f64 },
}

/// The largest start rate a = s'(0) of `Law::Continued`'s fallback (`Law::speed_only`):
/// beyond it no law of the family starts at a and keeps its rate >= 0, and `Decaying`
/// starts there instead.
pub const MAX_START_RATE: f64 = 5.0;

impl Law {
    /// The law that continues the motion `from` on `curve`, arriving `tau` seconds later.
    /// Where the quintic's rate would turn negative somewhere (the reference backing up:
    /// a path whose start is far from the old reference's motion), the law that matches
    /// the start speed alone (`speed_only`) instead.
    pub fn continuing(from: &Continuation, curve: &Curve, tau: f64) -> Law {
        let (d, dd) = (curve.derivative(0.0), curve.second_derivative(0.0));
        let speed = d.norm();
        let rate = from.speed / speed;
        let a = rate * tau;
        let b = (from.acceleration - d.dot(dd) / speed * rate * rate) / speed * tau * tau;
        let matched = Law::Continued { beta: 3.0 - a, gamma: (12.0 - 6.0 * a - b) / 2.0 };
        match matched.is_monotone() {
            true => matched,
            false => Law::speed_only(a),
        }
    }

    /// The law that starts at rate a (>= 0) with its rate >= 0 throughout: of the family
    /// (rate (1 - r)^2 h(r)) the quartic gamma = 0 up to a = 4, h(r) = a + 4 (3 - a) r,
    /// then gamma = a - 4, the least with h(1) >= 0, h(r) = (1 - r) (a - 5 (a - 4) r), up
    /// to MAX_START_RATE; beyond, `Decaying` (rate a (1 - r)^(a - 1)). Why beyond 4: a
    /// replan from the path onto a cubic whose parametrisation starts slow needed a = 4.03
    /// to 4.94 (8 of 22505 replans from a grid of goals and instants, the property test's),
    /// and 5.77 once in 20000 from random starts, goals, tau, l and instants; the quartic
    /// alone, clamped at 4, dropped the reference speed by up to 19 %.
    fn speed_only(a: f64) -> Law {
        match a > MAX_START_RATE {
            true => Law::Decaying { a },
            false => Law::Continued { beta: 3.0 - a.max(0.0), gamma: (a - 4.0).max(0.0) },
        }
    }

    /// Whether s'(r) >= 0 on [0, 1]; for `Continued` s'(r) = (1 - r)^2 h(r) with the
    /// quadratic h(r) = (3 - beta) + (4 beta - 2 gamma) r + 5 gamma r^2.
    fn is_monotone(&self) -> bool {
        let Law::Continued { beta, gamma } = *self else { return true };
        let (h0, h1, h2) = (3.0 - beta, 4.0 * beta - 2.0 * gamma, 5.0 * gamma);
        let h = |r: f64| h0 + r * (h1 + r * h2);
        let vertex = -h1 / (2.0 * h2);
        h(0.0) >= 0.0 && h(1.0) >= 0.0 && !(h2 > 0.0 && vertex > 0.0 && vertex < 1.0 && h(vertex) < 0.0)
    }

    /// (s(r), s'(r)) for r in [0, 1].
    pub fn eval(&self, r: f64) -> (f64, f64) {
        match *self {
            Law::Fresh(law) => law.eval(r),
            Law::Shaped(ref profile) => profile.eval(r),
            Law::Continued { beta, gamma } => {
                let q = 1.0 - r;
                let h = (3.0 - beta) + r * ((4.0 * beta - 2.0 * gamma) + r * 5.0 * gamma);
                (1.0 - q * q * q * (1.0 + r * (beta + r * gamma)), q * q * h)
            }
            Law::Decaying { a } => {
                let rest = math::pow(1.0 - r, a - 1.0); // (1 - r)^(a - 1)
                (1.0 - rest * (1.0 - r), a * rest)
            }
        }
    }

    /// s''(r) for r in [0, 1].
    pub fn acceleration(&self, r: f64) -> f64 {
        match *self {
            Law::Fresh(Polynomial::Quintic) => 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r),
            Law::Fresh(Polynomial::Linear) => 0.0,
            Law::Shaped(ref profile) => profile.acceleration(r),
            Law::Continued { beta, gamma } => {
                let q = 1.0 - r;
                let (h1, h2) = (4.0 * beta - 2.0 * gamma, 5.0 * gamma);
                let h = (3.0 - beta) + r * (h1 + r * h2);
                q * (q * (h1 + 2.0 * h2 * r) - 2.0 * h)
            }
            Law::Decaying { a } => -a * (a - 1.0) * math::pow(1.0 - r, a - 2.0),
        }
    }

    /// Whether the law starts at rest at t0 (a plan's), rather than continuing a motion.
    fn starts_at_rest(&self) -> bool {
        !matches!(self, Law::Continued { .. } | Law::Decaying { .. })
    }
}

impl From<Polynomial> for Law {
    fn from(law: Polynomial) -> Law {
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

/// The peaks of a nominal motion: |v| (m/s), |omega| (rad/s), |dv/dt| (m/s^2),
/// |d omega/dt| (rad/s^2) and the faster wheel's speed (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    pub v: f64,
    pub omega: f64,
    pub a: f64,
    pub alpha: f64,
    pub wheel: f64,
}

/// A planned path run in time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
                let inverse = 1.0 / dp.norm();
                let along = dp * inverse;
                // l kappa |P'| = l (P' x P'') / |P'|^2: one division for both terms
                let bend = l * dp.cross(self.curve.second_derivative(sigma)) * (inverse * inverse);
                (p + along * l, dp + Vec2::new(-along.y, along.x) * bend) // n of dp's angle
            }
        }
    }

    /// The normalised time r at t while the reference moves: from t0 on (a plan's law
    /// from just after t0: it starts at rest), up to t0 + tau.
    fn moving(&self, t: f64) -> Option<f64> {
        let r = (t - self.t0) / self.tau;
        match r {
            _ if r <= 0.0 && self.law.starts_at_rest() => None,
            _ if r >= 1.0 => None,
            _ => Some(r.max(0.0)),
        }
    }

    /// (sigma, dsigma/dt) at t: at rest at 0 until t0 (a replan's law moves from t0 on:
    /// it continues a motion) and at 1 after t0 + tau.
    fn progress(&self, t: f64) -> (f64, f64) {
        match self.moving(t) {
            Some(r) => {
                let (sigma, rate) = self.law.eval(r);
                (sigma, rate / self.tau)
            }
            None if t > self.t0 => (1.0, 0.0),
            None => (0.0, 0.0),
        }
    }

    /// The shaped point's motion along its path at t: what a replan continues. The
    /// speed |P'| sigma' and its rate (P' . P'' / |P'|) sigma'^2 + |P'| sigma''.
    pub fn continuation(&self, t: f64) -> Continuation {
        let (sigma, rate) = self.progress(t);
        let second = self.moving(t).map_or(0.0, |r| self.law.acceleration(r) / (self.tau * self.tau));
        let (d, dd) = (self.curve.derivative(sigma), self.curve.second_derivative(sigma));
        let speed = d.norm();
        Continuation { speed: speed * rate, acceleration: d.dot(dd) / speed * rate * rate + speed * second }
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

    /// The peaks of the nominal motion: for the axle shapes of the exact solution (v =
    /// |P'| sigma', omega = kappa v, and their rates by central differences: steps / 4
    /// samples refined around their local maxima), for the controlled point of the zero
    /// dynamics from heading `theta0` (RK4, `steps` steps, the rates at each by central
    /// differences along the motion). The speeds (and the wheels') scale with 1 / tau, the rates with
    /// 1 / tau^2. The rates are taken inside (t0, t0 + tau): the linear time law's steps
    /// from and to rest there are jumps no rate limit fits (the regulator's rate limit
    /// smooths them).
    pub fn peaks(&self, vp: &VirtualPoint, theta0: f64, steps: usize, wheels: &Wheels) -> Peaks {
        let mut p = Peaks::default();
        match self.shape {
            Shape::Axle { .. } | Shape::ReferenceRobot => {
                // closed forms of the time fraction r, sampled and refined (`peak`)
                let w = |r: f64| {
                    let (sigma, rate) = self.law.eval(r);
                    let v = self.curve.derivative(sigma).norm() * rate / self.tau;
                    Command { v, omega: self.curve.curvature(sigma) * v }
                };
                // d/dt = d/dr / tau; a step well inside a near-cusp's width
                let dr = 1e-6;
                let rate = |r: f64| {
                    let (before, after) = (w(r - dr), w(r + dr));
                    let scale = 0.5 / (dr * self.tau);
                    Command { v: (after.v - before.v) * scale, omega: (after.omega - before.omega) * scale }
                };
                let samples = (steps / 4).max(8);
                p.v = peak(|r| w(r).v, samples);
                p.omega = peak(|r| w(r).omega.abs(), samples);
                p.a = peak(|r| rate(r).v.abs(), samples);
                p.alpha = peak(|r| rate(r).omega.abs(), samples);
                p.wheel = peak(|r| wheels.fastest(w(r)), samples);
            }
            Shape::ControlledPoint => {
                // the rates along the motion, by central differences over 2 dt
                let dt = 1e-6 * self.tau;
                let mut k = 0;
                self.nominal(vp, theta0, steps, |t, theta, w| {
                    p.v = p.v.max(w.v.abs());
                    p.omega = p.omega.max(w.omega.abs());
                    p.wheel = p.wheel.max(wheels.fastest(w));
                    if (1..steps).contains(&k) {
                        let at = |d: f64| vp.inverse(theta + d * w.omega, self.at(t + d).1);
                        let (before, after) = (at(-dt), at(dt));
                        p.a = p.a.max((after.v - before.v).abs() / (2.0 * dt));
                        p.alpha = p.alpha.max((after.omega - before.omega).abs() / (2.0 * dt));
                    }
                    k += 1;
                });
            }
        }
        p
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

    /// f'(r) by central differences.
    fn fd(f: &dyn Fn(f64) -> f64, r: f64) -> f64 {
        let h = 1e-5;
        (f(r + h) - f(r - h)) / (2.0 * h)
    }

    #[test]
    fn quintic_is_rest_to_rest() {
        assert_eq!(Polynomial::Quintic.eval(0.0), (0.0, 0.0));
        let (s, ds) = Polynomial::Quintic.eval(1.0);
        assert!((s - 1.0).abs() < 1e-15 && ds.abs() < 1e-15);
        let (s, ds) = Polynomial::Quintic.eval(0.5);
        assert!((s - 0.5).abs() < 1e-15 && (ds - 1.875).abs() < 1e-15);
    }

    #[test]
    fn continued_law_matches_its_start_and_ends_at_rest() {
        for (a, b) in [(0.0, 0.0), (1.0, -2.0), (1.875, 0.0), (2.5, -4.0)] {
            let law = Law::Continued { beta: 3.0 - a, gamma: (12.0 - 6.0 * a - b) / 2.0 };
            assert!(law.is_monotone());
            assert_eq!(law.eval(0.0), (0.0, a));
            assert!((law.acceleration(0.0) - b).abs() < 1e-12);
            assert_eq!(law.eval(1.0), (1.0, 0.0));
            assert_eq!(law.acceleration(1.0), 0.0);
            for r in [0.1, 0.5, 0.9] {
                assert!((fd(&|r| law.eval(r).0, r) - law.eval(r).1).abs() < 1e-8, "a {a} b {b} r {r}");
                assert!((fd(&|r| law.eval(r).1, r) - law.acceleration(r)).abs() < 1e-6, "a {a} b {b} r {r}");
            }
        }
        for r in [0.2, 0.5, 0.8] {
            let quintic = Law::Fresh(Polynomial::Quintic);
            assert!((fd(&|r| quintic.eval(r).1, r) - quintic.acceleration(r)).abs() < 1e-6);
        }
        assert!(!Law::Continued { beta: 3.0 - 5.0, gamma: 0.0 }.is_monotone());
    }

    #[test]
    fn the_speed_only_law_starts_at_its_rate_and_never_backs_up() {
        for a in [0.0, 1.0, 3.9, 4.0, 4.2, 4.94, 5.0, 5.2, 5.77, 12.0] {
            let law = Law::speed_only(a);
            assert!(law.is_monotone(), "a {a}");
            assert_eq!(law.eval(0.0), (0.0, a), "a {a}");
            let (s, ds) = law.eval(1.0);
            assert!((s - 1.0).abs() < 1e-15 && ds.abs() < 1e-15 && law.acceleration(1.0).abs() < 1e-15, "a {a}");
            assert!((0..=100).all(|k| law.eval(k as f64 / 100.0).1 >= -1e-12), "a {a}");
            for r in [0.1, 0.5, 0.9] {
                assert!((fd(&|r| law.eval(r).0, r) - law.eval(r).1).abs() < 1e-7, "a {a} r {r}");
                assert!((fd(&|r| law.eval(r).1, r) - law.acceleration(r)).abs() < 1e-5, "a {a} r {r}");
            }
        }
        // just beyond the most, the family backs up: the decaying law is needed
        let a: f64 = 5.1;
        assert!(!Law::Continued { beta: 3.0 - a, gamma: a - 4.0 }.is_monotone());
        assert_eq!(Law::speed_only(a), Law::Decaying { a });
    }

    #[test]
    fn a_replan_along_the_same_curve_gives_back_the_old_law() {
        // the cubic from its point at sigma0 to the goal, with the same tangent there
        let old = Curve::new(crate::planning::path::Family::Cy, Vec2::new(3.0, 2.0), 0.5, 0.3, 0.0).unwrap();
        let reference = |curve, t0, tau, law| Reference {
            curve,
            goal: Vec2::ZERO,
            shape: Shape::ReferenceRobot,
            direction: Direction::Forward,
            t0,
            tau,
            law,
        };
        let before = reference(old, 0.0, 30.0, Law::Fresh(Polynomial::Quintic));
        let t = 12.0;
        let (sigma0, _) = before.progress(t);
        let start = old.point(sigma0);
        let phi = crate::numerics::math::atan(old.derivative(sigma0).y / old.derivative(sigma0).x);
        let new = Curve::new(crate::planning::path::Family::Cy, start, 0.5, phi, 0.0).unwrap();
        let law = Law::continuing(&before.continuation(t), &new, 18.0);
        let after = reference(new, t, 18.0, law);
        for s in [t, 15.0, 20.0, 25.0, 29.9] {
            assert!((after.at(s).0 - before.at(s).0).norm() < 1e-9, "t = {s}");
            assert!((after.at(s).1 - before.at(s).1).norm() < 1e-9, "t = {s}");
        }
    }

    #[test]
    fn derivative_matches_difference_quotient() {
        let curve = Curve::new(crate::planning::path::Family::Cy, Vec2::new(3.0, 2.0), 0.5, 0.3, 0.4).unwrap();
        for (law, shape) in
            [(Polynomial::Quintic, Shape::ControlledPoint), (Polynomial::Linear, Shape::Axle { l: 0.1 })]
        {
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
