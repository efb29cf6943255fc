"""Connects Unicycle.fmu and PoseRegulator.fmu in libcosim (libcosimpy) and prints the
final values as JSON. Run as a subprocess: libcosim aborts the process on an FMU error
during initialization. Usage:

    python libcosim_run.py REGULATOR.fmu PLANT.fmu THETA_GOAL CONTROLLER [NAME=VALUE ...] [--at T,T,...]

each NAME=VALUE a regulator parameter set as its type says (a String's text as it stands,
e.g. waypoints=...), after the paper's scenario's; with --at, the plant's pose at each of
those times too ("poses": [[t, x, y, theta], ...])."""

import json
import math
import sys

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message

NS = 1_000_000_000


def add(execution, path, name):
    """The slave's index, its value references and its variables' types by name."""
    slave = CosimLocalSlave(fmu_path=path, instance_name=name)
    if not slave.ptr():
        raise RuntimeError(f"cannot load {path}: {get_last_error_message()}")
    index = execution.add_local_slave(local_slave=slave)
    variables = execution.slave_variables(slave_index=index)
    return index, {v.name.decode(): v.reference for v in variables}, {v.name.decode(): v.type for v in variables}


def initial_value(execution, index, reference, kind, value):
    """Sets a text as a String, else the number its type reads."""
    if kind == CosimVariableType.STRING.value:
        return execution.string_initial_value(index, reference, value)
    if kind == CosimVariableType.INTEGER.value:
        return execution.integer_initial_value(index, reference, int(value))
    return execution.real_initial_value(index, reference, float(value))


def main(regulator_fmu, plant_fmu, theta_goal, controller, parameters=(), times=()):
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=round(0.01 * NS))
    reg, r, kinds = add(execution, regulator_fmu, "regulator")
    plant, p, _ = add(execution, plant_fmu, "plant")
    for name in ("x", "y", "theta"):
        assert execution.connect_real_variables(plant, p[name], reg, r[name]) == 0, get_last_error_message()
    for name in ("v", "omega"):
        assert execution.connect_real_variables(reg, r[name], plant, p[name]) == 0, get_last_error_message()
    assert execution.real_initial_value(reg, r["theta_goal"], theta_goal)
    assert execution.integer_initial_value(reg, r["controller"], controller)
    assert execution.integer_initial_value(reg, r["target"], 0)
    assert execution.integer_initial_value(reg, r["planner"], 0)  # the paper's scenario
    for name, value in parameters:
        assert initial_value(execution, reg, r[name], kinds[name], value), get_last_error_message()
    # the regulator plans from its pose inputs when initialization ends: give it the start
    for name, value in (("x", 3.0), ("y", 2.0), ("theta", math.pi)):
        assert execution.real_initial_value(reg, r[name], value)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)
    poses = []
    for t in times:
        if not execution.simulate_until(target_time=round(t * NS)):
            raise RuntimeError(f"simulation failed: {get_last_error_message()}")
        poses.append([execution.status().current_time / NS, *observer.last_real_values(plant, [p[v] for v in
                                                                                             ("x", "y", "theta")])])
    ok = execution.simulate_until(target_time=32 * NS)
    status = execution.status()
    if not ok or status.state == 2:
        raise RuntimeError(f"simulation failed: {get_last_error_message()}")
    x, y, theta = observer.last_real_values(plant, [p["x"], p["y"], p["theta"]])
    z1, z2 = observer.last_real_values(reg, [r["z1"], r["z2"]])
    family, direction = observer.last_integer_values(reg, [r["family"], r["direction"]])
    print(json.dumps({"time": status.current_time / NS, "x": x, "y": y, "theta": theta, "z1": z1, "z2": z2,
                      "family": family, "direction": direction, "poses": poses}))


if __name__ == "__main__":
    rest = sys.argv[5:]
    at = rest.index("--at") if "--at" in rest else len(rest)
    times = [float(t) for t in rest[at + 1].split(",")] if at < len(rest) else []
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), [a.split("=", 1) for a in rest[:at]], times)
