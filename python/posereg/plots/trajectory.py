"""The demo's closed loop: path with headings, heading, tracking error and commands."""

import math

import matplotlib.pyplot as plt

from posereg.master import ROW


def plot(rows, path, goal=(0.0, 0.0), course=None):
    """`rows` of posereg.master.ROW, to the PNG `path`; the goal position `goal`, and
    with `course` (a dict of `waypoints` [(x, y, theta_deg, t)], `obstacles` [(x, y, r)]
    and `robot_radius`) the obstacles, the robot's circle at the closest pass of each,
    and the waypoints with their headings."""
    col = {name: [r[i] for r in rows] for i, name in enumerate(ROW)}
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    a = ax[0][0]
    if course:
        draw_course(a, rows, course)
    a.plot(col["x_ref"], col["y_ref"], "k--", label="reference z_d")
    a.plot(col["z1"], col["z2"], "C1", label="controlled point z")
    a.plot(col["x"], col["y"], "C0", label="axle centre")
    for r in rows[:: max(1, len(rows) // 25)]:
        a.annotate("", xy=(r[1] + 0.15 * math.cos(r[3]), r[2] + 0.15 * math.sin(r[3])), xytext=(r[1], r[2]),
                   arrowprops={"arrowstyle": "->", "color": "C2"})
    a.plot([col["x"][0]], [col["y"][0]], "go", label="start")
    a.plot([goal[0]], [goal[1]], "r*", markersize=12, label="goal")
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


def draw_course(a, rows, course):
    """Obstacles (grey), the robot's circle where it passes each closest (dashed) and the
    waypoints (squares, arrows: heading) on the axes `a`."""
    radius = course.get("robot_radius", 0.0)
    for k, (x, y, r) in enumerate(course.get("obstacles", [])):
        a.add_patch(plt.Circle((x, y), r, color="0.6", label="obstacle" if k == 0 else None))
        closest = min(rows, key=lambda row: math.hypot(row[1] - x, row[2] - y))
        if radius > 0:
            a.add_patch(plt.Circle((closest[1], closest[2]), radius, fill=False, linestyle="--", color="C0",
                                   label="robot at its closest" if k == 0 else None))
    for k, (x, y, theta_deg, t) in enumerate(course.get("waypoints", [])):
        a.plot([x], [y], "ms", label="waypoint" if k == 0 else None)
        th = math.radians(theta_deg)
        a.annotate(f"{t:g} s", xy=(x + 0.3 * math.cos(th), y + 0.3 * math.sin(th)), xytext=(x, y),
                   arrowprops={"arrowstyle": "->", "color": "m"}, fontsize=8)
