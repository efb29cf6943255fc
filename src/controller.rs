//! The two robust trackers of METHOD.md section 4 as sampled-data objects: `output`
//! gives the commands from the sample at t_k without changing state, `advance`
//! applies the forward-Euler update of the integral states over [t_k, t_k + h].

use crate::geometry::Vec2;
use crate::plant::Command;
use crate::virtual_point::VirtualPoint;
use serde::{Deserialize, Serialize};

/// What a tracker sees at a sampling instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Measured heading (rad).
    pub theta: f64,
    /// Tracking error e = z - z_d (m).
    pub e: Vec2,
    /// Reference velocity z_d' (m/s), exact.
    pub z_d_dot: Vec2,
}

/// Which tracker, with its gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Gains {
    /// Proportional-integral: kp (1/s), ki (1/s^2).
    Pic { kp: f64, ki: f64 },
    /// Super-twisting sliding mode: k1 (m^1/2/s), k2 (m/s^2).
    Stc { k1: f64, k2: f64 },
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
        }
    }

    /// Every gain multiplied by `k` (the paper doubles them for its fast runs).
    pub fn scaled(self, k: f64) -> Gains {
        match self {
            Gains::Pic { kp, ki } => Gains::Pic { kp: kp * k, ki: ki * k },
            Gains::Stc { k1, k2 } => Gains::Stc { k1: k1 * k, k2: k2 * k },
        }
    }
}

/// Which tracker; `GainSet::select` picks its pair of gains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerKind {
    Pic,
    Stc,
}

/// All four gains, as an FMU holds them whichever tracker is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GainSet {
    pub kp: f64,
    pub ki: f64,
    pub k1: f64,
    pub k2: f64,
}

impl GainSet {
    /// The paper's gains: kp = ki = 1.5, k1 = 0.6, k2 = 0.03.
    pub const PAPER: GainSet = GainSet { kp: 1.5, ki: 1.5, k1: 0.6, k2: 0.03 };

    /// The pair the chosen tracker uses.
    pub fn select(&self, kind: ControllerKind) -> Gains {
        match kind {
            ControllerKind::Pic => Gains::Pic { kp: self.kp, ki: self.ki },
            ControllerKind::Stc => Gains::Stc { k1: self.k1, k2: self.k2 },
        }
    }

    /// This set with one tracker's pair replaced.
    pub fn with(self, gains: Gains) -> GainSet {
        match gains {
            Gains::Pic { kp, ki } => GainSet { kp, ki, ..self },
            Gains::Stc { k1, k2 } => GainSet { k1, k2, ..self },
        }
    }
}

/// A tracker with its integral state: xi in command units for PIC (the disturbance
/// estimate: xi -> d), q in the z plane for STC.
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

    /// Commands from the sample and the current state.
    pub fn output(&self, vp: &VirtualPoint, s: &Sample) -> Command {
        match self.gains {
            Gains::Pic { kp, .. } => {
                let w = vp.inverse(s.theta, s.z_d_dot - s.e * kp);
                Command { v: w.v - self.state.x, omega: w.omega - self.state.y }
            }
            Gains::Stc { k1, .. } => {
                let twist = |e: f64, q: f64| -k1 * e.abs().sqrt() * sign(e) + q;
                let nu = Vec2::new(twist(s.e.x, self.state.x), twist(s.e.y, self.state.y));
                vp.inverse(s.theta, s.z_d_dot + nu)
            }
        }
    }

    /// Forward-Euler update over a step of h seconds with the sample at its start.
    pub fn advance(&mut self, vp: &VirtualPoint, s: &Sample, h: f64) {
        match self.gains {
            Gains::Pic { ki, .. } => {
                let m = vp.inverse(s.theta, s.e);
                self.state = self.state + Vec2::new(m.v, m.omega) * (h * ki);
            }
            Gains::Stc { k2, .. } => {
                self.state = self.state - Vec2::new(sign(s.e.x), sign(s.e.y)) * (h * k2);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Direction;

    #[test]
    fn output_does_not_change_state_and_advance_does() {
        let vp = VirtualPoint { l: 0.1, direction: Direction::Forward };
        let s = Sample { theta: 0.3, e: Vec2::new(0.02, -0.01), z_d_dot: Vec2::new(0.1, 0.0) };
        for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
            let mut c = Controller::new(gains);
            let w0 = c.output(&vp, &s);
            assert_eq!(c.output(&vp, &s), w0);
            c.advance(&vp, &s, 0.01);
            assert_ne!(c.output(&vp, &s), w0);
        }
    }

    #[test]
    fn stc_zero_error_gives_feedforward() {
        let vp = VirtualPoint { l: 0.1, direction: Direction::Backward };
        let s = Sample { theta: 1.0, e: Vec2::ZERO, z_d_dot: Vec2::new(0.2, -0.1) };
        let mut c = Controller::new(Gains::PAPER_STC);
        c.advance(&vp, &s, 0.01);
        assert_eq!(c.state(), Vec2::ZERO, "sign(0) = 0 leaves q unchanged");
        assert_eq!(c.output(&vp, &s), vp.inverse(1.0, s.z_d_dot));
    }
}
