//! Planning among round obstacles (planning::obstacles, planning::detour): every planned
//! leg keeps its clearance, the legs chain from rest to rest, the errors name the
//! obstacle, and the closed loop (PIC and STC, d = (0.1, -0.1)) along a plan made around
//! obstacles placed on the plan made without them keeps the robot's circle off them and
//! ends on the goal at tau.

use posereg::numerics::geometry::{wrap, Vec2};
use posereg::planning::candidate::Verdict;
use posereg::planning::course::Obstacle;
use posereg::planning::detour::plan_among;
use posereg::planning::error::Error;
use posereg::planning::obstacles::{clearance, margin, Surroundings, MARGIN, RESOLUTION};
use posereg::planning::options::Request;
use posereg::planning::planner::{plan, plan_clear_of, replan, replan_clear_of};
use posereg::planning::reference::Shape;
use posereg::{Config, Gains, Motion, Options, Plan, PlannerKind, Pose, Regulator, Unicycle, PAPER_START};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

/// About the Pioneer 3-DX's half width.
const PIONEER: f64 = 0.26;

/// The least clearance of a closed-loop run's axle positions to `obstacles`.
fn least_along(outcome: &posereg::Outcome, obstacles: &[Obstacle]) -> f64 {
    let clear = outcome.trajectory.iter().map(|r| clearance(r.pose.position(), obstacles, PIONEER));
    clear.fold(f64::INFINITY, f64::min)
}

/// Prints a closed-loop run's least clearance and errors at tau, and asserts the targets:
/// clear of `obstacles`, within 5 mm and 0.5 deg at tau.
fn assert_clear_and_on_goal(label: &str, outcome: &posereg::Outcome, obstacles: &[Obstacle]) {
    let least = least_along(outcome, obstacles);
    let at_tau = &outcome.summary.at_tau;
    let heading = at_tau.heading.to_degrees();
    println!("{label}: least clearance {least:.4} m, at tau {:.2e} m and {heading:.4} deg", at_tau.axle);
    assert!(least > 0.0 && at_tau.axle < 5e-3 && heading.abs() < 0.5, "{label}");
}

fn obstacle(x: f64, y: f64, radius: f64) -> Obstacle {
    Obstacle { centre: Vec2::new(x, y), radius }
}

/// The paper's start (3, 2, 180 deg) to (0, 0, 0) in 30 s, the default planner.
fn default_request() -> Request {
    Config::default().request(PAPER_START, 0.0)
}

/// The point at half the arc length of a plan's curve.
fn mid_length(plan: &Plan) -> Vec2 {
    let r = &plan.reference;
    let n = 4000;
    let mut travelled = 0.0;
    let mut previous = r.curve.point(0.0);
    for k in 1..=n {
        let p = r.curve.point(k as f64 / n as f64);
        travelled += (p - previous).norm();
        previous = p;
        if travelled >= plan.chosen.length / 2.0 {
            return r.goal + p;
        }
    }
    r.goal
}

/// Where the leg's check has the robot's circle: the axle path itself, or for the paper
/// planner's controlled point, within l of its curve (a circle inflated by l).
fn checked_radius(plan: &Plan, robot_radius: f64, l: f64) -> f64 {
    match plan.reference.shape {
        Shape::ControlledPoint => robot_radius + l,
        Shape::Axle { .. } | Shape::ReferenceRobot => robot_radius,
    }
}

/// The least over `samples` points of the leg's path of its clearance from each obstacle
/// beyond what the check requires of it (`Surroundings::collision`), in m.
fn least_slack(plan: &Plan, obstacles: &[Obstacle], robot_radius: f64, l: f64, samples: usize) -> f64 {
    let r = &plan.reference;
    let radius = checked_radius(plan, robot_radius, l);
    let at = |sigma: f64| r.goal + r.curve.point(sigma);
    let margin = plan.chosen.mismatch.map_or(MARGIN, |m| margin(m, l));
    let mut least = f64::INFINITY;
    for o in obstacles {
        let one = std::slice::from_ref(o);
        let required = clearance(at(0.0), one, radius).min(clearance(at(1.0), one, radius)).clamp(0.0, margin);
        for k in 0..=samples {
            least = least.min(clearance(at(k as f64 / samples as f64), one, radius) - required);
        }
    }
    least
}

/// The least clearance of the robot's circle along the leg's axle path (m), sampled.
fn least_clearance(plan: &Plan, obstacles: &[Obstacle], robot_radius: f64) -> f64 {
    let r = &plan.reference;
    (0..=4000)
        .map(|k| clearance(r.goal + r.curve.point(k as f64 / 4000.0), obstacles, robot_radius))
        .fold(f64::INFINITY, f64::min)
}

/// The legs chain: each starts where and when the one before ended, the last on the
/// request's goal at its arrival time.
fn assert_chained(legs: &[Plan], request: &Request) {
    let mut t0 = request.t0;
    let mut at = request.start.position();
    for leg in legs {
        let r = &leg.reference;
        assert!((r.t0 - t0).abs() <= 1e-9, "t0 {} after {t0}", r.t0);
        let start = r.goal + r.curve.point(0.0);
        assert!((start - at).norm() <= 1e-9 || r.shape == Shape::ControlledPoint, "starts at {start:?}, not {at:?}");
        t0 = r.t0 + r.tau;
        at = r.goal + r.curve.point(1.0);
    }
    assert!((t0 - (request.t0 + request.tau)).abs() <= 1e-9, "arrives at {t0}");
}

/// What a closed loop along one plan measured: the least clearance of the robot's circle
/// (m), and the axle's distance (m) and the heading's error (deg) at t0 + tau.
struct Run {
    clearance: f64,
    axle: f64,
    heading: f64,
}

/// Regulators of `config` following the legs in turn on the paper's plant (d = (0.1,
/// -0.1)), 10 ms steps, from `start` to 2 s after the arrival; each leg's from its t0,
/// its controller from rest (the route's regulator, which carries the states across the
/// legs, comes with the waypoints).
fn run(config: &Config, legs: &[Plan], start: Pose, obstacles: &[Obstacle], robot_radius: f64) -> Run {
    let last = &legs[legs.len() - 1].reference;
    let plant = Unicycle::PAPER;
    let (h, arrival) = (0.01, last.t0 + last.tau);
    let steps = ((arrival + 2.0) / h).round() as usize;
    let mut motion = Motion::at_rest(start);
    let mut out = Run { clearance: f64::INFINITY, axle: f64::NAN, heading: f64::NAN };
    let mut next = 0;
    let mut regulator = Regulator::new(config, &legs[0]);
    for k in 0..=steps {
        let t = k as f64 * h;
        if next < legs.len() && t >= legs[next].reference.t0 - h / 2.0 {
            regulator = Regulator::new(config, &legs[next]);
            next += 1;
        }
        let tracking = regulator.track(t, &motion.pose);
        let command = regulator.command(&tracking);
        out.clearance = out.clearance.min(clearance(motion.pose.position(), obstacles, robot_radius));
        if (t - arrival).abs() < h / 2.0 {
            out.axle = (motion.pose.position() - config.goal.position()).norm();
            out.heading = wrap(motion.pose.theta - config.goal.theta).to_degrees();
        }
        if k < steps {
            motion = plant.step(motion, t, h, command, Vec2::ZERO);
            regulator.advance(&tracking, h);
        }
    }
    out
}

/// PIC and STC along the legs: the circle never touches an obstacle, and the goal is
/// reached within 5 mm and `degrees` at tau.
fn assert_closed_loops(legs: &[Plan], obstacles: &[Obstacle], degrees: f64) {
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        let mut config = Config::default();
        config.set_gains(gains);
        let run = run(&config, legs, PAPER_START, obstacles, PIONEER);
        let name = format!("{:?}", gains.kind());
        let planned = legs.iter().map(|leg| least_clearance(leg, obstacles, PIONEER)).fold(f64::INFINITY, f64::min);
        println!(
            "{name}, {} legs: least clearance {:.4} m (planned {planned:.4}), at tau {:.2e} m and {:.4} deg",
            legs.len(),
            run.clearance,
            run.axle,
            run.heading
        );
        assert!(run.clearance > 0.0, "{name}: the robot touches an obstacle ({:.4} m)", run.clearance);
        assert!(run.axle < 5e-3 && run.heading.abs() < degrees, "{name}: {:.4} m, {:.3} deg", run.axle, run.heading);
    }
}

#[test]
fn without_obstacles_the_plan_is_the_planners() {
    let request = default_request();
    assert_eq!(plan_among(&request, &[], PIONEER), Ok(vec![plan(&request).unwrap()]));
    assert_eq!(plan_clear_of(&request, &Surroundings::NONE), plan(&request));
    // an obstacle far from every candidate changes nothing but the path check's work
    let far = [obstacle(9.0, 9.0, 0.1)];
    let among = Surroundings { obstacles: &far, robot_radius: PIONEER };
    assert_eq!(plan_clear_of(&request, &among).unwrap(), plan(&request).unwrap());
}

#[test]
fn an_obstacle_on_the_default_plan_is_avoided() {
    let request = default_request();
    let direct = plan(&request).unwrap();
    let obstacles = [obstacle(mid_length(&direct).x, mid_length(&direct).y, 0.3)];
    assert!(least_slack(&direct, &obstacles, PIONEER, 0.1, 4000) < -0.5, "the obstacle is on the plan");
    let legs = plan_among(&request, &obstacles, PIONEER).unwrap();
    assert_eq!(legs.len(), 1, "a direct plan");
    assert_chained(&legs, &request);
    assert!(least_slack(&legs[0], &obstacles, PIONEER, 0.1, 4000) >= -RESOLUTION / 2.0);
    // the candidate without the obstacle collides now, and is named so
    let among = Surroundings { obstacles: &obstacles, robot_radius: PIONEER };
    let assessed = plan_clear_of(&request, &among).unwrap();
    let before = assessed.candidates[direct.selected].assessed().unwrap();
    assert_eq!(before.verdict, Verdict::Collides { obstacle: 0 });
    assert_closed_loops(&legs, &obstacles, 0.5);
}

#[test]
fn two_obstacles_on_the_default_plans_are_avoided() {
    let request = default_request();
    let first = obstacle(mid_length(&plan(&request).unwrap()).x, mid_length(&plan(&request).unwrap()).y, 0.3);
    let around = plan_among(&request, &[first], PIONEER).unwrap();
    let at = mid_length(&around[0]);
    let obstacles = [first, obstacle(at.x, at.y, 0.3)];
    let legs = plan_among(&request, &obstacles, PIONEER).unwrap();
    assert_eq!(legs.len(), 1, "a direct plan");
    assert_chained(&legs, &request);
    assert_closed_loops(&legs, &obstacles, 0.5);
}

#[test]
fn a_large_obstacle_between_start_and_goal_takes_a_via_pose() {
    let request = default_request();
    let obstacles = [obstacle(1.5, 1.0, 1.2)];
    let among = Surroundings { obstacles: &obstacles, robot_radius: PIONEER };
    assert!(matches!(plan_clear_of(&request, &among), Err(Error::Blocked { index: 0, .. })));
    let legs = plan_among(&request, &obstacles, PIONEER).unwrap();
    assert!(legs.len() >= 2, "{} legs", legs.len());
    assert_chained(&legs, &request);
    for leg in &legs {
        assert!(least_slack(leg, &obstacles, PIONEER, 0.1, 4000) >= -RESOLUTION / 2.0);
    }
    // the last leg, with its controller from rest (the disturbance not yet learnt),
    // ends 0.014 (PIC) and 0.003 deg (STC) off
    assert_closed_loops(&legs, &obstacles, 0.5);
}

#[test]
fn obstacles_over_the_start_or_the_goal_are_refused() {
    let request = default_request();
    let e = plan_among(&request, &[obstacle(9.0, 9.0, 1.0), obstacle(3.2, 2.0, 0.1)], PIONEER).unwrap_err();
    assert_eq!(e, Error::OverStart { index: 1, obstacle: obstacle(3.2, 2.0, 0.1) });
    assert_eq!(
        e.to_string(),
        "obstacle 2 (3.2, 2, 0.1) is over the start: the robot's circle there overlaps it; move the obstacle or \
         the start"
    );
    let e = plan_among(&request, &[obstacle(0.0, -0.5, 0.3)], PIONEER).unwrap_err();
    assert_eq!(e, Error::OverGoal { index: 0, obstacle: obstacle(0.0, -0.5, 0.3) });
    assert!(e.to_string().starts_with("obstacle 1 (0, -0.5, 0.3) is over the goal"), "{e}");
    // a robot beside an obstacle, not on it, is planned at the goal; at the start only
    // with START_GAP to spare for the start's transient
    assert!(plan_among(&request, &[obstacle(0.0, -0.6, 0.3)], PIONEER).is_ok());
    let e = plan_among(&request, &[obstacle(3.0, 2.58, 0.3)], PIONEER).unwrap_err();
    assert!(matches!(e, Error::NearStart { index: 0, .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "obstacle 1 (3, 2.58, 0.3) is 20 mm from the robot's circle at the start, under the 50 mm the start's \
         transient needs; move the obstacle or the start"
    );
    assert!(plan_among(&request, &[obstacle(3.0, 2.62, 0.3)], PIONEER).is_ok());
}

#[test]
fn a_robot_walled_in_has_no_free_path() {
    let request = default_request();
    let ring: Vec<Obstacle> = (0..16)
        .map(|k| {
            let a = k as f64 * TAU / 16.0;
            obstacle(3.0 + 1.2 * a.cos(), 2.0 + 1.2 * a.sin(), 0.3)
        })
        .collect();
    let e = plan_among(&request, &ring, PIONEER).unwrap_err();
    let Error::NoFreePath { index, obstacle } = e else { panic!("{e}") };
    assert_eq!(obstacle, ring[index]);
    assert!(e.to_string().starts_with(&format!("no free path: obstacle {} (", index + 1)), "{e}");
    assert!(e.to_string().contains("blocks every candidate and every via-pose tried"), "{e}");
}

#[test]
fn values_that_are_not_circles_are_refused() {
    let request = default_request();
    for bad in [obstacle(f64::NAN, 0.0, 0.3), obstacle(1.0, 1.0, 0.0), obstacle(1.0, 1.0, f64::INFINITY)] {
        let e = plan_among(&request, &[obstacle(9.0, 9.0, 0.1), bad], PIONEER).unwrap_err();
        assert!(matches!(e, Error::InvalidObstacle { index: 1, .. }), "{e}");
        assert!(e.to_string().starts_with("obstacle 2 ("), "{e}");
    }
    for radius in [f64::NAN, -0.1, f64::INFINITY] {
        let e = plan_among(&request, &[obstacle(9.0, 9.0, 0.1)], radius).unwrap_err();
        assert!(matches!(e, Error::InvalidRobotRadius { .. }), "{e}");
    }
}

#[test]
fn a_warm_replan_honours_the_obstacles() {
    // mid-run, an obstacle appears on the rest of the plan
    let config = Config::default();
    let first = plan(&config.request(PAPER_START, 0.0)).unwrap();
    let (t, old) = (15.0, first.reference);
    let on = old.goal + old.curve.point(0.5);
    let pose = Pose::new(on.x, on.y, old.direction.heading_along(old.curve.derivative(0.5)));
    let mut request = config.request(pose, t);
    request.tau = config.tau - t;
    let from = old.continuation(t);
    let ahead = old.goal + old.curve.point(0.75);
    let obstacles = [obstacle(ahead.x, ahead.y, 0.2)];
    let among = Surroundings { obstacles: &obstacles, robot_radius: PIONEER };
    assert!(replan(&request, &first.chosen, &from).is_ok(), "without it, the plan continues");
    match replan_clear_of(&request, &first.chosen, &from, &among) {
        Ok(p) => assert!(least_slack(&p, &obstacles, PIONEER, config.l, 4000) >= -RESOLUTION / 2.0),
        Err(e) => assert!(matches!(e, Error::Blocked { index: 0, .. }), "{e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Whatever the obstacles, every leg planned keeps the clearance the check requires
    /// (the margin, less RESOLUTION / 2), sampled 2000 times along its path, and the legs
    /// chain; what cannot be planned is an error, never a panic.
    #[test]
    fn every_leg_keeps_its_clearance(
        distance in 1.0..5.0f64, bearing in -PI..PI, theta0 in -PI..PI, theta_f in -PI..PI,
        spots in proptest::collection::vec((0.15..0.85f64, -0.8..0.8f64, 0.05..0.5f64), 1..5),
        robot_radius in 0.0..0.35f64, paper in any::<bool>(),
    ) {
        let start = Pose::new(distance * bearing.cos(), distance * bearing.sin(), theta0);
        let kind = if paper { PlannerKind::Paper } else { PlannerKind::HeadingExact };
        let config = Config { goal: Pose::new(0.0, 0.0, theta_f), planner: Options { kind, ..Options::default() }, ..Config::default() };
        let request = config.request(start, 0.0);
        // obstacles about the straight line from the start to the goal
        let (a, b) = (start.position(), config.goal.position());
        let across = Vec2::new(a.y - b.y, b.x - a.x) * (1.0 / distance);
        let obstacles: Vec<Obstacle> = spots
            .iter()
            .map(|&(along, side, radius)| {
                let c = a + (b - a) * along + across * side;
                obstacle(c.x, c.y, radius)
            })
            .collect();
        match plan_among(&request, &obstacles, robot_radius) {
            Ok(legs) => {
                assert_chained(&legs, &request);
                for leg in &legs {
                    let slack = least_slack(leg, &obstacles, robot_radius, config.l, 2000);
                    prop_assert!(slack >= -RESOLUTION / 2.0 - 1e-9, "{} legs: slack {slack}", legs.len());
                }
            }
            Err(e) => prop_assert!(
                matches!(e, Error::OverStart { .. } | Error::OverGoal { .. } | Error::NoFreePath { .. } | Error::UnsteadyRoute { .. } | Error::NearStart { .. }
                    | Error::NoAdmissibleCandidate { .. }),
                "{e}"
            ),
        }
    }
}

#[test]
fn the_native_loop_plans_around_the_course_obstacles() {
    // `simulate` plans the course (`route::plan_course`) and follows its legs; the
    // 1.2 m obstacle takes a via-pose: the regulator carries its states across the legs
    let mid = mid_length(&plan(&default_request()).unwrap());
    for (obstacle, legs) in [(obstacle(mid.x, mid.y, 0.3), 1), (obstacle(1.5, 1.0, 1.2), 2)] {
        for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
            let mut scenario = posereg::Scenario::default();
            scenario.config.set_gains(gains);
            scenario.config.course.obstacles = vec![obstacle];
            scenario.config.course.robot_radius = PIONEER;
            let outcome = posereg::simulate(&scenario).unwrap();
            assert_eq!(1 + outcome.later_legs.len(), legs);
            assert_clear_and_on_goal(&format!("{:?}, {legs} legs", gains.kind()), &outcome, &[obstacle]);
        }
    }
}

#[test]
fn with_tau_0_the_legs_arrive_as_early_as_they_can_one_after_the_other() {
    let mut config = Config { tau: 0.0, ..Config::default() };
    config.planner.time_law = posereg::TimeLaw::Shaped;
    config.planner.limits =
        posereg::Limits { v_max: 0.6, omega_max: 1.0, a_max: 0.5, alpha_max: 2.0, ..Default::default() };
    let request = config.request(PAPER_START, 0.0);
    let legs = plan_among(&request, &[obstacle(1.5, 1.0, 1.2)], PIONEER).unwrap();
    assert!(legs.len() >= 2, "{} legs", legs.len());
    for pair in legs.windows(2) {
        let (before, after) = (&pair[0].reference, &pair[1].reference);
        assert!(
            before.tau > 0.0 && after.t0 == before.t0 + before.tau,
            "{} + {} vs {}",
            before.t0,
            before.tau,
            after.t0
        );
    }
}

#[test]
fn obstacles_given_to_the_stabiliser_are_refused() {
    // controller 4 steers straight to the goal with no path to keep clear of them
    let mut config = Config { controller: posereg::ControllerKind::Stabiliser, ..Config::default() };
    config.course.obstacles = vec![obstacle(1.5, 1.0, 0.3)];
    config.course.robot_radius = PIONEER;
    let e = posereg::start(&config, PAPER_START, 0.0).unwrap_err();
    assert!(e.to_string().starts_with("obstacles need a controller that follows a plan"), "{e}");
    config.course.obstacles.clear();
    assert!(posereg::start(&config, PAPER_START, 0.0).is_ok(), "without them it runs");
}

/// A seeded uniform generator (splitmix64) for the fixed random scenarios.
struct Seeded(u64);

impl Seeded {
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        low + (high - low) * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The first `count` random scenarios (start 1 to 5 m from the goal (0, 0, theta_f), 1 to
/// 4 obstacles of 0.05 to 0.5 m about the straight line, none over the start or the goal,
/// robot PIONEER, tau 30 s) whose every direct candidate is blocked: via-poses are needed.
fn blocked_scenarios(count: usize) -> Vec<posereg::Scenario> {
    let mut random = Seeded(18);
    let mut found = Vec::new();
    while found.len() < count {
        let (distance, bearing) = (random.uniform(1.0, 5.0), random.uniform(-PI, PI));
        let start = Pose::new(distance * bearing.cos(), distance * bearing.sin(), random.uniform(-PI, PI));
        let mut scenario = posereg::Scenario { start, ..Default::default() };
        scenario.config.goal = Pose::new(0.0, 0.0, random.uniform(-PI, PI));
        let (a, b) = (start.position(), Vec2::ZERO);
        let across = Vec2::new(a.y - b.y, b.x - a.x) * (1.0 / distance);
        let n = 1 + (random.uniform(0.0, 4.0) as usize).min(3);
        let obstacles: Vec<Obstacle> = (0..n)
            .map(|_| {
                let c = a + (b - a) * random.uniform(0.15, 0.85) + across * random.uniform(-0.8, 0.8);
                obstacle(c.x, c.y, random.uniform(0.05, 0.5))
            })
            .collect();
        let over = |p: Vec2| clearance(p, &obstacles, PIONEER) <= 0.0;
        if over(a) || over(b) {
            continue;
        }
        let request = scenario.config.request(start, 0.0);
        let among = Surroundings { obstacles: &obstacles, robot_radius: PIONEER };
        if !matches!(plan_clear_of(&request, &among), Err(Error::Blocked { .. })) {
            continue;
        }
        scenario.config.course.obstacles = obstacles;
        scenario.config.course.robot_radius = PIONEER;
        found.push(scenario);
    }
    found
}

/// How many random blocked scenarios the closed-loop test runs.
const SCENARIOS: usize = 40;

#[test]
fn random_blocked_scenarios_reach_the_goal_clear_of_the_obstacles() {
    // 40 seeded scenarios that need via-poses, PIC and STC with d = (0.1, -0.1): each
    // reaches the goal within 5 mm and 0.5 deg at tau with the robot's circle never
    // touching an obstacle, or is refused with an error naming an obstacle
    let (mut worst_axle, mut worst_heading, mut least, mut refused, mut legs) = (0.0f64, 0.0f64, f64::INFINITY, 0, 0);
    let mut failures = Vec::new();
    for (k, scenario) in blocked_scenarios(SCENARIOS).into_iter().enumerate() {
        for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
            let mut scenario = scenario.clone();
            scenario.config.set_gains(gains);
            let obstacles = scenario.config.course.obstacles.clone();
            let outcome = match posereg::simulate(&scenario) {
                Ok(outcome) => outcome,
                Err(e) => {
                    let named = e.to_string().contains("obstacle ");
                    if !named {
                        failures.push(format!("{k} {:?}: refused without naming an obstacle: {e}", gains.kind()));
                    }
                    refused += 1;
                    println!("{k} {:?} refused: {e}", gains.kind());
                    continue;
                }
            };
            legs = legs.max(1 + outcome.later_legs.len());
            let clear = least_along(&outcome, &obstacles);
            let at_tau = outcome.summary.at_tau;
            let heading = at_tau.heading.to_degrees().abs();
            (worst_axle, worst_heading, least) =
                (worst_axle.max(at_tau.axle), worst_heading.max(heading), least.min(clear));
            if !(at_tau.axle < 5e-3 && heading < 0.5 && clear >= 0.0) {
                let ends = [scenario.start.position(), Vec2::ZERO].map(|p| clearance(p, &obstacles, PIONEER));
                failures.push(format!(
                    "{k} {:?}, {} legs: at tau {:.2e} m, {heading:.3} deg, least clearance {clear:.4} m (start {:.3}, \
                     goal {:.3})",
                    gains.kind(),
                    1 + outcome.later_legs.len(),
                    at_tau.axle,
                    ends[0],
                    ends[1]
                ));
            }
        }
    }
    println!(
        "worst at tau {worst_axle:.2e} m, {worst_heading:.4} deg; least clearance {least:.4} m; refused {refused} of \
         {}; up to {legs} legs",
        2 * SCENARIOS
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_goal_changed_mid_run_keeps_clear_of_an_obstacle_on_its_way() {
    // the goal changed at 10 s to (2, -1, 0 deg), arriving at 30 s; an obstacle of
    // 0.15 m where the new path without it runs farthest from the first plan (which
    // keeps clear of it by more than the margin): the new path goes around it
    use posereg::runtime::sim::GoalChange;
    let change = GoalChange { t: 10.0, goal: Pose::new(2.0, -1.0, 0.0), tau: 30.0 };
    let scenario = |gains, obstacles: Vec<Obstacle>| {
        let mut s = posereg::Scenario { goal_changes: vec![change], ..Default::default() };
        s.config.set_gains(gains);
        s.config.course.obstacles = obstacles;
        s.config.course.robot_radius = PIONEER;
        s
    };
    for gains in [Gains::PAPER_PIC, Gains::PAPER_STC] {
        let free = posereg::simulate(&scenario(gains, Vec::new())).unwrap();
        let first = free.plan.as_ref().unwrap();
        let off_first = |p: Vec2| least_clearance(first, &[obstacle(p.x, p.y, 0.15)], PIONEER);
        let after = free.trajectory.iter().filter(|r| r.t > 12.0 && r.t < 28.0).map(|r| r.pose.position());
        let at = after.max_by(|a, b| off_first(*a).total_cmp(&off_first(*b))).unwrap();
        let on = obstacle(at.x, at.y, 0.15);
        assert!(off_first(at) > MARGIN, "the first plan passes it");
        let outcome = posereg::simulate(&scenario(gains, vec![on])).unwrap();
        assert!(outcome.replans.len() == 1 && outcome.replans[0].path.is_some(), "{:?}", outcome.replans);
        assert_clear_and_on_goal(&format!("{:?}", gains.kind()), &outcome, &[on]);
        // the new goal over an obstacle is refused, naming it
        let e = posereg::simulate(&scenario(gains, vec![obstacle(2.0, -0.9, 0.2)])).unwrap_err().to_string();
        assert!(e.starts_with("the goal change at t = 10 s: obstacle 1 (2, -0.9, 0.2) is over the goal"), "{e}");
    }
}
