//! The time law shaped by the limits (docs/future_work.md): the time-optimal motion from
//! rest to rest along an axle path whose v, omega, dv/dt and d omega/dt keep within a
//! share of the limits, as a table on a sigma grid, normalised to run in r in [0, 1]
//! (stretched to any tau >= its duration T_opt it stays within them: speeds scale by
//! T_opt / tau, rates by its square).
//!
//! Along an axle path P(sigma) the exact motion has v = |P'| sigma' and omega = kappa v,
//! so with u = sigma'^2 and f = |P'|, g = kappa f:
//!     v^2 = f^2 u,   omega^2 = g^2 u,   a = f_sigma u + f u_sigma / 2,
//!     alpha = kappa_s v^2 + kappa a   (kappa_s = d kappa / d arc length).
//! The speed limits bound u at every node (v_max, omega_max / |kappa|, the wheels, and
//! |kappa_s| v^2 <= alpha_max, so that holding v is always admissible); a_max and
//! alpha_max bound u_sigma as a function of u (affinely, at each node). A forward pass from rest at sigma = 0
//! takes the steepest admissible rise, a backward pass from rest at sigma = 1 the
//! steepest admissible fall, each clamped to the other and to the speed limits (the
//! classic numerical phase-plane method). u is linear in sigma on each cell, so sigma''
//! is constant there: sigma(t) is piecewise quadratic, sigma'(t) continuous and
//! piecewise linear, and z_d, z_d' are continuous; the accelerations step at the nodes.

use crate::planning::path::Curve;
use crate::robot::command::limit;
use crate::robot::limits::{Bound, Limits};
use crate::robot::wheels::Wheels;
use serde::{Deserialize, Serialize};

/// Cells of the sigma grid.
pub const CELLS: usize = 128;
/// The fraction of its share each limit's profile aims at: the bounds hold at the
/// grid's nodes, and between them to second order in the cell's width (the peaks check
/// confirms, tests/time_law.rs). 0.99 left too little: a path whose kappa_s changes
/// fast within a cell went 0.1 % over alpha's share between nodes (found by the
/// property test); with 0.98, 6000 random cases keep within.
pub const MARGIN: f64 = 0.98;
/// The largest speed (m/s) of a profile no speed limit bounds: the largest limit the
/// parameters admit, so that a profile of unchecked limits stays finite (the checked
/// entry points refuse the shaped law without a limit on the speed along the path).
const FASTEST: f64 = 1e6;

/// A time-optimal profile, normalised: sigma(r) and dsigma/dr at the nodes sigma_i =
/// i / CELLS, for the motion that takes `duration` seconds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// T_opt (s): the shortest time within the limits.
    pub duration: f64,
    /// The limit active over the longest share of T_opt.
    pub bound: Bound,
    /// r_i = t_i / T_opt at the nodes, from 0 to 1.
    times: Vec<f64>,
    /// dsigma/dr at the nodes, 0 at both ends.
    rates: Vec<f64>,
}

/// The limits a profile keeps (inf where none).
struct Share {
    v: f64,
    omega: f64,
    a: f64,
    alpha: f64,
    /// The wheel-speed limit as a speed: radius x wheel_speed_max (m/s).
    wheel: f64,
    half_track: f64,
}

/// What the path asks of the motion at one node.
#[derive(Clone, Copy)]
struct Node {
    /// f = |P'| and df/dsigma.
    f: f64,
    f_sigma: f64,
    kappa: f64,
    /// dkappa / d arc length.
    kappa_s: f64,
    /// The largest u = sigma'^2, and the limit that sets it.
    u_max: f64,
    speed_bound: Bound,
}

impl Share {
    fn of(limits: &Limits, wheels: &Wheels, share: f64) -> Share {
        let scaled = |x: f64| limit(x).map_or(f64::INFINITY, |m| m * share * MARGIN);
        Share {
            v: scaled(limits.v_max),
            omega: scaled(limits.omega_max),
            a: scaled(limits.a_max),
            alpha: scaled(limits.alpha_max),
            wheel: scaled(limits.wheel_speed_max) * wheels.radius,
            half_track: wheels.track / 2.0,
        }
    }

    /// The largest v^2 at a node of curvature kappa, and the limit that sets it.
    fn speed(&self, kappa: f64, kappa_s: f64) -> (f64, Bound) {
        let wheel = self.wheel / (1.0 + kappa.abs() * self.half_track);
        [
            (FASTEST * FASTEST, Bound::V),
            (self.v * self.v, Bound::V),
            ((self.omega / kappa.abs()).powi(2), Bound::Omega),
            (self.alpha / kappa_s.abs(), Bound::Alpha),
            (wheel * wheel, Bound::Wheel),
        ]
        .into_iter()
        .fold((f64::INFINITY, Bound::V), |best, next| if next.0 < best.0 { next } else { best })
    }

    /// The admissible interval of c = du/dsigma of a cell at one of its nodes, where u =
    /// u0 + c e (e = 0 at the node the step starts from, +-dx at the other), with the
    /// limits that set its ends. At the node a = f_sigma u + f c / 2 and alpha =
    /// kappa_s f^2 u + kappa a are both affine in c: |p + q c| <= B bounds c on one side
    /// each way.
    fn slopes(&self, node: &Node, u0: f64, e: f64) -> ((f64, Bound), (f64, Bound)) {
        let (mut lo, mut hi) = ((f64::NEG_INFINITY, Bound::A), (f64::INFINITY, Bound::A));
        let turn = node.kappa_s * node.f * node.f + node.kappa * node.f_sigma; // d alpha / du at fixed a
        let a = (node.f_sigma * u0, node.f_sigma * e + node.f / 2.0);
        let alpha = (turn * u0, turn * e + node.kappa * node.f / 2.0);
        for ((p, q), max, bound) in [(a, self.a, Bound::A), (alpha, self.alpha, Bound::Alpha)] {
            if max.is_finite() && q != 0.0 {
                let ends = ((-max - p) / q, (max - p) / q);
                let (low, high) = (ends.0.min(ends.1), ends.0.max(ends.1));
                if low > lo.0 {
                    lo = (low, bound);
                }
                if high < hi.0 {
                    hi = (high, bound);
                }
            }
        }
        (lo, hi)
    }
}

impl Profile {
    /// The time-optimal motion along the axle path `curve` from rest to rest within
    /// `share` of `limits` (on `wheels`).
    pub fn new(curve: &Curve, limits: &Limits, wheels: &Wheels, share: f64) -> Profile {
        let share = Share::of(limits, wheels, share);
        let dx = 1.0 / CELLS as f64;
        let third = curve.third_derivative();
        let nodes: [Node; CELLS + 1] = std::array::from_fn(|i| {
            let sigma = i as f64 * dx;
            let (d, dd) = (curve.derivative(sigma), curve.second_derivative(sigma));
            let f = d.norm();
            let (along, bend) = (d.dot(dd), d.cross(dd));
            let f3 = f * f * f;
            let kappa = bend / f3;
            let kappa_sigma = d.cross(third) / f3 - 3.0 * bend * along / (f3 * f * f);
            let kappa_s = kappa_sigma / f;
            let (vv, speed_bound) = share.speed(kappa, kappa_s);
            Node { f, f_sigma: along / f, kappa, kappa_s, u_max: vv / (f * f), speed_bound }
        });
        // u on the nodes, and which limit bounds each cell: forward from rest, the
        // steepest rise the acceleration limits admit at both ends of the cell ...
        let mut u = [0.0; CELLS + 1];
        let mut rise = [Bound::V; CELLS];
        for i in 0..CELLS {
            let (a, b) = (&nodes[i], &nodes[i + 1]);
            let (_, start) = share.slopes(a, u[i], 0.0);
            let (_, end) = share.slopes(b, u[i], dx);
            let (c, bound) = if end.0 < start.0 { end } else { start };
            u[i + 1] = (u[i] + c * dx).clamp(0.0, b.u_max);
            rise[i] = if u[i + 1] == b.u_max { b.speed_bound } else { bound };
        }
        u[CELLS] = 0.0;
        // ... and backward from rest, the steepest fall admitted at both ends
        let mut fall: [Option<Bound>; CELLS] = [None; CELLS];
        for i in (0..CELLS).rev() {
            let (a, b) = (&nodes[i], &nodes[i + 1]);
            let (end, _) = share.slopes(b, u[i + 1], 0.0);
            let (start, _) = share.slopes(a, u[i + 1], -dx);
            let (c, bound) = if start.0 > end.0 { start } else { end };
            let back = (u[i + 1] - c * dx).clamp(0.0, a.u_max);
            if back < u[i] {
                u[i] = back;
                fall[i] = Some(bound);
            }
        }
        u[0] = 0.0;
        // the time of each cell, sigma'' constant in it: 2 dx / (sigma'_i + sigma'_i+1)
        let speed: Vec<f64> = u.iter().map(|u| u.sqrt()).collect();
        let mut times = vec![0.0; CELLS + 1];
        let mut shares = [0.0; 5];
        for i in 0..CELLS {
            let dt = 2.0 * dx / (speed[i] + speed[i + 1]);
            times[i + 1] = times[i] + dt;
            shares[fall[i].unwrap_or(rise[i]) as usize] += dt;
        }
        let duration = times[CELLS];
        times.iter_mut().for_each(|t| *t /= duration);
        times[CELLS] = 1.0;
        let rates = speed.iter().map(|s| s * duration).collect();
        let bound = [Bound::V, Bound::Omega, Bound::A, Bound::Alpha, Bound::Wheel]
            .into_iter()
            .fold(Bound::V, |best, b| if shares[b as usize] > shares[best as usize] { b } else { best });
        Profile { duration, bound, times, rates }
    }

    /// The cell of r (its first node's index), its r there, dsigma/dr there and the
    /// constant d^2 sigma / dr^2 in it.
    fn cell(&self, r: f64) -> (usize, f64, f64, f64) {
        let i = self.times.partition_point(|&t| t <= r).clamp(1, CELLS) - 1;
        let (r0, w0, w1) = (self.times[i], self.rates[i], self.rates[i + 1]);
        let span = self.times[i + 1] - r0;
        let k = if span > 0.0 { (w1 - w0) / span } else { 0.0 };
        (i, r0, w0, k)
    }

    /// (sigma(r), dsigma/dr) for r in [0, 1].
    pub fn eval(&self, r: f64) -> (f64, f64) {
        if r >= 1.0 {
            return (1.0, 0.0); // the last cell's formula leaves rounding there
        }
        let (i, r0, w0, k) = self.cell(r);
        let rho = r - r0;
        ((i as f64 / CELLS as f64 + rho * (w0 + 0.5 * k * rho)).min(1.0), w0 + k * rho)
    }

    /// d^2 sigma / dr^2 for r in [0, 1].
    pub fn acceleration(&self, r: f64) -> f64 {
        self.cell(r).3
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::geometry::Vec2;
    use crate::planning::path::Family;

    #[test]
    fn a_straight_path_under_v_and_a_is_a_trapezoid() {
        // 5 m straight: accelerate at 0.4 to 1 (1.25 m, 32 cells, each way), cruise 2.5 m
        let line = Curve::new(Family::Qy, Vec2::new(-3.0, -4.0), (4.0f64).atan2(3.0), 0.0, 0.0).unwrap();
        let limits = Limits { v_max: 1.25 / MARGIN, a_max: 0.5 / MARGIN, ..Limits::default() };
        let p = Profile::new(&line, &limits, &Wheels::PIONEER_3DX, 0.8);
        let exact = 2.0 * 1.0 / 0.4 + 2.5 / 1.0;
        assert!((p.duration - exact).abs() < 1e-9, "{} vs {exact}", p.duration);
        assert_eq!(p.bound, Bound::A, "accelerating and braking take 5 s of the 7.5");
        assert_eq!((p.eval(0.0), p.eval(1.0)), ((0.0, 0.0), (1.0, 0.0)));
        // sigma continuous, its rate the derivative of sigma and the acceleration the rate's
        let h = 1e-7;
        for r in [0.05, 0.3, 0.5, 0.77, 0.95] {
            let fd = (p.eval(r + h).0 - p.eval(r - h).0) / (2.0 * h);
            assert!((fd - p.eval(r).1).abs() < 1e-6, "r {r}");
            let fd = (p.eval(r + h).1 - p.eval(r - h).1) / (2.0 * h);
            assert!((fd - p.acceleration(r)).abs() < 1e-5 * p.acceleration(r).abs().max(1.0), "r {r}");
        }
    }
}
