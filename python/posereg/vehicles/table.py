"""The vehicle table (`cargo xtask vehicles`): the paper's scenarios and a few seeded pairs,
with PIC and STC, on the Unicycle, Pioneer3DX and Husky FMUs, with no sensor, a motion
capture or a GPS + compass PoseSensor between plant and regulator, all through the packed
FMUs and the project's master, in a process pool. Writes OUT/runs.csv (one row a run),
OUT/table.md (per vehicle, sensor and controller), OUT/paths_<vehicle>.png and
OUT/errors.png.

    python -m posereg.vehicles.table [--workers 2] [--vehicle ...] [--sensor ...] [--scenarios N] [--untold] [--set NAME=VALUE ...]

The regulator is told each sensor's specs (its pose_* parameters) unless --untold.
"""

import argparse
import csv
import math
import pathlib
import random
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from posereg import paths
from posereg.master import ROW, Loop, Run, instances, sensor_instance, summary
from posereg.setups import CONTROLLERS, PLANTS, SENSORS, sensor, told

PAPER_GAINS = {"kp": 1.5, "ki": 1.5, "k1": 0.6, "k2": 0.03}
FOUR_GOALS_DEG = (0.0, 150.0, 220.0, 315.0)
FOUR_STARTS = ((-2.0, -2.0, 0.0), (2.5, -1.5, 90.0), (3.0, 1.0, 180.0), (-3.0, 1.0, -90.0))
DRAWN, SEED = 4, 16  # the seeded further pairs: how many, and random.Random's seed
PATH_EVERY = 0.05  # s between the recorded path's points
COLUMNS = ["run", "scenario", "vehicle", "sensor", "controller", "x0", "y0", "theta0_deg", "x_goal", "y_goal",
           "theta_goal_deg", "tau", "step", "axle_error_m", "heading_error_deg", "mse_m2", "peak_v", "peak_omega",
           "wall_s", "error"]


@dataclass(frozen=True)
class Scenario:
    name: str
    start: tuple  # x m, y m, theta deg
    goal: tuple
    tau: float
    step: float = 0.01
    gains: float = 1.0  # times the paper's


def scenarios():
    """The paper's four goals (evaluation/src/paper.rs `four_goals`) and four starts
    (`four_starts`: tau 15 s, gains doubled, 1 ms), then DRAWN pairs: goal in the 4 m square
    about the origin, start 1.5 to 4 m from it in any direction, both headings uniform,
    tau 20 to 40 s."""
    out = [Scenario(f"four goals {g:g} deg", (3.0, 2.0, 180.0), (0.0, 0.0, g), 30.0) for g in FOUR_GOALS_DEG]
    out += [Scenario(f"four starts ({x:g}, {y:g}, {t:g} deg)", (x, y, t), (0.0, 0.0, 90.0), 15.0, 1e-3, 2.0)
            for x, y, t in FOUR_STARTS]
    r = random.Random(SEED)
    for k in range(DRAWN):
        goal = (r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-180, 180))
        distance, bearing = r.uniform(1.5, 4), r.uniform(-math.pi, math.pi)
        start = (goal[0] + distance * math.cos(bearing), goal[1] + distance * math.sin(bearing), r.uniform(-180, 180))
        out.append(Scenario(f"drawn {k + 1}", start, goal, round(r.uniform(20, 40), 1)))
    return out


def run_of(scenario, index, vehicle, sensor_name, controller, tell=True, extra=None):
    """The master's Run; the sensor's noise seed is the scenario's index + 1. With `tell`
    the regulator is told the sensor's specs (its pose_* parameters); `extra`: further
    regulator parameters."""
    x0, y0, t0 = scenario.start
    xg, yg, tg = scenario.goal
    plant = PLANTS[vehicle]
    regulator = {"x_goal": xg, "y_goal": yg, "theta_goal": math.radians(tg), "tau": scenario.tau,
                 "controller": CONTROLLERS[controller], **plant.limits, **(told(sensor_name) if tell else {}),
                 **{k: v * scenario.gains for k, v in PAPER_GAINS.items()}, **(extra or {})}
    return Run(regulator=regulator, plant={"x0": x0, "y0": y0, "theta0": math.radians(t0), **plant.parameters},
               step=scenario.step, stop=scenario.tau + 2.0, sensor=sensor(sensor_name, index + 1))


def execute(task):
    """One run in a pool process: (row, path as [(x, y)])."""
    run_index, index, scenario, vehicle, sensor_name, controller, fmu_dir, tell, extra = task
    run = run_of(scenario, index, vehicle, sensor_name, controller, tell, extra)
    row = {"run": run_index, "scenario": scenario.name, "vehicle": vehicle, "sensor": sensor_name,
           "controller": controller, "x0": scenario.start[0], "y0": scenario.start[1],
           "theta0_deg": scenario.start[2], "x_goal": scenario.goal[0], "y_goal": scenario.goal[1],
           "theta_goal_deg": scenario.goal[2], "tau": scenario.tau, "step": scenario.step, "error": ""}
    started = time.perf_counter()
    regulator, plant = instances(fmu_dir=fmu_dir, plant=fmu_dir / PLANTS[vehicle].fmu, keep_messages=True)
    sensor_fmu = None if run.sensor is None else sensor_instance(fmu_dir=fmu_dir, keep_messages=True)
    slaves = [s for s in (regulator, plant, sensor_fmu) if s is not None]
    path = []
    try:
        loop = Loop(run, regulator, plant, sensor=sensor_fmu).finish()
        s = summary(loop)
        v, omega = ROW.index("v"), ROW.index("omega")
        row.update(axle_error_m=s["axle"], heading_error_deg=s["heading_deg"], mse_m2=s["mse"],
                   peak_v=max(abs(r[v]) for r in loop.rows), peak_omega=max(abs(r[omega]) for r in loop.rows))
        every = max(1, round(PATH_EVERY / scenario.step))
        path = [(r[1], r[2]) for r in loop.rows[::every]] + [tuple(loop.pose[:2])]
    except Exception as e:  # the FMUs refused: a failed row with what they said
        said = "; ".join(m for s in slaves for m in s.messages)
        row.update({c: math.nan for c in ("axle_error_m", "heading_error_deg", "mse_m2", "peak_v", "peak_omega")},
                   error=f"{e}: {said}" if said else str(e))
    finally:
        for s in slaves:
            try:
                s.free()
            except Exception:  # an instance in error may refuse fmi2Terminate; it is dropped anyway
                pass
    row["wall_s"] = time.perf_counter() - started
    return row, path


def tasks(fmu_dir, vehicles, sensors, controllers, count, tell, extra):
    out = []
    for index, scenario in enumerate(scenarios()[:count]):
        for vehicle in vehicles:
            for sensor_name in sensors:
                for controller in controllers:
                    out.append((len(out), index, scenario, vehicle, sensor_name, controller, fmu_dir, tell, extra))
    return out


def run_all(fmu_dir, vehicles=tuple(PLANTS), sensors=tuple(SENSORS), controllers=tuple(CONTROLLERS), count=None,
            workers=2, tell=True, extra=None):
    """Every run, in `workers` processes: (rows, paths) in run order."""
    todo = tasks(pathlib.Path(fmu_dir), vehicles, sensors, controllers, count, tell, extra)
    with ProcessPoolExecutor(workers) as pool:
        results = []
        for n, result in enumerate(pool.map(execute, todo), 1):
            results.append(result)
            sys.stderr.write(f"\r{n}/{len(todo)} runs ")
        sys.stderr.write("\n")
    return [r for r, _ in results], [p for _, p in results]


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)


def main():
    from posereg.vehicles import pictures, report  # matplotlib: here, not in every pool process
    p = argparse.ArgumentParser(prog="python -m posereg.vehicles.table", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vehicle", nargs="+", choices=list(PLANTS), default=list(PLANTS))
    p.add_argument("--sensor", nargs="+", choices=list(SENSORS), default=list(SENSORS))
    p.add_argument("--controller", nargs="+", choices=list(CONTROLLERS), default=list(CONTROLLERS))
    p.add_argument("--scenarios", type=int, help="the first N scenarios only")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--untold", action="store_true", help="the regulator is not told the sensor's specs")
    p.add_argument("--set", nargs="+", default=[], metavar="NAME=VALUE", help="further regulator parameters")
    p.add_argument("--target", default=str(paths.TARGET), help="the build directory (its fmu/)")
    p.add_argument("--out", help="output directory (default: TARGET/vehicles)")
    a = p.parse_args()
    target = pathlib.Path(a.target)
    out = pathlib.Path(a.out) if a.out else target / "vehicles"
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    extra = {name: float(value) for name, value in (s.split("=", 1) for s in a.set)}
    rows, runs = run_all(target / "fmu", a.vehicle, a.sensor, a.controller, a.scenarios, a.workers, not a.untold,
                         extra)
    write_csv(out / "runs.csv", rows)
    (out / "table.md").write_text(report.table(rows))
    pictures.draw(rows, runs, out)
    failed = sum(1 for r in rows if r["error"])
    print(f"{len(rows)} runs in {time.monotonic() - started:.0f} s on {a.workers} processes, {failed} failed; "
          f"wrote {out / 'table.md'}, {out / 'runs.csv'} and the pictures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
