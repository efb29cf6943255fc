"""Issue 18's targets (docs/future_work.md) through the packed FMUs: PoseRegulator.fmu and
Unicycle.fmu with its default start (3, 2, 180 deg) and disturbance d = (0.1, -0.1), our
Gauss-Seidel master, PIC and STC (the heading-exact planner, the axle centre on the goal
(0, 0, 0) at tau = 30 s). Obstacles are placed on the plan the FMU makes without them
(the axle at mid-run, t = 15 s) with the Pioneer 3-DX's half width as robot_radius; the
output `clearance` is checked against the rows. Each course run is also the native
loop's (`posereg simulate`) to the bit, and the same for a master that sets no inputs
during initialization. Which other masters can set String parameters is tested last, on
PoseRegulation.ssp's set `course`: fmpy's simulate_ssp cannot; Ecos and libcosim can, and
their runs are a Jacobi coupling's (`jacobi`). `pytest -s` prints the numbers."""

import csv
import json
import math
import os
import stat
import subprocess
import sys

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssv
from test_ssp import ECOS, SSP, VENV_LIB

from posereg.master import GoalChange, Loop, Run, closed_loop, instances
from posereg.native import simulate
from posereg.paths import PLANT, REGULATOR
from posereg.setups import CONTROLLERS, sensor, told

DEG = math.pi / 180
ROBOT = 0.26  # about the Pioneer 3-DX's half width (m)
RADIUS = 0.3  # the obstacles'
MID, TAU = 15.0, 30.0
WAYPOINTS = "0.7,-0.5,-90,10; 2.5,0.5,0,20"
WAYPOINT_POSES = [(10.0, 0.7, -0.5, -90 * DEG), (20.0, 2.5, 0.5, 0.0)]
CLEARANCE = 12  # the `clearance` output's index in a row: after ROW's t, pose and OUTPUTS
LIBCOSIM = os.path.join(os.path.dirname(__file__), "libcosim_run.py")


def text(obstacles):
    """The `obstacles` text of (x, y, r) triples; repr is the shortest round trip, so the
    FMU reads the very floats."""
    return "; ".join(",".join(repr(float(v)) for v in o) for o in obstacles)


def course(controller, obstacles=(), **regulator):
    """The default scenario with the plant's defaults and `obstacles` (with robot_radius)."""
    if obstacles:
        regulator = {"obstacles": text(obstacles), "robot_radius": ROBOT, **regulator}
    return Run(regulator={"controller": controller, **regulator})


def observed(run, **options):
    return closed_loop(run, observed=("clearance",), **options)


def at(loop, t):
    """The row of the communication point nearest to t."""
    return min(loop.rows, key=lambda r: abs(r[0] - t))


def pose_errors(row, x, y, theta):
    """(m, deg) of the axle pose in `row` from (x, y, theta)."""
    return math.hypot(row[1] - x, row[2] - y), abs(math.remainder(row[3] - theta, 2 * math.pi)) / DEG


def least_clearance(loop, obstacles):
    """The least `clearance` output over the run, after checking it at every row against
    the robot's circle at the row's pose (the regulator's input, its estimate here)."""
    for row in loop.rows:
        computed = min(math.hypot(row[1] - x, row[2] - y) - r - ROBOT for x, y, r in obstacles)
        assert abs(row[CLEARANCE] - computed) < 1e-12, (row[0], row[CLEARANCE], computed)
    return min(row[CLEARANCE] for row in loop.rows)


def on_plan(controller, count):
    """`count` obstacles, each at the axle's mid-run position of the run among the ones
    before it (the first on the plan without obstacles)."""
    obstacles = []
    for _ in range(count):
        row = at(observed(course(controller, obstacles)), MID)
        obstacles.append((row[1], row[2], RADIUS))
    return obstacles


def bitwise(run, loop):
    """The FMUs' final pose is `posereg simulate`'s to the bit."""
    native = simulate(run)["final_pose"]
    ours = dict(zip(("x", "y", "theta"), loop.pose))
    print(f"  FMUs vs posereg simulate: |dx| {abs(ours['x'] - native['x']):.1e}, "
          f"|dy| {abs(ours['y'] - native['y']):.1e}, |dtheta| {abs(ours['theta'] - native['theta']):.1e}")
    assert ours == native


def test_without_obstacles_clearance_is_the_documented_constant():
    loop = observed(course(1))
    assert {row[CLEARANCE] for row in loop.rows} == {1e9}
    assert "1e9 m with no obstacle" in loop.regulator.variables["clearance"].description


def test_clearance_is_at_the_estimated_pose():
    """With a motion-capture sensor between plant and regulator (which is told of it), the
    clearance is that of the estimate (x_est, y_est), not of the noisy inputs."""
    obstacles = on_plan(1, 1)
    run = course(1, obstacles, **told("mocap"))
    run.sensor = sensor("mocap", 7)
    loop = closed_loop(run, observed=("clearance", "x_est", "y_est"))
    (x, y, r), gaps = obstacles[0], []
    for row in loop.rows:
        clearance, x_est, y_est = row[CLEARANCE:]
        assert abs(clearance - (math.hypot(x_est - x, y_est - y) - r - ROBOT)) < 1e-12
        gaps.append(abs(clearance - (math.hypot(row[1] - x, row[2] - y) - r - ROBOT)))
    print(f"motion capture: least clearance {min(r[CLEARANCE] for r in loop.rows):.4f} m, at most {max(gaps):.1e} m "
          f"from the true pose's")
    assert min(r[CLEARANCE] for r in loop.rows) > 0 and 0 < max(gaps) < 0.01


def reaches_the_goal_clear_of(name, obstacles, label):
    """Runs the course through the FMUs: the robot's circle clear of `obstacles`, within
    5 mm and 0.5 deg at tau, the native run's final pose to the bit."""
    run = course(CONTROLLERS[name], obstacles)
    loop = observed(run)
    least = least_clearance(loop, obstacles)
    position, heading = pose_errors(at(loop, TAU), 0.0, 0.0, 0.0)
    print(f"{name}, {label} {text(obstacles)}: least clearance {least:.4f} m; at tau {position:.2e} m, "
          f"{heading:.4f} deg")
    assert least > 0
    assert position < 0.005 and heading < 0.5
    bitwise(run, loop)


@pytest.mark.parametrize("count", [1, 2])
@pytest.mark.parametrize("name", CONTROLLERS)
def test_obstacles_on_the_plan_are_kept_clear_of_and_the_goal_reached(name, count):
    reaches_the_goal_clear_of(name, on_plan(CONTROLLERS[name], count), f"{count} obstacle(s)")


@pytest.mark.parametrize("name", CONTROLLERS)
def test_a_large_obstacle_between_start_and_goal_takes_a_via_pose(name):
    """Beyond the targets: no direct candidate is free, the robot stops on a via-pose
    (two legs; tests/obstacles.rs has the plan) and still meets them."""
    reaches_the_goal_clear_of(name, [(1.5, 1.0, 1.2)], "via-pose around")


@pytest.mark.parametrize("name", CONTROLLERS)
def test_waypoints_are_reached_at_their_times_and_the_goal_after_them(name):
    loop = observed(course(CONTROLLERS[name], waypoints=WAYPOINTS))
    for t, x, y, theta in [*WAYPOINT_POSES, (TAU, 0.0, 0.0, 0.0)]:
        position, heading = pose_errors(at(loop, t), x, y, theta)
        print(f"{name}, waypoints, t = {t}: within {position:.2e} m, {heading:.4f} deg")
        assert position < (0.01 if t < TAU else 0.005) and heading < (1 if t < TAU else 0.5)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_a_goal_changed_at_10_s_among_obstacles_is_reached_at_tau(name):
    obstacles = on_plan(CONTROLLERS[name], 1)
    run = course(CONTROLLERS[name], obstacles)
    run.goal_changes = [GoalChange(10.0, 0.5, -0.5, 90 * DEG, TAU)]
    loop = observed(run)
    least = least_clearance(loop, obstacles)
    position, heading = pose_errors(at(loop, TAU), 0.5, -0.5, 90 * DEG)
    print(f"{name}, goal changed at 10 s to (0.5, -0.5, 90 deg) beside {text(obstacles)}: least clearance "
          f"{least:.4f} m; at tau {position:.2e} m, {heading:.4f} deg")
    assert least > 0 and position < 0.005 and heading < 0.5
    bitwise(run, loop)


def failing(run, capsys, inputs_in_initialization=True):
    """What fmpy's default logger printed of a run that must fail (as test_fmi_rules)."""
    regulator, plant = instances("failing")
    capsys.readouterr()
    with pytest.raises(FMICallException):
        Loop(run, regulator, plant, inputs_in_initialization).finish()
    regulator.fmu.freeInstance()
    plant.fmu.freeInstance()
    return capsys.readouterr().out


@pytest.mark.parametrize("inputs_in_initialization", [True, False])
def test_an_obstacle_over_the_goal_is_refused_naming_it(inputs_in_initialization, capsys):
    messages = failing(course(1, [(0.0, -0.5, 0.3)]), capsys, inputs_in_initialization)
    with capsys.disabled():
        print(f"over the goal: {messages}")
    assert "obstacle 1 (0, -0.5, 0.3) is over the goal" in messages


def test_a_goal_changed_onto_an_obstacle_is_refused_naming_it(capsys):
    run = course(1, [(0.5, -0.5, 0.3)])
    run.goal_changes = [GoalChange(10.0, 0.5, -0.5, 90 * DEG, TAU)]
    messages = failing(run, capsys)
    with capsys.disabled():
        print(f"goal changed onto an obstacle: {messages}")
    assert "the goal change at t = 10 s" in messages and "obstacle 1 (0.5, -0.5, 0.3) is over the goal" in messages


def waypoints_among_obstacles(controller):
    """The waypoints with an obstacle at each of the first two legs' mid-run positions."""
    loop = observed(course(controller, waypoints=WAYPOINTS))
    obstacles = [(r[1], r[2], RADIUS) for r in (at(loop, 5.0), at(loop, 15.0))]
    return course(controller, obstacles, waypoints=WAYPOINTS), obstacles


@pytest.mark.parametrize("name", CONTROLLERS)
def test_waypoints_among_obstacles_are_the_native_run_in_either_master(name):
    run, obstacles = waypoints_among_obstacles(CONTROLLERS[name])
    loop = observed(run)
    least = least_clearance(loop, obstacles)
    for t, x, y, theta in [*WAYPOINT_POSES, (TAU, 0.0, 0.0, 0.0)]:
        position, heading = pose_errors(at(loop, t), x, y, theta)
        print(f"{name}, waypoints among {text(obstacles)}, t = {t}: within {position:.2e} m, {heading:.4f} deg")
        assert position < 0.01 and heading < 1
    print(f"{name}, waypoints among obstacles: least clearance {least:.4f} m")
    assert least > 0
    bitwise(run, loop)
    # a master that sets no inputs during initialization: the inputs' start values there,
    # the plant's pose from the first communication point on
    late = observed(run, inputs_in_initialization=False)
    assert late.rows == loop.rows


def test_a_start_off_the_inputs_start_values_with_inputs_only_before_steps():
    """The pose inputs' start values are the Unicycle's default start: from another start,
    a master that sets no inputs during initialization plans at the first communication
    point, and gets the other master's run."""
    run, obstacles = waypoints_among_obstacles(1)
    run.plant = {"x0": 3.0, "y0": 1.5}
    loop, late = observed(run), observed(run, inputs_in_initialization=False)
    least = least_clearance(late, obstacles)
    position, heading = pose_errors(at(late, TAU), 0.0, 0.0, 0.0)
    print(f"from (3, 1.5, 180 deg), inputs only before steps: least clearance {least:.4f} m; at tau "
          f"{position:.2e} m, {heading:.4f} deg")
    assert late.rows == loop.rows
    bitwise(run, late)


# Other masters and String parameters: PoseRegulation.ssp's set `course`, the waypoints
# beside an obstacle on their first leg


def course_set():
    """The set's regulator parameters (its texts as the .ssv holds them), and our master's run of it."""
    regulator = {}
    for p in read_ssv(str(SSP), "resources/course.ssv").parameters:
        component, name = p.name.split(".", 1)
        if component == "regulator":
            regulator[name] = {"Integer": int, "String": str}.get(p.type, float)(p.value)
    assert regulator["waypoints"] == WAYPOINTS and regulator["robot_radius"] == ROBOT
    return regulator, closed_loop(Run(regulator=regulator))


def test_fmpy_simulate_ssp_cannot_set_string_parameters():
    """fmpy 0.3.32's simulate_ssp sets a parameter as a Real, an Integer or a Boolean and
    raises on any other type: a set with waypoints or obstacles cannot run there (the
    SSPs leave empty texts out, so every other set runs)."""
    with pytest.raises(Exception, match="Unsupported type: String"):
        simulate_ssp(str(SSP), stop_time=32.0, step_size=0.01, parameter_set=read_ssv(str(SSP), "resources/course.ssv"))


def jacobi(regulator):
    """The rows (t, x, y, theta) of a Jacobi master, as Ecos and libcosim couple: the
    plant's pose and the regulator's commands are passed at each communication point as
    read after the step before, so the commands at t are the regulator's at t from the
    pose inputs of t - h (its reference a step ahead of the pose)."""
    reg, plant = instances("jacobi")
    reg.set(**regulator)
    for fmu in (reg.fmu, plant.fmu):
        fmu.setupExperiment(startTime=0.0, stopTime=32.0)
        fmu.enterInitializationMode()
    reg.set(**dict(zip(("x", "y", "theta"), plant.get("x", "y", "theta"))))
    plant.fmu.exitInitializationMode()
    reg.fmu.exitInitializationMode()
    h, rows, command = 0.01, [], reg.get("v", "omega")
    for k in range(3201):
        pose = plant.get("x", "y", "theta")
        rows.append((k * h, *pose))
        if k == 3200:
            break
        plant.set(v=command[0], omega=command[1])
        reg.set(x=pose[0], y=pose[1], theta=pose[2])
        reg.fmu.doStep(k * h, h)
        plant.fmu.doStep(k * h, h)
        command = reg.get("v", "omega")
    reg.free()
    plant.free()
    return rows


def report_masters(label, rows, reference, regulator, tolerance):
    """Waypoint and goal errors of another master's rows (t, x, y, theta); they are the
    Jacobi coupling's (`jacobi`) within `tolerance` (m, rad). Its final pose's distance
    from our master's."""
    coupled = jacobi(regulator)
    for t, x, y, theta in [*WAYPOINT_POSES, (TAU, 0.0, 0.0, 0.0)]:
        row = min(rows, key=lambda r: abs(r[0] - t))
        position, heading = pose_errors(row, x, y, theta)
        ours = pose_errors(at(reference, t), x, y, theta)
        print(f"{label}, t = {t}: within {position:.2e} m, {heading:.4f} deg (our master {ours[0]:.2e} m, "
              f"{ours[1]:.4f} deg)")
        assert position < 0.005 and heading < (3 if t < TAU else 1)
        assert max(abs(a - b) for a, b in zip(row, min(coupled, key=lambda r: abs(r[0] - t)))) < tolerance
    x, y, theta = rows[-1][1:4]
    apart = math.hypot(x - reference.pose[0], y - reference.pose[1])
    print(f"{label}: final pose {apart:.1e} m from our master's")
    return apart


def test_ecos_sets_string_parameters(tmp_path):
    os.chmod(ECOS, os.stat(ECOS).st_mode | stat.S_IXUSR)  # the wheel ships it without
    out = subprocess.run([ECOS, "simulate", "--path", str(SSP), "--stepSize", "0.01", "--stopTime", "32",
                          "--parameterSet", "course"], cwd=tmp_path, env={**os.environ, "LD_LIBRARY_PATH": VENV_LIB},
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    # Ecos ignores FMU errors: its CSV is the evidence. It writes the texts unquoted, so
    # their commas split them: only the columns before the first text are read by index
    # (the plant's), and the texts are found in the last line as they stand
    lines = (tmp_path / "PoseRegulation.csv").read_text().splitlines()
    header = [h.strip() for h in next(csv.reader(lines[:1]))]
    columns = [header.index(c) for c in ("time", "plant::x[REAL]", "plant::y[REAL]", "plant::theta[REAL]")]
    assert max(columns) < min(k for k, h in enumerate(header) if h.endswith("[STR]"))
    rows = [tuple(float(r[c]) for c in columns) for r in csv.reader(lines[1:])]
    regulator, reference = course_set()
    assert f" {regulator['waypoints']}" in lines[-1] and f" {regulator['obstacles']}" in lines[-1]
    # its CSV has 6 decimals
    assert report_masters("Ecos", rows, reference, regulator, 1e-6) < 1e-3


def test_libcosim_sets_string_parameters():
    regulator, reference = course_set()
    # over libcosim_run's paper scenario: the set's planner and target, its texts and radius
    chosen = ("planner", "target", "waypoints", "obstacles", "robot_radius")
    r = subprocess.run([sys.executable, LIBCOSIM, str(REGULATOR), str(PLANT), "0", "1",
                        *(f"{k}={regulator[k]}" for k in chosen), "--at", "10,20,30,32"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert report_masters("libcosim", out["poses"], reference, regulator, 1e-12) < 1e-3
