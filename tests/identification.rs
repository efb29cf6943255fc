//! The regulator's identification of the vehicle (`control::identification`): on a
//! skid-steer-like plant (a unicycle about a point c behind the reported one, turning by
//! g omega) it reaches the goal, which it misses without; on the ideal unicycle it
//! changes nothing, to the bit. On a plant that also slips sideways as it turns, the
//! straight run-in it ends the route with once it tracks the turning point
//! (`runtime::legs::RunIn`) brings the heading onto the goal's.

use posereg::control::identification::Identification;
use posereg::numerics::geometry::{frame, wrap};
use posereg::planning::course::{Course, Waypoint};
use posereg::robot::plant::arc;
use posereg::runtime::legs::RUN_IN_LENGTH;
use posereg::runtime::regulator::Tracking;
use posereg::runtime::settling::{PARK_RANGE, PARK_TURN};
use posereg::{
    simulate, Command, Config, ControllerKind, Limits, Options, Pose, Regulator, Scenario, Vec2, PAPER_START,
};

/// The Husky of Bullet as the previous investigation measured it (notes/husky): c = 0.175 m, g = 0.3.
const C: f64 = 0.175;
const G: f64 = 0.3;
/// The speed (m/s) at which a skid steer whose turning point moves with the speed turns
/// about a point C / 2 behind the reported one (`Skid::Moving`).
const HALF_SPEED: f64 = 0.2;

/// The skid plant, its pose the reported point's: it turns by g omega, about a point C
/// behind the reported one (`Fixed`), or about a point that moves towards it with the
/// speed (`Moving`: C HALF_SPEED / (HALF_SPEED + |v|) behind), as the Husky's fits of c
/// moved from turning on the spot to driving (docs/real_vehicles.md 5).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Skid {
    Fixed,
    Moving,
}

impl Skid {
    /// The offset of the turning point at speed `v` (m).
    fn offset(self, v: f64) -> f64 {
        match self {
            Skid::Fixed => C,
            Skid::Moving => C * HALF_SPEED / (HALF_SPEED + v.abs()),
        }
    }

    /// The reported pose `p` after a step of h: the arc of the turning point, which is
    /// offset(v) behind.
    fn step(self, p: Pose, v: f64, omega: f64, h: f64) -> Pose {
        let c = self.offset(v);
        arc(p.moved_back(c), v, G * omega, h, Vec2::ZERO).moved_back(-c)
    }
}

/// A run from the paper's start to (0, 0, `theta` deg) in 30 s at 10 ms on the `skid`
/// plant, through `course`, the goal changed to `change`'s pose at its time (s) if any;
/// the final (axle error m, heading error rad) of the reported point, and the regulator
/// at the end; `observe` sees each step's time, tracking and command, and may move the
/// robot (a push).
fn skid_run_on(
    theta: f64,
    controller: ControllerKind,
    identify: Identification,
    skid: Skid,
    course: Course,
    change: Option<(f64, Pose)>,
    observe: &mut dyn FnMut(f64, &Tracking, Command, &mut Pose),
) -> (f64, f64, Regulator) {
    let limits = Limits { v_max: 1.0, omega_max: 2.0, ..Limits::default() };
    let mut config = Config {
        controller,
        goal: Pose::new(0.0, 0.0, theta.to_radians()),
        planner: Options { limits, ..Options::default() },
        identify,
        course,
        ..Config::default()
    };
    let (h, steps) = (0.01, 3200);
    let mut pose = Pose::new(PAPER_START.x, PAPER_START.y, PAPER_START.theta);
    let (mut regulator, _) = Regulator::start(&config, pose, 0.0).unwrap();
    for k in 0..steps {
        let t = k as f64 * h;
        if let Some((_, goal)) = change.filter(|&(at, _)| k == (at / h).round() as usize) {
            config.goal = goal;
            regulator.retarget(&config, t, &pose).unwrap().unwrap();
        }
        regulator.replan_if_due(&config, t, &pose);
        let tracking = regulator.track(t, &pose);
        let command = regulator.command(&tracking);
        observe(t, &tracking, command, &mut pose);
        regulator.advance(&tracking, h);
        pose = skid.step(pose, command.v, command.omega, h);
    }
    let goal = config.goal;
    ((pose.position() - goal.position()).norm(), wrap(pose.theta - goal.theta), regulator)
}

/// `skid_run_on` with no slip and no waypoint: (axle error m, heading error rad).
fn skid_run(theta: f64, controller: ControllerKind, identify: Identification) -> (f64, f64) {
    let (position, heading, _) =
        skid_run_on(theta, controller, identify, Skid::Fixed, Course::default(), None, &mut |_, _, _, _| {});
    (position, heading)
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

#[test]
fn a_skid_steer_whose_turning_point_moves_ends_on_the_goal_heading() {
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        for theta in [0.0, 150.0, 220.0] {
            let (position, heading, regulator) = skid_run_on(
                theta,
                controller,
                Identification::On,
                Skid::Moving,
                Course::default(),
                None,
                &mut |_, _, _, _| {},
            );
            let label = format!("{controller:?}, goal {theta} deg");
            println!("{label}: {:.3} mm, {:.3} deg", position * 1e3, heading.to_degrees());
            // the route ends with the straight run-in, at least RUN_IN_LENGTH l long; without
            // it the heading ended 0.71 deg (PIC) and 0.60 deg (STC) off on goal 150 deg
            let curve = &regulator.reference().unwrap().curve;
            let (length, chord) = (curve.length(), (curve.point(1.0) - curve.point(0.0)).norm());
            assert!(
                (length - chord).abs() < 1e-6 * length,
                "{label}: the last path is {length} m long, {chord} m across"
            );
            assert!(length > RUN_IN_LENGTH * 0.1, "{label}: a run-in of {length} m");
            assert!(position < 2e-3 && heading.abs() < 0.1f64.to_radians(), "{label}: {position} m, {heading} rad");
        }
    }
}

#[test]
fn a_skid_steer_passes_a_waypoint_and_ends_on_the_goal() {
    // the leg after the waypoint, planned at the start for the reported point, is
    // tracked for the point it was planned for, and replanned for the turning point
    let course = Course {
        waypoints: vec![Waypoint { pose: Pose::new(1.5, 1.0, -90f64.to_radians()), t: 12.0 }],
        ..Course::default()
    };
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        let (position, heading, _) =
            skid_run_on(0.0, controller, Identification::On, Skid::Fixed, course.clone(), None, &mut |_, _, _, _| {});
        println!("{controller:?}: {:.3} mm, {:.3} deg", position * 1e3, heading.to_degrees());
        assert!(position < 5e-3 && heading.abs() < 0.5f64.to_radians(), "{controller:?}: {position} m, {heading} rad");
    }
}

#[test]
fn a_goal_change_ends_with_a_run_in_to_the_new_goal() {
    // changed at 5 s, after the first run-in's split, before that run-in begins (at 24 s:
    // RUN_IN_SHARE of the 30 s before the arrival): it is dropped, and the new goal gets its own
    let goal = Pose::new(0.5, -0.5, 90f64.to_radians());
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        let change = Some((5.0, goal));
        let (position, heading, regulator) = skid_run_on(
            150.0,
            controller,
            Identification::On,
            Skid::Moving,
            Course::default(),
            change,
            &mut |_, _, _, _| {},
        );
        println!("{controller:?}: {:.3} mm, {:.3} deg", position * 1e3, heading.to_degrees());
        let reference = regulator.reference().unwrap();
        let end = reference.goal + reference.curve.point(1.0);
        assert!((reference.t0 - 24.0).abs() < 1e-9, "{controller:?}: the last leg starts at {} s", reference.t0);
        assert!((end - goal.position()).norm() < 0.2, "{controller:?}: the last leg ends at {end:?}");
        assert!(position < 2e-3 && heading.abs() < 0.1f64.to_radians(), "{controller:?}: {position} m, {heading} rad");
    }
}

#[test]
fn an_identified_skid_steer_parks_at_the_goal() {
    // after the arrival (30 s) the vehicle is parked, never tracked: turning on the spot
    // to chase a lateral error of z moves a skid steer, and the integral states' values,
    // sent at rest, kept the Husky creeping in Bullet. Nudged at 30.1 s by 1 deg and 4 mm
    // sideways, it turns back onto the goal's heading (about its turning point, which
    // moves it sideways too) and is not tracked: the lateral offset is not chased.
    let (push_at, turn, sideways) = (30.1, 1f64.to_radians(), 4e-3);
    for controller in [ControllerKind::Pic, ControllerKind::Stc] {
        let (mut tracked, mut last) = (0, None);
        let mut observe = |t: f64, tracking: &Tracking, command: Command, pose: &mut Pose| {
            if t >= 30.0 {
                tracked += tracking.terminal.is_none() as usize;
                last = Some(command);
            }
            if (t - push_at).abs() < 1e-9 {
                let across = frame(pose.theta).1 * sideways;
                *pose = Pose::new(pose.x + across.x, pose.y + across.y, pose.theta + turn);
            }
        };
        let (position, heading, _) =
            skid_run_on(150.0, controller, Identification::On, Skid::Moving, Course::default(), None, &mut observe);
        println!("{controller:?}: {position} m, {heading} rad; tracked {tracked} steps after the arrival");
        assert_eq!(tracked, 0, "{controller:?}: tracked after the arrival");
        assert_eq!(last, Some(Command::default()), "{controller:?}: still moving at the end");
        assert!(heading.abs() < 2.0 * PARK_TURN, "{controller:?}: {heading} rad");
        assert!(position < PARK_RANGE, "{controller:?}: {position} m");
    }
}
