//! Speed targets of the core (issue: planning <= 50 us, controller step <= 200 ns,
//! a 30 s closed loop at 10 ms <= 2 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use posereg::controller::Sample;
use posereg::virtual_point::VirtualPoint;
use posereg::{paper, plan, simulate, Config, Controller, Direction, Gains, Pose, Vec2};
use std::hint::black_box;

fn planning(c: &mut Criterion) {
    let config = Config { goal: Pose::new(0.0, 0.0, 150f64.to_radians()), ..Config::default() };
    c.bench_function("plan: paper start, 40 candidates a pass", |b| {
        b.iter(|| plan(black_box(paper::START), black_box(&config), 0.0).unwrap())
    });
}

fn controller_step(c: &mut Criterion) {
    let vp = VirtualPoint { l: 0.1, direction: Direction::Forward };
    let sample = Sample { theta: 0.4, e: Vec2::new(0.01, -0.02), z_d_dot: Vec2::new(0.1, 0.05) };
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
    let mut scenario = paper::four_goals(150.0, Gains::PAPER_PIC);
    scenario.stop_time = 30.0;
    c.bench_function("closed loop: 30 s at 10 ms, PIC", |b| b.iter(|| simulate(black_box(&scenario)).unwrap()));
}

criterion_group!(benches, planning, controller_step, closed_loop);
criterion_main!(benches);
