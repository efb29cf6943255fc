"""`cargo xtask demo`: the default closed loop (the paper's start (3, 2, 180 deg), goal
(0, 0, 0), d = (0.1 m/s, -0.1 rad/s), PIC, axle centre on the goal) through the packed
FMUs of TARGET_DIR/fmu with the project's master. Prints the final errors and writes
TARGET_DIR/demo/trajectory.csv and trajectory.png; then the same through a waypoint and
past two obstacles (the paper's future work, docs/future_work.md), to course.csv and
course.png. python -m posereg.demo [TARGET_DIR]"""

import csv
import math
import pathlib
import sys

from posereg import paths
from posereg.master import ROW, Run, closed_loop, summary
from posereg.plots import trajectory

FAMILIES = {1: "Q_y", 2: "Q_x", 3: "C_y", 4: "C_x"}
# the first obstacle sits on the default run's path (its axle centre at t = 20 s)
COURSE = {"waypoints": [(2.0, -1.0, 0.0, 15.0)], "obstacles": [(1.9, 0.07, 0.3), (3.9, 1.2, 0.3)],
          "robot_radius": 0.26}


def text(entries):
    """A course list as PoseRegulator's text parameter: entries by ';', fields by ','."""
    return "; ".join(",".join(f"{v:g}" for v in entry) for entry in entries)


def write(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(ROW)
        w.writerows(rows)


def course_run(target, out):
    """The default scenario through COURSE's waypoint and past its obstacles."""
    regulator = {"waypoints": text(COURSE["waypoints"]), "obstacles": text(COURSE["obstacles"]),
                 "robot_radius": COURSE["robot_radius"]}
    loop = closed_loop(Run(regulator=regulator), fmu_dir=target / "fmu")
    s = summary(loop)
    write(loop.rows, out / "course.csv")
    trajectory.plot(loop.rows, out / "course.png", course=COURSE)
    radius = COURSE["robot_radius"]
    clear = min(math.hypot(r[1] - x, r[2] - y) - ob - radius for r in loop.rows for x, y, ob in COURSE["obstacles"])
    for x, y, theta_deg, t in COURSE["waypoints"]:
        row = min(loop.rows, key=lambda r: abs(r[0] - t))
        print(f"with a waypoint and two obstacles: at the waypoint ({x:g}, {y:g}, {theta_deg:g} deg) at {t:g} s "
              f"{math.dist(row[1:3], (x, y)) * 100:.3f} cm, "
              f"{math.degrees(math.remainder(row[3] - math.radians(theta_deg), 2 * math.pi)):+.3f} deg")
    print(f"with a waypoint and two obstacles: least clearance of the robot's circle {clear:.3f} m; final "
          f"position error {s['axle'] * 100:.3f} cm, heading error {s['heading_deg']:+.3f} deg")


def main(target):
    out = target / "demo"
    out.mkdir(parents=True, exist_ok=True)
    loop = closed_loop(Run(), fmu_dir=target / "fmu")
    s = summary(loop)
    write(loop.rows, out / "trajectory.csv")
    trajectory.plot(loop.rows, out / "trajectory.png")
    direction = "forward" if s["direction"] == 1 else "backward"
    print(f"default scenario through PoseRegulator.fmu + Unicycle.fmu: {FAMILIES[s['family']]} path, phi = "
          f"{math.degrees(s['phi']):.0f} deg, {direction}, {s['path_length']:.2f} m")
    print(f"final position error (axle centre): {s['axle'] * 100:.3f} cm")
    print(f"final heading error: {s['heading_deg']:+.3f} deg")
    print(f"mean squared tracking error over [0, tau]: {s['mse'] * 1e4:.3f} cm^2")
    course_run(target, out)
    print(f"wrote {out / 'trajectory.csv'}, {out / 'trajectory.png'}, {out / 'course.csv'} and {out / 'course.png'}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else paths.TARGET)
