//! The regulator's identification of the vehicle (`control::identification`): on a
//! skid-steer-like plant (a unicycle about a point c behind the reported one, turning by
//! g omega) it reaches the goal, which it misses without; on the ideal unicycle it
//! changes nothing, to the bit.

use posereg::control::identification::Identification;
use posereg::numerics::geometry::{u, wrap};
use posereg::{simulate, Config, ControllerKind, Limits, Options, Pose, Regulator, Scenario, PAPER_START};

/// The Husky of Bullet as the previous investigation measured it (notes/husky): c = 0.175 m, g = 0.3.
const C: f64 = 0.175;
const G: f64 = 0.3;

/// A run from the paper's start to (0, 0, `theta` deg) in 30 s at 10 ms on the skid
/// plant; the final (axle error m, heading error rad) of the reported point.
fn skid_run(theta: f64, controller: ControllerKind, identify: Identification) -> (f64, f64) {
    let limits = Limits { v_max: 1.0, omega_max: 2.0, ..Limits::default() };
    let config = Config {
        controller,
        goal: Pose::new(0.0, 0.0, theta.to_radians()),
        planner: Options { limits, ..Options::default() },
        identify,
        ..Config::default()
    };
    let (h, steps) = (0.01, 3200);
    // the no-slip point P, and the point the regulator is told of, c ahead of it
    let mut p = Pose::new(PAPER_START.x - C * PAPER_START.theta.cos(), PAPER_START.y, PAPER_START.theta);
    let reported = |p: &Pose| {
        let along = u(p.theta) * C;
        Pose::new(p.x + along.x, p.y + along.y, p.theta)
    };
    let (mut regulator, _) = Regulator::start(&config, reported(&p), 0.0).unwrap();
    for k in 0..steps {
        let (t, pose) = (k as f64 * h, reported(&p));
        regulator.replan_if_due(&config, t, &pose);
        let tracking = regulator.track(t, &pose);
        let command = regulator.command(&tracking);
        regulator.advance(&tracking, h);
        let omega = G * command.omega;
        let mid = p.theta + omega * h / 2.0;
        let chord = command.v * h * if omega == 0.0 { 1.0 } else { (omega * h / 2.0).sin() / (omega * h / 2.0) };
        p = Pose::new(p.x + chord * mid.cos(), p.y + chord * mid.sin(), p.theta + omega * h);
    }
    let end = reported(&p);
    (end.position().norm(), wrap(end.theta - config.goal.theta))
}

#[test]
fn a_skid_steer_reaches_the_goal_with_identification_only() {
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        for theta in [0.0, 150.0] {
            let (position, heading) = skid_run(theta, controller, Identification::On);
            let label = format!("{controller:?}, goal {theta} deg");
            println!("{label}: {:.3} mm, {:.3} deg", position * 1e3, heading.to_degrees());
            assert!(position < 0.01 && heading.abs() < 1f64.to_radians(), "{label}: {position} m, {heading} rad");
        }
    }
    let (position, heading) = skid_run(0.0, ControllerKind::Pic, Identification::Off);
    println!("PIC, goal 0 deg, without: {:.3} mm, {:.3} deg", position * 1e3, heading.to_degrees());
    assert!(position > 0.01 || heading.abs() > 1f64.to_radians(), "without: {position} m, {heading} rad");
}

#[test]
fn the_ideal_unicycle_runs_the_same_to_the_bit() {
    for (theta, controller) in [(0.0, ControllerKind::Pic), (150.0, ControllerKind::Stc), (220.0, ControllerKind::Pic)]
    {
        let mut s = Scenario::default();
        (s.config.goal, s.config.controller) = (Pose::new(0.0, 0.0, f64::to_radians(theta)), controller);
        let on = simulate(&s).unwrap();
        s.config.identify = Identification::Off;
        let off = simulate(&s).unwrap();
        assert_eq!(on.trajectory, off.trajectory, "goal {theta} deg, {controller:?}");
    }
}
