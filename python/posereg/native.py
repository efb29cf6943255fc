"""The native closed loop (`posereg simulate`, the core's own loop) on a master's
scenario, and the FMUs' final pose compared with it."""

import json
import subprocess

from posereg import paths
from posereg.master import Run


def arguments(run: Run):
    """The CLI's arguments for `run`, each FMU's by its component's name (some names,
    such as v_max and wheel_radius, two FMUs have); a text (waypoints, obstacles) is one
    argument as it stands, as no shell sees it."""
    args = []
    for component, values in (("regulator", run.regulator), ("plant", run.plant), ("sensor", run.sensor or {})):
        args += [f"{component}.{k}={v}" for k, v in values.items()]
    args += [f"step_size={run.step}", f"start_time={run.start}", f"stop_time={run.stop}"]
    args += [f"push={p.start}:{p.duration}:{p.vx}:{p.vy}" for p in run.pushes]
    args += [f"goal_change={c.t}:{c.x_goal}:{c.y_goal}:{c.theta_goal}:{c.tau}" for c in run.goal_changes]
    return args


def simulate(run: Run, cli=paths.POSEREG):
    """`posereg simulate` on `run`: its JSON output."""
    out = subprocess.run([str(cli), "simulate", *arguments(run)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def differences(pose, native):
    """|dx|, |dy|, |dtheta| of a final pose from the native loop's `final_pose`."""
    return abs(pose[0] - native["x"]), abs(pose[1] - native["y"]), abs(pose[2] - native["theta"])


def check(run: Run, pose, tolerance=1e-9):
    """The FMUs' final `pose` equals `posereg simulate`'s within `tolerance` (else an
    AssertionError); its JSON."""
    ref = simulate(run)
    dx, dy, dtheta = differences(pose, ref["final_pose"])
    print(f"  FMUs vs posereg simulate: |dx| {dx:.1e}, |dy| {dy:.1e}, |dtheta| {dtheta:.1e}")
    if max(dx, dy, dtheta) >= tolerance:
        raise AssertionError(f"FMUs {pose} vs native {ref['final_pose']}")
    return ref
