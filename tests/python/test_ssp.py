"""The closed loop as an SSP (target/fmu/PoseRegulation.ssp, written by `cargo xtask fmu`)
in three masters besides our Gauss-Seidel loop: fmpy's `simulate_ssp` (Jacobi; it sets
no inputs during initialization and feeds its connectors' zeros at the first step), Ecos
(it passes inputs during initialization) and the toolbox's container FMU (either
order: the first FMU listed is initialized without its loop inputs). Each parameter
set ends where our master ends it, within the tolerances below, and the default set
(heading-exact planner) within 0.5 deg and 5 mm of the goal. The set `course` has
String parameters (waypoints, obstacles), which simulate_ssp cannot set (it raises)."""

import csv
import importlib.util
import json
import math
import os
import shutil
import stat
import subprocess
import sys

import fmpy
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv

from posereg.master import Run, closed_loop, summary
from posereg.paths import PLANT, REGULATOR, TARGET

SSP = TARGET / "fmu" / "PoseRegulation.ssp"
SETS = json.loads((TARGET / "fmu" / "PoseRegulation.json").read_text())
# found without importing ecospy (its import loads libtbb, which is not on the path yet)
ECOS = os.path.join(importlib.util.find_spec("ecospy").submodule_search_locations[0], "binaries", "ecos")
VENV_LIB = os.path.join(sys.prefix, "lib")
# other masters (Jacobi, one step of delay) than ours: how far their final pose may be
# from our Gauss-Seidel master's
POSITION, HEADING_DEG = 1e-4, 0.05
# the set `course` (two waypoints, an obstacle): each stop at a waypoint moves a Jacobi
# master's run further from ours (Ecos ends 3.9e-4 m off; test_future_work.py)
COURSE_POSITION, COURSE_HEADING_DEG = 1e-3, 0.5

_reference = {}


def parameters(name):
    """(regulator, plant) parameters of a set, from its system-level .ssv."""
    groups = {"regulator": {}, "plant": {}}
    for p in read_ssv(str(SSP), f"resources/{name}.ssv").parameters:
        component, variable = p.name.split(".", 1)
        groups[component][variable] = {"Integer": int, "String": str}.get(p.type, float)(p.value)
    return groups["regulator"], groups["plant"]


def texts(s):
    """Whether set `s` has String parameters (waypoints, obstacles)."""
    return any(isinstance(v, str) for v in parameters(s["name"])[0].values())


def reference(s):
    """Our Gauss-Seidel master's final pose and summary for set `s`."""
    if s["name"] not in _reference:
        regulator, plant = parameters(s["name"])
        run = Run(regulator=regulator, plant=plant, step=s["step_size"], stop=s["stop_time"])
        _reference[s["name"]] = (regulator, summary(closed_loop(run, s["name"])))
    return _reference[s["name"]]


def ends(last_row_time, s):
    """The last row is the step that reaches the stop time (at 1 ms both masters sum
    their times and take one step more, so one step past it is accepted)."""
    h = s["step_size"]
    assert s["stop_time"] - 1e-9 <= last_row_time + h <= s["stop_time"] + h * 1.001


def compare(label, s, pose):
    regulator, ours = reference(s)
    x, y, theta = pose
    dx, dy = x - ours["final_pose"][0], y - ours["final_pose"][1]
    dtheta = math.degrees(math.remainder(theta - ours["final_pose"][2], 2 * math.pi))
    heading = math.degrees(math.remainder(theta - regulator["theta_goal"], 2 * math.pi))
    print(f"{label} {s['name']}: final heading error {heading:+.3f} deg; vs ours |dp| {math.hypot(dx, dy):.1e} m, "
          f"dtheta {dtheta:+.4f} deg")
    position, heading_deg = (COURSE_POSITION, COURSE_HEADING_DEG) if texts(s) else (POSITION, HEADING_DEG)
    assert math.hypot(dx, dy) < position and abs(dtheta) < heading_deg
    if s["name"] == "default":
        assert abs(heading) < 0.5 and math.hypot(x - regulator["x_goal"], y - regulator["y_goal"]) < 0.005


def test_the_ssp_and_its_parameter_sets_are_valid():
    ssd = read_ssd(str(SSP))  # validated against fmpy's SSP 1.0 schemas
    assert [c.name for c in ssd.system.elements] == ["regulator", "plant"]
    assert len(ssd.system.connections) == 5
    for s in SETS:
        for resource in (f"{s['name']}.ssv", f"{s['name']}.regulator.ssv", f"{s['name']}.plant.ssv"):
            assert read_ssv(str(SSP), f"resources/{resource}").name == s["name"]


@pytest.mark.parametrize("s", SETS, ids=lambda s: s["name"])
def test_fmpy_simulate_ssp(s):
    if texts(s):  # fmpy 0.3.32 sets Reals, Integers and Booleans only (docs/future_work.md)
        with pytest.raises(Exception, match="Unsupported type: String"):
            simulate_ssp(str(SSP), stop_time=s["stop_time"], step_size=s["step_size"],
                         parameter_set=read_ssv(str(SSP), f"resources/{s['name']}.ssv"))
        return
    r = simulate_ssp(str(SSP), stop_time=s["stop_time"], step_size=s["step_size"],
                     parameter_set=read_ssv(str(SSP), f"resources/{s['name']}.ssv"))
    # its rows hold the values after each step, labelled with the step's start
    ends(r["time"][-1], s)
    compare("simulate_ssp", s, (r["plant.x"][-1], r["plant.y"][-1], r["plant.theta"][-1]))


@pytest.mark.parametrize("s", SETS, ids=lambda s: s["name"])
def test_ecos(s, tmp_path):
    os.chmod(ECOS, os.stat(ECOS).st_mode | stat.S_IXUSR)  # the wheel ships it without
    env = {**os.environ, "LD_LIBRARY_PATH": VENV_LIB}
    out = subprocess.run([ECOS, "simulate", "--path", str(SSP), "--stepSize", str(s["step_size"]), "--stopTime",
                          str(s["stop_time"]), "--parameterSet", s["name"]], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    # Ecos ignores FMU errors: its CSV is the evidence
    with open(tmp_path / "PoseRegulation.csv") as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    # the numbers: Ecos logs the String parameters too ([STR] columns, the last ones: a
    # text's commas, unquoted, split it past the header's end)
    last = {h: float(v) for h, v in zip(header, rows[-1]) if not h.endswith("[STR]")}
    ends(last["time"], s)
    assert last["regulator::family[INT]"] != 0, "the regulator planned"
    compare("Ecos", s, (last["plant::x[REAL]"], last["plant::y[REAL]"], last["plant::theta[REAL]"]))


@pytest.mark.parametrize("first", ["PoseRegulator", "Unicycle"])
@pytest.mark.parametrize("name", ["default", "four_goals_150"])
def test_toolbox_container(first, name, tmp_path):
    s = next(s for s in SETS if s["name"] == name)
    regulator, plant = parameters(name)
    for fmu in (REGULATOR, PLANT):
        shutil.copy(fmu, tmp_path)
    order = ["PoseRegulator", "Unicycle"] if first == "PoseRegulator" else ["Unicycle", "PoseRegulator"]
    lines = ["rule;from_fmu;from_port;to_fmu;to_port"] + [f"FMU;{m}.fmu;;;" for m in order]
    lines += [f"LINK;Unicycle.fmu;{v};PoseRegulator.fmu;{v}" for v in ("x", "y", "theta")]
    lines += [f"LINK;PoseRegulator.fmu;{v};Unicycle.fmu;{v}" for v in ("v", "omega")]
    lines += [f"START;PoseRegulator.fmu;{k};{v};" for k, v in regulator.items()]
    lines += [f"START;Unicycle.fmu;{k};{v};" for k, v in plant.items()]
    lines += [f"OUTPUT;Unicycle.fmu;{v};;{v}" for v in ("x", "y", "theta")]
    (tmp_path / "loop.csv").write_text("\n".join(lines) + "\n")
    out = subprocess.run([os.path.join(os.path.dirname(sys.executable), "fmucontainer"), "-container",
                          f"loop.csv:{s['step_size']}", "-fmu-directory", str(tmp_path)],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert (tmp_path / "loop.fmu").exists(), out.stdout + out.stderr
    r = fmpy.simulate_fmu(str(tmp_path / "loop.fmu"), stop_time=s["stop_time"], output_interval=s["step_size"],
                          output=["x", "y", "theta"])
    compare(f"container ({first} first)", s, (r["x"][-1], r["y"][-1], r["theta"][-1]))
