//! The differential drive's wheels: body velocities (v, omega) and the wheel speeds
//! omega_l,r = (v -/+ omega track / 2) / radius that produce them.

use crate::robot::command::Command;
use serde::{Deserialize, Serialize};

/// Wheel radius and track (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wheels {
    pub radius: f64,
    /// The distance between the two wheels' contact points.
    pub track: f64,
}

/// Wheel speeds (rad/s), positive driving forward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeeds {
    pub left: f64,
    pub right: f64,
}

impl Wheels {
    /// The Pioneer 3-DX (Adept MobileRobots), the usual differential-drive research
    /// platform: drive wheels of 195 mm diameter (Pioneer 3 Operations Manual,
    /// MobileRobots Inc., 2006) and the wheel separation of about 0.33 m that published
    /// kinematic models of the robot use (a model's figure, not the manual's).
    pub const PIONEER_3DX: Wheels = Wheels { radius: 0.0975, track: 0.33 };

    pub fn speeds(&self, w: Command) -> WheelSpeeds {
        let rim = 0.5 * w.omega * self.track;
        WheelSpeeds { left: (w.v - rim) / self.radius, right: (w.v + rim) / self.radius }
    }

    /// The body velocities of wheel speeds `s`: the inverse of `speeds`.
    pub fn command(&self, s: WheelSpeeds) -> Command {
        Command { v: 0.5 * self.radius * (s.right + s.left), omega: self.radius * (s.right - s.left) / self.track }
    }

    /// The faster wheel's speed |v| / radius + |omega| track / (2 radius) (rad/s).
    pub fn fastest(&self, w: Command) -> f64 {
        let s = self.speeds(w);
        s.left.abs().max(s.right.abs())
    }

    /// `w` scaled down so that neither wheel turns faster than `max` (rad/s): both wheel
    /// speeds by the same factor, which keeps the path's curvature v / omega, and so the
    /// direction of travel and of turning.
    pub fn limit(&self, w: Command, max: f64) -> Command {
        let fastest = self.fastest(w);
        match fastest > max {
            true => {
                let k = max / fastest;
                Command { v: k * w.v, omega: k * w.omega }
            }
            false => w,
        }
    }
}

impl Default for Wheels {
    fn default() -> Self {
        Wheels::PIONEER_3DX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_and_command_are_inverse() {
        let wheels = Wheels { radius: 0.08, track: 0.41 };
        for w in [Command { v: 0.4, omega: -1.3 }, Command { v: -0.2, omega: 0.0 }, Command { v: 0.0, omega: 2.0 }] {
            let back = wheels.command(wheels.speeds(w));
            assert!((back.v - w.v).abs() < 1e-15 && (back.omega - w.omega).abs() < 1e-15, "{w:?} -> {back:?}");
        }
        // turning left (omega > 0) drives the right wheel faster
        let s = Wheels::PIONEER_3DX.speeds(Command { v: 0.5, omega: 1.0 });
        assert!((s.left - (0.5 - 0.165) / 0.0975).abs() < 1e-12 && (s.right - (0.5 + 0.165) / 0.0975).abs() < 1e-12);
    }

    #[test]
    fn limit_keeps_both_wheels_within_and_the_turning_direction() {
        let wheels = Wheels::PIONEER_3DX;
        let max = 5.0;
        for (v, omega) in [(1.2, 0.3), (-0.8, 2.5), (0.1, -9.0), (0.0, 4.0), (2.0, 0.0), (0.3, -0.1)] {
            let w = Command { v, omega };
            let limited = wheels.limit(w, max);
            let s = wheels.speeds(limited);
            assert!(s.left.abs() <= max * (1.0 + 1e-12) && s.right.abs() <= max * (1.0 + 1e-12), "{s:?}");
            assert_eq!(limited.v.signum(), v.signum());
            assert_eq!(limited.omega.signum(), omega.signum());
            // the same curvature: v omega' = v' omega
            assert!((limited.v * omega - v * limited.omega).abs() < 1e-12);
            let within = wheels.speeds(w).left.abs().max(wheels.speeds(w).right.abs()) <= max;
            assert_eq!(limited == w, within, "only commands over the limit change");
        }
    }
}
