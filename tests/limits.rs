//! The limits check sees the real peaks: with the planner's NOMINAL_STEPS, the peak
//! commands of every assessed candidate of both planners, from a range of starts, are
//! within 1 % of a 4000-step run's (the axle shape's closed forms are refined around
//! their local maxima, so a near-cusp's narrow peak is not missed).

use posereg::planning::planner::NOMINAL_STEPS;
use posereg::planning::reference::{Reference, Shape};
use posereg::robot::virtual_point::VirtualPoint;
use posereg::{plan, Candidate, Config, Options, PlannerKind, Pose};

#[test]
fn the_peaks_are_resolved() {
    let starts =
        [Pose::new(3.0, 2.0, 3.0), Pose::new(-2.0, -2.0, 0.0), Pose::new(0.5, -4.0, 1.0), Pose::new(4.5, 0.3, -2.5)];
    let mut checked = 0;
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        for (k, start) in starts.into_iter().enumerate() {
            let goal = Pose::new(0.0, 0.0, 0.7 * k as f64);
            let config = Config { goal, planner: Options { kind, ..Options::default() }, ..Config::default() };
            let p = plan(start, &config, 0.0).unwrap();
            for c in p.candidates.iter().filter_map(Candidate::assessed) {
                let shape = match kind {
                    PlannerKind::Paper => Shape::ControlledPoint,
                    PlannerKind::HeadingExact => Shape::Axle { l: config.l },
                };
                let r = Reference { curve: c.curve, shape, ..p.reference };
                let vp = VirtualPoint { l: config.l, direction: c.spec.pass };
                let (coarse, fine) = (r.peaks(&vp, start.theta, NOMINAL_STEPS), r.peaks(&vp, start.theta, 4000));
                let close = |a: f64, b: f64| (a - b).abs() <= 0.01 * b;
                assert!(close(coarse.v, fine.v), "{kind:?} {:?}: v {coarse:?} vs {fine:?}", c.spec);
                assert!(close(coarse.omega, fine.omega), "{kind:?} {:?}: omega {coarse:?} vs {fine:?}", c.spec);
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked}");
}
