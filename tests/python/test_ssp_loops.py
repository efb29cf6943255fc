"""The SSPs beside PoseRegulation.ssp (`cargo xtask fmu`): PoseRegulationSensor.ssp
(PoseSensor between Unicycle and regulator) and vehicles/PoseRegulation<vehicle>.ssp (the
regulator with a Bullet vehicle). Each is valid for fmpy's SSP reader; in fmpy's
`simulate_ssp` (Jacobi, no inputs during initialization, its connectors' zeros at the
first step) a set ends where our Gauss-Seidel master ends it with the same parameters,
within test_ssp's tolerances where the plant converges; Ecos (inputs passed during
initialization) runs every sensor set."""

import csv
import json
import math
import os
import stat
import subprocess

import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv
from test_ssp import ECOS, HEADING_DEG, POSITION, VENV_LIB

from posereg.master import Run, closed_loop
from posereg.paths import FMU_DIR

SENSED = FMU_DIR / "PoseRegulationSensor.ssp"
VEHICLES = FMU_DIR / "vehicles"
# SSP: (components, connections, parameter sets)
SSPS = {SENSED: (["regulator", "plant", "sensor"], 8, ["default", "motion_capture", "gps_compass"]),
        **{VEHICLES / f"PoseRegulation{v}.ssp": (["regulator", "plant"], 5, ["default", "goal_150"])
           for v in ("Husky", "Pioneer3DX")}}
STOP, STEP = 32.0, 0.01  # every set's: the .json beside each SSP says so
# the Husky, compared on goal 150 deg (on goal 0 deg it ends 4 m off, where runs part ways:
# test_vehicles.py), ends 4.5e-4 m and 0.12 deg from our master's run in simulate_ssp (the
# Pioneer 3-DX within test_ssp's tolerances, on the default set)
HUSKY_POSITION, HUSKY_HEADING_DEG = 1e-3, 0.5
COMPARED = {"Husky": "goal_150", "Pioneer3DX": "default"}
# GPS + compass (1 cm, 1 deg noise, 10 Hz): Ecos's one step of delay moves its end 0.43 mm
# and 0.16 deg from our master's
GPS_POSITION, GPS_HEADING_DEG = 1e-3, 0.5


def components(ssp, name):
    """{component: {variable: value}} of a set, from its system-level .ssv."""
    groups = {}
    for p in read_ssv(str(ssp), f"resources/{name}.ssv").parameters:
        component, variable = p.name.split(".", 1)
        groups.setdefault(component, {})[variable] = int(p.value) if p.type == "Integer" else float(p.value)
    return groups


def apart(pose, reference):
    """(position m, heading deg) between two final poses."""
    (x, y, theta), (xr, yr, thetar) = pose, reference
    return math.hypot(x - xr, y - yr), math.degrees(math.remainder(theta - thetar, 2 * math.pi))


def master_sensed(name):
    """Our master's final pose of a sensor set, the sensor between plant and regulator."""
    p = components(SENSED, name)
    run = Run(regulator=p["regulator"], plant=p["plant"], step=STEP, stop=STOP, sensor=p["sensor"])
    return list(closed_loop(run, name, record=False).pose)


def simulated(ssp, name):
    r = simulate_ssp(str(ssp), stop_time=STOP, step_size=STEP, parameter_set=read_ssv(str(ssp), f"resources/{name}.ssv"))
    assert STOP - 1e-9 <= r["time"][-1] + STEP <= STOP + 1e-9  # its rows are labelled with the step's start
    return r["plant.x"][-1], r["plant.y"][-1], r["plant.theta"][-1]


@pytest.mark.parametrize("ssp", SSPS, ids=lambda p: p.stem)
def test_the_ssp_and_its_parameter_sets_are_valid(ssp):
    names, connections, sets = SSPS[ssp]
    ssd = read_ssd(str(ssp))  # validated against fmpy's SSP 1.0 schemas
    assert [c.name for c in ssd.system.elements] == names
    assert len(ssd.system.connections) == connections
    # only connected inputs are declared (simulate_ssp feeds an unconnected one another's value)
    inputs = {(c.name, k.name) for c in ssd.system.elements for k in c.connectors if k.kind == "input"}
    assert inputs == {(c.endElement, c.endConnector) for c in ssd.system.connections}
    timing = json.loads(ssp.with_suffix(".json").read_text())
    assert timing == [{"name": name, "step_size": STEP, "stop_time": STOP} for name in sets]
    for name in sets:
        for resource in (f"{name}.ssv", *(f"{name}.{c}.ssv" for c in names)):
            assert read_ssv(str(ssp), f"resources/{resource}").name == name


@pytest.mark.parametrize("name", ["default", "motion_capture"])
def test_simulate_ssp_with_the_sensor_ends_where_the_master_ends(name):
    position, heading = apart(simulated(SENSED, name), master_sensed(name))
    print(f"simulate_ssp {name}: vs ours |dp| {position:.1e} m, dtheta {heading:+.4f} deg")
    assert position < POSITION and abs(heading) < HEADING_DEG


def test_simulate_ssp_cannot_run_gps_compass():
    """simulate_ssp's zeros at the first step are the sensor's sample 0, held 0.15 s (10 Hz,
    50 ms): the regulator steers the robot, which is at (3, 2, 180 deg), as if at (0, 0, 0)
    (omega -7.8 rad/s), and the run ends far off, where our master and Ecos reach the goal."""
    x, y, theta = simulated(SENSED, "gps_compass")
    ours = master_sensed("gps_compass")
    print(f"gps_compass: simulate_ssp ends at ({x:.4f}, {y:.4f}, {math.degrees(theta):.1f} deg), ours at "
          f"({ours[0]:.4f}, {ours[1]:.4f}, {math.degrees(ours[2]):.1f} deg)")
    assert math.hypot(*ours[:2]) < 0.01 and abs(math.degrees(math.remainder(ours[2], 2 * math.pi))) < 3
    assert math.hypot(x, y) > 0.05


@pytest.mark.parametrize("name", ["default", "motion_capture", "gps_compass"])
def test_ecos_with_the_sensor(name, tmp_path):
    os.chmod(ECOS, os.stat(ECOS).st_mode | stat.S_IXUSR)  # the wheel ships it without
    out = subprocess.run([ECOS, "simulate", "--path", str(SENSED), "--stepSize", str(STEP), "--stopTime", str(STOP),
                          "--parameterSet", name], cwd=tmp_path, env={**os.environ, "LD_LIBRARY_PATH": VENV_LIB},
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    with open(tmp_path / "PoseRegulationSensor.csv") as f:  # Ecos ignores FMU errors: its CSV is the evidence
        rows = list(csv.reader(f))
    # the numbers: Ecos logs the String parameters too ([STR] columns)
    last = {h.strip(): float(v) for h, v in zip(rows[0], rows[-1]) if not h.strip().endswith("[STR]")}
    assert last["regulator::family[INT]"] != 0, "the regulator planned"
    position, heading = apart([last[f"plant::{v}[REAL]"] for v in ("x", "y", "theta")], master_sensed(name))
    print(f"Ecos {name}: vs ours |dp| {position:.1e} m, dtheta {heading:+.4f} deg")
    bounds = (GPS_POSITION, GPS_HEADING_DEG) if name == "gps_compass" else (POSITION, HEADING_DEG)
    assert position < bounds[0] and abs(heading) < bounds[1]


def test_simulate_ssp_runs_the_husky_with_identification():
    """simulate_ssp's zeros at the first step must not enter the identification's fits (they
    read as 1.5 m of sideways slip, and the Husky ended 1.05 m off): with identify=1 it ends
    on goal 150 deg as our master does."""
    ssp = VEHICLES / "PoseRegulationHusky.ssp"
    parameters = read_ssv(str(ssp), "resources/goal_150.ssv")
    for p in parameters.parameters:
        if p.name == "regulator.identify":
            p.value = 1
    r = simulate_ssp(str(ssp), stop_time=STOP, step_size=STEP, parameter_set=parameters)
    x, y, theta = r["plant.x"][-1], r["plant.y"][-1], r["plant.theta"][-1]
    heading = math.degrees(math.remainder(theta - math.radians(150), 2 * math.pi))
    print(f"simulate_ssp Husky, identify=1: axle {math.hypot(x, y) * 1e3:.2f} mm, heading {heading:+.2f} deg")
    assert math.hypot(x, y) < 2e-3 and abs(heading) < 1.0


@pytest.mark.parametrize("vehicle", ["Pioneer3DX", "Husky"])
def test_simulate_ssp_with_a_vehicle_ends_near_the_master(vehicle):
    ssp, name = VEHICLES / f"PoseRegulation{vehicle}.ssp", COMPARED[vehicle]
    p = components(ssp, name)
    run = Run(regulator=p["regulator"], plant=p["plant"], step=STEP, stop=STOP)
    ours = closed_loop(run, vehicle, record=False, plant=VEHICLES / f"{vehicle}.fmu").pose
    position, heading = apart(simulated(ssp, name), ours)
    print(f"simulate_ssp {vehicle}: vs ours |dp| {position:.1e} m, dtheta {heading:+.4f} deg")
    bounds = (HUSKY_POSITION, HUSKY_HEADING_DEG) if vehicle == "Husky" else (POSITION, HEADING_DEG)
    assert position < bounds[0] and abs(heading) < bounds[1]
