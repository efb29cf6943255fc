//! Algorithm 2 (METHOD.md section 7): along every kept candidate, the zero dynamics
//! carry the heading to theta_f's side: forward candidates travel along theta_f at the
//! goal, backward ones against it, and in both the robot ends facing theta_f.
//!
//! The zero dynamics turn the heading towards the tangent at a rate of 1/l per metre,
//! so they can keep up with a path only where l times its curvature stays below 1;
//! a path that turns tighter near the goal leaves the heading behind whatever the
//! direction (the paper's planner is poor there, METHOD.md section 11). The property is
//! checked on the candidates that meet that premise, and the test insists that most do.

use posereg::numerics::geometry::{wrap, Pose};
use posereg::planning::candidate::Verdict;
use posereg::planning::options::{point_goal, Target};
use posereg::planning::path::Curve;
use posereg::planning::reference::{Polynomial, Reference, Shape};
use posereg::robot::virtual_point::VirtualPoint;
use posereg::{plan, Candidate, Config, PlannerKind};
use proptest::prelude::*;
use std::f64::consts::PI;

const L: f64 = 0.1;
/// How far from theta_f (deg) the zero dynamics may leave the heading along a gentle
/// candidate: the right direction ends near theta_f (worst seen 37.8 deg), the wrong one
/// would end near theta_f + 180 deg.
const FACING: f64 = 45.0;

fn gentle(curve: &Curve) -> bool {
    (0..=400).all(|k| L * curve.curvature(k as f64 / 400.0).abs() <= 0.9)
}

/// (kept candidates meeting the premise, kept candidates, largest final heading error in deg)
fn check(start: Pose, theta_f: f64, target: Target) -> Result<(usize, usize, f64), TestCaseError> {
    let goal = Pose::new(0.0, 0.0, theta_f);
    let mut config = Config { goal, l: L, ..Config::default() };
    config.planner.target = target;
    config.planner.kind = PlannerKind::Paper;
    let p = plan(start, &config, 0.0).map_err(|e| TestCaseError::fail(format!("{start:?} to {goal:?}: {e}")))?;
    let kept: Vec<_> =
        p.candidates.iter().filter_map(Candidate::assessed).filter(|c| c.verdict == Verdict::Admissible).collect();
    let (mut checked, mut worst) = (0, 0.0f64);
    for c in kept.iter().filter(|c| gentle(&c.curve)) {
        checked += 1;
        let pass = c.spec.pass;
        let reference = Reference {
            curve: c.curve,
            goal: point_goal(&goal, L, pass, target),
            shape: Shape::ControlledPoint,
            direction: pass,
            t0: 0.0,
            tau: 30.0,
            law: Polynomial::Quintic.into(),
        };
        let theta_end = reference.nominal(&VirtualPoint { l: L, direction: pass }, start.theta, 4000, |_, _, _| {});
        let off = wrap(theta_end - theta_f).to_degrees();
        worst = worst.max(off.abs());
        prop_assert!(
            off.abs() < FACING,
            "{:?} {:?} phi {:?}: heading ends at {:.1} deg, goal {:.1} deg",
            c.spec.family,
            pass,
            c.spec.phi,
            theta_end.to_degrees(),
            theta_f.to_degrees()
        );
    }
    Ok((checked, kept.len(), worst))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn kept_candidates_end_on_the_goal_headings_side(
        r in 1.0..6.0f64, bearing in -PI..PI, theta0 in -PI..PI, theta_f in -PI..PI, axle in any::<bool>(),
    ) {
        let start = Pose::new(r * bearing.cos(), r * bearing.sin(), theta0);
        check(start, theta_f, if axle { Target::Axle } else { Target::VirtualPoint })?;
    }
}

#[test]
fn most_kept_candidates_meet_the_premise() {
    let (mut checked, mut kept, mut worst) = (0, 0, 0.0f64);
    for i in 0..12 {
        for j in 0..12 {
            let bearing = i as f64 * PI / 6.0 + 0.1;
            let start = Pose::new(3.0 * bearing.cos(), 3.0 * bearing.sin(), j as f64 * 0.5);
            let (c, k, w) = check(start, j as f64 * PI / 6.0 - 1.0, Target::Axle).unwrap();
            checked += c;
            kept += k;
            worst = worst.max(w);
        }
    }
    println!("{checked} of {kept} kept candidates are gentle; their headings end within {worst:.2} deg");
    assert!(kept > 1000 && checked * 2 > kept, "{checked} of {kept} kept candidates are gentle");
}
