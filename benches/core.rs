//! Speed targets of the core: planning <= 50 us (with the shaped time law's profile of each
//! candidate <= 1 ms), a warm replan <= 200 us (and the run-in split's two), controller step <= 200 ns, a 30 s closed
//! loop at 10 ms <= 2 ms; planning among 5 obstacles, and a goal change among them, <= 5 ms; and the bounded work of the
//! worst admitted calls (<= 50 ms): the finest planning grid with the limits check, a huge
//! plant step under a fast sinusoid; and the pose estimator's step with a late sample to
//! replay, and (<= 2 ms, as any step) with every kept step's covariance carried at once.

use criterion::{criterion_group, criterion_main, Criterion};
use posereg::control::estimator::MAX_STEPS;
use posereg::control::identification::Turning;
use posereg::control::sample::Sample;
use posereg::planning::course::Obstacle;
use posereg::planning::detour::plan_among;
use posereg::planning::obstacles::Surroundings;
use posereg::planning::options::PLAN_SHARE;
use posereg::planning::planner::{replan, replan_turned};
use posereg::planning::profile::Profile;
use posereg::robot::actuators::Actuators;
use posereg::robot::limits::Limits;
use posereg::robot::plant::{Disturbance, Motion};
use posereg::robot::virtual_point::VirtualPoint;
use posereg::{
    plan, simulate, Command, Config, Controller, Direction, DirectionMode, Estimator, EstimatorSpec, Gains,
    PlannerKind, Pose, Regulator, Scenario, Target, TimeLaw, Unicycle, Vec2, PAPER_START,
};
use std::hint::black_box;

fn planning(c: &mut Criterion) {
    let mut config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    c.bench_function("plan: heading-exact, all 6 frames (252 candidates)", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
    config.planner.kind = PlannerKind::Paper;
    c.bench_function("plan: paper start, 40 candidates a pass", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
}

fn obstacles(c: &mut Criterion) {
    // the paper's start to (0, 0, 0), a robot of 0.26 m; five obstacles of 0.2 m in a wall
    // across the straight line, which one candidate passes; then five scattered about the
    // way, which block every candidate: a via-pose search
    let request = Config::default().request(PAPER_START, 0.0);
    let at = |x: f64, y: f64| Obstacle { centre: Vec2::new(x, y), radius: 0.2 };
    let (across, side) = (Vec2::new(-2.0, 3.0) * (0.4 / 13f64.sqrt()), Vec2::new(1.5, 1.0));
    let wall: Vec<Obstacle> = (-2..=2).map(|k| side + across * k as f64).map(|c| at(c.x, c.y)).collect();
    assert_eq!(plan_among(&request, &wall, 0.26).unwrap().len(), 1, "a direct plan");
    c.bench_function("plan among 5 obstacles: a direct candidate is free", |b| {
        b.iter(|| plan_among(black_box(&request), black_box(&wall), 0.26).unwrap())
    });
    let scattered = [at(1.0, 0.3), at(2.0, 1.0), at(0.5, 1.5), at(2.5, 0.0), at(1.5, 2.5)];
    assert!(plan_among(&request, &scattered, 0.26).unwrap().len() > 1, "via-poses");
    c.bench_function("plan among 5 obstacles: every candidate blocked, via-poses", |b| {
        b.iter(|| plan_among(black_box(&request), black_box(&scattered), 0.26).unwrap())
    });
    // the search's bound: a robot walled in by 16 obstacles, every via-pose tried in vain
    let ring: Vec<Obstacle> = (0..16)
        .map(|k| PAPER_START.position() + posereg::numerics::geometry::u(k as f64 * std::f64::consts::TAU / 16.0) * 1.2)
        .map(|c| Obstacle { centre: c, radius: 0.3 })
        .collect();
    assert!(plan_among(&request, &ring, 0.26).is_err(), "walled in");
    c.bench_function("plan among 16 obstacles: walled in, no free path", |b| {
        b.iter(|| plan_among(black_box(&request), black_box(&ring), 0.26).unwrap_err())
    });
    // what one step does at a goal change: at 10 s of the default run, to (2, -1, 0 deg)
    // at 30 s, continuing the motion; an obstacle at the middle of the path it takes
    // without obstacles and four more about it, 0.6 m off
    let mut config = Config::default();
    let (regulator, _) = Regulator::start(&config, PAPER_START, 0.0).unwrap();
    let run = simulate(&Scenario { config: config.clone(), ..Scenario::default() }).unwrap();
    let pose = run.trajectory.iter().find(|r| r.t >= 10.0).unwrap().pose;
    config.goal = Pose::new(2.0, -1.0, 0.0);
    let unobstructed = regulator.clone().retarget(&config, 10.0, &pose).unwrap().expect("a new path");
    let mid = unobstructed.reference.curve.point(0.5) + unobstructed.reference.goal;
    let offsets = [(0.0, 0.0), (0.6, 0.0), (-0.6, 0.0), (0.0, 0.6), (0.0, -0.6)];
    config.course.obstacles = offsets.iter().map(|(dx, dy)| at(mid.x + dx, mid.y + dy)).collect();
    config.course.robot_radius = 0.26;
    let new = regulator.clone().retarget(&config, 10.0, &pose).unwrap().expect("a new path");
    assert_ne!(new.chosen.spec, unobstructed.chosen.spec, "the obstacles change the new path");
    c.bench_function("goal change among 5 obstacles: a continuing plan, mid-run", |b| {
        b.iter(|| regulator.clone().retarget(black_box(&config), 10.0, black_box(&pose)).unwrap())
    });
}

fn shaped(c: &mut Criterion) {
    // the limits of tests/time_law.rs: the profile of every candidate the direction, length
    // and cusp filters leave, against the quintic's peaks check of the same candidates
    let limits = Limits { v_max: 0.6, omega_max: 1.0, a_max: 0.5, alpha_max: 2.0, wheel_speed_max: 0.0 };
    let mut config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    config.planner.limits = limits;
    c.bench_function("plan: heading-exact, quintic, limits checked (peaks)", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
    config.planner.time_law = TimeLaw::Shaped;
    config.tau = 0.0;
    let first = plan(PAPER_START, &config, 0.0).unwrap();
    c.bench_function("plan: heading-exact, shaped, tau = 0 (a profile per candidate)", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
    let curve = first.chosen.curve;
    c.bench_function("profile: one axle path, 128 cells", |b| {
        b.iter(|| Profile::new(black_box(&curve), black_box(&limits), &config.wheels, PLAN_SHARE))
    });
    config.planner.phi_step = 2f64.to_radians();
    c.bench_function("worst plan: heading-exact, shaped, tau = 0, phi_step 2 deg (1116 candidates)", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
}

fn replanning(c: &mut Criterion) {
    // mid-run (t = 15 s of 30) from a pose 2 cm and 2 deg off the plan's axle path
    let config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    let first = plan(PAPER_START, &config, 0.0).unwrap();
    let (t, old) = (15.0, first.reference);
    let on = old.curve.point(0.5) + old.goal;
    let heading = old.direction.heading_along(old.curve.derivative(0.5));
    let pose = Pose::new(on.x + 0.02, on.y - 0.01, heading + 2f64.to_radians());
    let mut request = config.request(pose, t);
    request.tau = config.tau - t;
    request.options.direction_mode = DirectionMode::Forward;
    let from = old.continuation(t);
    assert!(replan(&request, &first.chosen, &from).unwrap().candidates.len() <= 4, "a warm replan");
    c.bench_function("replan: warm, mid-run, 2 cm and 2 deg off the plan", |b| {
        b.iter(|| replan(black_box(&request), black_box(&first.chosen), &from).unwrap())
    });
    // the worst: nothing admissible near the previous candidate, nor among its frame's
    // candidates near it (REPLAN_REACH), every one's limits checked (v_max far too low:
    // TauTooShort), on the finest grid the rules admit (phi_step 2 deg)
    request.options.limits.v_max = 0.01;
    request.options.phi_step = 2f64.to_radians();
    let attempt = replan(&request, &first.chosen, &from);
    assert!(matches!(attempt, Err(posereg::planning::error::Error::TauTooShort { .. })), "{attempt:?}");
    c.bench_function("replan: nothing fits, its frame's nearby candidates' limits checked, phi_step 2 deg", |b| {
        b.iter(|| replan(black_box(&request), black_box(&first.chosen), &from))
    });
    // the same after three failures: the fallback three frames on (`replan_turned`)
    let none = Surroundings::NONE;
    let turned = replan_turned(&request, &first.chosen, &from, &none, 3);
    assert!(matches!(turned, Err(posereg::planning::error::Error::TauTooShort { .. })), "{turned:?}");
    c.bench_function("replan: nothing fits, a fallback frame 3 on, limits checked, phi_step 2 deg", |b| {
        b.iter(|| replan_turned(black_box(&request), black_box(&first.chosen), &from, &none, 3))
    });
}

/// The split of the last leg into a plan to the straight run-in and the run-in
/// (`runtime::legs::RunIn`), both warm replans: on a skid plant (turning by 0.3
/// omega about a point 0.175 m behind the reported one), at the first point the
/// identified offset makes it due.
fn run_in(c: &mut Criterion) {
    let limits = Limits { v_max: 1.0, omega_max: 2.0, ..Limits::default() };
    let mut config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    config.planner.limits = limits;
    let (h, offset, gain) = (0.01, 0.175, 0.3);
    let mut pose = PAPER_START;
    let (mut regulator, _) = Regulator::start(&config, pose, 0.0).unwrap();
    let mut t = 0.0;
    let split = loop {
        if let Some(attempt) = regulator.replan_due(&config, t, &pose) {
            if attempt.run_in.is_some() {
                break t;
            }
            regulator.adopt(&attempt);
        }
        let tracking = regulator.track(t, &pose);
        let w = regulator.command(&tracking);
        regulator.advance(&tracking, h);
        let pivot = posereg::robot::plant::arc(pose.moved_back(offset), w.v, gain * w.omega, h, Vec2::ZERO);
        pose = pivot.moved_back(-offset);
        t += h;
        assert!(t < 10.0, "no run-in split in the first 10 s");
    };
    c.bench_function("replan: the run-in split of an identified skid steer (two warm replans)", |b| {
        b.iter(|| regulator.replan_due(black_box(&config), split, black_box(&pose)).unwrap())
    });
}

fn controller_step(c: &mut Criterion) {
    let vp = VirtualPoint { l: 0.1, direction: Direction::Forward };
    let sample = Sample::new(0.4, Vec2::new(0.01, -0.02), Vec2::new(0.1, 0.05), 0.3, 0.02);
    for (name, gains) in [("PIC", Gains::PAPER_PIC), ("STC", Gains::PAPER_STC)] {
        let mut controller = Controller::new(gains);
        c.bench_function(&format!("controller {name}: output + advance"), |b| {
            b.iter(|| {
                let w = controller.output(&vp, black_box(&sample));
                controller.advance(&vp, black_box(&sample), 0.01);
                w
            })
        });
    }
}

fn closed_loop(c: &mut Criterion) {
    // the paper's first scenario: its planner, goal 150 deg, the virtual point on the goal
    let mut scenario = Scenario { stop_time: 30.0, ..Scenario::default() };
    scenario.config.planner.kind = PlannerKind::Paper;
    scenario.config.planner.target = Target::VirtualPoint;
    scenario.config.goal = Pose::new(0.0, 0.0, 150f64.to_radians());
    c.bench_function("closed loop: 30 s at 10 ms, PIC", |b| b.iter(|| simulate(black_box(&scenario)).unwrap()));
}

fn worst_cases(c: &mut Criterion) {
    let mut config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    config.planner.phi_step = 2f64.to_radians();
    config.planner.limits.v_max = 100.0;
    c.bench_function("worst plan: heading-exact, phi_step 2 deg (6 frames, 1116 candidates), limits checked", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
    config.planner.kind = PlannerKind::Paper;
    c.bench_function("worst plan: paper, phi_step 2 deg (368 candidates), limits checked", |b| {
        b.iter(|| plan(black_box(PAPER_START), black_box(&config), 0.0).unwrap())
    });
    // a lateral start: the paper's frame is all singular, so all six frames are built,
    // and with a tau too short for v_max every candidate's limits are checked
    let lateral = Pose::new(0.0, 2.0, 0.0);
    config.goal = Pose::default();
    config.planner.limits.v_max = 1e-3;
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        config.planner.kind = kind;
        c.bench_function(&format!("worst plan: {kind:?}, lateral start, phi_step 2 deg, tau too short"), |b| {
            b.iter(|| plan(black_box(lateral), black_box(&config), 0.0).unwrap_err())
        });
    }
    let wave = Disturbance { offset: 0.1, amplitude: 0.05, frequency: 100.0 };
    let plant = Unicycle { d1: wave, d2: wave, ..Default::default() };
    let w = Command { v: 0.5, omega: 0.2 };
    c.bench_function("worst plant step: h = 1e6 s, 100 Hz sinusoids (5e4 substeps)", |b| {
        b.iter(|| plant.step(black_box(Motion::at_rest(PAPER_START)), 0.0, black_box(1e6), w, Vec2::ZERO))
    });
    // lags so short their substeps hit the budget, and ramps that cut the step
    let actuators = Actuators { lag_v: 1e-6, lag_omega: 1e-6, accel_max: 1e-6, alpha_max: 1e-6, ..Actuators::IDEAL };
    let actuated = Unicycle { actuators, ..plant };
    c.bench_function("worst actuated plant step: h = 1e6 s, 100 Hz sinusoids, lags and limits", |b| {
        b.iter(|| actuated.step(black_box(Motion::at_rest(PAPER_START)), 0.0, black_box(1e6), w, Vec2::ZERO))
    });
}

fn estimator_step(c: &mut Criterion) {
    // a sample at every point, 150 ms late at 10 ms steps: each observation updates the
    // filter 15 steps back and replays them
    let (h, w) = (0.01, Command { v: 0.3, omega: 0.2 });
    let spec = EstimatorSpec { period: 0.0, latency: 0.15, sigma_xy: 0.01, sigma_theta: 0.002 };
    let mut estimator = Estimator::new(spec, 0.0, PAPER_START);
    let mut pose = PAPER_START;
    let measured = |n: usize, p: Pose| Pose::new(p.x + 1e-3 * (n % 7) as f64, p.y - 1e-3 * (n % 5) as f64, p.theta);
    for n in 0..100 {
        estimator.observe(n as f64 * h, measured(n, pose));
        estimator.predict(w, h, Turning::UNICYCLE);
        pose = posereg::robot::plant::arc(pose, w.v, w.omega, h, Vec2::ZERO);
    }
    let sample = measured(100, pose);
    c.bench_function("estimator: observe + predict, a new sample 150 ms late at 10 ms steps", |b| {
        b.iter_batched_ref(
            || estimator.clone(),
            |e| {
                e.observe(1.0, black_box(sample));
                e.predict(black_box(w), h, Turning::UNICYCLE);
            },
            criterion::BatchSize::SmallInput,
        )
    });
    // the most steps kept (MAX_STEPS: 1 s late at 0.5 ms steps), then a master's step of
    // 1 s: the next observation's instant is that step's start, so it carries the
    // filter's covariance over every kept step at once before its update
    let spec = EstimatorSpec { latency: 1.0, ..spec };
    let (h, mut t) = (0.5e-3, 0.0);
    let mut estimator = Estimator::new(spec, 0.0, PAPER_START);
    for n in 0..2200 {
        estimator.observe(t, measured(n, PAPER_START));
        estimator.predict(w, h, Turning::UNICYCLE);
        t += h;
    }
    estimator.observe(t, measured(2200, PAPER_START));
    estimator.predict(w, 1.0, Turning::UNICYCLE);
    let sample = measured(2201, PAPER_START);
    let mut trial = estimator.clone();
    trial.observe(t + 1.0, sample);
    trial.predict(w, 1.0, Turning::UNICYCLE);
    assert!(estimator.stored() == MAX_STEPS && trial.stored() <= 2, "{} then {}", estimator.stored(), trial.stored());
    c.bench_function("worst estimator step: 1024 kept steps carried at once, a 1 s step after 0.5 ms ones", |b| {
        b.iter_batched_ref(
            || estimator.clone(),
            |e| {
                e.observe(t + 1.0, black_box(sample));
                e.predict(black_box(w), 1.0, Turning::UNICYCLE);
            },
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group!(
    benches,
    planning,
    shaped,
    obstacles,
    replanning,
    run_in,
    controller_step,
    closed_loop,
    worst_cases,
    estimator_step
);
criterion_main!(benches);
