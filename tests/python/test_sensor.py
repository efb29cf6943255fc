"""PoseSensor.fmu between Unicycle.fmu and PoseRegulator.fmu, Gauss-Seidel (plant pose ->
sensor -> regulator -> plant commands -> doStep all): the ideal sensor (its defaults)
changes nothing, a motion-capture-grade one still reaches the goal; its noise has the
core's bits, and a bad parameter is refused by name."""

import math
import struct

import pytest
from fmpy.fmi1 import FMICallException

from posereg import setups
from posereg.fmu import Slave
from posereg.master import POSE, Run, closed_loop
from posereg.paths import PLANT, REGULATOR, SENSOR

MEASURED = ("x_meas", "y_meas", "theta_meas")
# 1 mm, 0.1 deg, 100 Hz, 20 ms, the vehicle table's motion capture, with seed 7
MOTION_CAPTURE = setups.sensor("mocap", 7)


def sensed_loop(sensor_parameters, run=Run()):
    """The final plant pose of `run` with the sensor between plant and regulator."""
    reg, plant, sensor = Slave(REGULATOR, "regulator"), Slave(PLANT, "plant"), Slave(SENSOR, "sensor")
    reg.set(**run.regulator)
    plant.set(**run.plant)
    sensor.set(**sensor_parameters)
    for s in (reg, plant, sensor):
        s.fmu.setupExperiment(startTime=run.start, stopTime=run.stop)
        s.fmu.enterInitializationMode()

    def measure():
        sensor.set(**dict(zip(POSE, plant.get(*POSE))))
        reg.set(**dict(zip(POSE, sensor.get(*MEASURED))))

    measure()
    for s in (plant, sensor, reg):
        s.fmu.exitInitializationMode()
    steps = round((run.stop - run.start) / run.step)
    for k in range(steps):
        t = run.start + k * run.step
        measure()
        plant.set(**dict(zip(("v", "omega"), reg.get("v", "omega"))))
        for s in (sensor, reg, plant):
            s.fmu.doStep(t, run.step)
    pose = plant.get(*POSE)
    for s in (reg, plant, sensor):
        s.free()
    return pose


def test_the_ideal_sensor_changes_nothing():
    without = closed_loop(Run(), record=False).pose
    with_sensor = sensed_loop({})
    print(f"final pose without the sensor {list(without)}, with it {with_sensor}")
    assert with_sensor == pytest.approx(list(without), abs=1e-12)


def test_motion_capture_still_reaches_the_goal():
    x, y, theta = sensed_loop(MOTION_CAPTURE)
    axle, heading = math.hypot(x, y), math.degrees(math.remainder(theta, 2 * math.pi))
    print(f"motion capture (1 mm, 0.1 deg, 100 Hz, 20 ms): axle {axle * 1e3:.3f} mm, heading {heading:+.3f} deg")
    assert axle < 5e-3
    assert abs(heading) < 1.0
    # and the noise did act: the run differs from the ideal one
    assert (x, y, theta) != pytest.approx(list(closed_loop(Run(), record=False).pose), abs=1e-9)


def test_the_fmu_draws_the_cores_bits():
    # tests/sensor.rs pins the first noisy sample of seed 5 with the true pose x = t
    sensor = Slave(SENSOR, "sensor")
    sensor.set(sigma_xy=0.1, sigma_theta=0.1, dropout=0.2, seed=5)
    sensor.fmu.setupExperiment(startTime=0.0)
    sensor.fmu.enterInitializationMode()
    sensor.fmu.exitInitializationMode()
    for k in range(2):
        t = 0.01 * k
        sensor.set(x=t, y=2 * t, theta=-t)
        x = sensor.get("x_meas")[0]
        sensor.fmu.doStep(t, 0.01)
    assert struct.pack("<d", x) == struct.pack("<Q", 0xbfc0_9e8f_ad0d_edf6)
    sensor.free()


@pytest.mark.parametrize("name,value,rule", [("dropout", 1.0, "[0, 1)"), ("sigma_xy", -1e-3, "[0, 1000] m"),
                                             ("latency", 1.5, "[0, 1] s"), ("seed", -1, "[0, 2147483647]")])
def test_bad_parameters_are_refused_by_name(name, value, rule, capsys):
    # fmpy's printing logger
    sensor = Slave(SENSOR, "sensor")
    with pytest.raises(FMICallException):
        sensor.set(**{name: value})
    out = capsys.readouterr().out
    assert f"'{name}': invalid parameter {name} = " in out and rule in out, out
    sensor.fmu.freeInstance()


def test_the_masters_sensor_loop_is_this_one():
    """master.Loop with `Run(sensor=...)` steps as `sensed_loop` does, bit for bit."""
    assert list(closed_loop(Run(sensor=MOTION_CAPTURE), record=False).pose) == sensed_loop(MOTION_CAPTURE)
