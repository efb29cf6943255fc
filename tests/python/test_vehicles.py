"""The vehicle FMUs on Bullet (posereg.vehicles): valid, kept out of target/fmu/*.fmu, and
closing the loop with PoseRegulator.fmu through the project's master from the paper's
start to the goal (0, 0, theta_goal) at tau = 30 s. The bounds are regression bounds on
what was measured (the Husky, a skid steer driven with the track of its URDF, ends far
off without the identification; see each bound), not targets."""

import math
import pathlib
import subprocess
import sys
from functools import lru_cache

import pytest
from fmpy.validation import validate_fmu

from posereg import master, paths
from posereg.fmu import Slave, unpacked

VEHICLES = paths.FMU_DIR / "vehicles"
NAMES = ("Husky", "Pioneer3DX")
# (vehicle, goal deg): measured (axle mm, heading deg) -> bounds (mm, |deg|), with the
# defaults (identification on):
#   Husky 0: 0.097 mm, -0.019 deg; Husky 150: 0.26 mm, -0.056 deg (identify=0: 3947 mm,
#   -27.2 deg and 11.8 mm, +6.79 deg);
#   Pioneer3DX 0: 0.007 mm, 0.001 deg; Pioneer3DX 150: 0.05 mm, -0.03 deg (the same with identify=0).
BOUNDS = {("Husky", 0): (3, 1), ("Husky", 150): (3, 1),
          ("Pioneer3DX", 0): (1, 0.1), ("Pioneer3DX", 150): (1, 0.1)}


def fmu(name):
    return VEHICLES / f"{name}.fmu"


def scenario(goal_deg):
    return master.Run(regulator={"theta_goal": math.radians(goal_deg), "tau": 30.0})


@lru_cache(maxsize=None)
def final(name, goal_deg):
    """The summary of the closed loop (the default regulator) on a fresh instance."""
    return master.summary(master.closed_loop(scenario(goal_deg), name=name, record=False, plant=fmu(name)))


def test_vehicles_are_built_apart():
    assert sorted(p.stem for p in VEHICLES.glob("*.fmu")) == sorted(NAMES)
    assert not set(paths.FMUS) & {fmu(n) for n in NAMES}


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_validate(name):
    assert validate_fmu(str(fmu(name))) == []
    cli = pathlib.Path(sys.executable).parent / "fmpy"
    r = subprocess.run([str(cli), "validate", str(fmu(name))], capture_output=True, text=True)
    assert r.returncode == 0 and "No problems found" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("name", NAMES)
def test_interface_as_unicycle(name):
    md, _ = unpacked(fmu(name))
    assert "pybullet==3.2.7" in md.description
    variables = {v.name: v for v in md.modelVariables}
    causality = {n: variables[n].causality for n in ("v", "omega", "x", "y", "theta")}
    assert causality == {"v": "input", "omega": "input", "x": "output", "y": "output", "theta": "output"}
    starts = [float(variables[n].start) for n in ("x0", "y0", "theta0")]
    assert starts == [3.0, 2.0, math.pi]
    assert all(variables[n].causality == "parameter" for n in ("max_torque", "max_wheel_speed", "friction"))


@pytest.mark.parametrize("name", NAMES)
def test_start_pose_from_the_parameters(name):
    """x, y, theta are x0, y0, theta0 in initialization mode, and where Bullet put the
    robot after it (Bullet's positions are single precision)."""
    plant = Slave(fmu(name), f"placed{name}")
    start = (-1.5, 0.25, math.radians(-100))
    plant.set(**dict(zip(("x0", "y0", "theta0"), start)))
    plant.fmu.setupExperiment(startTime=0.0)
    plant.fmu.enterInitializationMode()
    assert tuple(plant.get("x", "y", "theta")) == start
    plant.fmu.exitInitializationMode()
    assert plant.get("x", "y", "theta") == pytest.approx(start, abs=1e-6)
    plant.free()


@pytest.mark.parametrize("name, goal", BOUNDS, ids=[f"{n}-{g}" for n, g in BOUNDS])
def test_closed_loop_with_the_regulator(name, goal):
    s = final(name, goal)
    position, heading = BOUNDS[name, goal]
    print(f"{name} goal {goal} deg: axle {s['axle'] * 1e3:.3f} mm, heading {s['heading_deg']:.3f} deg")
    assert s["axle"] * 1e3 < position
    assert abs(s["heading_deg"]) < heading


@pytest.mark.parametrize("name", NAMES)
def test_same_bits_and_no_interference(name):
    """Two instances stepped in turn in one process end where a lone run ends, bit for bit."""
    loops = [master.Loop(scenario(150), *master.instances(f"{name}{i}", plant=fmu(name)), record=False)
             for i in range(2)]
    while all([loop.advance() for loop in loops]):
        pass
    for loop in loops:
        loop.free()
    alone = final(name, 150)["final_pose"]
    assert [tuple(loop.pose) for loop in loops] == [alone, alone]


def drive(name, v, omega, step, steps):
    """The poses of a lone plant under constant commands, after each communication step."""
    plant = Slave(fmu(name), f"driven{name}")
    plant.fmu.setupExperiment(startTime=0.0)
    plant.fmu.enterInitializationMode()
    plant.fmu.exitInitializationMode()
    plant.set(v=v, omega=omega)
    poses = []
    for k in range(steps):
        plant.fmu.doStep(k * step, step)
        poses.append(tuple(plant.get("x", "y", "theta")))
    plant.free()
    return poses


def test_heading_is_unwrapped():
    """Spinning in place for 10 s at 2 rad/s: theta runs on past pi, continuous."""
    headings = [pose[2] for pose in drive("Pioneer3DX", 0.0, 2.0, 0.01, 1000)]
    assert max(abs(b - a) for a, b in zip(headings, headings[1:])) < 0.03
    assert 19.0 < headings[-1] - math.pi < 20.0


def test_physics_steps_are_whole_milliseconds():
    """Bullet steps 1 ms whatever the communication step that divides into it: 1 s in steps
    of 10 ms or of 2 ms ends on the same bits (the commands are constant)."""
    assert drive("Husky", 0.5, 0.3, 0.01, 100)[-1] == drive("Husky", 0.5, 0.3, 0.002, 500)[-1]
