//! Waypoints and a changing goal (docs/future_work.md): every leg of a route ends on its
//! waypoint's pose at its time, the closed loop reaches each waypoint and the goal (also
//! replanning, per leg), bad waypoints and arrivals are refused naming them, and a goal
//! changed mid-run is reached at its arrival.

use posereg::numerics::geometry::wrap;
use posereg::planning::course::{Obstacle, Waypoint};
use posereg::planning::reference::Shape;
use posereg::planning::route::plan_route;
use posereg::runtime::sim::{GoalChange, Outcome};
use posereg::{simulate, start, Config, ControllerKind, Gains, PlannerKind, Pose, Replanning, Scenario, Vec2};
use proptest::prelude::*;

/// Both planners: the paper's leaves each leg's final heading to the zero dynamics
/// (METHOD.md 3), within 0.6 deg here.
const KINDS: [PlannerKind; 2] = [PlannerKind::HeadingExact, PlannerKind::Paper];

fn waypoint(x: f64, y: f64, theta_deg: f64, t: f64) -> Waypoint {
    Waypoint { pose: Pose::new(x, y, theta_deg.to_radians()), t }
}

/// Two waypoints from the paper's start (3, 2, 180 deg) to (0, 0, 0) in 30 s: down
/// past the goal, across and back, the last leg in the other direction.
fn two() -> Vec<Waypoint> {
    vec![waypoint(0.7, -0.5, -90.0, 10.0), waypoint(2.5, 0.5, 0.0, 20.0)]
}

/// The paper's scenario (start (3, 2, 180 deg), d = (0.1, -0.1)) for `gains` to the
/// goal (0, 0, 0) at tau = 30 s, through `waypoints`, run 2 s past tau.
fn scenario(gains: Gains, waypoints: Vec<Waypoint>) -> Scenario {
    let mut s = Scenario::default();
    s.config.set_gains(gains);
    s.config.course.waypoints = waypoints;
    s
}

/// The axle's distance (m) and the heading error (rad) from `pose` at the sample nearest `t`.
fn off(outcome: &Outcome, t: f64, pose: &Pose) -> (f64, f64) {
    let r = outcome.trajectory.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs())).unwrap();
    ((r.pose.position() - pose.position()).norm(), wrap(r.pose.theta - pose.theta).abs())
}

/// Every waypoint of `two` within 1 cm and 1 deg at its time (the axle centre).
fn assert_at_waypoints(outcome: &Outcome, label: &str) {
    for w in two() {
        let (distance, heading) = off(outcome, w.t, &w.pose);
        assert!(distance < 0.01 && heading < 1f64.to_radians(), "{label} at {} s: {distance} m, {heading} rad", w.t);
    }
}

/// The goal within 5 mm and 0.5 deg at tau (the regulated point, the axle centre).
fn assert_at_goal(outcome: &Outcome, label: &str) {
    let at = outcome.summary.at_tau;
    assert!(at.position < 5e-3 && at.heading.abs() < 0.5f64.to_radians(), "{label}: {at:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Every leg of a planned route (heading-exact planner) ends with the axle centre on
    /// its waypoint and the heading of travel on its heading at its time, and the next
    /// leg starts there and then.
    #[test]
    fn every_leg_ends_on_its_waypoint_at_its_time(
        start in (-3.0..3.0f64, -3.0..3.0f64, -3.1..3.1f64),
        poses in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64, -3.1..3.1f64), 1..4),
        gaps in prop::collection::vec(4.0..15.0f64, 4),
        t0 in 0.0..5.0f64,
    ) {
        let mut t = t0;
        let waypoints: Vec<Waypoint> = poses.iter().zip(&gaps).map(|(&(x, y, theta), gap)| {
            t += gap;
            Waypoint { pose: Pose::new(x, y, theta), t }
        }).collect();
        let config = Config { tau: t + gaps[3] - t0, ..Config::default() };
        let request = config.request(Pose::new(start.0, start.1, start.2), t0);
        // starts on a waypoint, or legs no candidate fits, are errors of their own
        let plans = plan_route(&request, &waypoints);
        prop_assume!(plans.is_ok());
        let plans = plans.unwrap();
        prop_assert_eq!(plans.len(), waypoints.len() + 1);
        let ends = waypoints.iter().copied().chain([Waypoint { pose: config.goal, t: t0 + config.tau }]);
        let mut begin = t0;
        for (plan, end) in plans.iter().zip(ends) {
            let r = &plan.reference;
            prop_assert_eq!(r.t0, begin);
            let arrival = r.t0 + r.tau;
            prop_assert!((arrival - end.t).abs() < 1e-9);
            let (z_d, _) = r.at(arrival);
            let (heading, _) = r.heading(arrival);
            let Shape::Axle { l } = r.shape else { panic!("the heading-exact reference") };
            // z_d = p + l T, and T is the heading of travel, + pi backward
            let axle = z_d - posereg::numerics::geometry::u(heading) * (r.direction.sign() * l);
            prop_assert!((axle - end.pose.position()).norm() < 1e-9, "{:?} vs {:?}", axle, end.pose);
            prop_assert!(wrap(heading - end.pose.theta).abs() < 1e-9);
            begin = end.t;
        }
    }
}

#[test]
fn the_closed_loop_reaches_every_waypoint_at_its_time_and_the_goal() {
    for (gains, kind) in [Gains::PAPER_PIC, Gains::PAPER_STC].into_iter().flat_map(|g| KINDS.map(|k| (g, k))) {
        let mut s = scenario(gains, two());
        s.config.planner.kind = kind;
        let outcome = simulate(&s).unwrap();
        let label = format!("{:?}, {kind:?}", gains.kind());
        let directions: Vec<_> = outcome.plan.iter().chain(&outcome.later_legs).map(|p| p.chosen.spec.pass).collect();
        assert_eq!(directions.len(), 3, "{label}");
        assert_ne!(directions[1], directions[2], "{label}: a leg in the other direction");
        assert_at_waypoints(&outcome, &label);
        assert_at_goal(&outcome, &label);
        // the commands stay continuous through the stops: at rest on both sides, they
        // change there within twice their largest change from sample to sample in the
        // second before (STC chatters at rest, and where the direction flips its
        // sqrt|e| term of the error left is seen from the other side: omega = n.nu / (s l)).
        // Not for the paper's planner: the heading error its legs leave (0.6 deg here)
        // moves z by 2 l times it where the direction flips, and the commands correct that.
        if kind == PlannerKind::Paper {
            continue;
        }
        let change = |k: usize| {
            let (before, after) = (outcome.trajectory[k - 1].command, outcome.trajectory[k].command);
            (after.v - before.v).abs().max((after.omega - before.omega).abs())
        };
        for w in two() {
            let k = outcome.trajectory.iter().position(|r| (r.t - w.t).abs() < 1e-9).unwrap();
            let usual = (k - 100..k).map(change).fold(0.0, f64::max);
            assert!(change(k) < 2.0 * usual + 1e-3, "{label} at {} s: {} (usual {usual})", w.t, change(k));
        }
    }
}

#[test]
fn replans_stay_within_their_leg() {
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        let mut s = scenario(gains, two());
        s.config.replan = Replanning { period: 1.0, error: 0.0 };
        let outcome = simulate(&s).unwrap();
        let label = format!("{:?}", gains.kind());
        assert!(outcome.replans.len() > 10 && outcome.replans.iter().all(|r| r.path.is_some()), "{label}");
        assert_at_waypoints(&outcome, &label);
        assert_at_goal(&outcome, &label);
    }
}

/// The error of planning the paper's scenario through `waypoints`, as printed.
fn refused(waypoints: Vec<Waypoint>) -> String {
    let s = scenario(Gains::PAPER_PIC, waypoints);
    start(&s.config, s.start, s.start_time).unwrap_err().to_string()
}

#[test]
fn bad_waypoints_are_refused_naming_them() {
    let e = refused(vec![waypoint(2.0, -0.5, -60.0, 14.0), waypoint(0.8, 1.0, 90.0, 12.0)]);
    assert_eq!(e, "waypoint 2 (t = 12 s): times must increase (waypoint 1 is at 14 s)");
    let e = refused(vec![waypoint(2.0, -0.5, -60.0, 0.0)]);
    assert_eq!(e, "waypoint 1 (t = 0 s): its time must be after the start time 0 s");
    let e = refused(vec![waypoint(2.0, -0.5, -60.0, 10.0), waypoint(0.8, 1.0, 90.0, 30.0)]);
    assert_eq!(e, "waypoint 2 (t = 30 s): its time must be before the arrival t0 + tau = 30 s; raise tau");
    // the waypoints parameter's rules come first (parameters::course), naming the entry
    let e = refused(vec![waypoint(f64::NAN, -0.5, -60.0, 10.0)]);
    assert_eq!(e, "waypoints entry 1 ('NaN,-0.5,-60,10'): x = NaN: it must be a number in [-1e6, 1e6] m");
    // the second waypoint on the first: its leg has nothing to plan
    let e = refused(vec![waypoint(2.0, -0.5, -60.0, 10.0), waypoint(2.0, -0.5, -60.0, 20.0)]);
    assert!(e.starts_with("leg 2, from waypoint 1 to waypoint 2: the start is already on the goal"), "{e}");
    // a last leg too short for the limits
    let mut s = scenario(Gains::PAPER_PIC, vec![waypoint(2.0, -0.5, -60.0, 29.5)]);
    s.config.planner.limits.v_max = 0.5;
    let e = start(&s.config, s.start, 0.0).unwrap_err().to_string();
    assert!(e.starts_with("leg 2, from waypoint 1 to the goal: tau = 0.5"), "{e}");
    let mut s = scenario(Gains::PAPER_PIC, two());
    s.config.controller = ControllerKind::Stabiliser;
    let e = start(&s.config, s.start, 0.0).unwrap_err().to_string();
    assert!(e.starts_with("waypoints need a controller that follows a plan"), "{e}");
}

/// The paper's scenario for `gains` with the goal changed at 10 s to (0.5, -0.5, 90 deg),
/// arriving at `tau` after the start.
fn changed(gains: Gains, tau: f64, waypoints: Vec<Waypoint>) -> Scenario {
    let mut s = scenario(gains, waypoints);
    s.goal_changes = vec![GoalChange { t: 10.0, goal: Pose::new(0.5, -0.5, 90f64.to_radians()), tau }];
    s.stop_time = tau.max(10.0) + 2.0;
    s
}

#[test]
fn a_goal_changed_mid_run_is_reached_at_its_arrival() {
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        for tau in [30.0, 40.0] {
            let outcome = simulate(&changed(gains, tau, Vec::new())).unwrap();
            let label = format!("{:?}, tau {tau} s", gains.kind());
            assert_eq!(outcome.replans.len(), 1, "{label}");
            assert!(outcome.replans[0].path.is_some() && outcome.replans[0].t == 10.0, "{label}");
            assert_at_goal(&outcome, &label);
            // the new path continues the motion: no step in v (omega steps by the change
            // of curvature times v, as in a replan)
            let k = outcome.trajectory.iter().position(|r| r.t == 10.0).unwrap();
            let (before, after) = (outcome.trajectory[k - 1].command, outcome.trajectory[k].command);
            assert!((after.v - before.v).abs() < 0.005, "{label}: {before:?} -> {after:?}");
        }
    }
}

#[test]
fn a_goal_changed_before_the_last_leg_keeps_the_waypoints() {
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        let outcome = simulate(&changed(gains, 35.0, two())).unwrap();
        let label = format!("{:?}", gains.kind());
        assert_at_waypoints(&outcome, &label);
        assert_at_goal(&outcome, &label);
    }
}

#[test]
fn a_goal_change_too_late_is_refused_naming_it() {
    let e = simulate(&changed(Gains::PAPER_PIC, 12.0, Vec::new())).unwrap_err().to_string();
    assert!(e.starts_with("the goal change at t = 10 s: the arrival t0 + tau = 12 s leaves 2.000 s after 10 s"), "{e}");
    let e = simulate(&changed(Gains::PAPER_PIC, 5.0, Vec::new())).unwrap_err().to_string();
    assert!(e.contains("leaves -5.000 s"), "{e}");
    // before the last leg: the new goal's arrival before the last waypoint's time
    let e = simulate(&changed(Gains::PAPER_PIC, 22.0, two())).unwrap_err().to_string();
    assert!(e.starts_with("the goal change at t = 10 s: the arrival t0 + tau = 22 s leaves 2.000 s after 20 s"), "{e}");
}

#[test]
fn a_goal_changed_after_the_arrival_is_reached() {
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        let mut s = changed(gains, 50.0, Vec::new());
        s.goal_changes[0].t = 32.0;
        let outcome = simulate(&s).unwrap();
        assert_at_goal(&outcome, &format!("{:?}", gains.kind()));
    }
}

#[test]
fn a_refused_goal_change_leaves_the_regulator_as_it_was() {
    let s = scenario(Gains::PAPER_STC, two());
    let (mut regulator, plans) = start(&s.config, s.start, 0.0).unwrap();
    assert_eq!(plans.len(), 3);
    let before = regulator.clone();
    let late = Config { tau: 21.0, ..s.config.clone() };
    let e = regulator.retarget(&late, 5.0, &s.start).unwrap_err().to_string();
    assert!(e.starts_with("the goal change at t = 5 s: the arrival t0 + tau = 21 s leaves 1.000 s after 20 s"), "{e}");
    assert_eq!(regulator, before);
    // a goal over an obstacle is refused, naming it
    let mut over = Config { goal: Pose::new(0.5, -0.5, 0.0), ..s.config.clone() };
    over.course.obstacles = vec![Obstacle { centre: Vec2::new(0.6, -0.5), radius: 0.3 }];
    over.course.robot_radius = 0.26;
    let e = regulator.retarget(&over, 5.0, &s.start).unwrap_err().to_string();
    assert!(e.starts_with("the goal change at t = 5 s: obstacle 1 (0.6, -0.5, 0.3) is over the goal"), "{e}");
    assert_eq!(regulator, before);
    // the stabiliser steers to the new goal without a plan
    let mut s = Scenario::default();
    s.config.controller = ControllerKind::Stabiliser;
    let (mut regulator, _) = start(&s.config, s.start, 0.0).unwrap();
    let moved = Config { goal: Pose::new(1.0, 0.0, 0.0), ..s.config.clone() };
    assert_eq!(regulator.retarget(&moved, 5.0, &s.start), Ok(None));
    let tracking = regulator.track(5.0, &s.start);
    assert_eq!(tracking.z_d, moved.goal.position());
}

/// With the shaped law and tau = 0 the waypoints keep their times and the last leg
/// arrives as early as the limits allow after the last one: the closed loop (PIC) passes
/// each waypoint and ends on the goal at the planned arrival.
#[test]
fn tau_zero_ends_the_last_leg_as_early_as_the_limits_allow() {
    let mut s = scenario(Gains::PAPER_PIC, two());
    s.config.tau = 0.0;
    s.config.planner.time_law = posereg::TimeLaw::Shaped;
    s.config.planner.limits =
        posereg::Limits { v_max: 0.6, omega_max: 1.0, a_max: 0.5, alpha_max: 2.0, ..Default::default() };
    let (_, plans) = start(&s.config, s.start, 0.0).unwrap();
    let last = &plans.last().unwrap().reference;
    let arrival = last.t0 + last.tau;
    assert_eq!(last.t0, 20.0);
    assert!(arrival > 20.0 && arrival < 30.0, "arrival {arrival} s");
    s.stop_time = arrival + 2.0;
    let outcome = simulate(&s).unwrap();
    assert_at_waypoints(&outcome, "PIC, tau = 0");
    assert_at_goal(&outcome, "PIC, tau = 0");
}
