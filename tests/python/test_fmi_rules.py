"""The rules a real FMU follows (FMI.md): state machine, GUID check, bad input refused
with a message that names it, outputs in initialization mode, FMU state round trips,
reset, variable steps, logging. Messages arrive through fmpy's default logger, which
prints them to stdout."""

import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from posereg.fmu import Slave, unpacked
from posereg.paths import PLANT, REGULATOR

DEG = math.pi / 180
START = {"x": 3.0, "y": 2.0, "theta": math.pi}


def initialized(**parameters):
    """A regulator planned from the paper's start, at t = 0."""
    reg = Slave(REGULATOR, "reg")
    reg.set(**parameters)
    reg.fmu.setupExperiment(startTime=0.0, stopTime=32.0)
    reg.fmu.enterInitializationMode()
    reg.set(**START)
    reg.fmu.exitInitializationMode()
    return reg


def fails(call, capsys, *fragments):
    with pytest.raises(FMICallException):
        call()
    out = capsys.readouterr().out
    for fragment in fragments:
        assert fragment in out, out
    return out


def test_calls_out_of_sequence_are_refused(capsys):
    reg = Slave(REGULATOR, "reg")
    fails(lambda: reg.fmu.doStep(0.0, 0.01), capsys, "[ERROR] fmi2DoStep: illegal call sequence")
    reg.fmu.reset()
    fails(lambda: reg.fmu.exitInitializationMode(), capsys, "illegal call sequence")
    reg.fmu.reset()
    fails(lambda: reg.get("v"), capsys, "fmi2GetReal: illegal call sequence")
    reg.fmu.freeInstance()


def test_a_wrong_guid_is_refused(capsys):
    md, directory = unpacked(REGULATOR)
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=directory,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="wrong")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate()
    assert "GUID mismatch" in capsys.readouterr().out
    fmu.freeLibrary()


def test_bad_parameters_are_named(capsys):
    reg = Slave(REGULATOR, "reg")
    fails(lambda: reg.set(controller=5), capsys, "invalid option controller = 5")
    reg.fmu.freeInstance()
    # refused when set, open bounds included, with the rule in the message; the value stays
    for name, value, message in [("l", 0.0, "invalid parameter l = 0: it must be a number in [1e-4, 100] m"),
                                 ("tau", -1.0, "invalid parameter tau = -1"),
                                 ("lookahead", 1.0, "invalid parameter lookahead = 1: it must be a number in (0, 1)"),
                                 ("phi_step", 0.0, "invalid parameter phi_step = 0"),
                                 ("k1", -1.0, "invalid parameter k1 = -1"),
                                 ("ky", -1.0, "invalid parameter ky = -1"),
                                 ("h_theta", 2e4, "invalid parameter h_theta = 20000"),
                                 ("pose_latency", 1.5, "invalid parameter pose_latency = 1.5: it must be a number in "
                                                       "[0, 1] s"),
                                 ("pose_sigma_xy", -1.0, "invalid parameter pose_sigma_xy = -1"),
                                 ("replan_period", -1.0, "invalid parameter replan_period = -1"),
                                 ("a_max", -1.0, "invalid parameter a_max = -1")]:
        reg = Slave(REGULATOR, "reg")
        fails(lambda: reg.set(**{name: value}), capsys, f"[ERROR] fmi2SetReal: '{name}': {message}")
        reg.fmu.reset()
        reg.fmu.enterInitializationMode()
        assert reg.get(name) == [float(reg.variables[name].start)], "the refused value was not taken"
        reg.fmu.freeInstance()
    plant = Slave(PLANT, "plant")
    fails(lambda: plant.set(d1_freq=-1.0), capsys, "invalid parameter d1_freq = -1: it must be a number in [0, 100] Hz")
    plant.fmu.freeInstance()


def test_planning_failures_are_errors_not_nan(capsys):
    # the first communication point decides (a master may set its inputs only then): the
    # outputs hold still until it, and its step is the error, naming the cause
    for parameters, pose, cause in [({}, {"x": 0.0, "y": 0.0, "theta": 1.0}, "the start is already on the goal"),
                                    ({"v_max": 0.1}, START, "tau = 30 s is too short")]:
        reg = Slave(REGULATOR, "reg")
        reg.set(**parameters)
        reg.fmu.setupExperiment(startTime=0.0)
        reg.fmu.enterInitializationMode()
        reg.set(**pose)
        reg.fmu.exitInitializationMode()
        assert reg.get("v", "omega", "family") == [0.0, 0.0, 0]
        fails(lambda: reg.fmu.doStep(0.0, 0.01), capsys, cause)
        reg.fmu.freeInstance()


def test_non_finite_inputs_are_refused(capsys):
    reg = initialized()
    fails(lambda: reg.set(x=float("nan")), capsys, "'x': NaN is not a finite number")
    reg.fmu.freeInstance()


def test_fixed_parameters_cannot_change_after_initialization(capsys):
    reg = initialized()
    fails(lambda: reg.set(kp=2.0), capsys, "parameter 'kp' is fixed")
    reg.fmu.freeInstance()


def test_outputs_cannot_be_set(capsys):
    reg = initialized()
    fails(lambda: reg.set(v=1.0), capsys, "'v' is an output")
    reg.fmu.freeInstance()


def test_outputs_in_initialization_mode_follow_the_inputs_of_that_moment(capsys):
    reg = Slave(REGULATOR, "reg")
    reg.fmu.setupExperiment(startTime=0.0)
    reg.fmu.enterInitializationMode()
    # a pose on the goal (0, 0, 0): nothing to plan yet, the outputs hold still
    reg.set(x=0.0, y=0.0, theta=0.0)
    assert reg.get("v", "omega", "family") == [0.0, 0.0, 0]
    assert "[WARNING] outputs hold still" in capsys.readouterr().out
    reg.set(**START)
    z1, z2, family, direction = reg.get("z1", "z2", "family", "direction")
    assert (family, direction) == (3, -1)  # the default scenario's plan: C_y, backward
    assert (z1, z2) == pytest.approx((3.1, 2.0))
    reg.fmu.exitInitializationMode()
    assert reg.get("z1", "family") == pytest.approx([3.1, 3])
    reg.fmu.freeInstance()


def steps(reg, t0, n, h=0.01):
    """n steps with a fixed pose input; the commands along the way."""
    out = []
    for k in range(n):
        reg.set(x=3.0 - 0.001 * k, y=2.0, theta=math.pi)
        out.append(reg.get("v", "omega"))
        reg.fmu.doStep(t0 + k * h, h)
    return out


@pytest.mark.parametrize("settings", [{}, {"replan_period": 0.5, "pose_sigma_xy": 0.01, "pose_period": 0.1,
                                             "pose_latency": 0.05}], ids=["defaults", "replanning and estimate"])
def test_fmu_state_round_trips_exactly(settings):
    reg = initialized(controller=2, **settings)
    steps(reg, 0.0, 100)
    state = reg.fmu.getFMUstate()
    first = steps(reg, 1.0, 100)
    reg.fmu.setFMUstate(state)
    assert steps(reg, 1.0, 100) == first
    data = reg.fmu.serializeFMUstate(state)
    reg.fmu.freeFMUstate(state)
    restored = reg.fmu.deSerializeFMUstate(data)
    reg.fmu.setFMUstate(restored)
    assert steps(reg, 1.0, 100) == first
    reg.fmu.freeFMUstate(restored)
    reg.fmu.freeInstance()


def test_serialized_state_of_another_fmu_is_refused(capsys):
    plant = Slave(PLANT, "plant")
    plant.fmu.enterInitializationMode()
    data = plant.fmu.serializeFMUstate(plant.fmu.getFMUstate())
    reg = initialized()
    fails(lambda: reg.fmu.deSerializeFMUstate(data), capsys, "does not belong to this FMU")
    reg.fmu.freeInstance()
    plant.fmu.freeInstance()


def test_reset_returns_to_start_values():
    reg = initialized(controller=2, theta_goal=150 * DEG)
    first = steps(reg, 0.0, 50)
    reg.fmu.reset()
    reg.set(controller=2, theta_goal=150 * DEG)
    reg.fmu.setupExperiment(startTime=0.0)
    reg.fmu.enterInitializationMode()
    reg.set(**START)
    reg.fmu.exitInitializationMode()
    assert steps(reg, 0.0, 50) == first
    reg.fmu.reset()
    reg.fmu.enterInitializationMode()
    assert reg.get("controller", "kp") == [1, 1.5], "start values again"
    reg.fmu.freeInstance()


def test_communication_points_are_checked(capsys):
    reg = initialized()
    fails(lambda: reg.fmu.doStep(0.5, 0.01), capsys, "communication point 0.5 is not the instance's time 0")
    reg.fmu.freeInstance()
    reg = initialized()
    fails(lambda: reg.fmu.doStep(0.0, -0.01), capsys, "step size -0.01 must be a positive")
    reg.fmu.freeInstance()
    reg = initialized()
    fails(lambda: reg.fmu.doStep(0.0, 40.0), capsys, "would pass the stop time 32")
    reg.fmu.freeInstance()


def test_variable_step_sizes():
    plant = Slave(PLANT, "plant")
    reg = Slave(REGULATOR, "reg")
    for s in (plant, reg):
        s.fmu.setupExperiment(startTime=0.0, stopTime=32.0)
        s.fmu.enterInitializationMode()
    reg.set(**dict(zip(("x", "y", "theta"), plant.get("x", "y", "theta"))))
    for s in (plant, reg):
        s.fmu.exitInitializationMode()
    t, k = 0.0, 0
    while t < 32.0 - 1e-9:
        h = min((0.005, 0.01, 0.02)[k % 3], 32.0 - t)
        pose = plant.get("x", "y", "theta")
        reg.set(x=pose[0], y=pose[1], theta=pose[2])
        v, omega = reg.get("v", "omega")
        plant.set(v=v, omega=omega)
        reg.fmu.doStep(t, h)
        plant.fmu.doStep(t, h)
        t, k = t + h, k + 1
    x, y, theta = plant.get("x", "y", "theta")
    assert math.hypot(x, y) < 0.01 and abs(math.remainder(theta, 2 * math.pi)) < 5 * DEG
    assert plant.fmu.getRealStatus(2) == pytest.approx(32.0)  # fmi2LastSuccessfulTime
    for s in (reg, plant):
        s.free()


def test_planning_is_logged_when_logging_is_on(capsys):
    reg = Slave(REGULATOR, "reg", logging_on=True)
    reg.fmu.enterInitializationMode()
    reg.set(**START)
    reg.fmu.exitInitializationMode()
    assert "[OK] planned when initialization ended from (3, 2, 3.14" in capsys.readouterr().out
    fails(lambda: reg.fmu.setDebugLogging(True, ["logNothing"]), capsys, "unknown log category 'logNothing'")
    reg.fmu.freeInstance()


def test_unsupported_functions_return_errors(capsys):
    reg = initialized()
    fails(lambda: reg.fmu.getDirectionalDerivative([21], [18], [1.0]), capsys, "not provided")
    reg.fmu.freeInstance()


def test_a_state_of_the_other_fmu_is_refused_without_being_read(capsys):
    plant = Slave(PLANT, "plant")
    state = plant.fmu.getFMUstate()
    reg = initialized()
    fails(lambda: reg.fmu.setFMUstate(state), capsys, "was not handed out by this instance")
    fails(lambda: reg.fmu.freeFMUstate(state), capsys, "was not handed out by this instance")
    reg.fmu.freeInstance()
    plant.fmu.freeFMUstate(state)
    plant.fmu.freeInstance()


def test_a_pose_far_off_the_plan_gets_a_warning_and_a_clipped_correction(capsys):
    # the paper's planner: its path starts at the controlled point, so the clean run's
    # integral increments stay small and the comparison below is sharp
    clean, glitched = initialized(planner=0), initialized(planner=0)
    steps(clean, 0.0, 100)
    steps(glitched, 0.0, 100)
    capsys.readouterr()
    glitched.set(x=1e5, y=2.0, theta=math.pi)
    v, omega = glitched.get("v", "omega")
    assert "the correction is clipped to 1 m and the integral state holds" in capsys.readouterr().out
    assert math.isfinite(v) and math.isfinite(omega) and abs(v) < 5 and abs(omega) < 50
    glitched.fmu.doStep(1.0, 0.01)
    clean.set(x=3.0 - 0.1, y=2.0, theta=math.pi)
    clean.fmu.doStep(1.0, 0.01)
    # the integral held over the glitch: the two differ by the clean run's one integral
    # increment (~1e-3), where a wound-up integral (ki h 1e5 m) would be off by ~1e3
    for s in (clean, glitched):
        s.set(x=2.9, y=2.0, theta=math.pi)
    a, b = clean.get("v", "omega"), glitched.get("v", "omega")
    assert a == pytest.approx(b, abs=1e-2), (a, b)
    for s in (clean, glitched):
        s.fmu.freeInstance()


def test_extreme_values_are_refused_where_they_are_set(capsys):
    reg = Slave(REGULATOR, "reg")
    for name, value in [("kp", 1e305), ("l", 1e-308), ("x_goal", 1e308), ("phi_step", 1e-9), ("tau", 1e-300)]:
        fails(lambda: reg.set(**{name: value}), capsys, f"'{name}': invalid parameter {name} =")
        reg.fmu.reset()
    reg.fmu.enterInitializationMode()
    fails(lambda: reg.set(x=1e154), capsys, "'x': invalid parameter x = ")
    reg.fmu.freeInstance()
    plant = Slave(PLANT, "plant")
    for name, value in [("d2", 1e308), ("d1_freq", 1e308)]:
        fails(lambda: plant.set(**{name: value}), capsys, f"invalid parameter {name} =")
        plant.fmu.reset()
    plant.fmu.freeInstance()


def test_text_parameters_are_set_read_back_canonical_and_fixed(capsys):
    reg = Slave(REGULATOR, "reg")
    reg.set(waypoints=" 1, 2 ,90,10 ;; 2,0,-45,2e1;", obstacles="", robot_radius=0.2)
    reg.fmu.enterInitializationMode()
    assert reg.get("waypoints", "obstacles", "robot_radius") == ["1,2,90,10; 2,0,-45,20", "", 0.2]
    reg.set(obstacles="1.5,0.5,0.25")
    assert reg.get("obstacles") == ["1.5,0.5,0.25"]
    reg.fmu.freeInstance()
    reg = initialized()
    fails(lambda: reg.set(waypoints="1,2,90,10"), capsys, "fmi2SetString: parameter 'waypoints' is fixed")
    reg.fmu.freeInstance()


def test_bad_text_entries_are_named(capsys):
    for name, text, message in [("waypoints", "1,2,90,10; 1,2,x,5", "waypoints entry 2 ('1,2,x,5'): theta_deg 'x' is "
                                                                   "not a number"),
                                ("waypoints", "1,2,3", "waypoints entry 1 ('1,2,3'): 3 fields where x,y,theta_deg,t "
                                                       "has 4"),
                                ("obstacles", "1,1,0", "obstacles entry 1 ('1,1,0'): r = 0: it must be a number in "
                                                       "(0, 1e6] m")]:
        reg = Slave(REGULATOR, "reg")
        fails(lambda: reg.set(**{name: text}), capsys, f"[ERROR] fmi2SetString: '{name}': {message}")
        reg.fmu.reset()
        reg.fmu.enterInitializationMode()
        assert reg.get(name) == [""], "the refused text was not taken"
        reg.fmu.freeInstance()
    reg = Slave(REGULATOR, "reg")
    fails(lambda: reg.fmu.setString([reg.variables["kp"].valueReference], ["1"]), capsys,
          "is Real 'kp', not a String variable")
    reg.fmu.freeInstance()


def test_fmu_state_round_trips_texts():
    reg = Slave(REGULATOR, "reg")
    reg.set(obstacles="5,5,0.5", waypoints="")
    reg.fmu.setupExperiment(startTime=0.0, stopTime=32.0)
    reg.fmu.enterInitializationMode()
    reg.set(**START)
    reg.fmu.exitInitializationMode()
    steps(reg, 0.0, 20)
    data = reg.fmu.serializeFMUstate(reg.fmu.getFMUstate())
    reg.fmu.reset()
    reg.fmu.enterInitializationMode()
    assert reg.get("obstacles") == [""]
    state = reg.fmu.deSerializeFMUstate(data)
    reg.fmu.setFMUstate(state)
    assert reg.get("obstacles", "waypoints") == ["5,5,0.5", ""]
    reg.fmu.freeFMUstate(state)
    reg.fmu.freeInstance()


def test_a_goal_change_no_plan_fits_is_an_error_naming_it(capsys):
    reg = initialized()
    steps(reg, 0.0, 100)
    reg.set(tau=1.005)  # an arrival 5 ms after the change
    fails(lambda: reg.get("v"), capsys, "the goal change at t = 1 s:")
    reg.fmu.freeInstance()
    reg = initialized()
    fails(lambda: reg.set(waypoints="1,2,90,10"), capsys, "parameter 'waypoints' is fixed")
    reg.fmu.freeInstance()
