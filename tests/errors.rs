//! Every bad parameter and every planning failure (METHOD.md section 10) comes back as
//! its own error, with a message that names the cause.

use posereg::{Error, Parameter};
use posereg::plant::Disturbance;
use posereg::{
    simulate, Config, ControllerKind, DirectionMode, Gains, Options, Pose, Regulator, Scenario, Target, TimeLaw,
};
use std::f64::consts::PI;

fn refused(s: &Scenario) -> Error {
    simulate(s).expect_err("the scenario must be refused")
}

fn assert_invalid(s: Scenario, parameter: Parameter, value: f64) {
    match refused(&s) {
        Error::InvalidParameter { parameter: p, value: v } => {
            assert_eq!(p, parameter);
            assert!(v == value || (v.is_nan() && value.is_nan()));
        }
        e => panic!("expected {parameter:?} to be refused, got {e}"),
    }
}

#[test]
fn each_bad_parameter_is_named() {
    let base = Scenario::default;
    let with = |f: &dyn Fn(&mut Scenario)| {
        let mut s = base();
        f(&mut s);
        s
    };
    assert_invalid(with(&|s| s.config.l = 0.0), Parameter::L, 0.0);
    assert_invalid(with(&|s| s.config.l = -0.1), Parameter::L, -0.1);
    assert_invalid(with(&|s| s.config.tau = 0.0), Parameter::Tau, 0.0);
    assert_invalid(with(&|s| s.config.tau = f64::INFINITY), Parameter::Tau, f64::INFINITY);
    assert_invalid(with(&|s| s.config.gains = Gains::Pic { kp: -1.0, ki: 1.5 }), Parameter::Kp, -1.0);
    assert_invalid(with(&|s| s.config.gains = Gains::Pic { kp: 1.5, ki: f64::NAN }), Parameter::Ki, f64::NAN);
    assert_invalid(with(&|s| s.config.gains = Gains::Stc { k1: -0.6, k2: 0.03 }), Parameter::K1, -0.6);
    assert_invalid(with(&|s| s.config.gains = Gains::Stc { k1: 0.6, k2: -0.03 }), Parameter::K2, -0.03);
    assert_invalid(with(&|s| s.config.planner.phi_step = 0.0), Parameter::PhiStep, 0.0);
    assert_invalid(with(&|s| s.config.planner.phi_step = 1.6), Parameter::PhiStep, 1.6);
    assert_invalid(with(&|s| s.config.planner.lookahead = 0.0), Parameter::Lookahead, 0.0);
    assert_invalid(with(&|s| s.config.planner.lookahead = 1.0), Parameter::Lookahead, 1.0);
    assert_invalid(with(&|s| s.config.planner.length_factor = 0.99), Parameter::LengthFactor, 0.99);
    assert_invalid(with(&|s| s.config.planner.v_max = Some(-1.0)), Parameter::VMax, -1.0);
    assert_invalid(with(&|s| s.config.planner.omega_max = Some(0.0)), Parameter::OmegaMax, 0.0);
    assert_invalid(with(&|s| s.goal.x = f64::NAN), Parameter::XGoal, f64::NAN);
    assert_invalid(with(&|s| s.goal.y = f64::NEG_INFINITY), Parameter::YGoal, f64::NEG_INFINITY);
    assert_invalid(with(&|s| s.goal.theta = f64::NAN), Parameter::ThetaGoal, f64::NAN);
    assert_invalid(with(&|s| s.start.x = f64::NAN), Parameter::X, f64::NAN);
    assert_invalid(with(&|s| s.start.y = f64::INFINITY), Parameter::Y, f64::INFINITY);
    assert_invalid(with(&|s| s.start.theta = f64::NAN), Parameter::Theta, f64::NAN);
    assert_invalid(with(&|s| s.plant.d1 = Disturbance::constant(f64::NAN)), Parameter::D1, f64::NAN);
    assert_invalid(with(&|s| s.plant.d2.amplitude = -0.1), Parameter::D2Amp, -0.1);
    assert_invalid(with(&|s| s.plant.d1.frequency = -1.0), Parameter::D1Freq, -1.0);
    assert_invalid(with(&|s| s.plant.v_max = Some(0.0)), Parameter::VMax, 0.0);
    let push = |start, duration| posereg::Push { start, duration, velocity: posereg::Vec2::new(0.0, 0.3) };
    assert_invalid(with(&|s| s.pushes.push(push(f64::NAN, 1.0))), Parameter::PushStart, f64::NAN);
    assert_invalid(with(&|s| s.pushes.push(push(10.0, -1.0))), Parameter::PushDuration, -1.0);
    assert_invalid(with(&|s| s.step = 0.0), Parameter::StepSize, 0.0);
    assert_invalid(with(&|s| s.duration = -1.0), Parameter::Duration, -1.0);
    assert_invalid(with(&|s| s.t0 = f64::NAN), Parameter::StartTime, f64::NAN);
}

#[test]
fn bad_option_codes_are_named() {
    for (e, name) in [
        (ControllerKind::from_code(0).unwrap_err(), "controller"),
        (DirectionMode::from_code(3).unwrap_err(), "direction_mode"),
        (Target::from_code(2).unwrap_err(), "target"),
        (TimeLaw::from_code(-1).unwrap_err(), "time_law"),
    ] {
        assert!(matches!(e, Error::InvalidOption { name: n, .. } if n == name), "{e}");
        assert!(e.to_string().contains(name));
    }
}

fn plan_error(start: Pose, goal: Pose, options: Options) -> Error {
    let config = Config { planner: options, ..Config::default() };
    Regulator::new(&config, start, goal, 0.0).expect_err("planning must fail")
}

#[test]
fn start_on_the_goal() {
    let e = plan_error(Pose::new(1.0, 2.0, 0.5), Pose::new(1.0, 2.0, 0.5), Options::default());
    assert!(matches!(e, Error::StartOnGoal { .. }), "{e}");
    assert!(e.to_string().contains("already on the goal"));
    // the controlled point l ahead is on the goal: only the forward pass is empty
    let on_forward =
        Options { target: Target::VirtualPoint, direction_mode: DirectionMode::Forward, ..Options::default() };
    let e = plan_error(Pose::new(-0.1, 0.0, 0.0), Pose::new(0.0, 0.0, 1.0), on_forward);
    assert!(matches!(e, Error::StartOnGoal { .. }), "{e}");
}

#[test]
fn pure_lateral_offset() {
    // beside the goal, same heading: every family is singular
    let e = plan_error(Pose::new(0.0, 2.0, 0.0), Pose::new(0.0, 0.0, 0.0), Options::default());
    assert!(matches!(e, Error::PureLateralOffset { .. }), "{e}");
    assert!(e.to_string().contains("beside the goal"));
    let e = plan_error(Pose::new(-1.5, 0.0, PI / 2.0), Pose::new(0.0, 0.0, PI / 2.0), Options::default());
    assert!(matches!(e, Error::PureLateralOffset { .. }), "{e}");
}

#[test]
fn no_admissible_candidate() {
    let straight_only = Options { length_factor: 1.0, ..Options::default() };
    let e = plan_error(Pose::new(3.0, 2.0, PI), Pose::new(0.0, 0.0, 0.0), straight_only);
    match e {
        Error::NoAdmissibleCandidate { singular, wrong_direction, too_long, .. } => {
            assert_eq!(singular + wrong_direction + too_long, 80);
            assert!(too_long > 0);
        }
        e => panic!("{e}"),
    }
}

#[test]
fn tau_too_short_names_the_shortest_feasible_tau() {
    let start = Pose::new(3.0, 2.0, PI);
    let goal = Pose::new(0.0, 0.0, 0.0);
    let limited = Options { v_max: Some(0.1), omega_max: Some(3.0), ..Options::default() };
    let Error::TauTooShort { minimum_tau, v_peak, .. } = plan_error(start, goal, limited) else { panic!() };
    assert!(v_peak > 0.1 && minimum_tau > 30.0, "{v_peak} {minimum_tau}");
    let config = Config { tau: minimum_tau * 1.01, planner: limited, ..Config::default() };
    Regulator::new(&config, start, goal, 0.0).expect("a slightly longer tau is feasible");
    let config = Config { tau: minimum_tau * 0.99, planner: limited, ..Config::default() };
    assert!(matches!(Regulator::new(&config, start, goal, 0.0), Err(Error::TauTooShort { .. })));
}
