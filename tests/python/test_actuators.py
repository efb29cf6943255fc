"""The actuators (Unicycle's lags, acceleration and wheel-speed limits) and
PoseRegulator's wheel speeds, through the packed FMUs: closed loops equal to the native
loop of `posereg simulate` to 1e-9, the wheel speeds consistent with the commands, the
lag's step response and its state through an FMU state round trip."""

import json
import math
import subprocess

import pytest

from posereg.fmu import Slave
from posereg.master import PAPER_START, Run, closed_loop, instances, Loop, summary
from posereg.native import check
from posereg.paths import PLANT, POSEREG

LAGGED = {"lag_v": 0.1, "lag_omega": 0.05, "accel_max": 0.5, "alpha_max": 2.0}
WHEELS = {"wheel_radius": 0.08, "track": 0.4}


@pytest.mark.parametrize("controller,plant", [
    (1, LAGGED),
    (2, LAGGED),
    (1, {**LAGGED, "wheel_speed_max": 5.0}),
    (2, {"lag_v": 0.3, "lag_omega": 0.3, "d1_amp": 0.05, "d1_freq": 0.05}),
    (2, {"accel_max": 0.3, "alpha_max": 2.0, **WHEELS, "wheel_speed_max": 8.0}),
], ids=["lags", "lags-stc", "lags-wheels", "lags-sinusoid-stc", "limits-wheels-stc"])
def test_actuated_loops_equal_the_native_loop(controller, plant):
    run = Run(regulator={"controller": controller}, plant={**PAPER_START, **plant})
    s = summary(closed_loop(run))
    print(f"{plant}: axle {s['axle']:.2e} m, heading {s['heading_deg']:+.3f} deg, MSE {s['mse'] * 1e4:.3f} cm2")
    assert s["axle"] < 0.005 and abs(s["heading_deg"]) < 0.5
    check(run, s["final_pose"])


def test_wheel_speeds_give_back_the_commands():
    run = Run(regulator=WHEELS, plant={**PAPER_START, **WHEELS, **LAGGED})
    loop = Loop(run, *instances("wheels"))
    r, b = WHEELS["wheel_radius"], WHEELS["track"]
    worst, turning = 0.0, 0
    while loop.advance():
        v, omega, left, right = loop.regulator.get("v", "omega", "omega_left", "omega_right")
        worst = max(worst, abs(r * (right + left) / 2 - v), abs(r * (right - left) / b - omega))
        turning += (right > left) == (omega > 0) or omega == 0
        assert right - left == pytest.approx(omega * b / r, rel=1e-12, abs=1e-12)
    loop.free()
    assert worst < 1e-12, worst
    assert turning == 3200, "the right wheel is the faster one exactly when turning left"


def test_an_unscoped_wheel_name_sets_both_fmus_in_the_cli():
    def final(*args):
        out = subprocess.run([str(POSEREG), "simulate", "plant.wheel_speed_max=5", *args], capture_output=True,
                             text=True, check=True)
        return json.loads(out.stdout)["final_pose"]

    both = final("regulator.wheel_radius=0.05", "plant.wheel_radius=0.05")
    assert final("wheel_radius=0.05") == both
    assert final("plant.wheel_radius=0.05") == both, "without its own wheel limit the regulator's wheels change no command"
    assert final() != both, "the plant's wheels set its wheel-speed limit"


def test_a_lag_rises_like_one_minus_exp_and_its_state_round_trips():
    plant = Slave(PLANT, "plant")
    plant.set(x0=0.0, y0=0.0, theta0=0.0, d1=0.0, d2=0.0, lag_v=0.25, lag_omega=0.1)
    plant.fmu.setupExperiment(startTime=0.0, stopTime=10.0)
    plant.fmu.enterInitializationMode()
    plant.fmu.exitInitializationMode()
    plant.set(v=0.6, omega=0.4)
    h, worst = 0.01, 0.0
    for k in range(50):
        plant.fmu.doStep(k * h, h)
        t = (k + 1) * h
        v, omega = plant.get("v_actual", "omega_actual")
        worst = max(worst, abs(v - 0.6 * (1 - math.exp(-t / 0.25))), abs(omega - 0.4 * (1 - math.exp(-t / 0.1))))
    assert worst < 1e-12, worst
    saved = plant.fmu.serializeFMUstate(plant.fmu.getFMUstate())
    names = ("x", "y", "theta", "v_actual", "omega_actual")

    def go_on():
        for k in range(50, 100):
            plant.fmu.doStep(k * h, h)
        return plant.get(*names)

    first = go_on()
    plant.fmu.setFMUstate(plant.fmu.deSerializeFMUstate(saved))
    assert plant.get("v_actual")[0] == pytest.approx(0.6 * (1 - math.exp(-0.5 / 0.25)), abs=1e-12)
    assert go_on() == first, "the delivered velocities are part of the serialized state"
    plant.free()
