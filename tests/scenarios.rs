//! The paper's scenarios (METHOD.md section 12) through the native closed loop.
//! Run with `--nocapture` to see the measured errors.

use posereg::{paper, simulate, Direction, Family, Gains, Scenario, Target};

const CONTROLLERS: [(&str, Gains); 2] = [("PIC", Gains::PAPER_PIC), ("STC", Gains::PAPER_STC)];

fn run(label: &str, s: &Scenario) -> posereg::sim::Summary {
    let m = simulate(s).unwrap_or_else(|e| panic!("{label}: {e}")).summary;
    println!(
        "{label}: position error {:.2e} m (axle {:.2e} m), heading error {:+.2} deg, MSE {:.3} cm^2, {} phi {:.0} deg {:?}",
        m.end.position,
        m.end.axle,
        m.end.heading.to_degrees(),
        m.mse * 1e4,
        m.family.name(),
        m.phi.to_degrees(),
        m.direction
    );
    m
}

#[test]
fn same_start_four_goals() {
    for (name, gains) in CONTROLLERS {
        for goal in paper::FOUR_GOALS_DEG {
            let m = run(&format!("{name} goal {goal} deg"), &paper::four_goals(goal, gains));
            assert!(m.end.position < 0.01, "position error {}", m.end.position);
            assert!(m.mse < 10e-4, "MSE {} m^2", m.mse);
            assert!(m.end.heading.to_degrees().abs() < 5.0, "heading error {}", m.end.heading.to_degrees());
            assert!(matches!(m.family, Family::Cy | Family::Cx), "cubic expected, got {:?}", m.family);
            let backward = goal == 0.0;
            assert_eq!(m.direction == Direction::Backward, backward, "goal {goal}: {:?}", m.direction);
        }
    }
}

#[test]
fn one_goal_four_starts_fast() {
    // heading errors are reported, not asserted: the paper's planner is poor on two of these
    for (name, gains) in CONTROLLERS {
        for start in paper::FOUR_STARTS {
            let m = run(&format!("{name} start {start:?}"), &paper::four_starts(start, gains));
            assert!(m.end.position < 0.01, "position error {}", m.end.position);
            assert!(m.mse < 10e-4, "MSE {} m^2", m.mse);
        }
    }
}

#[test]
fn real_robot_with_a_push() {
    for (name, gains) in [("PIC", Gains::PAPER_PIC), ("STC", paper::ROBOT_STC)] {
        for target in [Target::Axle, Target::VirtualPoint] {
            let mut s = paper::real_robot(gains);
            s.config.planner.target = target;
            let m = run(&format!("{name} real robot, target {target:?}"), &s);
            assert!(m.end.position < 0.01, "position error {}", m.end.position);
            assert!(m.end.heading.to_degrees().abs() < 5.0, "heading error {}", m.end.heading.to_degrees());
            assert!(m.max_error > 0.05, "the push must throw the robot off the path: max |e| {}", m.max_error);
        }
    }
}

#[test]
fn default_scenario_reaches_the_pose_with_the_axle_on_the_goal() {
    let m = run("default", &Scenario::default());
    assert!(m.end.axle < 0.01 && m.end.heading.to_degrees().abs() < 5.0);
}
