"""PoseRegulator's estimate of the pose (its pose_* parameters) and its replanning, through
the packed FMUs: with the defaults the estimate is the input itself; told the sensor's
specs, the FMUs' loop through PoseSensor.fmu is the native loop's (`posereg simulate`
with the same sensor), the estimate is closer to the truth than the measurement, and the
goal is reached; replanning gives the native run too."""

import math

import pytest

from posereg import native, setups
from posereg.master import POSE, Loop, Push, Run, instances, sensor_instance

ESTIMATE = ("x_est", "y_est", "theta_est", "d1_est", "d2_est", "omega_gain_error_est")
PAPER = {"d1": 0.1, "d2": -0.1}


def loop_with_estimates(run):
    """The run through the FMUs, with (truth, measured, estimate, d estimate, omega gain
    error estimate) at each point.
    It reads the regulator's outputs after each step, before the master sets the new pose
    inputs, as a careless master would: a replan decided on those stale inputs must not
    stick (the step adopts only the one of the inputs it steps with)."""
    regulator, plant = instances()
    sensor = None if run.sensor is None else sensor_instance()
    loop = Loop(run, regulator, plant, record=False, sensor=sensor)
    rows = []
    while True:
        truth = plant.get(*POSE)
        more = loop.advance()
        measured = regulator.get(*POSE)
        estimate = regulator.get(*ESTIMATE)
        rows.append((truth, measured, estimate[:3], estimate[3:5], estimate[5]))
        if not more:
            break
    loop.finish()
    loop.free()
    return loop, rows


def test_with_the_defaults_the_estimate_is_the_input():
    _, rows = loop_with_estimates(Run(plant=PAPER))
    for truth, measured, estimate, d, gain_error in rows:
        assert estimate == measured and d == [0.0, 0.0] and gain_error == 0.0


RUNS = {
    "gps told": Run(regulator=setups.told("gps"), plant=PAPER, sensor=setups.sensor("gps", 3)),
    "mocap told": Run(regulator={**setups.told("mocap"), "controller": 2}, plant=PAPER, sensor=setups.sensor("mocap", 4)),
    "replanning after a push": Run(regulator={"replan_period": 1.0, "replan_error": 0.02, "theta_goal": 2.6},
                                   plant=PAPER, pushes=[Push(10.0, 1.0, 0.0, 0.2)]),
}


@pytest.mark.parametrize("name", RUNS)
def test_the_fmus_loop_is_the_native_loop(name):
    run = RUNS[name]
    loop, _ = loop_with_estimates(run)
    reference = native.check(run, list(loop.pose))
    x, y, theta = loop.pose
    print(f"{name}: axle {math.hypot(x, y) * 1e3:.3f} mm, native replans {reference['summary'].get('replans', 0)}")


def test_the_estimate_is_closer_to_the_truth_than_the_measurement():
    _, rows = loop_with_estimates(RUNS["gps told"])

    def rms(pick):
        return math.sqrt(sum(math.dist(r[0][:2], pick(r)[:2]) ** 2 for r in rows) / len(rows))
    measured, estimated = rms(lambda r: r[1]), rms(lambda r: r[2])
    (d1, d2), gain_error = rows[-1][3:]
    print(f"GPS + compass: RMS position error measured {measured * 1e3:.2f} mm, estimated {estimated * 1e3:.2f} mm; "
          f"d estimated ({d1:.4f}, {d2:.4f}), omega gain error {gain_error:.4f}")
    assert estimated < 0.5 * measured
    assert d1 == pytest.approx(0.1, abs=0.03) and d2 == pytest.approx(-0.1, abs=0.03)
    # the unicycle turns at exactly omega: the gain error learnt is small beside its prior (0.1)
    assert abs(gain_error) < 0.02
