"""Builds the peer FMUs into target/peer/: PeerRegulator.fmu and PeerUnicycle.fmu, each
also unpacked beside it (for tests/c/timing.c). The parameters come from the posereg CLI
(`posereg plan` for the chosen reference, `posereg parameters` for the defaults), so the
peer follows the plan ours makes with the default configuration.

    python -m posereg.peer.build      (the project's venv: `cargo xtask timing` runs it)
"""

import json
import subprocess
import sys
import zipfile
from pathlib import Path

from posereg import paths

HERE = Path(__file__).resolve().parent
TARGET = paths.TARGET / "peer"


def posereg(*args):
    """The JSON a command of the posereg CLI (built in release) prints."""
    return json.loads(subprocess.run([str(paths.POSEREG), *args], check=True, capture_output=True, text=True).stdout)


def parameters():
    """What the peer's two slaves need: the curve and its time law, and the defaults."""
    reference = posereg("plan")["chosen"]["reference"]
    defaults = {p["name"]: p["default"] for p in posereg("parameters")}
    curve, shape = reference["curve"], reference["shape"]
    if reference["law"] != {"Fresh": "Quintic"} or "Axle" not in shape or defaults["controller"] != 1:
        sys.exit(f"the peer implements PIC on the axle shape with the quintic law, not {reference}")
    c1, c2, c3 = curve["c"]
    regulator = {
        "f0": curve["f0"], "c1": c1, "c2": c2, "c3": c3, "free_y": 1.0 if curve["free"] == "Y" else 0.0,
        "turn_c": curve["turn"][0], "turn_s": curve["turn"][1],
        "goal_x": reference["goal"]["x"], "goal_y": reference["goal"]["y"], "l": shape["Axle"]["l"],
        "sign": 1.0 if reference["direction"] == "Forward" else -1.0,
        "t0": reference["t0"], "tau": reference["tau"], "kp": defaults["kp"], "ki": defaults["ki"],
        "x": defaults["x0"], "y": defaults["y0"], "theta": defaults["theta0"],
    }
    unicycle = {name: defaults[name] for name in ("x0", "y0", "theta0", "d1", "d2")}
    ideal = ("d1_amp", "d2_amp", "v_max", "omega_max", "lag_v", "lag_omega", "accel_max", "alpha_max",
             "wheel_speed_max")
    if any(defaults[name] != 0 for name in ideal):
        sys.exit("the peer's plant has constant disturbances, no saturation and ideal actuators")
    return {"regulator": regulator, "unicycle": unicycle}


def main():
    TARGET.mkdir(parents=True, exist_ok=True)
    project = TARGET / "peer.json"
    project.write_text(json.dumps(parameters(), indent=1))
    for script, name in (("regulator.py", "PeerRegulator"), ("unicycle.py", "PeerUnicycle")):
        subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(HERE / script), str(project),
                        "-d", str(TARGET)], check=True)
        with zipfile.ZipFile(TARGET / f"{name}.fmu") as fmu:
            fmu.extractall(TARGET / name)
        print(f"{TARGET / name}.fmu, unpacked in {TARGET / name}/")


if __name__ == "__main__":
    main()
