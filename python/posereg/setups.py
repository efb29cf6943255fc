"""The controllers, plants and pose sensors the vehicle table and the campaign combine: each plant's FMU
(under the FMU directory), the limits the regulator is told, and the plant parameters that
only the Unicycle has (the paper's disturbance: Bullet's vehicles have no disturbance
inputs); each sensor's PoseSensor parameters (None: no sensor FMU at all)."""

import math
from dataclasses import dataclass, field

CONTROLLERS = {"PIC": 1, "STC": 2}  # PoseRegulator's `controller` codes


@dataclass(frozen=True)
class Plant:
    fmu: str  # relative to the FMU directory
    limits: dict = field(default_factory=dict)  # the regulator's v_max, omega_max
    parameters: dict = field(default_factory=dict)


PLANTS = {
    "Unicycle": Plant("Unicycle.fmu", parameters={"d1": 0.1, "d2": -0.1}),
    # the datasheet's 1.2 m/s and about 300 deg/s
    "Pioneer3DX": Plant("vehicles/Pioneer3DX.fmu", {"v_max": 1.2, "omega_max": math.radians(300)}),
    # Clearpath's 1.0 m/s and 2.0 rad/s
    "Husky": Plant("vehicles/Husky.fmu", {"v_max": 1.0, "omega_max": 2.0}),
}

SENSORS = {
    "ideal": None,
    "mocap": {"sigma_xy": 1e-3, "sigma_theta": math.radians(0.1), "period": 0.01, "latency": 0.02},
    "gps": {"sigma_xy": 1e-2, "sigma_theta": math.radians(1.0), "period": 0.1, "latency": 0.05},
}
SENSOR_LABELS = {"ideal": "ideal", "mocap": "motion capture (1 mm, 0.1 deg, 100 Hz, 20 ms)",
                 "gps": "GPS + compass (1 cm, 1 deg, 10 Hz, 50 ms)"}


def sensor(name, seed):
    """The sensor's parameters with its noise seed, or None for the ideal one."""
    return None if SENSORS[name] is None else {**SENSORS[name], "seed": seed}


def told(name):
    """PoseRegulator's pose_* parameters for the sensor: what it is told of its inputs."""
    spec = SENSORS[name] or {}
    return {f"pose_{k}": spec[k] for k in ("sigma_xy", "sigma_theta", "period", "latency") if k in spec}
