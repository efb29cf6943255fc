"""Drives PoseRegulator.fmu and Unicycle.fmu from Python: an explicit FMU2Slave master
(Gauss-Seidel: plant pose -> regulator inputs -> regulator commands -> plant inputs ->
doStep both) and the native closed loop of `posereg simulate` for comparison."""

import json
import math
import os
import pathlib
import subprocess
from dataclasses import dataclass, field

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("POSEREG_TARGET_DIR", ROOT / "target"))
FMUS = sorted((TARGET / "fmu").glob("*.fmu"))
REGULATOR = TARGET / "fmu" / "PoseRegulator.fmu"
PLANT = TARGET / "fmu" / "Unicycle.fmu"
POSEREG = TARGET / "release" / "posereg"

_extracted = {}


def unpacked(path):
    """(model description, directory) of an FMU, extracted once per process."""
    if path not in _extracted:
        _extracted[path] = (read_model_description(str(path)), extract(str(path)))
    return _extracted[path]


class Slave:
    """One FMU instance with name-based access."""

    def __init__(self, path, name, callbacks=None, logging_on=False):
        md, directory = unpacked(path)
        self.variables = {v.name: v for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=callbacks, loggingOn=logging_on)

    def set(self, **values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "Integer":
                self.fmu.setInteger([v.valueReference], [int(value)])
            else:
                self.fmu.setReal([v.valueReference], [float(value)])

    def get(self, *names):
        out = []
        for name in names:
            v = self.variables[name]
            get = self.fmu.getInteger if v.type == "Integer" else self.fmu.getReal
            out.append(get([v.valueReference])[0])
        return out

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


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
class Run:
    """A closed-loop scenario: parameters by FMU variable name."""
    regulator: dict = field(default_factory=dict)
    plant: dict = field(default_factory=dict)
    step: float = 0.01
    start: float = 0.0
    stop: float = 32.0
    pushes: list = field(default_factory=list)

    def cli_args(self):
        args = [f"{k}={v}" for k, v in self.regulator.items() if k not in ("v_max", "omega_max")]
        args += [f"regulator.{k}={v}" for k, v in self.regulator.items() if k in ("v_max", "omega_max")]
        args += [f"{k}={v}" for k, v in self.plant.items() if k not in ("v_max", "omega_max")]
        args += [f"plant.{k}={v}" for k, v in self.plant.items() if k in ("v_max", "omega_max")]
        args += [f"step_size={self.step}", f"start_time={self.start}", f"stop_time={self.stop}"]
        args += [f"push={p.start}:{p.duration}:{p.vx}:{p.vy}" for p in self.pushes]
        return args


# The paper's start and disturbances, as Unicycle parameters.
PAPER_START = {"x0": 3.0, "y0": 2.0, "theta0": math.pi, "d1": 0.1, "d2": -0.1}

POSE = ("x", "y", "theta")
RECORDED = ("v", "omega", "z1", "z2", "x_ref", "y_ref", "e1", "e2")


class Loop:
    """A regulator and a plant stepped together; `rows` holds (t, x, y, theta, v, omega,
    z1, z2, x_ref, y_ref, e1, e2) at every communication point."""

    def __init__(self, run: Run, name="", inputs_in_initialization=True):
        """`inputs_in_initialization=False`: a master that sets the regulator's pose inputs
        only before each step, never during initialization mode."""
        self.run = run
        self.regulator = Slave(REGULATOR, f"regulator{name}")
        self.plant = Slave(PLANT, f"plant{name}")
        self.regulator.set(**run.regulator)
        self.plant.set(**run.plant)
        for s in (self.regulator, self.plant):
            s.fmu.setupExperiment(startTime=run.start, stopTime=run.stop)
            s.fmu.enterInitializationMode()
        if inputs_in_initialization:
            self.regulator.set(**dict(zip(POSE, self.plant.get(*POSE))))
        for s in (self.plant, self.regulator):
            s.fmu.exitInitializationMode()
        self.steps = round((run.stop - run.start) / run.step)
        self.k = 0
        self.rows = []

    def advance(self):
        """One communication point; False once the stop time is reached."""
        run, h = self.run, self.run.step
        t = run.start + self.k * h
        pose = self.plant.get(*POSE)
        self.regulator.set(**dict(zip(POSE, pose)))
        out = self.regulator.get(*RECORDED)
        self.rows.append((t, *pose, *out))
        if self.k == self.steps:
            return False
        push = [sum(p.vx for p in run.pushes if p.active(t, h)), sum(p.vy for p in run.pushes if p.active(t, h))]
        self.plant.set(v=out[0], omega=out[1], push_vx=push[0], push_vy=push[1])
        self.regulator.fmu.doStep(t, h)
        self.plant.fmu.doStep(t, h)
        self.k += 1
        return True

    def finish(self):
        self.discrete = dict(zip(("direction", "family", "phi", "path_length"),
                                 self.regulator.get("direction", "family", "phi", "path_length")))
        for s in (self.regulator, self.plant):
            s.free()
        return self


def closed_loop(run: Run, name="", inputs_in_initialization=True):
    loop = Loop(run, name, inputs_in_initialization)
    while loop.advance():
        pass
    return loop.finish()


def summary(loop: Loop):
    """Final errors the way the issue measures them."""
    reg = {"tau": 30.0, "x_goal": 0.0, "y_goal": 0.0, "theta_goal": 0.0, "target": 1} | loop.run.regulator
    goal = (reg["x_goal"], reg["y_goal"])
    t, x, y, theta, v, omega, z1, z2, *_ = loop.rows[-1]
    point = (z1, z2) if reg["target"] == 0 else (x, y)
    arrival = loop.run.start + reg["tau"]
    errors = [r[10] ** 2 + r[11] ** 2 for r in loop.rows if r[0] <= arrival + loop.run.step / 2]
    heading = math.remainder(theta - reg["theta_goal"], 2 * math.pi)
    return {
        "position": math.dist(point, goal),
        "axle": math.dist((x, y), goal),
        "heading_deg": math.degrees(heading),
        "mse": sum(errors) / len(errors),
        "max_error": max(math.hypot(r[10], r[11]) for r in loop.rows),
        "final_pose": (x, y, theta),
        **loop.discrete,
    }


def native(run: Run):
    """`posereg simulate` on the same scenario: its JSON output."""
    out = subprocess.run([str(POSEREG), "simulate", *run.cli_args()], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def check_against_native(run: Run, result):
    """The FMUs' final pose equals `posereg simulate`'s to 1e-9; its JSON."""
    ref = native(run)
    x, y, theta = result["final_pose"]
    pose = ref["final_pose"]
    print(f"  FMUs vs posereg simulate: |dx| {abs(x - pose['x']):.1e}, |dy| {abs(y - pose['y']):.1e}, "
          f"|dtheta| {abs(theta - pose['theta']):.1e}")
    assert abs(x - pose["x"]) < 1e-9 and abs(y - pose["y"]) < 1e-9, (result["final_pose"], pose)
    assert abs(theta - pose["theta"]) < 1e-9
    return ref
