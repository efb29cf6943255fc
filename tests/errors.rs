//! Every bad parameter and every planning failure (METHOD.md section 10) comes back as
//! its own error, with a message that names the cause.

use posereg::parameters::table::{Param, REGULATOR};
use posereg::planning::error::Error as PlanError;
use posereg::robot::limits::Limits;
use posereg::robot::plant::Disturbance;
use posereg::{plan, simulate, Config, DirectionMode, Gains, Options, PlannerKind, Pose, Scenario, Target};
use posereg::{Error, Parameter};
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
    assert_invalid(with(&|s| s.config.tau = 1e-4), Parameter::Tau, 1e-4);
    assert_invalid(with(&|s| s.config.tau = -1.0), Parameter::Tau, -1.0);
    assert_invalid(with(&|s| s.config.tau = f64::INFINITY), Parameter::Tau, f64::INFINITY);
    assert_invalid(with(&|s| s.config.set_gains(Gains::Pic { kp: -1.0, ki: 1.5 })), Parameter::Kp, -1.0);
    assert_invalid(with(&|s| s.config.set_gains(Gains::Pic { kp: 1.5, ki: f64::NAN })), Parameter::Ki, f64::NAN);
    assert_invalid(with(&|s| s.config.set_gains(Gains::Stc { k1: -0.6, k2: 0.03 })), Parameter::K1, -0.6);
    assert_invalid(with(&|s| s.config.set_gains(Gains::Stc { k1: 0.6, k2: -0.03 })), Parameter::K2, -0.03);
    // the unused tracker's gains are checked too
    assert_invalid(with(&|s| s.config.gains.k1 = -1.0), Parameter::K1, -1.0);
    assert_invalid(with(&|s| s.config.planner.phi_step = 0.0), Parameter::PhiStep, 0.0);
    assert_invalid(with(&|s| s.config.planner.phi_step = 1.6), Parameter::PhiStep, 1.6);
    assert_invalid(with(&|s| s.config.planner.lookahead = 0.0), Parameter::Lookahead, 0.0);
    assert_invalid(with(&|s| s.config.planner.lookahead = 1.0), Parameter::Lookahead, 1.0);
    assert_invalid(with(&|s| s.config.planner.length_factor = 0.99), Parameter::LengthFactor, 0.99);
    assert_invalid(with(&|s| s.config.planner.limits.v_max = -1.0), Parameter::VMax, -1.0);
    assert_invalid(with(&|s| s.config.planner.limits.omega_max = f64::NAN), Parameter::OmegaMax, f64::NAN);
    assert_invalid(with(&|s| s.config.goal.x = f64::NAN), Parameter::XGoal, f64::NAN);
    assert_invalid(with(&|s| s.config.goal.y = f64::NEG_INFINITY), Parameter::YGoal, f64::NEG_INFINITY);
    assert_invalid(with(&|s| s.config.goal.theta = f64::NAN), Parameter::ThetaGoal, f64::NAN);
    assert_invalid(with(&|s| s.start.x = f64::NAN), Parameter::X, f64::NAN);
    assert_invalid(with(&|s| s.start.y = f64::INFINITY), Parameter::Y, f64::INFINITY);
    assert_invalid(with(&|s| s.start.theta = f64::NAN), Parameter::Theta, f64::NAN);
    assert_invalid(with(&|s| s.plant.d1 = Disturbance::constant(f64::NAN)), Parameter::D1, f64::NAN);
    assert_invalid(with(&|s| s.plant.d2.amplitude = -0.1), Parameter::D2Amp, -0.1);
    assert_invalid(with(&|s| s.plant.d1.frequency = -1.0), Parameter::D1Freq, -1.0);
    assert_invalid(with(&|s| s.plant.v_max = -0.5), Parameter::SaturationV, -0.5);
    let push = |start, duration| posereg::Push { start, duration, velocity: posereg::Vec2::new(0.0, 0.3) };
    assert_invalid(with(&|s| s.pushes.push(push(f64::NAN, 1.0))), Parameter::PushStart, f64::NAN);
    assert_invalid(with(&|s| s.pushes.push(push(10.0, -1.0))), Parameter::PushDuration, -1.0);
    assert_invalid(with(&|s| s.step_size = 0.0), Parameter::StepSize, 0.0);
    assert_invalid(with(&|s| s.stop_time = f64::INFINITY), Parameter::StopTime, f64::INFINITY);
    assert_invalid(with(&|s| s.start_time = f64::NAN), Parameter::StartTime, f64::NAN);
    let e = refused(&with(&|s| s.stop_time = -1.0));
    assert_eq!(e, Error::EmptyRun { start_time: 0.0, stop_time: -1.0 });
    assert!(e.to_string().contains("stop time -1 s must be after the start time 0 s"), "{e}");
}

#[test]
fn bad_option_codes_are_named() {
    let choice = |p: Parameter| REGULATOR.iter().find(|d| d.parameter == p).unwrap();
    for (parameter, code) in
        [(Parameter::Controller, 0), (Parameter::DirectionMode, 3), (Parameter::Target, 2), (Parameter::TimeLaw, -1)]
    {
        let mut config = Config::default();
        let e = choice(parameter).set_code(&mut config, code).unwrap_err();
        assert_eq!(e, Error::InvalidOption { parameter, value: code.into() });
        assert!(
            e.to_string().starts_with(&format!("invalid option {} = {code}: allowed are ", parameter.name())),
            "{e}"
        );
        assert_eq!(config, Config::default(), "a refused code changes nothing");
    }
    let real: &Param<Config> = choice(Parameter::Controller);
    assert_eq!(real.set_real(&mut Config::default(), 1.0), Err(Error::NotReal { parameter: Parameter::Controller }));
}

/// The paper's planner with these options.
fn paper(options: Options) -> Options {
    Options { kind: PlannerKind::Paper, ..options }
}

fn plan_error(start: Pose, goal: Pose, options: Options) -> Error {
    let config = Config { goal, planner: options, ..Config::default() };
    plan(start, &config, 0.0).expect_err("planning must fail")
}

#[test]
fn start_on_the_goal() {
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        let options = Options { kind, ..Options::default() };
        let e = plan_error(Pose::new(1.0, 2.0, 0.5), Pose::new(1.0, 2.0, 0.5), options);
        assert!(matches!(e, Error::Plan(PlanError::StartOnGoal { .. })), "{e}");
        assert!(e.to_string().contains("already on the goal"));
    }
    // the controlled point l ahead is on the goal: only the forward pass is empty
    let on_forward =
        paper(Options { target: Target::VirtualPoint, direction_mode: DirectionMode::Forward, ..Options::default() });
    let e = plan_error(Pose::new(-0.1, 0.0, 0.0), Pose::new(0.0, 0.0, 1.0), on_forward);
    assert!(matches!(e, Error::Plan(PlanError::StartOnGoal { .. })), "{e}");
}

#[test]
fn pure_lateral_offsets_get_a_plan_from_a_turned_frame() {
    // beside the goal, across its heading: every family of the paper's frame is singular
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        for (start, goal) in [
            (Pose::new(0.0, 2.0, 0.0), Pose::new(0.0, 0.0, 0.0)),
            (Pose::new(-1.5, 0.0, PI / 2.0), Pose::new(0.0, 0.0, PI / 2.0)),
        ] {
            let config = Config { goal, planner: Options { kind, ..Options::default() }, ..Config::default() };
            let p = plan(start, &config, 0.0).unwrap_or_else(|e| panic!("{kind:?} {start:?}: {e}"));
            assert_ne!(p.chosen.spec.frame, 0.0, "{kind:?}: a turned frame");
        }
    }
}

#[test]
fn no_admissible_candidate() {
    let straight_only = paper(Options { length_factor: 1.0, ..Options::default() });
    let e = plan_error(Pose::new(3.0, 2.0, PI), Pose::new(0.0, 0.0, 0.0), straight_only);
    match e {
        Error::Plan(PlanError::NoAdmissibleCandidate { singular, wrong_direction, too_long, near_cusp, .. }) => {
            assert_eq!(singular + wrong_direction + too_long + near_cusp, 6 * 80, "all six frames were tried");
            assert!(too_long > 0);
        }
        e => panic!("{e}"),
    }
}

#[test]
fn tau_too_short_names_the_shortest_feasible_tau() {
    let start = Pose::new(3.0, 2.0, PI);
    let goal = Pose::new(0.0, 0.0, 0.0);
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        let limited =
            Options { kind, limits: Limits { v_max: 0.1, omega_max: 3.0, ..Limits::default() }, ..Options::default() };
        let e = plan_error(start, goal, limited);
        let Error::Plan(PlanError::TauTooShort { minimum_tau, .. }) = e else { panic!("{kind:?}: {e}") };
        assert!(minimum_tau > 30.0, "{kind:?}: {minimum_tau}");
        assert!(e.to_string().contains(&format!("tau >= {minimum_tau:.3} s")), "{e}");
        let config = Config { tau: minimum_tau * 1.01, goal, planner: limited, ..Config::default() };
        plan(start, &config, 0.0).unwrap_or_else(|e| panic!("{kind:?}: a slightly longer tau is feasible: {e}"));
        let config = Config { tau: minimum_tau * 0.99, goal, planner: limited, ..Config::default() };
        assert!(matches!(plan(start, &config, 0.0), Err(Error::Plan(PlanError::TauTooShort { .. }))), "{kind:?}");
    }
}

#[test]
fn the_limits_choose_among_the_candidates_not_only_check_the_chosen_one() {
    // a limit that the cost-optimal candidate breaks but another meets: a plan, within it
    let start = Pose::new(3.0, 2.0, PI);
    let goal = Pose::new(0.0, 0.0, 150f64.to_radians());
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        let free = Config { goal, planner: Options { kind, ..Options::default() }, ..Config::default() };
        let best = plan(start, &free, 0.0).unwrap();
        let vp = posereg::robot::virtual_point::VirtualPoint { l: free.l, direction: best.chosen.spec.pass };
        let omega_peak = best.reference.peaks(&vp, start.theta, 200, &free.wheels).omega;
        let mut limited = free.clone();
        limited.planner.limits.omega_max = omega_peak * 0.9;
        match plan(start, &limited, 0.0) {
            Ok(p) => {
                let vp = posereg::robot::virtual_point::VirtualPoint { l: free.l, direction: p.chosen.spec.pass };
                assert!(
                    p.reference.peaks(&vp, start.theta, 200, &free.wheels).omega
                        <= limited.planner.limits.omega_max * (1.0 + 1e-12)
                );
                assert_ne!(p.selected, best.selected, "{kind:?}: another candidate");
            }
            Err(e) => assert!(matches!(e, Error::Plan(PlanError::TauTooShort { .. })), "{kind:?}: {e}"),
        }
    }
}
