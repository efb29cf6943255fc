//! The limits: the commands keep them (speeds and rates) over closed loops and for
//! random samples, the integral states hold while they bind, and the planner's check
//! sees the real peaks: with the planner's NOMINAL_STEPS, the peak commands of every
//! assessed candidate of both planners, from a range of starts, are within 1 % of a
//! 4000-step run's, their rates within RATES (the axle shape's closed forms are refined
//! around their local maxima, so a near-cusp's narrow peak is not missed).

use posereg::planning::error::Error as PlanError;
use posereg::planning::options::PLAN_SHARE;
use posereg::planning::planner::NOMINAL_STEPS;
use posereg::planning::reference::{Reference, Shape};
use posereg::robot::command::Command;
use posereg::robot::limits::{Bound, Limits};
use posereg::robot::virtual_point::VirtualPoint;
use posereg::runtime::sim::Record;
use posereg::{plan, simulate, Candidate, Config, ControllerKind, Error, GainSet, Gains, Options, PlannerKind, Pose};
use posereg::{Regulator, Scenario, PAPER_START};
use proptest::prelude::*;
use std::f64::consts::PI;

/// How close NOMINAL_STEPS resolves the rate peaks, of a 4000-step run's: sharper than
/// the speeds', sampled without refinement for the controlled point (worst seen 1.3 %,
/// well inside the plan's headroom, PLAN_SHARE).
const RATES: f64 = 0.02;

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
                let r = Reference { curve: c.curve, shape, ..p.reference.clone() };
                let vp = VirtualPoint { l: config.l, direction: c.spec.pass };
                let (coarse, fine) = (
                    r.peaks(&vp, start.theta, NOMINAL_STEPS, &config.wheels),
                    r.peaks(&vp, start.theta, 4000, &config.wheels),
                );
                let close = |a: f64, b: f64| (a - b).abs() <= 0.01 * b;
                assert!(close(coarse.v, fine.v), "{kind:?} {:?}: v {coarse:?} vs {fine:?}", c.spec);
                assert!(close(coarse.omega, fine.omega), "{kind:?} {:?}: omega {coarse:?} vs {fine:?}", c.spec);
                // the rates: refined for the axle, at the steps for the controlled point
                let near = |a: f64, b: f64| (a - b).abs() <= RATES * b;
                assert!(near(coarse.a, fine.a), "{kind:?} {:?}: a {coarse:?} vs {fine:?}", c.spec);
                assert!(near(coarse.alpha, fine.alpha), "{kind:?} {:?}: alpha {coarse:?} vs {fine:?}", c.spec);
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked}");
}

/// Limits the paper's scenario hits (the first seconds' corrections, at tau = 30 s) but
/// whose plan the planner accepts.
const TIGHT: Limits = Limits { v_max: 0.3, omega_max: 1.0, a_max: 0.5, alpha_max: 3.0, wheel_speed_max: 0.0 };

/// The paper's scenario with `limits` told to the regulator and the same saturation in
/// the plant.
fn limited(gains: Gains, limits: Limits) -> Scenario {
    let mut s = Scenario::default();
    s.config.set_gains(gains);
    s.config.planner.limits = limits;
    s.plant.v_max = limits.v_max;
    s.plant.omega_max = limits.omega_max;
    s
}

/// Whether `b` keeps the limits after `a`, `h` seconds before (to rounding).
fn within(limits: &Limits, a: Option<(Command, f64)>, b: Command) -> bool {
    let le = |x: f64, max: f64| max == 0.0 || x.abs() <= max * (1.0 + 1e-12);
    // a change is a difference of two commands: its rounding is theirs, not the limit's
    let step = |from: f64, to: f64, max: f64| {
        max == 0.0 || (to - from).abs() <= max * (1.0 + 1e-12) + 4.0 * f64::EPSILON * from.abs().max(to.abs())
    };
    let rates = a.is_none_or(|(a, h)| step(a.v, b.v, limits.a_max * h) && step(a.omega, b.omega, limits.alpha_max * h));
    le(b.v, limits.v_max) && le(b.omega, limits.omega_max) && rates
}

/// Whether `w` keeps the wheel-speed limit on the regulator's wheels (to rounding).
fn on_wheels(limits: &Limits, config: &Config, w: Command) -> bool {
    limits.wheel_speed_max == 0.0 || config.wheels.fastest(w) <= limits.wheel_speed_max * (1.0 + 1e-12)
}

#[test]
fn a_regulator_told_the_wheel_limit_reaches_the_goal_within_it() {
    // the plant's wheels (the Pioneer 3-DX's, the regulator's default) at 3 rad/s: the
    // unaware regulator ends 0.74 m and 4.4 deg off (its commands up to 7.8 m/s)
    let mut s = Scenario::default();
    s.plant.actuators.wheel_speed_max = 3.0;
    s.config.planner.limits.wheel_speed_max = 3.0;
    let out = simulate(&s).unwrap();
    assert!(out.trajectory.iter().all(|r| on_wheels(&s.config.planner.limits, &s.config, r.command)));
    let end = out.summary.end;
    assert!(end.position < 5e-3 && end.heading.abs() < 1f64.to_radians(), "{end:?}");
}

#[test]
fn every_command_of_a_closed_loop_keeps_the_limits() {
    let gains = [Gains::PAPER_PIC, Gains::PAPER_STC, GainSet::PAPER.select(ControllerKind::Tracker)];
    for gains in gains.into_iter().chain([GainSet::PAPER.select(ControllerKind::Stabiliser)]) {
        let out = simulate(&limited(gains, TIGHT)).unwrap();
        let h = Scenario::default().step_size;
        let mut previous = None;
        for r in &out.trajectory {
            assert!(within(&TIGHT, previous, r.command), "{gains:?} t = {}: {:?} after {previous:?}", r.t, r.command);
            previous = Some((r.command, h));
        }
        let hit = |r: &Record| r.command.v.abs() >= TIGHT.v_max * (1.0 - 1e-12);
        assert!(out.trajectory.iter().any(hit) || gains.kind() != ControllerKind::Pic, "{gains:?} never at v_max");
    }
}

#[test]
fn held_integrals_reach_the_goal_at_the_limits() {
    // PIC asks up to 3.8 m/s in the first second here; with the integral state running
    // on while the commands are held (no anti-windup) the same loop ends 0.59 m and
    // 159 deg off
    let out = simulate(&limited(Gains::PAPER_PIC, Limits { a_max: 0.0, alpha_max: 0.0, ..TIGHT })).unwrap();
    let end = out.summary.end;
    assert!(end.position < 1e-3 && end.heading.abs() < 0.5f64.to_radians(), "{end:?}");
    let at_limit = out.trajectory.iter().filter(|r| r.command.omega.abs() >= TIGHT.omega_max * (1.0 - 1e-12));
    assert!(at_limit.count() > 10);
}

#[test]
fn limits_that_never_bind_change_nothing_and_the_disturbance_is_rejected() {
    let free = simulate(&Scenario::default()).unwrap();
    let wide = Limits { v_max: 5.0, omega_max: 10.0, a_max: 50.0, alpha_max: 500.0, wheel_speed_max: 100.0 };
    let bounded =
        simulate(&Scenario { config: limited(Gains::PAPER_PIC, wide).config, ..Scenario::default() }).unwrap();
    assert_eq!(free.trajectory, bounded.trajectory);
    assert!(bounded.summary.end.position < 1e-3, "{:?}", bounded.summary.end);
}

#[test]
fn the_planner_refuses_accelerations_over_the_limits_and_names_them() {
    let start = PAPER_START;
    for kind in [PlannerKind::Paper, PlannerKind::HeadingExact] {
        for (bound, limits) in [
            (Bound::A, Limits { a_max: 1e-3, ..Limits::default() }),
            (Bound::Alpha, Limits { alpha_max: 1e-3, ..Limits::default() }),
        ] {
            let config = Config { planner: Options { kind, limits, ..Options::default() }, ..Config::default() };
            let Err(e) = plan(start, &config, 0.0) else { panic!("{kind:?} {bound:?}: a plan") };
            let Error::Plan(PlanError::TauTooShort { minimum_tau, bound: named, .. }) = e else { panic!("{e}") };
            assert_eq!(named, bound, "{kind:?}");
            assert!(e.to_string().contains(bound.name()), "{e}");
            let at = |k: f64| plan(start, &Config { tau: minimum_tau * k, ..config.clone() }, 0.0);
            assert!(matches!(at(0.999), Err(Error::Plan(PlanError::TauTooShort { .. }))), "{kind:?} {bound:?}");
            // the rate peaks scale with 1 / tau^2: the plan fits at minimum_tau and keeps
            // within the planner's share of the limit
            let p = at(1.001).unwrap_or_else(|e| panic!("{kind:?} {bound:?}: {e}"));
            let vp = VirtualPoint { l: config.l, direction: p.chosen.spec.pass };
            let peaks = p.reference.peaks(&vp, start.theta, NOMINAL_STEPS, &config.wheels);
            let peak = if bound == Bound::A { peaks.a } else { peaks.alpha };
            assert!(
                peak <= PLAN_SHARE * limits.of(bound) && peak > 0.99 * PLAN_SHARE * limits.of(bound) / 1.001f64.powi(2)
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn commands_keep_the_limits_anywhere(
        x in -4.0..4.0f64, y in -4.0..4.0f64, theta in -PI..PI, t in -1.0..35.0f64, h in 1e-3..0.1f64,
        stc in any::<bool>(), v_max in 0.0..2.0f64, omega_max in 0.0..5.0f64, a_max in 0.0..5.0f64, alpha_max in 0.0..20.0f64,
        wheel_speed_max in 0.0..20.0f64,
    ) {
        let limits = Limits { v_max, omega_max, a_max, alpha_max, wheel_speed_max };
        let gains = if stc { Gains::PAPER_STC } else { Gains::PAPER_PIC };
        let mut config = Config::default();
        config.set_gains(gains);
        let p = plan(PAPER_START, &config, 0.0).unwrap();
        config.planner.limits = limits;
        let mut regulator = Regulator::new(&config, &p);
        let first = regulator.track(t, &Pose::new(x, y, theta));
        let w0 = regulator.command(&first);
        prop_assert!(within(&limits, None, w0) && on_wheels(&limits, &config, w0));
        regulator.advance(&first, h);
        let next = regulator.track(t + h, &Pose::new(y, x, -theta));
        let w1 = regulator.command(&next);
        prop_assert_eq!(regulator.command(&next), w1);
        prop_assert!(within(&limits, Some((w0, h)), w1), "{:?} after {:?}", w1, w0);
        prop_assert!(on_wheels(&limits, &config, w1));
    }
}
