"""Connects Unicycle.fmu and PoseRegulator.fmu in libcosim (libcosimpy) and prints the
final values as JSON. Run as a subprocess: libcosim aborts the process on an FMU error
during initialization. Usage: python libcosim_run.py REGULATOR.fmu PLANT.fmu THETA_GOAL CONTROLLER"""

import json
import math
import sys

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message

NS = 1_000_000_000


def add(execution, path, name):
    slave = CosimLocalSlave(fmu_path=path, instance_name=name)
    if not slave.ptr():
        raise RuntimeError(f"cannot load {path}: {get_last_error_message()}")
    index = execution.add_local_slave(local_slave=slave)
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(slave_index=index)}
    return index, refs


def main(regulator_fmu, plant_fmu, theta_goal, controller):
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=round(0.01 * NS))
    reg, r = add(execution, regulator_fmu, "regulator")
    plant, p = add(execution, plant_fmu, "plant")
    for name in ("x", "y", "theta"):
        assert execution.connect_real_variables(plant, p[name], reg, r[name]) == 0, get_last_error_message()
    for name in ("v", "omega"):
        assert execution.connect_real_variables(reg, r[name], plant, p[name]) == 0, get_last_error_message()
    assert execution.real_initial_value(reg, r["theta_goal"], theta_goal)
    assert execution.integer_initial_value(reg, r["controller"], controller)
    assert execution.integer_initial_value(reg, r["target"], 0)
    assert execution.integer_initial_value(reg, r["planner"], 0)  # the paper's scenario
    # the regulator plans from its pose inputs when initialization ends: give it the start
    for name, value in (("x", 3.0), ("y", 2.0), ("theta", math.pi)):
        assert execution.real_initial_value(reg, r[name], value)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)
    ok = execution.simulate_until(target_time=32 * NS)
    status = execution.status()
    if not ok or status.state == 2:
        raise RuntimeError(f"simulation failed: {get_last_error_message()}")
    x, y, theta = observer.last_real_values(plant, [p["x"], p["y"], p["theta"]])
    z1, z2 = observer.last_real_values(reg, [r["z1"], r["z2"]])
    family, direction = observer.last_integer_values(reg, [r["family"], r["direction"]])
    print(json.dumps({"time": status.current_time / NS, "x": x, "y": y, "theta": theta, "z1": z1, "z2": z2,
                      "family": family, "direction": direction}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]))
