use posereg::*;
fn main() {
    for (ctrl, gains) in [("PIC", Gains::PAPER_PIC), ("STC", Gains::PAPER_STC)] {
        for (x, y, deg) in [(-2.0, -2.0, 0.0f64), (2.5, -1.5, 90.0), (3.0, 1.0, 180.0), (-3.0, 1.0, -90.0)] {
            for target in [Target::VirtualPoint, Target::Axle] {
            let mut s = Scenario::default();
            s.start = Pose::new(x, y, deg.to_radians());
            s.goal = Pose::new(0.0, 0.0, 90f64.to_radians());
            s.config.gains = gains.scaled(2.0);
            s.config.tau = 15.0; s.duration = 17.0; s.step = 0.001;
            s.config.planner.target = target;
            let o = simulate(&s).unwrap();
            let m = o.summary;
            println!("{ctrl} {x} {y} {deg:5} {target:?}: pos {:.2e} axle {:.3} head {:.2} deg mse {:.2e} {:?} phi {:.0} {:?} L {:.2} max|e| {:.3}", m.end.position, m.end.axle, m.end.heading.to_degrees(), m.mse, m.family, m.phi.to_degrees(), m.direction, m.path_length, m.max_error);
            }
        }
    }
    for (ctrl, gains) in [("PIC", Gains::PAPER_PIC), ("STC", Gains::Stc{k1:0.57,k2:0.05})] {
        for target in [Target::VirtualPoint, Target::Axle] {
        for push in [false, true] {
            let mut s = Scenario::default();
            s.goal = Pose::new(0.0, 0.0, 315f64.to_radians());
            s.plant = Unicycle { d1: Disturbance::constant(0.2), d2: Disturbance::constant(-0.2), ..Default::default() };
            s.config.gains = gains;
            s.config.planner.target = target;
            if push { s.pushes.push(Push{start:10.0,duration:1.0,velocity:Vec2::new(0.0,0.3)}); }
            let o = simulate(&s).unwrap();
            let m = o.summary;
            println!("robot {ctrl} {target:?} push {push}: pos {:.2e} axle {:.3} head {:.2} deg mse {:.2e} {:?} {:?} max|e| {:.3}", m.end.position, m.end.axle, m.end.heading.to_degrees(), m.mse, m.family, m.direction, m.max_error);
        }}
    }
    // STC time-varying
    for (a, f) in [(0.05, 0.05), (0.05, 0.1), (0.1, 0.02)] {
        let mut s = Scenario::default();
        s.config.gains = Gains::PAPER_STC;
        s.plant.d1 = Disturbance{offset:0.1, amplitude:a, frequency:f};
        s.plant.d2 = Disturbance{offset:-0.1, amplitude:a, frequency:f};
        let o = simulate(&s).unwrap();
        let m = o.summary;
        let late = o.trajectory.iter().filter(|r| r.t > 5.0).map(|r| r.e.norm()).fold(0.0, f64::max);
        println!("stc tv a={a} f={f}: pos {:.2e} head {:.2} mse {:.2e} max|e| {:.4} after5s {:.4}", m.end.position, m.end.heading.to_degrees(), m.mse, m.max_error, late);
    }
}
