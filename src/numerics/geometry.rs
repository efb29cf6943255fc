//! Plane vectors, poses and the angle conventions of METHOD.md section 1.

use crate::numerics::math;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::ops::{Add, Mul, Neg, Sub};

/// A vector of the plane (metres, or metres per second).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// The z component of the 3-D cross product.
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    pub fn norm(self) -> f64 {
        math::hypot(self.x, self.y)
    }
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
    /// This vector turned by the angle whose (cos, sin) is `cs`.
    pub fn turned(self, (c, s): (f64, f64)) -> Vec2 {
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
    /// The angle of the vector, in (-pi, pi].
    pub fn angle(self) -> f64 {
        math::atan2(self.y, self.x)
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

/// u(a) = (cos a, sin a): the unit vector at angle a.
pub fn u(a: f64) -> Vec2 {
    let (s, c) = math::sin_cos(a);
    Vec2::new(c, s)
}

/// n(a) = (-sin a, cos a): u(a) turned a quarter left.
pub fn n(a: f64) -> Vec2 {
    let (s, c) = math::sin_cos(a);
    Vec2::new(-s, c)
}

/// (u(a), n(a)) from one sine and cosine: the platform's `sin_cos` was one LLVM
/// intrinsic that the compiler merged between `u` and `n`; `libm`'s is a plain call.
pub fn frame(a: f64) -> (Vec2, Vec2) {
    let (s, c) = math::sin_cos(a);
    (Vec2::new(c, s), Vec2::new(-s, c))
}

/// Maps an angle to (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let shifted = a + PI;
    // within one turn already, where rem_euclid (an fmod) returns it unchanged
    let r = if (0.0..TAU).contains(&shifted) { shifted } else { shifted.rem_euclid(TAU) } - PI;
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// Angle between two lines (directions taken modulo pi), in [0, pi/2].
pub fn line_angle(a: Vec2, b: Vec2) -> f64 {
    math::atan2(a.cross(b).abs(), a.dot(b).abs())
}

/// A planar pose: position in metres, heading in radians counter-clockwise from +x.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose {
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// The pose moved `c` back along its heading (forward for c < 0): from the point a
    /// vehicle reports to the point it turns about (`control::identification`); the pose
    /// itself, to the bit, for c = 0.
    pub fn moved_back(&self, c: f64) -> Pose {
        match c {
            0.0 => *self,
            c => self.moved_back_along(c, frame(self.theta).0),
        }
    }

    /// `moved_back` where the caller has u(theta) already (a sine and a cosine fewer).
    pub fn moved_back_along(&self, c: f64, u: Vec2) -> Pose {
        match c {
            0.0 => *self,
            c => Pose::new(self.x - c * u.x, self.y - c * u.y, self.theta),
        }
    }
}

/// Motion direction s of METHOD.md section 3: which side of the axle the controlled
/// point sits on and which way the robot drives along the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Direction {
    Forward,
    Backward,
}

impl Direction {
    /// s = +1 forward, -1 backward.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Forward => 1.0,
            Direction::Backward => -1.0,
        }
    }

    /// The heading that travels along `travel` in this direction.
    pub fn heading_along(self, travel: Vec2) -> f64 {
        match self {
            Direction::Forward => travel.angle(),
            Direction::Backward => travel.angle() + PI,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_maps_into_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap(7.0) - (7.0 - TAU)).abs() < 1e-12);
    }

    #[test]
    fn line_angle_ignores_orientation() {
        let a = Vec2::new(1.0, 0.0);
        assert!((line_angle(a, Vec2::new(-1.0, 0.0))).abs() < 1e-15);
        assert!((line_angle(a, Vec2::new(0.0, -2.0)) - PI / 2.0).abs() < 1e-15);
        assert!((line_angle(a, Vec2::new(-1.0, 1.0)) - PI / 4.0).abs() < 1e-15);
    }
}
