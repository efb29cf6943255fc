//! An extended Kalman filter on the perturbed unicycle of METHOD.md 2 with its matched
//! disturbances and the error e of its omega gain as states: s = (x, y, theta, d1, d2, e),
//!
//! ```text
//! x' = (v + d1) cos theta,  y' = (v + d1) sin theta,  theta' = (1 + e) omega + d2,  d' = e' = 0,
//! ```
//!
//! propagated exactly over a step with the command held (the plant's arc), the
//! covariance through the arc's Jacobian, and updated by a pose measurement. On a
//! vehicle identified as no unicycle (`Turning`, control::identification) the arc is
//! that of the point it turns about, `offset` behind the reported one, at turn rate
//! (gain + e) omega + d2: a unicycle model would lag its sideways slip and leave d2 to absorb
//! (gain - 1) omega, which changes with every command (GAIN_PRIOR: e takes what the
//! gain used leaves).

use crate::control::identification::Turning;
use crate::numerics::geometry::{frame, wrap, Pose, Vec2};
use crate::numerics::math;
use crate::numerics::matrix::{congruence, diagonal, identity, inverse3, product, sum, transpose, Matrix};
use crate::robot::command::Command;
use crate::robot::plant::arc;
use serde::{Deserialize, Serialize};

/// The state's size: the pose, the two disturbances and the omega gain's error.
const N: usize = 6;

/// Process noise, as white-noise densities (variance per second) whose integral over a
/// step is added to the covariance, each a small floor at rest plus a part that grows
/// with the motion the filter believes, |v + d1| and |omega + d2| (a variance per metre
/// travelled or radian turned). The model is exact for the plant the regulator was
/// designed for (constant disturbances, ideal actuators), so the noise stands for what it
/// leaves out on a real robot and in the other plants, which comes with motion: wheel
/// slip, actuator lags and saturation (position 3 mm and heading 1 mrad per square root
/// of a metre or radian), disturbances that change with the motion (d 1.4 mm/s or
/// mrad/s likewise). At rest (the end of a run, where the commands only cancel d and so
/// are not 0) little is left out, and the filter averages the samples of the whole
/// approach: a 1 cm, 1 deg GPS + compass at 10 Hz ends with the estimate a few mm and
/// about 0.2 deg off, where noise sized for motion everywhere (the first tuning's 1 cm
/// and 5 mrad in a second, d 0.02 in a second) kept it near the sensor's own 1 cm and
/// the regulator chased it (ends 1 cm and 3 deg off). The floors keep the covariance
/// from collapsing over a long rest. What this little noise does not expect (a push) is
/// followed by the suspect rule (SUSPECT) and, beyond the gate, the reset. Chosen on
/// the vehicle table's scenarios with a GPS + compass and a motion-capture sensor;
/// beyond the model (tests/estimator.rs: lags, oscillating d) the estimate is a little
/// worse than with the first tuning (lagged 8 vs 7 mm RMS, oscillating d's heading 12
/// vs 7 mrad at 1 cm) and still well within the measurement's.
const POSITION_AT_REST: f64 = 1e-9; // m^2 / s
const POSITION_PER_METRE: f64 = 1e-5; // m^2 / m
const HEADING_AT_REST: f64 = 1e-9; // rad^2 / s
const HEADING_PER_MOTION: f64 = 1e-6; // rad^2 / m or rad^2 / rad
const D_AT_REST: f64 = 1e-7; // (m/s)^2 / s, (rad/s)^2 / s
const D_PER_MOTION: f64 = 2e-6; // (m/s)^2 / m or / rad, and (rad/s)^2 likewise
/// The disturbances' share per motion on a vehicle identified as no unicycle
/// (`Turning`), times D_PER_MOTION: a constant offset c and gain g only approximate a
/// skid steer, whose slip changes with the manoeuvre (the Husky's g is 0.1 on the spot
/// and about 0.3 on the move), and d1, d2 must follow what they leave out. On the
/// Husky's vehicle table with identify=1 (runs within 10 mm and 1 deg, motion capture
/// and GPS + compass of 24 each): 1 gave 21 and 5, 3 gave 20 and 7, 10 gave 21 and 8,
/// 30 gave 17 and 3.
const SKID_NOISE: f64 = 10.0;

/// The omega gain's error e, a state: the filter turns at (gain + e) omega + d2, the
/// gain the identification uses (1 until it uses one) corrected. An additive d2 can stand
/// for a wrong gain only while omega keeps its sign: the Pioneer3DX turns at about 0.96
/// omega (within MIN_GAIN_CHANGE of 1, so never identified), the filter's d2 learnt
/// +0.02 rad/s in a left turn, and in the right turn that followed its heading ran 2 deg
/// ahead of the compass's average for 3 s (four starts (2.5, -1.5, 90 deg), STC: ended
/// 0.66 deg off); the Husky's d2 learnt -0.68 rad/s before its gain was used. The
/// prior's standard deviation (GAIN_PRIOR) and a random walk per radian turned
/// (GAIN_PER_TURN, 1 / rad: a skid steer's gain changes with the manoeuvre) were
/// chosen on the vehicle tables with a GPS + compass (runs within target, before ->
/// after): prior 0.1 and 1e-3 took the Husky's 24 from 15 to 17 (its worst from 0.13 m and
/// 25 deg to 30 mm and 9.4 deg), its larger table's 40 drawn runs from 26 to 30 (seed
/// 16) and 28 to 29 (seed 99), the Pioneer3DX's 24 from 22 to 23; 3e-3 gave 17, 30
/// and 26; 1e-2 gave 18 and 32 with a run 79 mm and 27 deg off; 3e-4 gave 15 and 31 with
/// one 0.18 m and 77 deg off; prior 0.05 or 0.2 gave 13 or 17, and 28 of 40 each. On the
/// unicycle, whose gain is exact, the worst runs within their targets move from 0.26 to
/// 0.34 deg (GPS + compass) and 0.016 to 0.056 deg (motion capture).
const GAIN_PRIOR: f64 = 0.1;
const GAIN_PER_TURN: f64 = 1e-3;

/// The process noise densities (x, y, theta, d1, d2, e) at body velocities (v, omega):
/// those of the plant, the commands plus the disturbances, on the vehicle `turning`.
fn process_noise(v: f64, omega: f64, turning: Turning) -> [f64; N] {
    let scale = if turning == Turning::UNICYCLE { 1.0 } else { SKID_NOISE };
    let (travel, turn) = (v.abs(), omega.abs());
    let position = POSITION_AT_REST + POSITION_PER_METRE * travel;
    let heading = HEADING_AT_REST + HEADING_PER_MOTION * (travel + turn);
    let d = D_AT_REST + D_PER_MOTION * scale * (travel + turn);
    [position, position, heading, d, d, GAIN_PER_TURN * turn]
}

/// The disturbances' prior standard deviation (m/s, rad/s): the paper's are 0.1 and
/// its real robot's 0.2.
const D_PRIOR: f64 = 0.2;

/// The smallest variance kept (m^2, rad^2): an exact measurement's, tiny but positive,
/// so that the filter snaps to it and its covariance stays invertible.
pub const VARIANCE_FLOOR: f64 = 1e-18;

/// The largest variance kept: a filter left without samples for ages stays finite.
const VARIANCE_CAP: f64 = 1e12;

/// The squared Mahalanobis distance beyond which a measurement is refused as an
/// outlier: the chi-square quantile of 3 degrees of freedom at 1 - 1e-6.
const GATE: f64 = 30.66;

/// The squared Mahalanobis distance beyond which a measurement the gate admits is
/// suspect (the chi-square quantile of 3 degrees of freedom at 0.99). The second suspect
/// in a row (white noise: once in 10^4 pairs) is taken as a sign that the model is off:
/// the pose's variances grow by the innovation's squares before the update, so that the
/// filter follows what its little process noise at rest does not expect (a push, a
/// slip), where it would creep towards it by a gain of its old variance.
const SUSPECT: f64 = 11.34;

/// The filter's mean at one instant: all the estimate now needs, carried without a
/// covariance (no update is made now: samples are late, they update the anchor).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub time: f64,
    /// (x, y, theta, d1, d2, e): m, m, rad, m/s, rad/s, 1 (e the omega gain's error).
    pub mean: [f64; N],
}

impl State {
    pub fn pose(&self) -> Pose {
        Pose::new(self.mean[0], self.mean[1], self.mean[2])
    }

    pub fn disturbance(&self) -> (f64, f64) {
        (self.mean[3], self.mean[4])
    }

    pub fn gain_error(&self) -> f64 {
        self.mean[5]
    }

    /// Over `h` seconds with command `w` held on the vehicle `turning`: the exact arc of
    /// the point it turns about, at turn rate (gain + e) omega + d2 (the pose kept where
    /// it would overflow).
    pub fn propagate(&mut self, w: Command, h: f64, turning: Turning) {
        let (v, omega) = self.velocities(w, turning);
        let offset = turning.offset;
        let pivot = arc(self.pose().moved_back(offset), v, omega, h, Vec2::ZERO);
        let pose = pivot.moved_back(-offset);
        if pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite() {
            self.mean[..3].copy_from_slice(&[pose.x, pose.y, pose.theta]);
        }
        self.time += h;
    }

    /// The body velocities the filter believes under command `w` on the vehicle
    /// `turning`: (v + d1, (gain + e) omega + d2).
    fn velocities(&self, w: Command, turning: Turning) -> (f64, f64) {
        let [.., d1, d2, e] = self.mean;
        (w.v + d1, (turning.gain + e) * w.omega + d2)
    }
}

/// The filter's mean and covariance at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Belief {
    pub state: State,
    pub covariance: Matrix<N, N>,
    /// The last measurement used was suspect (SUSPECT).
    pub doubted: bool,
}

impl Belief {
    /// At `time`, a pose measured with variances `r` and no disturbance known.
    pub fn new(time: f64, pose: Pose, r: [f64; 3]) -> Belief {
        let prior = D_PRIOR * D_PRIOR;
        let covariance = diagonal([r[0], r[1], r[2], prior, prior, GAIN_PRIOR * GAIN_PRIOR]);
        let state = State { time, mean: [pose.x, pose.y, pose.theta, 0.0, 0.0, 0.0] };
        Belief { state, covariance: conditioned(covariance), doubted: false }
    }

    /// Over `h` seconds with command `w` held on the vehicle `turning`: the mean's arc,
    /// the covariance through its Jacobian plus the process noise.
    pub fn propagate(&mut self, w: Command, h: f64, turning: Turning) {
        let (v, omega) = self.state.velocities(w, turning);
        let f = transition(self.state.mean[2], v, omega, h, turning.offset, w.omega);
        let noise = diagonal(process_noise(v, omega, turning).map(|q| q * h));
        self.covariance = conditioned(sum(&congruence(&f, &self.covariance), &noise));
        self.state.propagate(w, h, turning);
    }

    /// Updates by pose `z` measured with variances `r`, the heading's innovation wrapped
    /// (the mean's heading stays continuous); refuses it, changing nothing, when its
    /// Mahalanobis distance is beyond the gate or the result would not be finite.
    pub fn update(&mut self, z: Pose, r: [f64; 3]) -> bool {
        let m = self.state.mean;
        let innovation = [z.x - m[0], z.y - m[1], wrap(z.theta - m[2])];
        let column = innovation.map(|e| [e]);
        let distance = |p: &Matrix<N, N>| {
            let pose_block: Matrix<3, 3> = std::array::from_fn(|i| std::array::from_fn(|j| p[i][j]));
            let s_inverse = inverse3(&sum(&pose_block, &diagonal(r)))?;
            let d = product(&transpose(&column), &product(&s_inverse, &column))[0][0];
            d.is_finite().then_some((d, s_inverse))
        };
        let Some((first, s_inverse)) = distance(&self.covariance) else { return false };
        if first > GATE {
            return false;
        }
        let suspect = first > SUSPECT;
        let (p, s_inverse) = match suspect && self.doubted {
            false => (self.covariance, s_inverse),
            true => {
                let mut p = self.covariance;
                for (i, e) in innovation.iter().enumerate() {
                    p[i][i] += e * e;
                }
                let p = conditioned(p);
                let Some((_, s_inverse)) = distance(&p) else { return false };
                (p, s_inverse)
            }
        };
        // K = P H^T S^-1, H = [I 0]; Joseph's form (I - K H) P (I - K H)^T + K R K^T
        // keeps P symmetric positive where the measurement is nearly exact
        let p_h: Matrix<N, 3> = std::array::from_fn(|i| std::array::from_fn(|j| p[i][j]));
        let k = product(&p_h, &s_inverse);
        let correction = product(&k, &column);
        let mean = std::array::from_fn(|i| m[i] + correction[i][0]);
        let mut a = identity::<N>();
        for (row, gain) in a.iter_mut().zip(&k) {
            for (x, g) in row.iter_mut().zip(gain) {
                *x -= g;
            }
        }
        let covariance = conditioned(sum(&congruence(&a, &p), &congruence(&k, &diagonal(r))));
        if !(mean.iter().chain(covariance.iter().flatten()).all(|x| x.is_finite())) {
            return false;
        }
        self.state.mean = mean;
        self.covariance = covariance;
        // a suspect that grew the variances starts a new pair
        self.doubted = suspect && !self.doubted;
        true
    }

    /// Takes pose `z` (measured with variances `r`) as it is, after the gate refused a
    /// run of them: the robot moved (or the sensor did) beyond what the filter believed.
    /// The disturbances and the gain error keep their means, their variances back to
    /// the prior so that they learn again.
    pub fn reset(&mut self, z: Pose, r: [f64; 3]) {
        let kept = self.state.mean;
        *self = Belief::new(self.state.time, z, r);
        self.state.mean[3..].copy_from_slice(&kept[3..]);
    }
}

/// The arc's Jacobian with respect to the state at heading theta, for body velocities
/// (v, omega) = (v + d1, (gain + e) commanded + d2) held for h: with a = omega h / 2 and
/// ds = v h sinc(a), x += ds cos(theta + a), y += ds sin(theta + a), theta += omega h.
/// The gain error e moves omega as d2 does, `commanded` times as much.
fn jacobian(theta: f64, v: f64, omega: f64, h: f64, commanded: f64) -> Matrix<N, N> {
    let a = 0.5 * omega * h;
    let sinc = math::sinc(a);
    // d sinc / da = (cos a - sinc a) / a, by its series -a/3 + a^3/30 near 0
    let slope = if a.abs() < 1e-4 { a * (a * a / 30.0 - 1.0 / 3.0) } else { (math::sin_cos(a).1 - sinc) / a };
    let (s, c) = math::sin_cos(theta + a);
    let ds = v * h * sinc;
    // d/d d2 through a (da/dd2 = h/2) and the mid heading theta + a
    let turn = v * h * 0.5 * h;
    let mut f = identity::<N>();
    f[0][2] = -ds * s;
    f[1][2] = ds * c;
    f[0][3] = h * sinc * c;
    f[1][3] = h * sinc * s;
    f[0][4] = turn * (slope * c - sinc * s);
    f[1][4] = turn * (slope * s + sinc * c);
    f[2][4] = h;
    for row in &mut f[..3] {
        row[5] = commanded * row[4];
    }
    f
}

/// The step's Jacobian with respect to the state for a reported point `offset` ahead of
/// the turning point: moved back to it, the arc (`jacobian`), moved ahead again.
fn transition(theta: f64, v: f64, omega: f64, h: f64, offset: f64, commanded: f64) -> Matrix<N, N> {
    match offset {
        0.0 => jacobian(theta, v, omega, h, commanded),
        c => {
            let arc = product(&jacobian(theta, v, omega, h, commanded), &offset_jacobian(-c, theta));
            product(&offset_jacobian(c, theta + omega * h), &arc)
        }
    }
}

/// The Jacobian of the pose moved c ahead along its heading theta, (x, y) + c u(theta),
/// with respect to the state: the turning point's arc is taken between two of them.
fn offset_jacobian(c: f64, theta: f64) -> Matrix<N, N> {
    let n = frame(theta).1;
    let mut f = identity::<N>();
    (f[0][2], f[1][2]) = (c * n.x, c * n.y);
    f
}

/// Symmetric, its variances within [VARIANCE_FLOOR, VARIANCE_CAP] and its correlations
/// within +-1, NaN as 0 correlation or the floor: the guard that keeps rounding from
/// making it indefinite, and anything from making it not finite.
fn conditioned(p: Matrix<N, N>) -> Matrix<N, N> {
    let variance = |x: f64| if x >= VARIANCE_FLOOR { x.min(VARIANCE_CAP) } else { VARIANCE_FLOOR };
    let sd: [f64; N] = std::array::from_fn(|i| variance(p[i][i]).sqrt());
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let c = 0.5 * (p[i][j] + p[j][i]);
            if i == j {
                variance(c)
            } else if c.is_nan() {
                0.0
            } else {
                c.clamp(-sd[i] * sd[j], sd[i] * sd[j])
            }
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let mean = [0.3, -0.2, 0.7, 0.1, -0.1, 0.05];
        let w = Command { v: 0.4, omega: 0.9 };
        let h = 0.3;
        let skid = Turning { offset: 0.175, gain: 0.3 };
        for (omega, turning) in [(0.9, Turning::UNICYCLE), (1e-7, Turning::UNICYCLE), (0.9, skid)] {
            let w = Command { omega, ..w };
            let (v, omega) = State { time: 0.0, mean }.velocities(w, turning);
            let f = transition(mean[2], v, omega, h, turning.offset, w.omega);
            let step = |mean: [f64; N]| {
                let mut state = State { time: 0.0, mean };
                state.propagate(w, h, turning);
                state.mean
            };
            for j in 0..N {
                let e = 1e-6;
                let (mut up, mut down) = (mean, mean);
                up[j] += e;
                down[j] -= e;
                let (a, b) = (step(up), step(down));
                for i in 0..N {
                    let numeric = (a[i] - b[i]) / (2.0 * e);
                    assert!((numeric - f[i][j]).abs() < 1e-8, "omega {omega}: F[{i}][{j}] {} vs {numeric}", f[i][j]);
                }
            }
        }
    }

    #[test]
    fn a_wrong_omega_gain_is_told_from_d2_once_omega_changes_sign() {
        // a vehicle turning at 0.9 omega, commanded left and right turns in 4 s halves,
        // measured at 10 Hz with 1 mm and 1 mrad of variance (exactly, here)
        let mut truth = State { time: 0.0, mean: [0.0, 0.0, 0.0, 0.0, 0.0, -0.1] };
        let r = [1e-6; 3];
        let mut b = Belief::new(0.0, truth.pose(), r);
        for k in 0..400 {
            let w = Command { v: 0.3, omega: if k / 40 % 2 == 0 { 0.5 } else { -0.5 } };
            truth.propagate(w, 0.1, Turning::UNICYCLE);
            b.propagate(w, 0.1, Turning::UNICYCLE);
            assert!(b.update(truth.pose(), r));
        }
        let [.., d2, e] = b.state.mean;
        assert!((e + 0.1).abs() < 0.01 && d2.abs() < 0.005, "e {e}, d2 {d2}");
    }

    #[test]
    fn an_exact_measurement_snaps_the_pose() {
        let mut b = Belief::new(0.0, Pose::new(1.0, 2.0, 0.5), [1e-4; 3]);
        b.propagate(Command { v: 0.5, omega: 0.2 }, 0.1, Turning::UNICYCLE);
        let z = Pose::new(1.04, 2.03, 0.52);
        assert!(b.update(z, [VARIANCE_FLOOR; 3]));
        let p = b.state.pose();
        assert!((p.x - z.x).abs() < 1e-12 && (p.y - z.y).abs() < 1e-12 && (p.theta - z.theta).abs() < 1e-12);
        assert!(b.covariance[0][0] < 1e-15 && b.covariance[3][3] > 0.0);
    }

    #[test]
    fn the_heading_innovation_is_wrapped_and_outliers_refused() {
        let mut b = Belief::new(0.0, Pose::new(0.0, 0.0, 3.1), [1e-4; 3]);
        // the same heading on the next branch: consistent, and the mean stays near 3.1
        assert!(b.update(Pose::new(0.0, 0.0, 3.1 - std::f64::consts::TAU), [1e-4; 3]));
        assert!((b.state.mean[2] - 3.1).abs() < 1e-12, "{}", b.state.mean[2]);
        let before = b;
        assert!(!b.update(Pose::new(1e6, 0.0, 0.0), [1e-4; 3]));
        assert!(!b.update(Pose::new(f64::NAN, 0.0, 0.0), [1e-4; 3]));
        assert_eq!(b, before);
    }

    #[test]
    fn a_run_of_suspect_measurements_is_followed() {
        // settled at rest on many samples: the variances are small
        let r = [1e-4, 1e-4, 3e-4];
        let mut b = Belief::new(0.0, Pose::default(), r);
        for _ in 0..200 {
            b.propagate(Command::default(), 0.1, Turning::UNICYCLE);
            assert!(b.update(Pose::default(), r));
        }
        // moved 4.5 cm (about 4.5 sigma: admitted, suspect): the second one follows
        let moved = Pose::new(0.045, 0.0, 0.0);
        for _ in 0..2 {
            b.propagate(Command::default(), 0.1, Turning::UNICYCLE);
            assert!(b.update(moved, r));
        }
        assert!(b.state.mean[0] > 0.02, "{}", b.state.mean[0]);
    }
}
