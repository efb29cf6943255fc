//! The limits the regulator's commands and the planned motion keep, where 0 means none:
//! speeds, their rates and the wheels' speed.

use crate::robot::command::{limit, Command};
use crate::robot::wheels::Wheels;
use serde::{Deserialize, Serialize};

/// What the commands (and the planned motion) must keep to; 0 means none for each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Largest |v| (m/s).
    pub v_max: f64,
    /// Largest |omega| (rad/s).
    pub omega_max: f64,
    /// Largest |dv/dt| (m/s^2): between commands h apart, |delta v| <= a_max h.
    pub a_max: f64,
    /// Largest |d omega/dt| (rad/s^2).
    pub alpha_max: f64,
    /// Largest speed of either wheel (rad/s), of the regulator's wheels: |v| + |omega|
    /// track / 2 <= radius wheel_speed_max, which couples v and omega.
    pub wheel_speed_max: f64,
}

/// One of the limits, by its parameter's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Bound {
    V,
    Omega,
    A,
    Alpha,
    Wheel,
}

impl Bound {
    pub fn name(self) -> &'static str {
        match self {
            Bound::V => "v_max",
            Bound::Omega => "omega_max",
            Bound::A => "a_max",
            Bound::Alpha => "alpha_max",
            Bound::Wheel => "wheel_speed_max",
        }
    }
}

/// A command within the limits, and whether they changed it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limited {
    pub command: Command,
    /// A limit was active: the command was scaled.
    pub active: bool,
}

/// The factor in (0, 1] that brings |x| within `max` (1 without a limit).
fn factor(x: f64, max: f64) -> f64 {
    match limit(max) {
        Some(m) if x.abs() > m => m / x.abs(),
        _ => 1.0,
    }
}

impl Limits {
    /// Whether any limit is set.
    pub fn any(&self) -> bool {
        [self.v_max, self.omega_max, self.a_max, self.alpha_max, self.wheel_speed_max].iter().any(|&x| x > 0.0)
    }

    /// The limit of `bound` (0: none).
    pub fn of(&self, bound: Bound) -> f64 {
        match bound {
            Bound::V => self.v_max,
            Bound::Omega => self.omega_max,
            Bound::A => self.a_max,
            Bound::Alpha => self.alpha_max,
            Bound::Wheel => self.wheel_speed_max,
        }
    }

    /// `w` within the limits on `wheels`; `previous` is the last command and the step
    /// since (s), none at the first communication point, where only the speed limits
    /// (v, omega, wheels) apply. Both kinds scale, never clip: the speeds `w` towards
    /// zero and the change from `previous` by one factor each, which keeps the direction
    /// of w and of its change in the (v, omega) plane, and so of the controlled point's
    /// velocity z' = M w. The result is within both: `previous` and the speed-limited w
    /// are within the speed limits, a convex set, and so is every point between them.
    pub fn apply(&self, w: Command, previous: Option<(Command, f64)>, wheels: &Wheels) -> Limited {
        let k = factor(w.v, self.v_max).min(factor(w.omega, self.omega_max));
        let k = k.min(factor(wheels.fastest(w), self.wheel_speed_max));
        let w = if k < 1.0 { Command { v: k * w.v, omega: k * w.omega } } else { w };
        let Some((p, h)) = previous else { return Limited { command: w, active: k < 1.0 } };
        let (dv, domega) = (w.v - p.v, w.omega - p.omega);
        let r = factor(dv, self.a_max * h).min(factor(domega, self.alpha_max * h));
        let w = if r < 1.0 { Command { v: p.v + r * dv, omega: p.omega + r * domega } } else { w };
        Limited { command: w, active: k < 1.0 || r < 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Wheels = Wheels::PIONEER_3DX;

    #[test]
    fn speeds_scale_together_and_rates_scale_the_change() {
        let limits = Limits { v_max: 1.0, omega_max: 2.0, ..Limits::default() };
        let out = limits.apply(Command { v: 4.0, omega: 1.0 }, None, &W);
        assert_eq!(out, Limited { command: Command { v: 1.0, omega: 0.25 }, active: true });
        let within = Command { v: 0.5, omega: -1.0 };
        assert_eq!(limits.apply(within, None, &W), Limited { command: within, active: false });
        let rates = Limits { a_max: 1.0, alpha_max: 10.0, ..limits };
        let out = rates.apply(Command { v: 0.5, omega: 0.5 }, Some((Command { v: 0.1, omega: 0.0 }, 0.1)), &W);
        // the change (0.4, 0.5) by 0.25: |dv| = a_max h
        assert!((out.command.v - 0.2).abs() < 1e-15 && (out.command.omega - 0.125).abs() < 1e-15 && out.active);
        assert!(!Limits::default().any() && rates.any());
    }

    #[test]
    fn the_wheel_limit_scales_both_speeds_as_the_plant_does() {
        let limits = Limits { wheel_speed_max: 3.0, ..Limits::default() };
        for w in [Command { v: 0.5, omega: 2.0 }, Command { v: -0.2, omega: 0.3 }, Command { v: 0.01, omega: -4.0 }] {
            let out = limits.apply(w, None, &W);
            assert_eq!(out.command, W.limit(w, 3.0));
            assert_eq!(out.active, out.command != w);
        }
    }
}
