"""`cargo xtask demo`: the default closed loop (the paper's start (3, 2, 180 deg), goal
(0, 0, 0), d = (0.1 m/s, -0.1 rad/s), PIC, axle centre on the goal) through the packed
FMUs, driven by an fmpy master. Prints the final errors and writes
target/demo/trajectory.csv and target/demo/trajectory.png."""

import csv
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from cosim import Run, closed_loop, summary  # noqa: E402

COLUMNS = ("t", "x", "y", "theta", "v", "omega", "z1", "z2", "x_ref", "y_ref", "e1", "e2")


def plot(rows, path):
    col = {name: [r[i] for r in rows] for i, name in enumerate(COLUMNS)}
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    a = ax[0][0]
    a.plot(col["x_ref"], col["y_ref"], "k--", label="reference z_d")
    a.plot(col["z1"], col["z2"], "C1", label="controlled point z")
    a.plot(col["x"], col["y"], "C0", label="axle centre")
    for r in rows[:: max(1, len(rows) // 25)]:
        a.annotate("", xy=(r[1] + 0.15 * math.cos(r[3]), r[2] + 0.15 * math.sin(r[3])), xytext=(r[1], r[2]),
                   arrowprops={"arrowstyle": "->", "color": "C2"})
    a.plot([col["x"][0]], [col["y"][0]], "go", label="start")
    a.plot([0], [0], "r*", markersize=12, label="goal")
    a.set(xlabel="x (m)", ylabel="y (m)", title="Path (arrows: heading)", aspect="equal")
    a.legend(fontsize=8)
    a = ax[0][1]
    a.plot(col["t"], [math.degrees(math.remainder(th, 2 * math.pi)) for th in col["theta"]], label="theta")
    a.axhline(0.0, color="r", linestyle=":", label="goal heading")
    a.set(xlabel="t (s)", ylabel="deg", title="Heading")
    a.legend(fontsize=8)
    a = ax[1][0]
    a.plot(col["t"], [e * 100 for e in col["e1"]], label="e1")
    a.plot(col["t"], [e * 100 for e in col["e2"]], label="e2")
    a.set(xlabel="t (s)", ylabel="cm", title="Tracking error e = z - z_d")
    a.legend(fontsize=8)
    a = ax[1][1]
    a.plot(col["t"], col["v"], label="v (m/s)")
    a.plot(col["t"], col["omega"], label="omega (rad/s)")
    a.set(xlabel="t (s)", title="Commands")
    a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(target):
    out = pathlib.Path(target) / "demo"
    out.mkdir(parents=True, exist_ok=True)
    loop = closed_loop(Run())
    s = summary(loop)
    with open(out / "trajectory.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(loop.rows)
    plot(loop.rows, out / "trajectory.png")
    family = {1: "Q_y", 2: "Q_x", 3: "C_y", 4: "C_x"}[s["family"]]
    direction = "forward" if s["direction"] == 1 else "backward"
    print(f"default scenario through PoseRegulator.fmu + Unicycle.fmu: {family} path, phi = "
          f"{math.degrees(s['phi']):.0f} deg, {direction}, {s['path_length']:.2f} m")
    print(f"final position error (axle centre): {s['axle'] * 100:.3f} cm")
    print(f"final heading error: {s['heading_deg']:+.3f} deg")
    print(f"mean squared tracking error over [0, tau]: {s['mse'] * 1e4:.3f} cm^2")
    print(f"wrote {out / 'trajectory.csv'} and {out / 'trajectory.png'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ROOT / "target")
