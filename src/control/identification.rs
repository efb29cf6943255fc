//! Online identification of how the vehicle departs from the unicycle the trackers
//! assume, from successive poses and the command held between them: where it turns
//! about (the offset c of the reported point ahead of its no-slip point) and how much of
//! the commanded omega it turns by (the gain g). A skid steer (the Husky in Bullet:
//! c = 0.175 m and g = 0.3 fitted offline over whole runs) is a unicycle about a point
//! behind the one it reports, turning by a fraction of the command; the regulator tracks
//! that point and divides its omega by g (`runtime::regulator`), and the pose estimator
//! predicts with both (`Turning`, `control::ekf`).
//!
//! The poses are the inputs at successive communication points when the pose is exact
//! (`Identifier::observe`), and with a noisy sensor the samples the estimator used, at
//! their instants, with the omega sent in between (`Displacement`,
//! `Estimator::sampled`): the estimate moves as the filter's model predicts between
//! samples (a unicycle until the fits are used), so fitted it would hide what is
//! fitted (on the Husky with a motion capture c then wandered to 0.07 m, with a GPS +
//! compass it stayed near 0).
//!
//! Both fits are least squares with exponential forgetting (memory MEMORY), i.e. RLS
//! solved from its running sums, over blocks of BLOCK s (the steps' sums; longer for a
//! noisy compass, SAMPLED_BLOCK_PER_NOISE): a block averages the pose noise and the
//! actuators' lag out, which per step would pass for a gain below 1 and a random offset.
//! - c: over a step the heading goes theta_0 -> theta_1; a unicycle about the no-slip
//!   point P moves P along the chord at the mid-step heading theta_m, and the reported
//!   point p = P + c u(theta) then moves sideways (across u(theta_m)) by exactly
//!   c (u(theta_1) - u(theta_0)) . n(theta_m) = 2 c sin((theta_1 - theta_0) / 2).
//!   An ideal unicycle's chord is along theta_m: its lateral displacement is 0 up to
//!   rounding, so c is 0 up to rounding.
//! - g with an intercept: (theta_1 - theta_0) / h = g omega_sent + d, the intercept
//!   taking the constant disturbance d2 (which PIC and STC reject themselves).
//!
//! An estimate is used only once it is significant (`Identifier::offset`,
//! `Identifier::gain`): enough excitation (the heading swept MIN_SWEEP in all, the
//! blocks' omega spread by MIN_SPREAD over the memory), a fit that explains the data
//! (R^2 >= MIN_FIT; the offset's only with exact poses), a departure beyond the
//! threshold (|c| > MIN_OFFSET, |g - 1| > MIN_GAIN_CHANGE), beyond SIGNIFICANCE standard
//! errors of the fit and, for a noisy sensor's samples, over MIN_SAMPLED_BLOCKS blocks at
//! least. An ideal unicycle stays below the thresholds by orders of magnitude, so the regulator
//! runs exactly as without identification: the same floating-point operations, bit for
//! bit.

use crate::numerics::geometry::{frame, wrap, Pose, Vec2};
use crate::numerics::math::{exp, sin, sin_cos};
use serde::{Deserialize, Serialize};

/// Memory of the fits (s): the weight of a block decays as exp(-age / MEMORY). On the
/// Husky 20 s passed more of the vehicle table than 5 s (whose c wandered with the
/// manoeuvre) and about as many as no forgetting.
pub const MEMORY: f64 = 20.0;
/// The duration of a block of steps (s), one data point of each fit.
pub const BLOCK: f64 = 0.25;
/// The least coefficient of determination of a fit used (the offset's only with exact
/// poses, see SAMPLED_BLOCK_PER_NOISE).
pub const MIN_FIT: f64 = 0.5;
/// The duration of a block of a noisy sensor's samples per rad of the heading's noise
/// (s/rad; at least BLOCK): 0.5 s for a 1 deg compass, BLOCK for motion capture's
/// 0.1 deg. A block's heading change and lateral displacement carry the noise of its two
/// end samples (the samples between cancel), the signal grows with its duration. The
/// offset's fit of such samples is then used on its significance alone, without
/// MIN_FIT: its R^2 measures the sensor's noise too (the Husky with a GPS + compass:
/// 0.2 to 0.4 with c 3 to 5 standard errors from 0, so it was never used). The Husky's
/// runs within target with a GPS + compass, of 40 drawn pairs: 14 with 0.25 s blocks
/// and MIN_FIT, 26 with 0.5 s (24 with R^2 >= 0.35), 29 with 0.75 s but a run 0.69 m
/// off on the vehicle table, 23 with 1 s (docs/real_vehicles.md 5).
pub const SAMPLED_BLOCK_PER_NOISE: f64 = 0.5 * 180.0 / std::f64::consts::PI;
/// The heading swept in all (rad) before the offset is used.
pub const MIN_SWEEP: f64 = 0.2;
/// The least offset used (m).
pub const MIN_OFFSET: f64 = 0.01;
/// The least standard deviation of the omega sent over the memory (rad/s) before the
/// gain is used. A disturbance d2(t) that varies in time, which the tracker compensates,
/// spreads the omega sent without spreading the turn rate, and biases the fitted gain
/// towards 0 (the closed loop's bias: roughly by var(d2) / var(omega sent)): with
/// MIN_GAIN_CHANGE 0.3, at 0.05 rad/s 44 of the accuracy suite's unicycle runs (d2(t) up
/// to 0.05 rad/s) read a gain for a while, at 0.1 none.
pub const MIN_SPREAD: f64 = 0.1;
/// How many standard errors of its fit an estimate must depart by (c from 0, g from 1):
/// with a noisy sensor the first blocks' fits can explain their few points well by
/// chance (the Pioneer 3-DX with a GPS + compass read c = -0.22 m, g = 0.34 in its first
/// 2 s).
pub const SIGNIFICANCE: f64 = 3.0;
/// The least number of blocks (weighted by the forgetting) either fit needs before its
/// estimate is used, when it fits a noisy sensor's samples (`Identifier::sampled`): the
/// standard errors behind SIGNIFICANCE mean little with a few degrees of freedom (with 2
/// blocks, 3 standard errors of the fit through 0 are passed by chance one time in 5).
/// On by default, the identification had the Pioneer 3-DX with a GPS + compass end up
/// to 8.1 mm and 0.57 deg off (6.7 mm and 0.54 deg with it off) from early false fits.
pub const MIN_SAMPLED_BLOCKS: f64 = 8.0;
/// The least |g - 1| used.
pub const MIN_GAIN_CHANGE: f64 = 0.3;
/// The range the gain used is kept in: at most 3 times the command, as the fit on a
/// vehicle that barely turns on the spot (the Husky: 0.1 there, 0.3 on the move) would
/// otherwise amplify omega tenfold (on the Husky's vehicle table a bound of 0.1 passed
/// 18 of 24 runs, 1/3 passed 21 and 1/2 passed 17); a fit above 1.5 is no plausible
/// vehicle.
pub const GAIN_RANGE: (f64, f64) = (1.0 / 3.0, 1.5);

/// Whether the regulator identifies the vehicle and uses what it finds. On by default:
/// an ideal unicycle stays below every threshold, so its runs are the same to the bit
/// (docs/real_vehicles.md 5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Identification {
    Off,
    #[default]
    On,
}

/// The vehicle as far as it is identified, as the estimator predicts it
/// (`control::ekf`): the reported point sits `offset` m ahead of the point it turns about
/// and it turns by `gain` times the omega sent. `UNICYCLE` (0, 1) is the paper's robot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Turning {
    pub offset: f64,
    pub gain: f64,
}

impl Turning {
    pub const UNICYCLE: Turning = Turning { offset: 0.0, gain: 1.0 };
}

impl Default for Turning {
    fn default() -> Self {
        Turning::UNICYCLE
    }
}

/// The motion measured between two instants: the poses at both and the integral of the
/// omega sent (rad) over the `duration` (s) between them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Displacement {
    pub from: Pose,
    pub to: Pose,
    pub commanded: f64,
    pub duration: f64,
}

/// Running sums of a weighted line fit y = a x + b (b fixed at 0 for `slope_through_0`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Sums {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
}

impl Sums {
    fn add(&mut self, forget: f64, x: f64, y: f64) {
        let s = *self;
        *self = Sums {
            n: forget * s.n + 1.0,
            x: forget * s.x + x,
            y: forget * s.y + y,
            xx: forget * s.xx + x * x,
            xy: forget * s.xy + x * y,
            yy: forget * s.yy + y * y,
        };
    }

    /// n^2 times the weighted variance of x.
    fn spread(&self) -> f64 {
        self.n * self.xx - self.x * self.x
    }

    /// The slope of the fit with an intercept.
    fn slope(&self) -> f64 {
        (self.n * self.xy - self.x * self.y) / self.spread()
    }

    /// The coefficient of determination of the fit with an intercept.
    fn fit(&self) -> f64 {
        let cross = self.n * self.xy - self.x * self.y;
        cross * cross / (self.spread() * (self.n * self.yy - self.y * self.y))
    }

    /// The standard error of the slope of the fit with an intercept (NaN with 2 blocks
    /// or fewer: no test passes on it).
    fn slope_error(&self) -> f64 {
        let cross = self.n * self.xy - self.x * self.y;
        let residual = ((self.n * self.yy - self.y * self.y) - cross * cross / self.spread()).max(0.0) / self.n;
        (residual / (self.n - 2.0) * self.n / self.spread()).sqrt()
    }

    /// The standard error of the slope of the fit through the origin (NaN with 1 block).
    fn slope_error_through_0(&self) -> f64 {
        let residual = (self.yy - self.xy * self.xy / self.xx).max(0.0);
        (residual / (self.n - 1.0) / self.xx).sqrt()
    }

    /// The slope of the fit through the origin.
    fn slope_through_0(&self) -> f64 {
        self.xy / self.xx
    }

    /// The coefficient of determination of the fit through the origin.
    fn fit_through_0(&self) -> f64 {
        self.xy * self.xy / (self.xx * self.yy)
    }
}

/// The pose a step started from, its heading's unit vector, and the omega held over it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Start {
    pose: Pose,
    heading: Vec2,
    omega: f64,
    h: f64,
}

/// The block of steps in progress: the sums of the steps' regressors and data.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Block {
    /// Sum of 2 sin(delta theta / 2) and of the lateral displacements (m).
    chord_turn: f64,
    lateral: f64,
    /// Integral of the omega sent (rad) and the heading change (rad).
    commanded: f64,
    turned: f64,
    duration: f64,
}

/// The two fits, the block and the step in progress.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identifier {
    start: Option<Start>,
    block: Block,
    lateral: Sums,
    turn: Sums,
    /// The heading swept in all (rad).
    swept: f64,
    /// Fitting a noisy sensor's samples (`sampled`), not exact poses.
    sampled: bool,
    /// The duration of a block (s): BLOCK, longer for a noisy compass.
    block_length: f64,
    /// What `offset` and `gain` give, kept from when they last could change (a block
    /// completed, or the heading swept passed MIN_SWEEP): read at every step, they are
    /// not recomputed there.
    used: Turning,
    /// What `fitted` gives, kept from the last block.
    estimates: (f64, f64),
}

impl Default for Identifier {
    /// The identifier of exact poses (`observe`).
    fn default() -> Self {
        Identifier {
            start: None,
            block: Block::default(),
            lateral: Sums::default(),
            turn: Sums::default(),
            swept: 0.0,
            sampled: false,
            block_length: BLOCK,
            used: Turning::UNICYCLE,
            estimates: (0.0, 0.0),
        }
    }
}

impl Identifier {
    /// The identifier of a noisy sensor's samples (`fit`), not of exact poses (`observe`),
    /// the sensor's heading noise `sigma_theta` (rad).
    pub fn sampled(sigma_theta: f64) -> Identifier {
        let block_length = BLOCK.max(SAMPLED_BLOCK_PER_NOISE * sigma_theta);
        Identifier { sampled: true, block_length, ..Identifier::default() }
    }

    /// Records that `omega` (rad/s) is held for `h` s from `pose`, whose heading's unit
    /// vector is `heading` (u(theta), which the tracker has computed already), completing
    /// the step that ended at `pose`.
    #[inline]
    pub fn observe(&mut self, pose: Pose, heading: Vec2, omega: f64, h: f64) {
        if let Some(s) = self.start.filter(|s| s.h > 0.0) {
            let m = Displacement { from: s.pose, to: pose, commanded: s.omega * s.h, duration: s.h };
            self.fit_along(&m, s.heading, heading);
        }
        self.start = Some(Start { pose, heading, omega, h });
    }

    /// Adds the motion `m` to the block in progress, and the block to the fits once it
    /// lasts its length.
    pub fn fit(&mut self, m: &Displacement) {
        self.fit_along(m, frame(m.from.theta).0, frame(m.to.theta).0);
    }

    /// `fit` with the unit vectors u0, u1 of the headings at both ends: the mid-step
    /// heading's is their bisector (u0 + u1) / |u0 + u1| and 2 sin(dtheta / 2) is
    /// 2 (u0 x u1) / |u0 + u1|, a square root for a sine and a cosine, as the step turns
    /// by less than pi (beyond 2.4 rad, where they lose accuracy, the sines).
    fn fit_along(&mut self, m: &Displacement, u0: Vec2, u1: Vec2) {
        let (from, to) = (m.from, m.to);
        let dtheta = wrap(to.theta - from.theta);
        let d = to.position() - from.position();
        let bisector = u0 + u1;
        let squared = bisector.norm_squared();
        let (chord_turn, lateral) = if squared > 0.5 {
            let inverse = 1.0 / squared.sqrt();
            (2.0 * u0.cross(u1) * inverse, bisector.cross(d) * inverse)
        } else {
            let (sin_mid, cos_mid) = sin_cos(from.theta + dtheta / 2.0);
            (2.0 * sin(dtheta / 2.0), d.y * cos_mid - d.x * sin_mid)
        };
        let b = self.block;
        self.block = Block {
            chord_turn: b.chord_turn + chord_turn,
            lateral: b.lateral + lateral,
            commanded: b.commanded + m.commanded,
            turned: b.turned + dtheta,
            duration: b.duration + m.duration,
        };
        let unswept = self.swept < MIN_SWEEP;
        self.swept += dtheta.abs();
        let mut changed = unswept && self.swept >= MIN_SWEEP;
        // the relative margin makes sums like 0.2499999 s count as a block
        if self.block.duration >= self.block_length * (1.0 - 1e-9) {
            let (b, forget) = (self.block, exp(-self.block.duration / MEMORY));
            self.lateral.add(forget, b.chord_turn, b.lateral);
            self.turn.add(forget, b.commanded / b.duration, b.turned / b.duration);
            self.block = Block::default();
            self.estimates = self.fitted();
            changed = true;
        }
        if changed {
            self.used = Turning { offset: self.offset(), gain: self.gain().unwrap_or(1.0) };
        }
    }

    /// Drops the step under way: a pose far off the plan (a glitch, a master's initial
    /// zeros) paired with the next would read as metres of sideways slip.
    pub fn interrupt(&mut self) {
        self.start = None;
    }

    /// The blocks either fit needs before it is used: MIN_SAMPLED_BLOCKS for a noisy
    /// sensor's samples, 0 for exact poses.
    fn min_blocks(&self) -> f64 {
        if self.sampled {
            MIN_SAMPLED_BLOCKS
        } else {
            0.0
        }
    }

    /// The offset c (m) of the reported point ahead of the no-slip point, once
    /// significant; else 0.
    pub fn offset(&self) -> f64 {
        let c = self.lateral.slope_through_0();
        // a noisy sensor's samples: significance alone (see SAMPLED_BLOCK_PER_NOISE)
        let fitted = self.sampled || self.lateral.fit_through_0() >= MIN_FIT;
        match self.swept >= MIN_SWEEP
            && self.lateral.n >= self.min_blocks()
            && c.abs() > MIN_OFFSET
            && fitted
            && c.abs() > SIGNIFICANCE * self.lateral.slope_error_through_0()
        {
            true => c,
            false => 0.0,
        }
    }

    /// The omega gain g within GAIN_RANGE, once significant; else `None` (taken as 1).
    pub fn gain(&self) -> Option<f64> {
        let n = self.turn.n;
        let excited = n > 0.0 && n >= self.min_blocks() && self.turn.spread() > (MIN_SPREAD * n).powi(2);
        let g = self.turn.slope();
        let departs = (g - 1.0).abs() > MIN_GAIN_CHANGE;
        (excited && departs && self.turn.fit() >= MIN_FIT && (g - 1.0).abs() > SIGNIFICANCE * self.turn.slope_error())
            .then(|| g.clamp(GAIN_RANGE.0, GAIN_RANGE.1))
    }

    /// The offset and gain used (`offset`, `gain`; 1 for none): the unicycle until they
    /// are significant.
    #[inline]
    pub fn turning(&self) -> Turning {
        self.used
    }

    /// The fits as they stand, significant or not: (c m, g); (0, 1) before any data.
    #[inline]
    pub fn estimates(&self) -> (f64, f64) {
        match self.lateral.n > 0.0 {
            true => self.estimates,
            false => (0.0, 1.0),
        }
    }

    /// `estimates` computed from the sums.
    fn fitted(&self) -> (f64, f64) {
        let c = if self.lateral.xx > 0.0 { self.lateral.slope_through_0() } else { 0.0 };
        let g = if self.turn.spread() > 0.0 { self.turn.slope() } else { 1.0 };
        (c, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unicycle about the point c behind the reported one, turning by g omega + d.
    fn drive(c: f64, g: f64, d: f64, h: f64, steps: usize) -> Identifier {
        let mut id = Identifier::default();
        let (mut x, mut y, mut theta) = (0.5, -0.2, 0.3);
        for k in 0..=steps {
            let (v, omega) = (0.3, 0.8 * (k as f64 * h * 0.7).sin());
            let u = frame(theta).0;
            id.observe(Pose::new(x + c * u.x, y + c * u.y, theta), u, omega, h);
            let w = g * omega + d;
            let mid = theta + w * h / 2.0;
            let chord = if w == 0.0 { v * h } else { 2.0 * v / w * (w * h / 2.0).sin() };
            (x, y, theta) = (x + chord * mid.cos(), y + chord * mid.sin(), theta + w * h);
        }
        id
    }

    #[test]
    fn finds_offset_and_gain_of_a_skid_steer() {
        let id = drive(0.175, 0.5, -0.05, 0.01, 3000);
        let (c, g) = id.estimates();
        assert!((c - 0.175).abs() < 1e-9 && (g - 0.5).abs() < 1e-6, "c = {c}, g = {g}");
        assert_eq!((id.offset(), id.gain().map(|g| (g - 0.5).abs() < 1e-6)), (c, Some(true)));
        assert_eq!(drive(0.175, 0.1, 0.0, 0.01, 3000).gain(), Some(GAIN_RANGE.0), "bounded");
    }

    #[test]
    fn the_motion_between_samples_fits_as_the_steps_do() {
        // every 10th pose of a skid steer as a sample, with the omega sent in between
        let (c, g, h) = (0.175, 0.5, 0.01);
        let mut poses = Vec::new();
        let mut id = Identifier::default();
        let (mut x, mut y, mut theta) = (0.5, -0.2, 0.3);
        for k in 0..=3000 {
            let (v, omega) = (0.3, 0.8 * (k as f64 * h * 0.7).sin());
            let u = frame(theta).0;
            poses.push((Pose::new(x + c * u.x, y + c * u.y, theta), omega));
            let w = g * omega;
            let chord = if w == 0.0 { v * h } else { 2.0 * v / w * (w * h / 2.0).sin() };
            (x, y, theta) =
                (x + chord * (theta + w * h / 2.0).cos(), y + chord * (theta + w * h / 2.0).sin(), theta + w * h);
        }
        for pair in poses.chunks(10).collect::<Vec<_>>().windows(2) {
            let commanded = pair[0].iter().map(|(_, omega)| omega * h).sum();
            id.fit(&Displacement { from: pair[0][0].0, to: pair[1][0].0, commanded, duration: 10.0 * h });
        }
        let (c_fit, g_fit) = id.estimates();
        assert!((c_fit - c).abs() < 1e-3 && (g_fit - g).abs() < 1e-3, "c = {c_fit}, g = {g_fit}");
        assert_eq!(id.turning(), Turning { offset: c_fit, gain: g_fit });
    }

    #[test]
    fn what_is_used_is_what_the_fits_give_at_every_step() {
        // the kept `used` against the fits recomputed, through the swept threshold and
        // every block, on a skid steer and a unicycle, exact and sampled
        for (c, g, sampled) in [(0.175, 0.5, false), (0.0, 1.0, false), (0.175, 0.5, true)] {
            let mut id = if sampled { Identifier::sampled(0.0) } else { Identifier::default() };
            let (mut x, mut y, mut theta, h) = (0.5, -0.2, 0.3, 0.01);
            let mut used = 0;
            for k in 0..2000 {
                let (v, omega) = (0.3, 0.8 * (k as f64 * h * 0.7).sin());
                let u = frame(theta).0;
                id.observe(Pose::new(x + c * u.x, y + c * u.y, theta), u, omega, h);
                let fresh = Turning { offset: id.offset(), gain: id.gain().unwrap_or(1.0) };
                assert_eq!(id.turning(), fresh, "step {k}");
                assert_eq!(id.estimates(), id.fitted(), "step {k}");
                used += usize::from(fresh != Turning::UNICYCLE);
                let w = g * omega;
                let chord = if w == 0.0 { v * h } else { 2.0 * v / w * (w * h / 2.0).sin() };
                (x, y, theta) =
                    (x + chord * (theta + w * h / 2.0).cos(), y + chord * (theta + w * h / 2.0).sin(), theta + w * h);
            }
            assert_eq!(used > 0, c != 0.0, "c = {c}: used at {used} steps");
        }
    }

    #[test]
    fn a_sampled_fit_waits_for_enough_blocks() {
        // exact poses: used after 2 blocks already; a noisy sensor's samples: MIN_SAMPLED_BLOCKS
        let blocks = |mut id: Identifier| {
            let (mut x, mut y, mut theta, h) = (0.5, -0.2, 0.3, 0.01);
            for k in 0..3000 {
                let omega = 0.8 * (k as f64 * h * 3.0).sin() + 0.5;
                let u = frame(theta).0;
                id.observe(Pose::new(x + 0.175 * u.x, y + 0.175 * u.y, theta), u, omega, h);
                if id.offset() != 0.0 && id.gain().is_some() {
                    return (k as f64 * h / BLOCK).floor();
                }
                let (w, v) = (0.5 * omega, 0.3);
                let chord = 2.0 * v / w * (w * h / 2.0).sin();
                (x, y, theta) =
                    (x + chord * (theta + w * h / 2.0).cos(), y + chord * (theta + w * h / 2.0).sin(), theta + w * h);
            }
            f64::INFINITY
        };
        let (exact, sampled) = (blocks(Identifier::default()), blocks(Identifier::sampled(0.0)));
        assert!(exact < MIN_SAMPLED_BLOCKS && sampled >= MIN_SAMPLED_BLOCKS, "{exact} {sampled} blocks");
        assert!(sampled < 2.0 * MIN_SAMPLED_BLOCKS, "{sampled} blocks");
    }

    #[test]
    fn a_noisy_compass_finds_the_offset_on_its_significance() {
        // the Husky-like skid steer (c = 0.175 m, g = 0.5) sampled at 10 Hz by a 1 cm,
        // 1 deg sensor: 0.5 s blocks, and the offset used where its R^2 is below MIN_FIT
        let sigma_theta = 1f64.to_radians();
        let mut id = Identifier::sampled(sigma_theta);
        assert!(
            (id.block_length - 0.5).abs() < 1e-12 && Identifier::sampled(0.1f64.to_radians()).block_length == BLOCK
        );
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut normal = move || {
            let mut uniform = || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let (a, b) = (uniform().max(1e-300), uniform());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        };
        let (mut x, mut y, mut theta, h) = (0.5, -0.2, 0.3, 0.01);
        let (mut last, mut commanded, mut first_used, mut low_fit_used) = (None, 0.0, None, false);
        for k in 0..3000 {
            let omega = 0.5 * (k as f64 * h * 0.7).sin() + 0.1;
            if k % 10 == 0 {
                let u = frame(theta).0;
                let z = Pose::new(
                    x + 0.175 * u.x + 0.01 * normal(),
                    y + 0.175 * u.y + 0.01 * normal(),
                    theta + sigma_theta * normal(),
                );
                if let Some(from) = last {
                    id.fit(&Displacement { from, to: z, commanded, duration: 0.1 });
                }
                (last, commanded) = (Some(z), 0.0);
                if id.offset() != 0.0 {
                    first_used.get_or_insert(k);
                    low_fit_used |= id.lateral.fit_through_0() < MIN_FIT;
                }
            }
            commanded += omega * h;
            let (w, v) = (0.5 * omega, 0.3);
            let chord = 2.0 * v / w * (w * h / 2.0).sin();
            (x, y, theta) =
                (x + chord * (theta + w * h / 2.0).cos(), y + chord * (theta + w * h / 2.0).sin(), theta + w * h);
        }
        let (c, g) = (id.offset(), id.gain());
        assert!((c - 0.175).abs() < 0.03 && g.is_some_and(|g| (g - 0.5).abs() < 0.1), "c = {c}, g = {g:?}");
        assert!(
            first_used.is_some_and(|k| k < 1500) && low_fit_used,
            "first used at step {first_used:?}, R^2 {}",
            id.lateral.fit_through_0()
        );
    }

    #[test]
    fn the_bisector_gives_the_sines() {
        // the block sums from u0, u1 against 2 sin(dtheta / 2) and the displacement across
        // the mid-step heading, for turns up to 3 rad (the sines' branch beyond 2.4)
        for k in 0..=60 {
            let (theta, dtheta) = (-3.0 + 0.1 * k as f64, -3.0 + 0.1 * k as f64);
            let (from, to) = (Pose::new(0.2, -0.1, theta), Pose::new(0.25, -0.13, theta + dtheta));
            let mut id = Identifier::default();
            id.fit(&Displacement { from, to, commanded: 0.0, duration: 0.01 });
            let mid = theta + dtheta / 2.0;
            let lateral = -0.03 * mid.cos() - 0.05 * mid.sin();
            let (b, sines) = (id.block, 2.0 * (dtheta / 2.0).sin());
            assert!((b.chord_turn - sines).abs() < 1e-14 && (b.lateral - lateral).abs() < 1e-14, "{dtheta}: {b:?}");
        }
    }

    #[test]
    fn an_interrupted_step_is_not_fitted() {
        // a master's initial zeros, then the robot 3.6 m away: one step of that would read
        // as metres of sideways slip
        let mut id = drive(0.0, 1.0, 0.0, 0.01, 10);
        let before = id.estimates();
        id.observe(Pose::new(0.0, 0.0, 0.0), frame(0.0).0, 0.0, 0.01);
        id.interrupt();
        id.observe(Pose::new(3.0, 2.0, std::f64::consts::PI), frame(std::f64::consts::PI).0, 0.0, 0.01);
        assert_eq!(id.estimates(), before);
        assert_eq!(id.offset(), 0.0);
    }

    #[test]
    fn an_ideal_unicycle_stays_below_the_thresholds() {
        let id = drive(0.0, 1.0, -0.1, 0.01, 3000);
        let (c, g) = id.estimates();
        assert!(c.abs() < 1e-12 && (g - 1.0).abs() < 1e-9, "c = {c}, g = {g}");
        assert_eq!((id.offset(), id.gain()), (0.0, None));
    }

    #[test]
    fn nothing_is_used_before_the_robot_turns() {
        let id = drive(0.175, 0.3, 0.0, 0.01, 5);
        assert_eq!((id.offset(), id.gain()), (0.0, None));
    }
}
