//! The time law shaped by the limits (time_law 2) and tau = 0: the shaped motion keeps
//! within PLAN_SHARE of each limit set and arrives at rest exactly at tau; its T_opt
//! falls as the limits rise; tau = 0 arrives as early as the limits allow; the closed
//! loops of PIC and STC under the paper's disturbance reach the goal at the planned
//! arrival; replans continue a shaped plan; the combinations that cannot run are named.

use posereg::parameters::error::Conflict;
use posereg::planning::error::Error as PlanError;
use posereg::planning::options::PLAN_SHARE;
use posereg::planning::planner::{ARRIVAL_STEP, NOMINAL_STEPS};
use posereg::planning::profile::Profile;
use posereg::planning::reference::Law;
use posereg::robot::limits::{Bound, Limits};
use posereg::robot::virtual_point::VirtualPoint;
use posereg::{plan, simulate, Candidate, Config, ControllerKind, Error, PlannerKind, Pose, Scenario, TimeLaw};
use posereg::{Plan, Replanning, Unicycle, PAPER_START};
use proptest::prelude::*;

/// The closed loops' limits: with the paper's d1 = 0.1 m/s the commands need 0.1 m/s
/// above the plan, which 20 % of v_max = 0.6 leaves (v_max = 0.3 does not: tests below).
const LIMITS: Limits = Limits { v_max: 0.6, omega_max: 1.0, a_max: 0.5, alpha_max: 2.0, wheel_speed_max: 0.0 };

fn shaped(goal: Pose, tau: f64, limits: Limits) -> Config {
    let mut config = Config { goal, tau, ..Config::default() };
    config.planner.time_law = TimeLaw::Shaped;
    config.planner.limits = limits;
    config
}

/// The shaped plan's peaks over PLAN_SHARE of each limit set (at most 1 when within).
fn usage(p: &Plan, config: &Config, start: &Pose) -> [f64; 5] {
    let vp = VirtualPoint { l: config.l, direction: p.chosen.spec.pass };
    let peaks = p.reference.peaks(&vp, start.theta, NOMINAL_STEPS, &config.wheels);
    let l = config.planner.limits;
    let over = |peak: f64, max: f64| if max > 0.0 { peak / (PLAN_SHARE * max) } else { 0.0 };
    [
        over(peaks.v, l.v_max),
        over(peaks.omega, l.omega_max),
        over(peaks.a, l.a_max),
        over(peaks.alpha, l.alpha_max),
        over(peaks.wheel, l.wheel_speed_max),
    ]
}

fn duration(p: &Plan) -> f64 {
    match &p.reference.law {
        Law::Shaped(profile) => profile.duration,
        law => panic!("not shaped: {law:?}"),
    }
}

/// A limit or none (0).
fn limit(max: f64) -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.2 * max..max]
}

fn limits() -> impl Strategy<Value = Limits> {
    (0.1..1.0, limit(2.0), limit(2.0), limit(5.0), limit(20.0)).prop_map(
        |(v_max, omega_max, a_max, alpha_max, wheel_speed_max)| Limits {
            v_max,
            omega_max,
            a_max,
            alpha_max,
            wheel_speed_max,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Within the share of every limit set, at rest on the goal exactly at tau, for
    /// tau = 0 (T_opt rounded up) and any longer tau.
    #[test]
    fn the_shaped_motion_keeps_the_limits_and_arrives_at_tau(
        x in -5.0..5.0f64, y in -5.0..5.0f64, theta0 in -3.1..3.1f64, theta_f in -3.1..3.1f64,
        limits in limits(), stretch in prop_oneof![Just(0.0), 1.0..3.0f64], tracker in any::<bool>(),
    ) {
        prop_assume!(x.hypot(y) > 0.5);
        let start = Pose::new(x, y, theta0);
        let mut config = shaped(Pose::new(0.0, 0.0, theta_f), 0.0, limits);
        if tracker {
            config.controller = ControllerKind::Tracker;
        }
        let Ok(earliest) = plan(start, &config, 0.0) else { return Ok(()) };
        let t_opt = duration(&earliest);
        config.tau = stretch * earliest.reference.tau;
        let p = plan(start, &config, 2.0).unwrap();
        let tau = p.reference.tau;
        prop_assert!(tau >= t_opt && (stretch > 0.0 || tau - t_opt < ARRIVAL_STEP + 1e-12), "{tau} vs {t_opt}");
        for (k, used) in usage(&p, &config, &start).into_iter().enumerate() {
            prop_assert!(used <= 1.0, "limit {k}: {used} of the share");
        }
        // z_d and z_d' continuous: across the profile's nodes too
        for k in 1..200 {
            let t = 2.0 + tau * k as f64 / 200.0;
            let (before, after) = (p.reference.at(t - 1e-9), p.reference.at(t + 1e-9));
            prop_assert!((after.0 - before.0).norm() < 1e-8 && (after.1 - before.1).norm() < 1e-6, "t {t}");
        }
        // at rest on the path's end at t0 + tau (to rounding: t0 + tau - t0 is tau to an ulp)
        let end = p.reference.goal + p.reference.shaped(1.0).0;
        let (z, dz) = p.reference.at(2.0 + tau);
        let (sigma, rate) = p.reference.law.eval(1.0);
        prop_assert!((z - end).norm() < 1e-9 && dz.norm() < 1e-6, "{z:?} {dz:?} vs {end:?}");
        prop_assert!((sigma - 1.0).abs() < 1e-12 && rate == 0.0);
        prop_assert!(p.reference.at(2.0 + tau * (1.0 + 1e-12)) == (end, posereg::Vec2::ZERO));
    }

    /// T_opt falls (or stays) as a limit rises or is lifted (0), on the same path.
    #[test]
    fn t_opt_is_monotone_in_the_limits(limits in limits(), which in 0..5usize, factor in 1.0..3.0f64) {
        let config = shaped(Pose::new(0.0, 0.0, 2.6), 30.0, Limits { v_max: 0.5, ..Limits::default() });
        let curve = plan(PAPER_START, &config, 0.0).unwrap().chosen.curve;
        let t = |l: &Limits| Profile::new(&curve, l, &config.wheels, PLAN_SHARE).duration;
        let with = |change: &dyn Fn(f64) -> f64| {
            let mut l = limits;
            let field = [&mut l.v_max, &mut l.omega_max, &mut l.a_max, &mut l.alpha_max, &mut l.wheel_speed_max];
            let limit = field.into_iter().nth(which).unwrap();
            *limit = change(*limit);
            l
        };
        let (raised, lifted) = (with(&|m| m * factor), with(&|_| 0.0));
        prop_assert!(t(&raised) <= t(&limits) * (1.0 + 1e-9), "{} > {}", t(&raised), t(&limits));
        prop_assert!(t(&lifted) <= t(&limits) * (1.0 + 1e-9), "{} > {}", t(&lifted), t(&limits));
    }
}

#[test]
fn tau_zero_arrives_as_early_as_the_limits_allow() {
    let start = PAPER_START;
    let mut config = shaped(Pose::new(0.0, 0.0, 150f64.to_radians()), 0.0, LIMITS);
    let earliest = plan(start, &config, 0.0).unwrap();
    let (tau, t_opt) = (earliest.reference.tau, duration(&earliest));
    assert!(tau >= t_opt && tau < t_opt + ARRIVAL_STEP + 1e-12 && (tau / ARRIVAL_STEP).fract().abs() < 1e-6);
    // the planned tau given as tau plans the same; a shorter one does not fit that path
    config.tau = tau;
    let again = plan(start, &config, 0.0).unwrap();
    assert_eq!((again.selected, &again.reference), (earliest.selected, &earliest.reference));
    config.tau = t_opt * 0.999;
    match plan(start, &config, 0.0) {
        Ok(other) => assert_ne!(other.selected, earliest.selected),
        Err(e) => assert!(matches!(e, Error::Plan(PlanError::TauTooShort { .. })), "{e}"),
    }
    // every candidate's verdict says the T_opt it fits from
    let fastest = earliest
        .candidates
        .iter()
        .filter_map(Candidate::assessed)
        .filter(|a| a.verdict == posereg::planning::candidate::Verdict::Admissible)
        .map(|a| Profile::new(&a.curve, &LIMITS, &config.wheels, PLAN_SHARE).duration)
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "tau = 0: planned tau {tau} s (T_opt {t_opt:.4} s); the fastest admissible candidate's T_opt {fastest:.4} s"
    );
    assert!(fastest <= t_opt);
}

#[test]
fn a_tau_too_short_names_t_opt_and_its_limit() {
    let config = shaped(Pose::new(0.0, 0.0, 0.0), 5.0, Limits { v_max: 0.2, ..Limits::default() });
    match plan(PAPER_START, &config, 0.0) {
        Err(Error::Plan(PlanError::TauTooShort { tau, minimum_tau, bound })) => {
            assert_eq!((tau, bound), (5.0, Bound::V));
            // the straight distance at 80 % of v_max is a lower bound
            assert!(minimum_tau > 13f64.sqrt() / (PLAN_SHARE * 0.2), "{minimum_tau}");
        }
        other => panic!("{other:?}"),
    }
}

/// A closed loop's errors (m, deg) at the planned arrival and at its end.
struct Run {
    at_tau: (f64, f64),
    end: (f64, f64),
    tau: f64,
    /// Every command within the limits, and each change within the rate limits.
    within: bool,
    /// Replans made, of those attempted.
    replans: (usize, usize),
}

/// STC's gain k2 beyond the rate of the paper's disturbance in the tracker's frame:
/// d/dt (M d) has the size omega |d1|, which the super-twisting rejects below k2
/// (METHOD.md 4), and the shaped law turns at up to 0.8 omega_max = 0.8 rad/s, so 0.08
/// m/s^2; the paper's k2 = 0.03 ends 3.5 mm and 0.75 deg off at 150 deg (0.3 rad/s
/// would be its turn rate).
const FAST_K2: f64 = 0.1;

fn run(controller: ControllerKind, theta_goal: f64, tau: f64, limits: Limits, replan: Replanning) -> Run {
    let mut scenario = Scenario { stop_time: 40.0, plant: Unicycle::PAPER, ..Scenario::default() };
    scenario.config = shaped(Pose::new(0.0, 0.0, theta_goal), tau, limits);
    scenario.config.controller = controller;
    scenario.config.gains.k2 = FAST_K2;
    scenario.config.replan = replan;
    let outcome = simulate(&scenario).unwrap();
    let s = &outcome.summary;
    let h = scenario.step_size;
    let tolerance = 1e-9;
    let within = outcome.trajectory.windows(2).all(|w| {
        let (a, b) = (w[0].command, w[1].command);
        b.v.abs() <= limits.v_max + tolerance
            && b.omega.abs() <= limits.omega_max + tolerance
            && (b.v - a.v).abs() <= limits.a_max * h + tolerance
            && (b.omega - a.omega).abs() <= limits.alpha_max * h + tolerance
    });
    Run {
        at_tau: (s.at_tau.position, s.at_tau.heading.to_degrees()),
        end: (s.end.position, s.end.heading.to_degrees()),
        tau: outcome.plan.unwrap().reference.tau,
        within,
        replans: (outcome.replans.iter().filter(|r| r.path.is_some()).count(), outcome.replans.len()),
    }
}

const GOALS: [f64; 3] = [0.0, 1.5, 150.0 * std::f64::consts::PI / 180.0];

#[test]
fn pic_and_stc_reach_the_goal_at_the_planned_arrival() {
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        for theta_goal in GOALS {
            for tau in [0.0, 20.0] {
                let r = run(controller, theta_goal, tau, LIMITS, Replanning::default());
                eprintln!(
                    "{controller:?} goal {:.0} deg tau {tau}: planned {} s; at it {:.2} mm {:.3} deg, at 40 s {:.2} mm \
                     {:.3} deg",
                    theta_goal.to_degrees(),
                    r.tau,
                    r.at_tau.0 * 1e3,
                    r.at_tau.1,
                    r.end.0 * 1e3,
                    r.end.1
                );
                assert!(r.at_tau.0 < 5e-3 && r.at_tau.1.abs() < 0.5, "{controller:?} {theta_goal} tau {tau}");
                assert!(r.within, "{controller:?} {theta_goal} tau {tau}: a command beyond the limits");
            }
        }
    }
}

/// A replan continues the shaped plan's motion with `Law::Continued` (quintic-based),
/// whose peaks are checked: with tau = 20 s (T_opt 10 to 14 s) it fits, with tau = 0
/// the rest of a time-optimal motion leaves no room for it, the attempts are refused
/// (over the limits) and the plan is kept.
#[test]
fn a_replan_continues_a_shaped_plan() {
    let replan = Replanning { period: 3.0, error: 0.0 };
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        for theta_goal in GOALS {
            for tau in [0.0, 20.0] {
                let r = run(controller, theta_goal, tau, LIMITS, replan);
                eprintln!(
                    "{controller:?} goal {:.0} deg tau {tau}, replanned every 3 s ({} of {} made): at the arrival \
                     {:.2} mm {:.3} deg",
                    theta_goal.to_degrees(),
                    r.replans.0,
                    r.replans.1,
                    r.at_tau.0 * 1e3,
                    r.at_tau.1
                );
                assert!(r.at_tau.0 < 5e-3 && r.at_tau.1.abs() < 0.5 && r.within, "{controller:?} {theta_goal}");
                assert!(r.replans.1 > 0 && (tau == 0.0 || r.replans.0 == r.replans.1), "{:?}", r.replans);
            }
        }
    }
}

#[test]
fn too_little_headroom_for_the_disturbance_shows() {
    // v_max = 0.3: the plan takes 0.24 m/s, the backward path to goal 0 against d1 =
    // 0.1 m/s needs 0.34, so v saturates and the robot falls behind (measured: 0.67 m)
    let r = run(ControllerKind::Pic, 0.0, 0.0, Limits { v_max: 0.3, ..LIMITS }, Replanning::default());
    eprintln!("v_max 0.3: at the arrival {:.1} mm", r.at_tau.0 * 1e3);
    assert!(r.at_tau.0 > 0.1 && r.within);
}

#[test]
fn the_combinations_that_cannot_run_are_named() {
    let refused = |config: Config| match simulate(&Scenario { config, ..Scenario::default() }) {
        Err(Error::TimeLaw(conflict)) => conflict,
        other => panic!("{:?}", other.map(|o| o.summary)),
    };
    let quintic = Config { tau: 0.0, ..Config::default() };
    assert_eq!(refused(quintic), Conflict::EarliestUnshaped);
    let turn_only = shaped(Pose::default(), 0.0, Limits { omega_max: 1.0, alpha_max: 2.0, ..Limits::default() });
    assert_eq!(refused(turn_only.clone()), Conflict::ShapedUnbounded);
    assert_eq!(refused(Config { tau: 30.0, ..turn_only }), Conflict::ShapedUnbounded);
    let mut paper = shaped(Pose::default(), 30.0, LIMITS);
    paper.planner.kind = PlannerKind::Paper;
    assert_eq!(refused(paper.clone()), Conflict::ShapedControlledPoint);
    for (conflict, names) in [
        (Conflict::EarliestUnshaped, &["tau = 0", "time_law = 2"][..]),
        (Conflict::ShapedUnbounded, &["time_law = 2", "v_max", "a_max", "wheel_speed_max"]),
        (Conflict::ShapedControlledPoint, &["time_law = 2", "planner = 0", "planner = 1"]),
    ] {
        let text = Error::TimeLaw(conflict).to_string();
        assert!(names.iter().all(|n| text.contains(n)), "{text}");
    }
    // the paper's planner with the tracker shapes its reference robot's axle path
    paper.controller = ControllerKind::Tracker;
    assert!(simulate(&Scenario { config: paper, ..Scenario::default() }).is_ok());
}
