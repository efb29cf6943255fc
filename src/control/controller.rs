//! The controllers as sampled-data objects: the two robust trackers of METHOD.md
//! section 4 and the two baselines of section 13 (`baseline`). `output` gives the
//! commands from the sample at t_k without changing state, `advance` applies the
//! forward-Euler update of the integral states over [t_k, t_k + h] (the baselines have none).

use crate::control::baseline;
use crate::control::sample::Sample;
use crate::numerics::geometry::Vec2;
use crate::robot::command::Command;
use crate::robot::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};

/// Which tracker, with its gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Gains {
    /// Proportional-integral: kp (1/s), ki (1/s^2).
    Pic { kp: f64, ki: f64 },
    /// Super-twisting sliding mode: k1 (m^1/2/s), k2 (m/s^2).
    Stc { k1: f64, k2: f64 },
    /// Virtual reference robot tracker (Kanayama et al. 1990, METHOD.md 13): kx (1/s),
    /// ky (1/m^2), ktheta (1/m).
    Tracker { kx: f64, ky: f64, ktheta: f64 },
    /// Polar stabiliser (Aicardi et al. 1995, METHOD.md 13): gamma (1/s), k_alpha (1/s),
    /// h_theta (1).
    Stabiliser { gamma: f64, k_alpha: f64, h_theta: f64 },
}

impl Gains {
    /// The paper's PIC gains.
    pub const PAPER_PIC: Gains = Gains::Pic { kp: GainSet::PAPER.kp, ki: GainSet::PAPER.ki };
    /// The paper's STC gains.
    pub const PAPER_STC: Gains = Gains::Stc { k1: GainSet::PAPER.k1, k2: GainSet::PAPER.k2 };

    pub fn kind(self) -> ControllerKind {
        match self {
            Gains::Pic { .. } => ControllerKind::Pic,
            Gains::Stc { .. } => ControllerKind::Stc,
            Gains::Tracker { .. } => ControllerKind::Tracker,
            Gains::Stabiliser { .. } => ControllerKind::Stabiliser,
        }
    }

    /// Every gain multiplied by `k` (the paper doubles them for its fast runs).
    pub fn scaled(self, k: f64) -> Gains {
        match self {
            Gains::Pic { kp, ki } => Gains::Pic { kp: kp * k, ki: ki * k },
            Gains::Stc { k1, k2 } => Gains::Stc { k1: k1 * k, k2: k2 * k },
            Gains::Tracker { kx, ky, ktheta } => Gains::Tracker { kx: kx * k, ky: ky * k, ktheta: ktheta * k },
            Gains::Stabiliser { gamma, k_alpha, h_theta } => {
                Gains::Stabiliser { gamma: gamma * k, k_alpha: k_alpha * k, h_theta: h_theta * k }
            }
        }
    }
}

/// Which controller; `GainSet::select` picks its gains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerKind {
    Pic,
    Stc,
    /// The virtual reference robot tracker: a baseline (METHOD.md 13).
    Tracker,
    /// The polar stabiliser: a baseline that plans nothing (METHOD.md 13).
    Stabiliser,
}

impl ControllerKind {
    /// Whether it follows a planned path (all but the stabiliser).
    pub fn plans(self) -> bool {
        self != ControllerKind::Stabiliser
    }

    /// Whether it drives a virtual point at l from the axle (PIC, STC); the baselines
    /// steer the axle centre itself.
    pub fn steers_virtual_point(self) -> bool {
        matches!(self, ControllerKind::Pic | ControllerKind::Stc)
    }
}

/// Every gain, as an FMU holds them whichever controller is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GainSet {
    pub kp: f64,
    pub ki: f64,
    pub k1: f64,
    pub k2: f64,
    pub kx: f64,
    pub ky: f64,
    pub ktheta: f64,
    pub gamma: f64,
    pub k_alpha: f64,
    pub h_theta: f64,
}

impl GainSet {
    /// The paper's gains, kp = ki = 1.5, k1 = 0.6, k2 = 0.03, with the baselines' of
    /// METHOD.md 13: Kanayama's kx = 10, ky = 64, ktheta = 16 and gamma = 0.3,
    /// k_alpha = 0.5, h_theta = 1.
    pub const PAPER: GainSet = GainSet {
        kp: 1.5,
        ki: 1.5,
        k1: 0.6,
        k2: 0.03,
        kx: 10.0,
        ky: 64.0,
        ktheta: 16.0,
        gamma: 0.3,
        k_alpha: 0.5,
        h_theta: 1.0,
    };

    /// The gains the chosen controller uses.
    pub fn select(&self, kind: ControllerKind) -> Gains {
        match kind {
            ControllerKind::Pic => Gains::Pic { kp: self.kp, ki: self.ki },
            ControllerKind::Stc => Gains::Stc { k1: self.k1, k2: self.k2 },
            ControllerKind::Tracker => Gains::Tracker { kx: self.kx, ky: self.ky, ktheta: self.ktheta },
            ControllerKind::Stabiliser => {
                Gains::Stabiliser { gamma: self.gamma, k_alpha: self.k_alpha, h_theta: self.h_theta }
            }
        }
    }

    /// This set with one controller's gains replaced.
    pub fn with(self, gains: Gains) -> GainSet {
        match gains {
            Gains::Pic { kp, ki } => GainSet { kp, ki, ..self },
            Gains::Stc { k1, k2 } => GainSet { k1, k2, ..self },
            Gains::Tracker { kx, ky, ktheta } => GainSet { kx, ky, ktheta, ..self },
            Gains::Stabiliser { gamma, k_alpha, h_theta } => GainSet { gamma, k_alpha, h_theta, ..self },
        }
    }
}

/// A controller with its integral state: xi in command units for PIC (the disturbance
/// estimate: xi -> d), q in the z plane for STC, none (zero) for the baselines.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    gains: Gains,
    state: Vec2,
}

/// sign with sign(0) = 0, as super-twisting needs.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller {
    /// Starts with zero integral state.
    pub fn new(gains: Gains) -> Self {
        Controller { gains, state: Vec2::ZERO }
    }

    pub fn gains(&self) -> Gains {
        self.gains
    }

    /// The integral state: (xi_v, xi_omega) for PIC, (q1, q2) for STC.
    pub fn state(&self) -> Vec2 {
        self.state
    }

    /// Commands from the sample and the current state; `vp` is the controlled point of
    /// PIC and STC (the baselines steer the axle centre). Inline: the tracker calls it
    /// at every communication point with the sample it has just built.
    #[inline]
    pub fn output(&self, vp: &VirtualPoint, s: &Sample) -> Command {
        match self.gains {
            Gains::Pic { kp, .. } => {
                let w = vp.inverse_along(s.axes, s.z_d_dot - s.e * kp);
                Command { v: w.v - self.state.x, omega: w.omega - self.state.y }
            }
            Gains::Stc { k1, .. } => {
                let twist = |e: f64, q: f64| -k1 * e.abs().sqrt() * sign(e) + q;
                let nu = Vec2::new(twist(s.e.x, self.state.x), twist(s.e.y, self.state.y));
                vp.inverse_along(s.axes, s.z_d_dot + nu)
            }
            Gains::Tracker { kx, ky, ktheta } => baseline::track(s, kx, ky, ktheta),
            Gains::Stabiliser { gamma, k_alpha, h_theta } => baseline::stabilise(s, gamma, k_alpha, h_theta),
        }
    }

    /// The controller for the controlled point `to` where it was `from` (a route's next
    /// leg in the other direction): the integral state's commands at the heading of `s`
    /// stay the same. PIC's xi is in command units already; STC's q is in the z plane,
    /// where the same commands move z = p + s l u(theta) differently for each s.
    pub fn redirected(&self, from: &VirtualPoint, to: &VirtualPoint, s: &Sample) -> Controller {
        match self.gains {
            Gains::Stc { .. } => {
                let held = from.inverse_along(s.axes, self.state);
                Controller { state: to.velocity(s.theta, held), ..*self }
            }
            Gains::Pic { .. } | Gains::Tracker { .. } | Gains::Stabiliser { .. } => *self,
        }
    }

    /// Forward-Euler update over a step of h seconds with the sample at its start.
    pub fn advance(&mut self, vp: &VirtualPoint, s: &Sample, h: f64) {
        match self.gains {
            Gains::Pic { ki, .. } => {
                let m = vp.inverse_along(s.axes, s.e);
                self.state = self.state + Vec2::new(m.v, m.omega) * (h * ki);
            }
            Gains::Stc { k2, .. } => {
                self.state = self.state - Vec2::new(sign(s.e.x), sign(s.e.y)) * (h * k2);
            }
            Gains::Tracker { .. } | Gains::Stabiliser { .. } => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::geometry::Direction;

    #[test]
    fn output_does_not_change_state_and_advance_does() {
        let vp = VirtualPoint { l: 0.1, direction: Direction::Forward };
        let s = Sample::new(0.3, Vec2::new(0.02, -0.01), Vec2::new(0.1, 0.0), 0.0, 0.0);
        for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
            let mut c = Controller::new(gains);
            let w0 = c.output(&vp, &s);
            assert_eq!(c.output(&vp, &s), w0);
            c.advance(&vp, &s, 0.01);
            assert_ne!(c.output(&vp, &s), w0);
        }
    }

    #[test]
    fn redirected_state_gives_the_same_commands() {
        let forward = VirtualPoint { l: 0.1, direction: Direction::Forward };
        let backward = VirtualPoint { direction: Direction::Backward, ..forward };
        let s = Sample::new(0.7, Vec2::new(0.02, -0.01), Vec2::new(0.1, 0.0), 0.0, 0.0);
        let at_rest = Sample { e: Vec2::ZERO, z_d_dot: Vec2::ZERO, ..s };
        for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
            let mut c = Controller::new(gains);
            c.advance(&forward, &s, 0.5);
            let turned = c.redirected(&forward, &backward, &at_rest);
            let (before, after) = (c.output(&forward, &at_rest), turned.output(&backward, &at_rest));
            assert!((before.v - after.v).abs() < 1e-15 && (before.omega - after.omega).abs() < 1e-14, "{gains:?}");
        }
    }

    #[test]
    fn stc_zero_error_gives_feedforward() {
        let vp = VirtualPoint { l: 0.1, direction: Direction::Backward };
        let s = Sample::new(1.0, Vec2::ZERO, Vec2::new(0.2, -0.1), 0.0, 0.0);
        let mut c = Controller::new(Gains::PAPER_STC);
        c.advance(&vp, &s, 0.01);
        assert_eq!(c.state(), Vec2::ZERO, "sign(0) = 0 leaves q unchanged");
        assert_eq!(c.output(&vp, &s), vp.inverse(1.0, s.z_d_dot));
    }
}
