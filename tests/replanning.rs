//! Replanning from the measured pose (`Regulator::replan_if_due`, `planner::replan`):
//! the goal is still reached, the commands stay continuous across a replan, no replan
//! comes in the final window, and a replan after a push brings the robot home.

use posereg::numerics::geometry::{u, wrap};
use posereg::planning::error::Error as PlanError;
use posereg::planning::planner::{replan, replan_turned};
use posereg::runtime::config::{FINAL_DISTANCE, FINAL_WINDOW};
use posereg::runtime::regulator::Cause;
use posereg::runtime::sim::Outcome;
use posereg::{simulate, Config, Pose, Push, Replanning, Scenario, Vec2};
use proptest::prelude::*;

/// The paper's scenario (ideal unicycle, d = (0.1, -0.1)) to the goal heading `theta`
/// (deg), replanning as `replan` says.
fn scenario(theta: f64, replan: Replanning) -> Scenario {
    let mut s = Scenario::default();
    s.config.goal = Pose::new(0.0, 0.0, theta.to_radians());
    s.config.replan = replan;
    s
}

fn every(period: f64) -> Replanning {
    Replanning { period, error: 0.0 }
}

/// Within 1 mm and `heading` rad of the goal at the end.
fn assert_reaches_goal(outcome: &Outcome, heading: f64, label: &str) {
    let end = outcome.summary.end;
    assert!(end.position < 1e-3 && end.heading.abs() < heading, "{label}: {end:?}");
}

#[test]
fn replanning_still_reaches_the_goal() {
    for theta in [0.0, 150.0] {
        for period in [0.5, 1.0, 2.0, 5.0] {
            let outcome = simulate(&scenario(theta, every(period))).unwrap();
            assert!(!outcome.replans.is_empty() && outcome.replans.iter().all(|r| r.path.is_some()));
            assert_reaches_goal(&outcome, 1e-3, &format!("goal {theta} deg, period {period} s"));
        }
    }
}

#[test]
fn commands_stay_continuous_across_a_replan() {
    let outcome = simulate(&scenario(150.0, every(1.0))).unwrap();
    let kp = Config::default().gains.kp;
    let steps = &outcome.trajectory;
    let replanned_at = |t: f64| outcome.replans.iter().any(|r| (r.t - t).abs() < 1e-9);
    // the largest change of v between two samples without a replan, after the start transient
    let usual = steps
        .windows(2)
        .filter(|w| w[0].t > 1.0 && !replanned_at(w[1].t))
        .map(|w| (w[1].command.v - w[0].command.v).abs())
        .fold(0.0, f64::max);
    for r in &outcome.replans {
        let k = steps.iter().position(|s| (s.t - r.t).abs() < 1e-9).unwrap();
        let (before, after) = (&steps[k - 1], &steps[k]);
        let jump = (after.command.v - before.command.v).abs();
        // the error correction kp e the new path no longer needs
        let correction = kp * before.e.norm();
        assert!(jump <= correction + usual, "t = {}: v jumps {jump:.2e} (correction {correction:.2e})", r.t);
        assert!(after.e.norm() < 1e-3, "t = {}: the new path starts at the robot, |e| = {:.2e}", r.t, after.e.norm());
    }
}

#[test]
fn no_replan_in_the_final_window() {
    let s = scenario(150.0, Replanning { period: 0.01, error: 1e-6 });
    let outcome = simulate(&s).unwrap();
    let arrival = s.start_time + s.config.tau;
    let window = arrival - FINAL_WINDOW * s.config.tau;
    let near = |p: &Pose| (p.position() - s.config.goal.position()).norm() < FINAL_DISTANCE * s.config.l;
    let steps = &outcome.trajectory;
    for r in &outcome.replans {
        let k = steps.iter().position(|s| (s.t - r.t).abs() < 1e-9).unwrap();
        assert!(r.t <= window + 1e-9 && !near(&steps[k].pose), "a replan at {} s", r.t);
    }
    // replans go on at every sample after t0 until a rule stops them
    let last = outcome.replans.last().unwrap().t;
    let next = steps.iter().find(|s| s.t > last + 1e-9).unwrap();
    assert!(next.t > window || near(&next.pose), "the last replan at {last} s");
    assert_eq!(outcome.replans.len(), steps.iter().position(|s| s.t == next.t).unwrap() - 1);
    // chasing the path at every step costs a little heading (0.004 rad)
    assert_reaches_goal(&outcome, 1e-2, "a replan at every step");
}

#[test]
fn a_replan_after_a_push_brings_the_robot_to_the_goal() {
    let push = Push { start: 10.0, duration: 1.0, velocity: Vec2::new(0.0, 0.1) };
    let mut s = scenario(150.0, Replanning { period: 0.0, error: 0.02 });
    s.pushes = vec![push];
    let outcome = simulate(&s).unwrap();
    let after: Vec<_> = outcome.replans.iter().filter(|r| r.t >= push.start).collect();
    assert!(!after.is_empty() && after.iter().all(|r| r.cause == Cause::Error && r.path.is_some()));
    assert_reaches_goal(&outcome, 1e-3, "pushed");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A warm replan from the reference robot's pose on the current path at t: its path
    /// starts at the pose and ends on the goal along the goal heading, and the reference
    /// speed carries on (the robot is on the path, heading along it).
    #[test]
    fn a_replan_from_the_path_ends_on_the_goal_at_the_same_speed(theta in -170.0..170.0f64, r in 0.1..0.75f64) {
        let mut config = Config { goal: Pose::new(0.0, 0.0, theta.to_radians()), ..Config::default() };
        config.replan = every(1.0);
        let start = posereg::PAPER_START;
        let plan = posereg::plan(start, &config, 0.0).unwrap();
        let old = plan.reference;
        let t = r * config.tau;
        let (sigma, _) = old.law.eval(r);
        let at = old.curve.point(sigma) + old.goal;
        let pose = Pose::new(at.x, at.y, old.direction.heading_along(old.curve.derivative(sigma)));
        let mut request = config.request(pose, t);
        request.tau = config.tau - t;
        let new = match replan(&request, &plan.chosen, &old.continuation(t)) {
            Ok(new) => new,
            // the candidates near the path can all fail Algorithms 1 and 2 from where the
            // robot stands (theta 99.84 deg, r 0.425: of 24, 14 too long, 8 near a cusp);
            // the regulator then keeps its plan (`a_failed_replan_keeps_the_plan_...`)
            Err(PlanError::NoAdmissibleCandidate { too_long, near_cusp, .. }) if too_long + near_cusp > 0 => {
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(format!("replan failed: {e}"))),
        };
        let curve = new.reference.curve;
        prop_assert!((curve.point(0.0) + new.reference.goal - pose.position()).norm() < 1e-9);
        prop_assert!(curve.point(1.0).norm() < 1e-9);
        let end = curve.derivative(1.0) * new.chosen.spec.pass.sign();
        prop_assert!(wrap(posereg::numerics::math::atan2(end.y, end.x) - config.goal.theta).abs() < 1e-9);
        prop_assert!(end.dot(u(config.goal.theta)) > 0.0);
        let (v_old, v_new) = (old.continuation(t).speed, new.reference.continuation(t).speed);
        prop_assert!((v_new - v_old).abs() < 1e-6 * (1.0 + v_old), "speed {v_old} -> {v_new}");
    }
}

#[test]
fn a_replan_keeps_the_integral_states_and_the_paper_planner_never_replans() {
    let s = scenario(150.0, every(1.0));
    let (mut regulator, _) = posereg::start(&s.config, s.start, 0.0).unwrap();
    let pose = s.start;
    for k in 0..100 {
        let tracking = regulator.track(k as f64 * 0.01, &pose);
        regulator.advance(&tracking, 0.01);
    }
    let xi = regulator.controller().state();
    assert_ne!(xi, Vec2::ZERO);
    let attempt = regulator.replan_if_due(&s.config, 1.0, &pose).unwrap();
    assert!(attempt.cause == Cause::Period && attempt.plan.is_ok());
    assert_eq!(regulator.controller().state(), xi);
    assert_eq!(regulator.reference().unwrap().t0 + regulator.reference().unwrap().tau, s.config.tau);
    assert!(regulator.replan_if_due(&s.config, 1.5, &pose).is_none(), "not due before the period");

    let mut paper = s.clone();
    paper.config.planner.kind = posereg::PlannerKind::Paper;
    assert!(simulate(&paper).unwrap().replans.is_empty());
}

#[test]
fn a_failed_replan_keeps_the_plan_and_a_failed_warm_start_falls_back_to_its_frame() {
    let mut s = scenario(150.0, every(1.0));
    s.config.planner.limits.v_max = 0.5;
    let (mut regulator, _) = posereg::start(&s.config, s.start, 0.0).unwrap();
    let before = regulator.clone();
    // 14 m from the goal with 10 s left: no path within v_max
    let attempt = regulator.replan_if_due(&s.config, 20.0, &Pose::new(10.0, 10.0, 0.0)).unwrap();
    assert!(matches!(attempt.plan, Err(posereg::planning::error::Error::TauTooShort { .. })), "{attempt:?}");
    assert_eq!(regulator.reference(), before.reference());
    assert_eq!(regulator.path(), before.path());

    // a previous candidate singular at the goal heading: C_y in the paper's frame, goal 90 deg
    let config = Config { goal: Pose::new(0.0, 0.0, 90f64.to_radians()), ..Config::default() };
    let first = posereg::plan(s.start, &s.config, 0.0).unwrap();
    let mut previous = first.chosen;
    (previous.spec.family, previous.spec.frame) = (posereg::Family::Cy, 0.0);
    let full = posereg::plan(s.start, &config, 0.0).unwrap();
    let fallback = replan(&config.request(s.start, 0.0), &previous, &first.reference.continuation(0.0)).unwrap();
    // a candidate of the previous frame near the previous phi, never the other frames'
    let admissible_in_frame: Vec<f64> = full
        .candidates
        .iter()
        .filter_map(posereg::Candidate::assessed)
        .filter(|a| a.spec.frame == 0.0 && a.verdict == posereg::planning::candidate::Verdict::Admissible)
        .map(|a| a.cost)
        .collect();
    assert_eq!(fallback.chosen.spec.frame, 0.0);
    assert!(admissible_in_frame.contains(&fallback.chosen.cost), "{:?}", fallback.chosen.spec);
    let bound = 4 + 2 + 2 * (2 * posereg::planning::planner::REPLAN_REACH + 2);
    assert!(fallback.candidates.len() <= bound, "{} candidates", fallback.candidates.len());
}

#[test]
fn a_replan_that_keeps_failing_falls_back_to_the_next_frame_each_time() {
    // the neighbourhood of C_y in the paper's frame is singular at goal 90 deg: the plan
    // comes from the fallback frame, `turns` frames on (FRAME_STEP = 15 deg), cyclically
    let s = scenario(150.0, every(1.0));
    let config = Config { goal: Pose::new(0.0, 0.0, 90f64.to_radians()), ..Config::default() };
    let first = posereg::plan(s.start, &config, 0.0).unwrap();
    let mut previous = first.chosen;
    (previous.spec.family, previous.spec.frame) = (posereg::Family::Cy, 0.0);
    let (request, from) = (config.request(s.start, 0.0), first.reference.continuation(0.0));
    let none = posereg::planning::obstacles::Surroundings::NONE;
    let plans: Vec<_> = (0..7).map(|turns| replan_turned(&request, &previous, &from, &none, turns)).collect();
    let mut frames = Vec::new();
    for (turns, plan) in plans.iter().enumerate().take(6) {
        if let Ok(plan) = plan {
            let turned = turns as f64 * 15f64.to_radians();
            assert!((plan.chosen.spec.frame - turned).abs() < 1e-12, "turns {turns}: {:?}", plan.chosen.spec);
            frames.push(turns);
        }
    }
    assert!(frames.len() >= 2, "plans from the fallback frames {frames:?}");
    assert_eq!(plans[6].as_ref().ok().map(|p| p.chosen), plans[0].as_ref().ok().map(|p| p.chosen), "cyclic");
}
