"""The paper's scenarios (the paper's planner, planner = 0) through the two FMUs with an
explicit fmpy master, with the same tolerances, and each matched against `posereg
simulate` to 1e-9."""

import math

import pytest

from posereg.master import PAPER_START, GoalChange, Push, Run, closed_loop, summary
from posereg.native import check

DEG = math.pi / 180


def report(label, s):
    print(f"{label}: position {s['position']:.2e} m, axle {s['axle']:.2e} m, heading {s['heading_deg']:+.2f} deg, "
          f"MSE {s['mse'] * 1e4:.3f} cm2, family {s['family']}, phi {s['phi'] / DEG:.0f} deg, direction {s['direction']}")


@pytest.mark.parametrize("controller", [1, 2])
@pytest.mark.parametrize("goal_deg", [0, 150, 220, 315])
def test_same_start_four_goals(controller, goal_deg):
    run = Run(regulator={"planner": 0, "controller": controller, "theta_goal": goal_deg * DEG, "target": 0},
              plant=PAPER_START)
    s = summary(closed_loop(run))
    report(f"controller {controller} goal {goal_deg}", s)
    assert s["position"] < 0.01
    assert s["mse"] < 10e-4
    assert abs(s["heading_deg"]) < 5
    assert s["family"] in (3, 4), "a cubic path"
    assert s["direction"] == (-1 if goal_deg == 0 else 1)
    check(run, s["final_pose"])


@pytest.mark.parametrize("controller", [1, 2])
@pytest.mark.parametrize("start", [(-2, -2, 0), (2.5, -1.5, 90), (3, 1, 180), (-3, 1, -90)])
def test_one_goal_four_starts_at_1ms(controller, start):
    gains = {"kp": 3.0, "ki": 3.0} if controller == 1 else {"k1": 1.2, "k2": 0.06}
    run = Run(regulator={"planner": 0, "controller": controller, "theta_goal": 90 * DEG, "tau": 15.0, "target": 0,
                         **gains},
              plant={"x0": start[0], "y0": start[1], "theta0": start[2] * DEG, "d1": 0.1, "d2": -0.1},
              step=0.001, stop=17.0)
    s = summary(closed_loop(run))
    report(f"controller {controller} start {start}", s)  # heading errors reported, not asserted
    assert s["position"] < 0.01
    assert s["mse"] < 10e-4
    check(run, s["final_pose"])


@pytest.mark.parametrize("controller,gains", [(1, {}), (2, {"k1": 0.57, "k2": 0.05})])
def test_real_robot_push(controller, gains):
    run = Run(regulator={"planner": 0, "controller": controller, "theta_goal": 315 * DEG, **gains},
              plant={**PAPER_START, "d1": 0.2, "d2": -0.2}, pushes=[Push(10.0, 1.0, 0.0, 0.3)])
    s = summary(closed_loop(run))
    report(f"real robot, controller {controller}", s)
    assert s["position"] < 0.01
    assert abs(s["heading_deg"]) < 5
    assert s["max_error"] > 0.05, "the push throws the robot off the path"
    check(run, s["final_pose"])


@pytest.mark.parametrize("goal_deg", [0, 150, 220, 315])
def test_stc_time_varying_disturbances(goal_deg):
    wave = {"d1_amp": 0.05, "d1_freq": 0.05, "d2_amp": 0.05, "d2_freq": 0.05}
    run = Run(regulator={"planner": 0, "controller": 2, "theta_goal": goal_deg * DEG, "target": 0},
              plant={**PAPER_START, **wave})
    loop = closed_loop(run)
    s = summary(loop)
    report(f"STC time-varying, goal {goal_deg}", s)
    assert s["max_error"] < 0.025
    assert max(math.hypot(r[10], r[11]) for r in loop.rows if r[0] >= 30.0) < 0.001
    assert s["position"] < 0.01 and abs(s["heading_deg"]) < 5
    check(run, s["final_pose"])


def test_default_scenario_puts_the_axle_on_the_goal():
    run = Run()
    s = summary(closed_loop(run))
    report("defaults (heading-exact planner)", s)
    assert s["axle"] < 0.005 and abs(s["heading_deg"]) < 0.5
    check(run, s["final_pose"])


def at(loop, t):
    """The row of the communication point nearest to t."""
    return min(loop.rows, key=lambda r: abs(r[0] - t))


def pose_errors(row, x, y, theta):
    return math.hypot(row[1] - x, row[2] - y), abs(math.remainder(row[3] - theta, 2 * math.pi)) / DEG


@pytest.mark.parametrize("controller", [1, 2])
def test_a_goal_changed_at_10_s_is_reached_at_tau(controller):
    # x_goal, y_goal, theta_goal and tau are tunable: set between steps, planned to at once
    run = Run(regulator={"controller": controller}, plant=PAPER_START,
              goal_changes=[GoalChange(10.0, 0.5, -0.5, 90 * DEG, 30.0)])
    loop = closed_loop(run)
    position, heading = pose_errors(at(loop, 30.0), 0.5, -0.5, 90 * DEG)
    print(f"controller {controller}: the changed goal at tau within {position:.2e} m, {heading:.3f} deg")
    assert position < 0.005 and heading < 0.5
    assert summary(loop)["axle"] < 0.005, "the summary measures to the changed goal"
    check(run, loop.pose)


@pytest.mark.parametrize("controller", [1, 2])
def test_waypoints_set_as_text_are_reached_at_their_times(controller):
    run = Run(regulator={"controller": controller, "waypoints": "0.7,-0.5,-90,10; 2.5,0.5,0,20"}, plant=PAPER_START)
    loop = closed_loop(run)
    for t, x, y, theta in [(10.0, 0.7, -0.5, -90 * DEG), (20.0, 2.5, 0.5, 0.0), (30.0, 0.0, 0.0, 0.0)]:
        position, heading = pose_errors(at(loop, t), x, y, theta)
        print(f"controller {controller}, t = {t}: within {position:.2e} m, {heading:.3f} deg")
        assert position < 0.01 and heading < 1
    check(run, loop.pose)
