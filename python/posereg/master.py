"""The project's one fmpy master of PoseRegulator.fmu and Unicycle.fmu: the two stepped
together, Gauss-Seidel (plant pose -> regulator inputs -> regulator commands -> plant
inputs -> doStep both), the order of the native loop of `posereg simulate`. Optionally
PoseSensor.fmu sits between plant and regulator (plant pose -> sensor -> measured pose ->
regulator), stepped first."""

import math
from ctypes import c_double
from dataclasses import dataclass, field
from functools import partial

from fmpy.fmi2 import fmi2True

from posereg import paths
from posereg.fmu import Slave

POSE = ("x", "y", "theta")
MEASURED = ("x_meas", "y_meas", "theta_meas")
OUTPUTS = ("v", "omega", "z1", "z2", "x_ref", "y_ref", "e1", "e2")
ROW = ("t", *POSE, *OUTPUTS)
GOAL = ("x_goal", "y_goal", "theta_goal", "tau", "target")
DISCRETE = ("direction", "family", "phi", "path_length")

# The paper's start and disturbances, as Unicycle parameters.
PAPER_START = {"x0": 3.0, "y0": 2.0, "theta0": math.pi, "d1": 0.1, "d2": -0.1}


@dataclass
class Push:
    start: float
    duration: float
    vx: float
    vy: float

    def active(self, t, h):
        # the same half-step margin as the core's sim::Push
        return self.start - h / 2 <= t < self.start + self.duration - h / 2


@dataclass
class GoalChange:
    """A new goal and tau (from the start time) set at `t` through PoseRegulator's tunable
    parameters, at the first communication point at or after it (the native loop's
    `goal_change`)."""
    t: float
    x_goal: float
    y_goal: float
    theta_goal: float
    tau: float

    def due(self, t, h):
        # the same half-step margin as the core's sim::run
        return t >= self.t - h / 2


@dataclass
class Run:
    """A closed-loop scenario: parameters by FMU variable name; a String parameter's value is its text
    (`regulator={"waypoints": "1,2,90,10; 2,0,0,20", "obstacles": "1,1,0.2"}`)."""
    regulator: dict = field(default_factory=dict)
    plant: dict = field(default_factory=dict)
    step: float = 0.01
    start: float = 0.0
    stop: float = 32.0
    pushes: list = field(default_factory=list)
    goal_changes: list = field(default_factory=list)  # GoalChange, in time order
    sensor: dict = None  # PoseSensor parameters; None: no sensor, the regulator reads the plant


def instances(name="", fmu_dir=paths.FMU_DIR, plant=None, keep_messages=False):
    """A fresh regulator and plant from the packed FMUs in `fmu_dir`; the plant Unicycle.fmu,
    or the FMU at `plant` (any with inputs v, omega and outputs x, y, theta)."""
    return (Slave(fmu_dir / "PoseRegulator.fmu", f"regulator{name}", keep_messages=keep_messages),
            Slave(plant or fmu_dir / "Unicycle.fmu", f"plant{name}", keep_messages=keep_messages))


def sensor_instance(name="", fmu_dir=paths.FMU_DIR, keep_messages=False):
    """A fresh PoseSensor, for a run with `sensor` parameters."""
    return Slave(fmu_dir / "PoseSensor.fmu", f"sensor{name}", keep_messages=keep_messages)


class Loop:
    """`run` on an instantiated regulator and plant (fresh or reset). With `record`,
    `rows` holds a ROW at every communication point; `pose` and `out` hold the last, and
    once at the stop time, `mse` (of the tracking error over [start, the planned arrival]) and
    `max_error`. `pose` is the plant's (true) pose, also with a sensor."""

    def __init__(self, run: Run, regulator: Slave, plant: Slave, inputs_in_initialization=True, record=True,
                 sensor: Slave = None, observed=()):
        """`inputs_in_initialization=False`: a master that sets the regulator's pose inputs
        only before each step, never during initialization mode. `sensor`: the PoseSensor
        instance that `run.sensor` needs. `observed`: names of further regulator outputs
        (e.g. `("clearance",)`) that each row holds after the ROW's."""
        if (sensor is None) != (run.sensor is None):
            raise ValueError("a sensor instance goes with run.sensor's parameters, and only with them")
        self.run, self.regulator, self.plant, self.sensor = run, regulator, plant, sensor
        self.observed = observed
        self.slaves = (regulator, plant) if sensor is None else (regulator, plant, sensor)
        regulator.set(**run.regulator)
        plant.set(**run.plant)
        if sensor is not None:
            sensor.set(**run.sensor)
        for s in self.slaves:
            s.fmu.setupExperiment(startTime=run.start, stopTime=run.stop)
            s.fmu.enterInitializationMode()
        if inputs_in_initialization:
            pose = plant.get(*POSE)
            if sensor is not None:
                sensor.set(**dict(zip(POSE, pose)))
                pose = sensor.get(*MEASURED)
            regulator.set(**dict(zip(POSE, pose)))
        for s in self.slaves[1:] + self.slaves[:1]:  # the regulator last, as it plans when leaving
            s.fmu.exitInitializationMode()
        self.goal = dict(zip(GOAL, regulator.get(*GOAL)))
        self.pose, self.out = (c_double * len(POSE))(), (c_double * len(OUTPUTS))()
        self.rows = [] if record else None
        self._points = self._communication_points()

    def advance(self):
        """One communication point; False once the stop time is reached."""
        return next(self._points, False)

    def _communication_points(self):
        """Yields after each step; its state in locals, as it runs 10^3 to 10^4 times a run."""
        run, h, pose, out, rows = self.run, self.run.step, self.pose, self.out, self.rows
        commands = ("v", "omega", "push_vx", "push_vy") if run.pushes else ("v", "omega")
        command = (c_double * len(commands))()
        # value references, buffers and the calls on them made once: fmpy's getReal/setReal
        # build the arrays at every call, which doubled the loop's time
        rf, pf = self.regulator.fmu, self.plant.fmu
        get_pose = partial(pf.fmi2GetReal, pf.component, self.plant.refs(*POSE), len(pose), pose)
        sensor = self.sensor
        if sensor is not None:
            sf, measured = sensor.fmu, (c_double * len(MEASURED))()
            sense = partial(sf.fmi2SetReal, sf.component, sensor.refs(*POSE), len(pose), pose)
            get_measured = partial(sf.fmi2GetReal, sf.component, sensor.refs(*MEASURED), len(measured), measured)
            step_sensor = partial(sf.fmi2DoStep, sf.component)
        read = pose if sensor is None else measured
        set_pose = partial(rf.fmi2SetReal, rf.component, self.regulator.refs(*POSE), len(read), read)
        get_out = partial(rf.fmi2GetReal, rf.component, self.regulator.refs(*OUTPUTS), len(out), out)
        seen = (c_double * len(self.observed))()
        get_seen = partial(rf.fmi2GetReal, rf.component, self.regulator.refs(*self.observed), len(seen), seen)
        set_command = partial(pf.fmi2SetReal, pf.component, self.plant.refs(*commands), len(command), command)
        step_regulator, step_plant = partial(rf.fmi2DoStep, rf.component), partial(pf.fmi2DoStep, pf.component)
        arrival = math.inf  # the planned arrival (output `arrival`), read at the first point
        steps = round((run.stop - run.start) / h)
        squares, samples, max_error = 0.0, 0, 0.0
        changes = list(run.goal_changes)
        for k in range(steps + 1):
            t = run.start + k * h
            while changes and changes[0].due(t, h):
                c = changes.pop(0)
                self.regulator.set(x_goal=c.x_goal, y_goal=c.y_goal, theta_goal=c.theta_goal, tau=c.tau)
            get_pose()
            if sensor is not None:
                sense()
                get_measured()
            set_pose()
            get_out()
            if k == 0:
                # the plan as it stands at the first point; tau = 0 leaves it to the limits
                planned = self.regulator.get("arrival")[0]
                arrival = (planned if planned > 0 else run.start + self.goal["tau"]) + h / 2
            e1, e2 = out[6], out[7]
            if t <= arrival:
                squares += e1 * e1 + e2 * e2
                samples += 1
            error = math.hypot(e1, e2)
            if error > max_error:
                max_error = error
            if rows is not None:
                if self.observed:
                    get_seen()
                rows.append((t, *pose, *out, *seen))
            if k == steps:
                break
            command[0], command[1] = out[0], out[1]
            if run.pushes:
                command[2] = sum(p.vx for p in run.pushes if p.active(t, h))
                command[3] = sum(p.vy for p in run.pushes if p.active(t, h))
            set_command()
            if sensor is not None:
                step_sensor(t, h, fmi2True)
            step_regulator(t, h, fmi2True)  # noSetFMUStatePriorToCurrentPoint
            step_plant(t, h, fmi2True)
            yield True
        self.mse, self.max_error = squares / samples, max_error

    def finish(self):
        """Advances to the stop time and reads the plan's discrete outputs and the goal as it
        ends (after any goal change)."""
        while self.advance():
            pass
        self.discrete = dict(zip(DISCRETE, self.regulator.get(*DISCRETE)))
        self.goal = dict(zip(GOAL, self.regulator.get(*GOAL)))
        return self

    def free(self):
        for s in self.slaves:
            s.free()


def closed_loop(run: Run, name="", inputs_in_initialization=True, record=True, fmu_dir=paths.FMU_DIR, plant=None,
                observed=()):
    """`run` on fresh instances (`plant` as in `instances`, a sensor when `run.sensor`), freed at the end;
    `observed` as in `Loop`."""
    sensor = None if run.sensor is None else sensor_instance(name, fmu_dir)
    loop = Loop(run, *instances(name, fmu_dir, plant), inputs_in_initialization, record, sensor=sensor,
                observed=observed).finish()
    loop.free()
    return loop


def summary(loop: Loop):
    """Final errors the way the paper measures them."""
    g = loop.goal
    x, y, theta = loop.pose
    point = (loop.out[2], loop.out[3]) if g["target"] == 0 else (x, y)
    goal = (g["x_goal"], g["y_goal"])
    return {
        "position": math.dist(point, goal),
        "axle": math.dist((x, y), goal),
        "heading_deg": math.degrees(math.remainder(theta - g["theta_goal"], 2 * math.pi)),
        "mse": loop.mse,
        "max_error": loop.max_error,
        "final_pose": (x, y, theta),
        **loop.discrete,
    }
