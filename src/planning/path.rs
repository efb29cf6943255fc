//! The four candidate families of METHOD.md section 6 in one form: a free coordinate F
//! running linearly from F0 to 0, and a dependent coordinate D = c1 F + c2 F^2 + c3 F^3.
//! Coordinates are relative to the goal of the shaped point, in a frame whose axes are
//! the world's turned by alpha (METHOD.md 11.1; alpha = 0 is the paper's frame).

use crate::numerics::geometry::{u, Vec2};
use crate::numerics::math;
use crate::numerics::peak::peak;
use serde::{Deserialize, Serialize};

/// Which coordinate runs free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Axis {
    X,
    Y,
}

impl Axis {
    /// (free, dependent) components of a vector.
    fn split(self, v: Vec2) -> (f64, f64) {
        match self {
            Axis::X => (v.x, v.y),
            Axis::Y => (v.y, v.x),
        }
    }
    fn join(self, free: f64, dependent: f64) -> Vec2 {
        match self {
            Axis::X => Vec2::new(free, dependent),
            Axis::Y => Vec2::new(dependent, free),
        }
    }
}

/// Candidate family; its codes and labels (`codes.rs`) are the FMU's `family` output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Family {
    /// Parabola Y = m X + c X^2 (axis parallel to y).
    Qy,
    /// Parabola X = n Y + c Y^2 (axis parallel to x).
    Qx,
    /// Cubic Y = a3 X^3 + a2 X^2 + m X.
    Cy,
    /// Cubic X = b3 Y^3 + b2 Y^2 + n Y.
    Cx,
}

impl Family {
    pub fn free_axis(self) -> Axis {
        match self {
            Family::Qy | Family::Cy => Axis::X,
            Family::Qx | Family::Cx => Axis::Y,
        }
    }
    pub fn is_cubic(self) -> bool {
        matches!(self, Family::Cy | Family::Cx)
    }
}

/// Why a candidate cannot be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Singularity {
    /// The goal heading is parallel to the dependent axis (slope infinite).
    GoalHeading,
    /// The start has no offset along the free axis.
    StartOnAxis,
    /// The cubic's start angle phi is parallel to the dependent axis.
    StartAngle,
}

impl Singularity {
    pub fn describe(self) -> &'static str {
        match self {
            Singularity::GoalHeading => "goal heading parallel to the dependent axis",
            Singularity::StartOnAxis => "start has no offset along the free axis",
            Singularity::StartAngle => "start angle phi parallel to the dependent axis",
        }
    }
}

/// Relative tolerance under which a divisor counts as zero.
const SINGULAR: f64 = 1e-9;

/// A candidate path P(sigma), sigma in [0, 1], relative to the goal: P(0) is the start,
/// P(1) = 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    free: Axis,
    f0: f64,
    /// c1 (the goal slope), c2, c3.
    c: [f64; 3],
    /// The frame's turn alpha (rad), and its (cos, sin).
    alpha: f64,
    turn: (f64, f64),
}

/// Slope d(dependent)/d(free) of direction `a`, or `None` where it is singular.
fn slope(axis: Axis, a: f64) -> Option<f64> {
    let (f, d) = axis.split(u(a));
    (f.abs() >= SINGULAR).then(|| d / f)
}

/// Where the late part of a path begins (sigma).
pub const LATE: f64 = 0.75;

/// How a path bends (`Curve::bends`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bends {
    /// The largest |curvature| (1/m).
    pub peak_curvature: f64,
    /// The tangent's total turning over sigma in [LATE, 1] (rad).
    pub late_turn: f64,
}

impl Curve {
    /// The candidate of `family` from `start` (relative to the goal, world axes) to the
    /// goal with heading `theta_f`, built in the frame turned by `alpha`; `phi` is the
    /// cubic's start angle in that frame (ignored by parabolas).
    pub fn new(family: Family, start: Vec2, theta_f: f64, phi: f64, alpha: f64) -> Result<Curve, Singularity> {
        let axis = family.free_axis();
        let (sin_a, cos_a) = if alpha == 0.0 { (0.0, 1.0) } else { math::sin_cos(alpha) };
        let (start, theta_f) = (start.turned((cos_a, -sin_a)), theta_f - alpha);
        let g = slope(axis, theta_f).ok_or(Singularity::GoalHeading)?;
        let (f0, d0) = axis.split(start);
        if f0.abs() <= SINGULAR * start.norm() {
            return Err(Singularity::StartOnAxis);
        }
        let a = d0 - g * f0;
        let c = if family.is_cubic() {
            let b = slope(axis, phi).ok_or(Singularity::StartAngle)? - g;
            [g, (3.0 * a - b * f0) / (f0 * f0), (b * f0 - 2.0 * a) / (f0 * f0 * f0)]
        } else {
            [g, a / (f0 * f0), 0.0]
        };
        Ok(Curve { free: axis, f0, c, alpha, turn: (cos_a, sin_a) })
    }

    /// The frame's turn alpha (rad).
    pub fn frame(&self) -> f64 {
        self.alpha
    }

    fn free_at(&self, sigma: f64) -> f64 {
        self.f0 * (1.0 - sigma)
    }

    /// P(sigma).
    pub fn point(&self, sigma: f64) -> Vec2 {
        let f = self.free_at(sigma);
        let [c1, c2, c3] = self.c;
        self.free.join(f, f * (c1 + f * (c2 + f * c3))).turned(self.turn)
    }

    /// dP/dsigma.
    pub fn derivative(&self, sigma: f64) -> Vec2 {
        let slope = self.slopes(sigma).0;
        self.free.join(-self.f0, -self.f0 * slope).turned(self.turn)
    }

    /// d^2P/dsigma^2.
    pub fn second_derivative(&self, sigma: f64) -> Vec2 {
        let bend = self.slopes(sigma).1;
        self.free.join(0.0, self.f0 * self.f0 * bend).turned(self.turn)
    }

    /// d^3P/dsigma^3, the same at every sigma: the dependent coordinate is a cubic in
    /// F, D''' = 6 c3.
    pub fn third_derivative(&self) -> Vec2 {
        let f0 = self.f0;
        self.free.join(0.0, -f0 * f0 * f0 * 6.0 * self.c[2]).turned(self.turn)
    }

    /// Signed curvature (1/m), positive turning left along the direction of travel.
    pub fn curvature(&self, sigma: f64) -> f64 {
        let d = self.derivative(sigma);
        d.cross(self.second_derivative(sigma)) / d.norm().powi(3)
    }

    /// Arc length: composite 5-point Gauss-Legendre quadrature of |P'|.
    pub fn length(&self) -> f64 {
        const PANELS: usize = 8;
        const NODES: [(f64, f64); 5] = [
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let half = 0.5 / PANELS as f64;
        (0..PANELS)
            .map(|k| {
                let mid = (2 * k + 1) as f64 * half;
                NODES.iter().map(|&(x, w)| w * self.speed(mid + half * x)).sum::<f64>() * half
            })
            .sum()
    }

    /// The slope D'(F) and the second derivative D''(F) of the graph at sigma.
    fn slopes(&self, sigma: f64) -> (f64, f64) {
        let f = self.free_at(sigma);
        let [c1, c2, c3] = self.c;
        (c1 + f * (2.0 * c2 + 3.0 * f * c3), 2.0 * c2 + 6.0 * f * c3)
    }

    /// |P'(sigma)| = |F0| sqrt(1 + D'^2), in the frame (turning keeps lengths).
    fn speed(&self, sigma: f64) -> f64 {
        let slope = self.slopes(sigma).0;
        self.f0.abs() * (1.0 + slope * slope).sqrt()
    }

    /// The largest |curvature| (1/m), from the graph's |D''| / (1 + D'^2)^(3/2), which
    /// turning the frame keeps (33 points, refined around their local maxima: a
    /// near-cusp's peak is narrow); and the tangent's total turning (rad) over sigma in
    /// [LATE, 1], from the graph's tangent angle atan D' at 33 points.
    pub fn bends(&self) -> Bends {
        let curvature = |sigma: f64| {
            let (d1, d2) = self.slopes(sigma);
            let q = 1.0 + d1 * d1;
            d2.abs() / (q * q.sqrt())
        };
        let mut late_turn = 0.0;
        let mut previous: Option<f64> = None;
        for k in 0..=32 {
            let angle = math::atan(self.slopes(LATE + (1.0 - LATE) * k as f64 / 32.0).0);
            late_turn += previous.map_or(0.0, |p| (angle - p).abs());
            previous = Some(angle);
        }
        Bends { peak_curvature: peak(curvature, 32), late_turn }
    }

    /// max |P'(sigma)| over [0, 1], exactly: the slope D'(F) is a quadratic in F, so its
    /// largest |D'| over F in [0, F0] is at an end or at its vertex. Bounds how far the
    /// curve can move per unit sigma (the obstacle check's steps).
    pub fn peak_speed(&self) -> f64 {
        let [c1, c2, c3] = self.c;
        let slope = |f: f64| (c1 + f * (2.0 * c2 + 3.0 * f * c3)).abs();
        let vertex = -c2 / (3.0 * c3); // not finite for a parabola: skipped
        let inside = vertex.is_finite() && vertex * self.f0 > 0.0 && vertex.abs() < self.f0.abs();
        let steepest = slope(0.0).max(slope(self.f0)).max(if inside { slope(vertex) } else { 0.0 });
        self.f0.abs() * (1.0 + steepest * steepest).sqrt()
    }

    /// Angle of the tangent line at the start (world axes), in [0, pi).
    pub fn start_angle(&self) -> f64 {
        let d = self.derivative(0.0);
        math::atan2(d.y, d.x).rem_euclid(std::f64::consts::PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn straight_line_length_is_exact() {
        // start on the goal's heading line: the parabola degenerates to the line
        let c = Curve::new(Family::Qy, Vec2::new(-3.0, -4.0), (4.0f64).atan2(3.0), 0.0, 0.0).unwrap();
        assert!((c.length() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn singular_inputs_are_refused() {
        let z = Vec2::new(1.0, 1.0);
        assert_eq!(Curve::new(Family::Qy, z, FRAC_PI_2, 0.0, 0.0), Err(Singularity::GoalHeading));
        assert_eq!(Curve::new(Family::Qx, z, 0.0, 0.0, 0.0), Err(Singularity::GoalHeading));
        assert_eq!(Curve::new(Family::Cy, Vec2::new(0.0, 2.0), 0.3, 0.1, 0.0), Err(Singularity::StartOnAxis));
        assert_eq!(Curve::new(Family::Cy, z, 0.3, 9.0 * 10f64.to_radians(), 0.0), Err(Singularity::StartAngle));
        assert_eq!(Curve::new(Family::Cx, z, 0.3, std::f64::consts::PI, 0.0), Err(Singularity::StartAngle));
    }
}
