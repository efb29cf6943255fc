//! The end of the run: the terminal law of a noisy sensor (`Settling`), its sideways
//! shift (`Shift`) and the parking of an identified vehicle (docs/real_vehicles.md 4
//! and 7); `Regulator::settling` and `Regulator::parking` decide which applies.

use crate::numerics::geometry::Pose;
use crate::numerics::math;
use crate::robot::command::Command;
use serde::{Deserialize, Serialize};

/// After the arrival time, with a sensor whose position is noisy, PIC and STC stop
/// tracking z and settle the pose directly: at rest, the lateral error of z, n.(z - z_d), is the
/// axle's lateral offset plus l sin(theta - theta_goal), so driving it to 0 turns the
/// robot by every lateral error of the position estimate over l (a GPS's few mm are
/// degrees), while the heading estimate is the better measure of the heading (a
/// compass's 1 deg). The terminal law holds the commands that cancel the disturbances
/// (`Settling::hold`; the integral states hold) and corrects
/// the regulated point's error along u(theta) with v and the heading error with omega,
/// both at rate TERMINAL_RATE; the lateral offset left is the estimate's, within the
/// sensor's position accuracy. Only within TERMINAL_REACH position standard deviations
/// of the goal, the offsets the sensor cannot resolve in a few samples: a robot farther
/// off (pushed away at the end) is tracked back first.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settling {
    /// u(theta).(regulated point - goal) (m).
    pub along: f64,
    /// theta - theta_goal, wrapped (rad).
    pub heading: f64,
    /// The commands that cancel the disturbances: -(d1, d2) as estimated, or the
    /// tracker's own estimate (its commands at e = 0, z_d' = 0).
    pub hold: Command,
    /// The sideways shift under way or decided at this point (`Shift`), which `along`
    /// and `heading` are measured from; the step keeps a new one.
    pub shift: Option<Shift>,
}

impl Settling {
    /// At rest: no command, the integral states held (`Regulator::parking`).
    pub(crate) const PARKED: Settling =
        Settling { along: 0.0, heading: 0.0, hold: Command { v: 0.0, omega: 0.0 }, shift: None };
}

/// The along error (m) a parked vehicle leaves (`Regulator::parking`). A skid steer is
/// not tracked at rest: the integral states' values (its slip read as a disturbance
/// during the manoeuvres) kept the Husky creeping, its heading turning by up to 1.4 deg
/// in the 2 s after tau with z within a millimetre of the goal, and chasing a lateral
/// error of z by turning on the spot moved it by millimetres, with omega at its limit
/// (the gain's division), out of the terminal law's reach, then tracked at rest.
pub const PARK_REACH: f64 = 0.5e-3;
/// The heading error (rad) a parked vehicle leaves.
pub const PARK_TURN: f64 = 1e-3;
/// How far from the goal (m) a vehicle parks after the arrival (or TERMINAL_REACH
/// sigma_xy, if farther); beyond it, it is tracked.
pub const PARK_RANGE: f64 = 10e-3;

/// A sideways shift of the terminal law: a unicycle at rest cannot move sideways, and
/// the lateral offset the tracker leaves at the end is the position estimate's lateral
/// error when the motion became too slow to correct it (the estimate converges later,
/// at rest, on more samples). SHIFT_AFTER after the arrival the terminal law reads the
/// regulated point's lateral offset from the goal, n(theta_goal).(point - goal), and if
/// it is beyond SHIFT_LEAST sigma_xy removes it by one period of the sinusoidal steering
/// of nonholonomic motion planning: over SHIFT_DURATION, with u = 2 pi (t - start) /
/// SHIFT_DURATION, the reference heading theta_goal + SHIFT_TURN sin u and the along
/// offset amplitude (1 - cos u), driven by v = amplitude u' sin u. Along and heading
/// come back to 0, and the axle moves sideways by amplitude 2 pi J1(SHIFT_TURN)
/// (`SHIFT_GAIN`; J1 the Bessel function: the integral of sin u sin(SHIFT_TURN sin u)
/// over a period) and not at all along the goal's heading. The terminal law tracks the
/// reference's along offset and heading (the feed-forward plus its correction at
/// TERMINAL_RATE); the sideways motion is the reference's, open loop. One shift a run,
/// decided once (a goal change allows another); only where the axle is regulated (the
/// heading-exact planner, the paper's planner with `Target::Axle`): a controlled point
/// ahead of the axle moves sideways as the robot turns.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shift {
    /// When it starts (s).
    pub start: f64,
    /// Its along amplitude (m), signed: forward first if positive; 0: no shift (the
    /// offset read was within SHIFT_LEAST sigma_xy).
    pub amplitude: f64,
}

/// How long after the arrival the shift's offset is read (s): the estimate has
/// SHIFT_AFTER of samples at rest more.
pub const SHIFT_AFTER: f64 = 0.5;
/// The shift's duration (s).
pub const SHIFT_DURATION: f64 = 1.0;
/// The shift's heading amplitude (rad): a 5 mm shift goes 16 mm out and back, at up to
/// 0.1 m/s and 0.63 rad/s.
pub const SHIFT_TURN: f64 = 0.1;
/// 2 pi J1(SHIFT_TURN): the sideways shift per metre of along amplitude.
pub const SHIFT_GAIN: f64 = 0.313_766_729_867_813_8;
/// The least lateral offset shifted, and the most (larger ones are shifted by this),
/// in position standard deviations sigma_xy: the estimate's own lateral error at rest
/// is up to about 0.3 sigma_xy (GPS + compass on the vehicle table), and shifting an
/// offset it cannot resolve is as likely to add to it as to remove it.
pub const SHIFT_LEAST: f64 = 0.25;
pub const SHIFT_MOST: f64 = 2.0;

impl Shift {
    /// The shift that moves the regulated point `lateral` (m) back to the goal's line,
    /// starting at `t` (within `most`; amplitude 0 for `lateral` 0).
    pub(crate) fn removing(lateral: f64, t: f64, most: f64) -> Shift {
        Shift { start: t, amplitude: -lateral.clamp(-most, most) / SHIFT_GAIN }
    }

    /// At `t`: the reference's along offset (m) from the goal and heading offset (rad)
    /// from the goal's heading, and its commands; all 0 outside the shift and for no
    /// shift (amplitude 0).
    pub(crate) fn at(&self, t: f64) -> (f64, f64, Command) {
        let r = (t - self.start) / SHIFT_DURATION;
        if !(0.0..1.0).contains(&r) || self.amplitude == 0.0 {
            return (0.0, 0.0, Command::default());
        }
        let rate = std::f64::consts::TAU / SHIFT_DURATION;
        let (s, c) = math::sin_cos(std::f64::consts::TAU * r);
        let command = Command { v: self.amplitude * rate * s, omega: SHIFT_TURN * rate * c };
        (self.amplitude * (1.0 - c), SHIFT_TURN * s, command)
    }
}

/// The terminal law's rate (1/s): the errors at the arrival fall to e^-4 in the 2 s
/// after it.
pub const TERMINAL_RATE: f64 = 2.0;
/// The terminal law acts within this many sigma_xy of the goal (the regulated point's
/// distance, as estimated).
pub const TERMINAL_REACH: f64 = 5.0;

/// Where the terminal law applies: its goal, and the distance from it (m); the least
/// and the most lateral offset it shifts (m; `Shift`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Terminal {
    pub(crate) goal: Pose,
    pub(crate) reach: f64,
    pub(crate) least: f64,
    pub(crate) most: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::geometry::{frame, wrap, Vec2};
    use crate::robot::plant::arc;

    /// The shift's own commands, held over 1 ms steps on the exact unicycle from `start`.
    fn shifted(shift: &Shift, start: Pose) -> Pose {
        let h = 1e-3;
        let steps = (SHIFT_DURATION / h).round() as usize;
        (0..steps).fold(start, |pose, k| {
            let (_, _, w) = shift.at(shift.start + k as f64 * h);
            arc(pose, w.v, w.omega, h, Vec2::ZERO)
        })
    }

    #[test]
    fn a_shift_moves_the_axle_sideways_only() {
        for (theta, lateral) in [(0.0, 0.004), (2.0, -0.004), (-1.0, 0.0007), (3.0, 0.02)] {
            let goal = Pose::new(0.5, -0.2, theta);
            let (u, n) = frame(theta);
            let start = goal.position() + n * lateral;
            let shift = Shift::removing(lateral, 10.0, 1.0);
            let end = shifted(&shift, Pose::new(start.x, start.y, theta));
            let offset = end.position() - goal.position();
            // the along excursion is 2 amplitude, the turn SHIFT_TURN: errors of the 1 ms
            // steps only
            assert!(n.dot(offset).abs() < 1e-3 * lateral.abs(), "{theta}: lateral {} of {lateral}", n.dot(offset));
            assert!(u.dot(offset).abs() < 1e-3 * shift.amplitude.abs(), "{theta}: along {}", u.dot(offset));
            assert!(wrap(end.theta - theta).abs() < 1e-6, "{theta}: heading {}", end.theta - theta);
        }
        // the most it shifts, and nothing outside its time
        assert_eq!(Shift::removing(0.5, 0.0, 0.02), Shift::removing(0.02, 0.0, 0.02));
        let shift = Shift::removing(0.004, 1.0, 1.0);
        let none = (0.0, 0.0, Command::default());
        assert_eq!((shift.at(0.999), shift.at(1.0 + SHIFT_DURATION)), (none, none));
        assert_ne!(shift.at(1.2), none);
        assert_eq!(Shift::removing(0.0, 1.0, 1.0).at(1.2), none);
    }
}
