//! The pose estimator (control::estimator) in the closed loop it is made for: the paper's
//! regulator tracking with the estimate of the plant's pose as the pose sensor
//! (robot::sensor) delivers it, read and committed as the PoseSensor FMU does.

use posereg::control::estimator::MAX_STEPS;
use posereg::control::identification::Turning;
use posereg::numerics::geometry::wrap;
use posereg::robot::actuators::Actuators;
use posereg::robot::plant::{arc, Disturbance, Motion};
use posereg::runtime::sim::{run, Scenario};
use posereg::{
    Command, Config, Estimator, EstimatorSpec, Pose, Regulator, Sampler, Sensor, Unicycle, Vec2, PAPER_START,
};
use proptest::prelude::*;

const H: f64 = 0.01;

/// One step of a run: the time, the plant's pose, what the sensor showed (after
/// `corrupt`) and the sample it is, the estimate and disturbances, and the command then
/// held.
#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    truth: Pose,
    measured: Pose,
    sample: u64,
    estimate: Pose,
    d: (f64, f64),
    /// The estimated omega gain error.
    gain_error: f64,
    command: Command,
}

/// What drives the robot: the paper's regulator from the estimate, or fixed commands.
enum Driver {
    Regulator(Box<Regulator>),
    Open(fn(f64) -> Command),
}

struct Setup {
    plant: Unicycle,
    sensor: Sensor,
    spec: EstimatorSpec,
    start: Pose,
    steps: usize,
    /// The sensor's output as the estimator receives it, at t.
    corrupt: fn(f64, Pose) -> Pose,
}

/// The sensor's noise, period and latency, as the estimator is told them.
fn spec_of(sensor: &Sensor) -> EstimatorSpec {
    EstimatorSpec {
        period: sensor.period,
        latency: sensor.latency,
        sigma_xy: sensor.sigma_xy,
        sigma_theta: sensor.sigma_theta,
    }
}

impl Setup {
    fn new(sensor: Sensor) -> Setup {
        Setup {
            plant: Unicycle::PAPER,
            sensor,
            spec: spec_of(&sensor),
            start: PAPER_START,
            steps: 3200,
            corrupt: |_, p| p,
        }
    }

    fn run(&self, mut driver: Driver) -> (Vec<Row>, Estimator) {
        let mut sampler = Sampler::new(0.0);
        let mut motion = Motion::at_rest(self.start);
        let mut estimator = Estimator::new(self.spec, 0.0, self.start);
        let mut rows = Vec::with_capacity(self.steps + 1);
        for n in 0..=self.steps {
            let t = n as f64 * H;
            let reading = sampler.read(&self.sensor, t, motion.pose);
            let measured = (self.corrupt)(t, reading.pose);
            estimator.observe(t, measured);
            let estimate = estimator.estimate();
            let command = match &mut driver {
                Driver::Regulator(regulator) => {
                    let tracking = regulator.track(t, &estimate);
                    let w = regulator.command(&tracking);
                    regulator.advance(&tracking, H);
                    w
                }
                Driver::Open(w) => w(t),
            };
            let (d, gain_error) = (estimator.disturbance(), estimator.gain_error());
            let (truth, sample) = (motion.pose, reading.sample);
            rows.push(Row { t, truth, measured, sample, estimate, d, gain_error, command });
            sampler.commit(&self.sensor, t, motion.pose, reading);
            motion = self.plant.step(motion, t, H, command, Vec2::ZERO);
            estimator.predict(command, H, Turning::UNICYCLE);
        }
        (rows, estimator)
    }

    fn closed_loop(&self) -> (Vec<Row>, Estimator) {
        let (regulator, _) = Regulator::start(&Config::default(), self.start, 0.0).unwrap();
        self.run(Driver::Regulator(Box::new(regulator)))
    }
}

fn noisy(seed: i32) -> Sensor {
    Sensor { sigma_xy: 0.01, sigma_theta: 0.002, period: 0.1, latency: 0.05, seed, ..Sensor::default() }
}

/// Position and heading errors of `of` from the truth: RMS over the rows.
fn rms(rows: &[Row], of: fn(&Row) -> Pose) -> (f64, f64) {
    let n = rows.len() as f64;
    let position = rows.iter().map(|r| (of(r).position() - r.truth.position()).norm_squared()).sum::<f64>() / n;
    let heading = rows.iter().map(|r| wrap(of(r).theta - r.truth.theta).powi(2)).sum::<f64>() / n;
    (position.sqrt(), heading.sqrt())
}

fn largest(rows: &[Row], error: impl Fn(&Row) -> f64) -> f64 {
    rows.iter().map(error).fold(0.0, f64::max)
}

fn distance(a: Pose, b: Pose) -> f64 {
    (a.position() - b.position()).norm().max(wrap(a.theta - b.theta).abs())
}

#[test]
fn an_exact_spec_leaves_the_closed_loop_as_it_was_to_the_bit() {
    let mut setup = Setup::new(Sensor::default());
    setup.steps = Scenario::default().steps() as usize;
    let (rows, estimator) = setup.closed_loop();
    let native = run(&Scenario::default()).unwrap().trajectory;
    assert_eq!(rows.len(), native.len());
    for (row, record) in rows.iter().zip(&native) {
        assert_eq!((row.estimate, row.truth, row.command), (record.pose, record.pose, record.command), "t {}", row.t);
    }
    assert_eq!(estimator.stored(), 0);
}

proptest! {
    #[test]
    fn an_exact_spec_passes_any_measurement_through(
        inputs in prop::collection::vec((any::<f64>(), any::<f64>(), any::<f64>(), any::<f64>(), any::<f64>()), 1..50)
    ) {
        let mut estimator = Estimator::new(EstimatorSpec::default(), 0.0, PAPER_START);
        let fresh = estimator.clone();
        for (n, &(x, y, theta, v, h)) in inputs.iter().enumerate() {
            let measured = Pose::new(x, y, theta);
            estimator.observe(n as f64 * 0.01, measured);
            let e = estimator.estimate();
            prop_assert_eq!((e.x.to_bits(), e.y.to_bits(), e.theta.to_bits()), (x.to_bits(), y.to_bits(), theta.to_bits()));
            prop_assert_eq!(estimator.disturbance(), (0.0, 0.0));
            estimator.predict(Command { v, omega: v }, h, Turning::UNICYCLE);
        }
        estimator.observe(0.0, PAPER_START);
        prop_assert_eq!(estimator, fresh);
    }

    #[test]
    fn no_measurement_or_command_makes_the_estimate_not_finite(
        inputs in prop::collection::vec((any::<f64>(), -1e300..1e300f64, any::<f64>(), any::<f64>(), 0.0..1.0f64), 1..60)
    ) {
        let spec = EstimatorSpec { period: 0.02, latency: 0.03, sigma_xy: 0.01, sigma_theta: 0.0 };
        let mut estimator = Estimator::new(spec, 0.0, Pose::new(inputs[0].0, 0.0, 0.0));
        for (n, &(x, y, theta, v, h)) in inputs.iter().enumerate() {
            estimator.observe(n as f64 * 0.01, Pose::new(x, y, theta));
            let (e, d) = (estimator.estimate(), estimator.disturbance());
            prop_assert!(e.x.is_finite() && e.y.is_finite() && e.theta.is_finite() && d.0.is_finite() && d.1.is_finite(),
                "{:?} {:?}", e, d);
            estimator.predict(Command { v, omega: -v }, h, Turning::UNICYCLE);
        }
    }
}

/// The noisy, held, late sensor of the task in the paper's closed loop, over seeds:
/// the estimate's RMS errors against the measurement's, and how far the disturbance
/// estimates stray from (0.1, -0.1) after `settle` seconds.
#[test]
fn the_estimate_beats_the_measurement_and_finds_the_disturbances() {
    let settle = 10.0;
    for seed in 1..=4 {
        let (rows, _) = Setup::new(noisy(seed)).closed_loop();
        let (raw, estimated) = (rms(&rows, |r| r.measured), rms(&rows, |r| r.estimate));
        let after: Vec<Row> = rows.iter().copied().filter(|r| r.t >= settle).collect();
        let (d1, d2) = (largest(&after, |r| (r.d.0 - 0.1).abs()), largest(&after, |r| (r.d.1 + 0.1).abs()));
        let mean_square = |f: fn(&Row) -> f64| after.iter().map(|r| f(r).powi(2)).sum::<f64>() / after.len() as f64;
        let d_rms = (mean_square(|r| r.d.0 - 0.1).sqrt(), mean_square(|r| r.d.1 + 0.1).sqrt());
        let end = rows.last().unwrap();
        println!(
            "seed {seed}: RMS position {:.2} mm (measured {:.2}), heading {:.3} mrad (measured {:.3}); after \
             {settle} s |d1 - 0.1| <= {d1:.4} m/s (RMS {:.4}), |d2 + 0.1| <= {d2:.4} rad/s (RMS {:.4}); final \
             position error {:.2} mm",
            estimated.0 * 1e3,
            raw.0 * 1e3,
            estimated.1 * 1e3,
            raw.1 * 1e3,
            d_rms.0,
            d_rms.1,
            end.truth.position().norm() * 1e3
        );
        assert!(estimated.0 < 0.5 * raw.0 && estimated.1 < 0.5 * raw.1, "{estimated:?} vs {raw:?}");
        assert!(d1 < 0.03 && d2 < 0.02 && d_rms.0 < 0.01 && d_rms.1 < 0.006, "{d1} {d2} {d_rms:?}");
    }
}

/// Plants the model leaves out (actuator lags and an acceleration limit, disturbances
/// that oscillate) and a GPS-like sensor (5 cm, 10 mrad at 5 Hz, 0.2 s late).
#[test]
fn the_estimate_beats_the_measurement_beyond_its_model() {
    let gps = Sensor { sigma_xy: 0.05, sigma_theta: 0.01, period: 0.2, latency: 0.2, seed: 3, ..Sensor::default() };
    let lagged = Actuators { lag_v: 0.2, lag_omega: 0.1, accel_max: 0.5, ..Actuators::IDEAL };
    let waves = (
        Disturbance { amplitude: 0.1, frequency: 0.2, ..Disturbance::constant(0.1) },
        Disturbance { amplitude: 0.1, frequency: 0.3, ..Disturbance::constant(-0.1) },
    );
    for sensor in [noisy(1), gps] {
        for (name, plant) in [
            ("lagged", Unicycle { actuators: lagged, ..Unicycle::PAPER }),
            ("waves", Unicycle { d1: waves.0, d2: waves.1, ..Unicycle::PAPER }),
        ] {
            let mut setup = Setup::new(sensor);
            setup.plant = plant;
            let (rows, _) = setup.closed_loop();
            let (raw, estimated) = (rms(&rows, |r| r.measured), rms(&rows, |r| r.estimate));
            println!(
                "{name}, sigma {} m: RMS position {:.2} mm (measured {:.2}), heading {:.2} mrad (measured {:.2})",
                sensor.sigma_xy,
                estimated.0 * 1e3,
                raw.0 * 1e3,
                estimated.1 * 1e3,
                raw.1 * 1e3
            );
            assert!(estimated.0 < 0.75 * raw.0 && estimated.1 < 0.75 * raw.1, "{estimated:?} vs {raw:?}");
        }
    }
}

/// The true pose at the instant of the sample shown at step n (t0 + k period, or
/// point k), carried over the commands since with the estimated disturbances and gain
/// error: what an exact late sample and the replay give.
fn replayed(rows: &[Row], n: usize, period: f64) -> Pose {
    let k = rows[n].sample as f64;
    let m = if period > 0.0 { rows.iter().rposition(|r| r.t <= k * period + 1e-9).unwrap() } else { k as usize };
    let ((d1, d2), gain) = (rows[n].d, 1.0 + rows[n].gain_error);
    rows[m..n].iter().fold(rows[m].truth, |p, r| arc(p, r.command.v + d1, gain * r.command.omega + d2, H, Vec2::ZERO))
}

#[test]
fn exact_late_samples_are_replayed_to_the_true_pose() {
    // a period and latency that are steps, that are not, and late samples at every step
    let timings = [(0.1, 0.05), (0.025, 0.033), (0.0, 0.15), (0.1, 0.0)];
    for (period, latency) in timings {
        for dropout in [0.0, 0.3] {
            let sensor = Sensor { period, latency, dropout, seed: 7, ..Sensor::default() };
            let mut setup = Setup::new(sensor);
            // without disturbances the replayed pose is the truth
            setup.plant = Unicycle::default();
            let (rows, _) = setup.closed_loop();
            let exact = largest(&rows, |r| distance(r.estimate, r.truth));
            assert!(exact < 1e-9, "period {period}, latency {latency}, dropout {dropout}: {exact:e}");
            // with them, the truth at the sample's instant replayed with the estimated ones
            setup.plant = Unicycle::PAPER;
            let (rows, _) = setup.closed_loop();
            let replay =
                (0..rows.len()).map(|n| distance(rows[n].estimate, replayed(&rows, n, period))).fold(0.0, f64::max);
            let late = rows.iter().filter(|r| r.t >= 10.0).collect::<Vec<_>>();
            let truth = late.iter().map(|r| distance(r.estimate, r.truth)).fold(0.0, f64::max);
            let d = late.iter().map(|r| (r.d.0 - 0.1).abs().max((r.d.1 + 0.1).abs())).fold(0.0, f64::max);
            println!(
                "exact samples, period {period} s, latency {latency} s, dropout {dropout}: {exact:.1e} from the truth \
                 without disturbances; with them {replay:.1e} from the replay, after 10 s {truth:.1e} from the truth \
                 and {d:.1e} from d"
            );
            // the sensor's history thins inputs to latency / 1000 apart; ours are exact
            assert!(replay < 1e-9, "period {period}, latency {latency}, dropout {dropout}: {replay:e}");
        }
    }
}

#[test]
fn dropouts_hold_the_value_and_change_nothing_else() {
    let sensor = Sensor { dropout: 0.3, ..noisy(3) };
    let (rows, estimator) = Setup::new(sensor).closed_loop();
    let (raw, estimated) = (rms(&rows, |r| r.measured), rms(&rows, |r| r.estimate));
    println!("dropout 0.3: RMS position {:.2} mm (measured {:.2})", estimated.0 * 1e3, raw.0 * 1e3);
    assert!(estimated.0 < 0.5 * raw.0, "{estimated:?} vs {raw:?}");
    // the steps since the last sample used, at most a few periods' worth
    assert!(estimator.stored() < 40, "{}", estimator.stored());
}

#[test]
fn an_outlier_is_refused_and_a_jump_followed() {
    let mut setup = Setup::new(noisy(2));
    // the largest estimate error once the start's transient is over
    let settled = |rows: &[Row]| largest(rows, |r| if r.t >= 3.0 { distance(r.estimate, r.truth) } else { 0.0 });
    let normal = settled(&setup.closed_loop().0);
    // one sample far off, one not finite, one at the edge of the doubles
    setup.corrupt = |t, p| match (t * 10.0).round() as i64 {
        52 => Pose::new(p.x + 1e6, p.y, p.theta),
        101 => Pose::new(f64::NAN, p.y, f64::INFINITY),
        153 => Pose::new(1e308, -1e308, 1e300),
        _ => p,
    };
    let (rows, _) = setup.closed_loop();
    let worst = settled(&rows);
    println!("single outliers: largest estimate error {worst:.4} (clean run {normal:.4})");
    assert!(worst < 1.5 * normal, "{worst} vs {normal}");
    // the sensor moved by 0.5 m at 12 s for good: the estimate follows its third sample
    setup.corrupt = |t, p| if t >= 12.0 { Pose::new(p.x + 0.5, p.y, p.theta) } else { p };
    let (rows, _) = setup.closed_loop();
    let moved = |r: &Row| distance(r.estimate, Pose::new(r.truth.x + 0.5, r.truth.y, r.truth.theta));
    let after = rows.iter().filter(|r| r.t >= 12.5).collect::<Vec<_>>();
    let followed = after.iter().map(|r| moved(r)).fold(0.0, f64::max);
    println!("a 0.5 m jump: largest error from the moved pose after 0.5 s {followed:.4}");
    assert!(followed < 0.05, "{followed}");
}

#[test]
fn the_heading_stays_continuous_over_many_turns() {
    let mut setup = Setup::new(noisy(5));
    setup.steps = 2000;
    let (rows, _) = setup.run(Driver::Open(|_| Command { v: 0.2, omega: 3.0 }));
    let end = rows.last().unwrap();
    assert!(end.truth.theta > 50.0, "{}", end.truth.theta);
    let off = largest(&rows, |r| (r.estimate.theta - r.truth.theta).abs());
    assert!(off < 0.05, "unwrapped error {off}");
}

#[test]
fn observing_again_at_a_point_replaces_the_observation() {
    let spec = spec_of(&noisy(1));
    let mut estimator = Estimator::new(spec, 0.0, PAPER_START);
    for n in 0..20 {
        estimator.predict(Command { v: 0.1, omega: 0.0 }, H, Turning::UNICYCLE);
        let t = (n + 1) as f64 * H;
        let mut again = estimator.clone();
        estimator.observe(t, Pose::new(3.0 + 0.1 * t, 2.0, 3.0));
        again.observe(t, Pose::new(9.0, 9.0, 0.0));
        again.observe(t, Pose::new(3.0 + 0.1 * t, 2.0, 3.0));
        assert_eq!(again, estimator, "at {t}");
    }
}

#[test]
fn the_history_stays_bounded() {
    // the longest latency over steps far shorter than its thousandth: the oldest steps
    // are folded into the anchor
    let spec = EstimatorSpec { latency: 1.0, ..spec_of(&noisy(1)) };
    let mut estimator = Estimator::new(spec, 0.0, Pose::default());
    for n in 0..5000 {
        let t = n as f64 * 1e-4;
        estimator.observe(t, Pose::new(t * 0.1, 0.0, 0.0));
        estimator.predict(Command { v: 0.1, omega: 0.0 }, 1e-4, Turning::UNICYCLE);
        assert!(estimator.stored() <= MAX_STEPS);
    }
    // no new sample for a long while (a robot at rest, an exact sensor): the steps
    // since the due sample only
    let spec = EstimatorSpec { period: 0.1, latency: 0.15, ..EstimatorSpec::default() };
    let mut estimator = Estimator::new(spec, 0.0, Pose::default());
    for n in 0..5000 {
        estimator.observe(n as f64 * H, Pose::default());
        estimator.predict(Command::default(), H, Turning::UNICYCLE);
        assert!(estimator.stored() <= 27, "{} at step {n}", estimator.stored());
    }
}

#[test]
fn the_motion_between_the_samples_used_is_handed_on() {
    // the identification fits the samples, not the estimate (Estimator::sampled): each
    // used sample comes with the one before it and the omega sent in between
    let spec = EstimatorSpec { period: 0.1, latency: 0.05, sigma_xy: 0.01, sigma_theta: 0.02 };
    let w = Command { v: 0.3, omega: 0.5 };
    let pose_at = |t: f64| arc(PAPER_START, w.v, w.omega, t, Vec2::ZERO);
    let mut estimator = Estimator::new(spec, 0.0, pose_at(0.0));
    let mut handed = Vec::new();
    for k in 1..=100 {
        estimator.predict(w, H, Turning::UNICYCLE);
        let t = k as f64 * H;
        // the sample last delivered: taken at a multiple of the period, latency before
        let taken = ((t - spec.latency) / spec.period + 1e-9).floor().max(0.0) * spec.period;
        estimator.observe(t, pose_at(taken));
        handed.extend(estimator.sampled().map(|m| (taken, m)));
    }
    // samples 1 to 9 (sample 0 is the start pose)
    assert_eq!(handed.len(), 9);
    for (j, (taken, m)) in handed.iter().enumerate() {
        let from = if j == 0 { pose_at(0.0) } else { handed[j - 1].1.to };
        assert_eq!((m.from, m.to), (from, pose_at(*taken)));
        assert!((m.duration - spec.period).abs() < 1e-9 && (m.commanded - w.omega * spec.period).abs() < 1e-9, "{m:?}");
    }
}

/// The end of the run with a noisy sensor (runtime::regulator `Settling`, `Shift`): a
/// robot pushed sideways just before the arrival, too late for the slowing motion to
/// correct, is left off the goal's line at rest, where a unicycle cannot move sideways;
/// the terminal law's shift moves it back. The sensor is exact, the regulator told a
/// motion capture's 1 mm and 0.1 deg at 100 Hz, so that the estimate has found the push
/// when the shift is decided.
#[test]
fn the_terminal_law_shifts_a_lateral_offset_away() {
    let mut scenario = Scenario::default();
    scenario.config.estimator =
        EstimatorSpec { sigma_xy: 0.001, sigma_theta: 0.1_f64.to_radians(), period: 0.01, latency: 0.0 };
    // 1.5 mm sideways of the goal (0, 0, 0) in the last half second of motion
    scenario.pushes.push(posereg::Push { start: 29.4, duration: 0.2, velocity: Vec2::new(0.0, 0.0075) });
    let outcome = run(&scenario).unwrap();
    let at = |t: f64| outcome.trajectory.iter().find(|r| (r.t - t).abs() < 1e-6).unwrap();
    // at the arrival and when the shift is decided the robot is still off the line
    let (arrival, decided) = (at(30.0), at(30.5));
    assert!(arrival.pose.y > 1e-3 && decided.pose.y > 1e-3, "{} {}", arrival.pose.y, decided.pose.y);
    assert!(decided.estimate.y > 1e-3, "the estimate has found the push: {}", decided.estimate.y);
    let end = outcome.summary.end;
    // 1.5 mm without the shift; what is left is the estimate's error when it was decided
    assert!(end.axle < 0.5e-3 && end.heading.abs() < 0.1_f64.to_radians(), "{end:?}");
}
