"""A validation campaign: the first N runs of the accuracy suite (`posereg cases`, the same
generator and seeds as `cargo xtask accuracy`, so run k here is run k there) through the
packed FMUs, with an fmpy Gauss-Seidel master, on Dask workers: a LocalCluster on
127.0.0.1 by default, or any cluster by address. One row a run, sorted by run index, in
runs.parquet and runs.csv; a run the FMUs refuse is a failed row with the FMU's message;
`resume` keeps the rows already written. Run it as `python -m xtask.campaign --help`."""

import csv
import hashlib
import json
import math
import os
import pathlib
import socket
import subprocess
import sys
import tempfile
import time

COLUMNS = ["run", "pair", "seed", "draw", "planner", "controller", "heading_error_deg", "axle_error_m", "mse_m2",
           "fmu_vs_native", "wall_s", "worker", "error"]
POSE = ("x", "y", "theta")


def suite_cases(posereg, runs):
    """The suite's first `runs` runs, with their FMU parameters and native results."""
    # every pair has at least four runs (both planners, both baselines): a quarter as many pairs suffice
    pairs = max(1, math.ceil(runs / 4))
    out = subprocess.run([str(posereg), "cases", str(pairs)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)[:runs]


# --- worker side: FMUs extracted once per worker process, instances reused ---------------

_WORKER = {}


class _Fmu:
    """One FMU instance kept for the worker's tasks (reset between runs), with the
    messages its logger received."""

    def __init__(self, path, name):
        from ctypes import byref
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
            fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
        from fmpy import calloc, free
        from fmpy.logging import addLoggerProxy
        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.messages = []

        def logger(env, instance, status, category, message):
            if status > 1:  # above fmi2Warning: keep what the FMU said
                self.messages.append(message.decode(errors="replace"))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))  # formats the FMU's "%s" messages
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path, tempfile.mkdtemp()),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks)
        self.fresh = True

    def start(self, parameters):
        if not self.fresh:
            self.fmu.reset()
        self.fresh = False
        self.messages.clear()
        for name, value in parameters.items():
            if self.types[name] == "Integer":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])


def _instances(fmus):
    """The worker's two FMU instances for these FMU bytes: extracted and loaded once."""
    key = hashlib.sha256(b"".join(fmus[n] for n in sorted(fmus))).hexdigest()
    if key not in _WORKER:
        directory = pathlib.Path(tempfile.mkdtemp(prefix="posereg-campaign-"))
        paths = {}
        for name, data in fmus.items():
            paths[name] = directory / f"{name}.fmu"
            paths[name].write_bytes(data)
        _WORKER[key] = (_Fmu(str(paths["PoseRegulator"]), "regulator"), _Fmu(str(paths["Unicycle"]), "plant"))
    return _WORKER[key]


def run_case(case, regulator, plant):
    """One closed loop (Gauss-Seidel: plant pose -> regulator -> commands -> plant ->
    doStep both): its row."""
    started = time.perf_counter()
    reg, pl = case["regulator"], case["plant"]
    p = case["run_parameters"]
    row = {"run": case["run"], "pair": case["pair"], "seed": case["seed"], "draw": case["draw"],
           "planner": case["planner"], "controller": case["controller"], "worker": socket.gethostname()
           + f":{os.getpid()}", "error": ""}
    try:
        regulator.start(reg)
        plant.start(pl)
        t0, h, stop = p["start_time"], p["step_size"], p["stop_time"]
        for f in (regulator.fmu, plant.fmu):
            f.setupExperiment(startTime=t0, stopTime=stop)
            f.enterInitializationMode()
        # the inner loop calls fmpy's ctypes functions with arrays made once: half the
        # time of getReal/setReal, which build them at every call
        from ctypes import c_double, c_uint
        vrs = lambda fmu, names: (c_uint * len(names))(*(fmu.vr[n] for n in names))
        pose_vr, reg_pose = vrs(plant, POSE), vrs(regulator, POSE)
        outs, cmd = vrs(regulator, ("v", "omega", "e1", "e2")), vrs(plant, ("v", "omega"))
        pose, out, command = (c_double * 3)(), (c_double * 4)(), (c_double * 2)()
        rc, pc = regulator.fmu.component, plant.fmu.component
        get, set_reg, set_plant = plant.fmu.fmi2GetReal, regulator.fmu.fmi2SetReal, plant.fmu.fmi2SetReal
        get(pc, pose_vr, 3, pose)
        set_reg(rc, reg_pose, 3, pose)
        plant.fmu.exitInitializationMode()
        regulator.fmu.exitInitializationMode()
        steps = round((stop - t0) / h)
        arrival = t0 + reg["tau"]
        squares = []
        for k in range(steps + 1):
            t = t0 + k * h
            get(pc, pose_vr, 3, pose)
            set_reg(rc, reg_pose, 3, pose)
            regulator.fmu.fmi2GetReal(rc, outs, 4, out)
            if t <= arrival + h / 2:
                squares.append(out[2] * out[2] + out[3] * out[3])
            if k == steps:
                break
            command[0], command[1] = out[0], out[1]
            set_plant(pc, cmd, 2, command)
            regulator.fmu.doStep(t, h)
            plant.fmu.doStep(t, h)
        x, y, theta = pose[0], pose[1], pose[2]
        native = case["native"]["final_pose"]
        row.update(heading_error_deg=abs(math.degrees(math.remainder(theta - reg["theta_goal"], 2 * math.pi))),
                   axle_error_m=math.hypot(x - reg["x_goal"], y - reg["y_goal"]),
                   mse_m2=sum(squares) / len(squares),
                   fmu_vs_native=max(abs(x - native["x"]), abs(y - native["y"]), abs(theta - native["theta"])))
    except Exception as e:  # the FMU refused: a failed row with what it said
        said = "; ".join(regulator.messages + plant.messages)
        row.update(heading_error_deg=math.nan, axle_error_m=math.nan, mse_m2=math.nan, fmu_vs_native=math.nan,
                   error=f"{e}: {said}" if said else str(e))
    row["wall_s"] = time.perf_counter() - started
    return row


def run_batch(fmus, batch):
    """A task: a batch of cases on one worker."""
    regulator, plant = _instances(fmus)
    return [run_case(case, regulator, plant) for case in batch]


# --- client side ----------------------------------------------------------------------

def read_rows(path):
    if not path.exists():
        return {}
    with open(path, newline="") as f:
        return {int(r["run"]): r for r in csv.DictReader(f)}


def write_rows(directory, rows):
    """runs.csv and runs.parquet, sorted by run index; each written to a temporary file
    and renamed, so a campaign killed while writing leaves the previous complete file."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    ordered = [rows[k] for k in sorted(rows)]
    with open(directory / "runs.csv.part", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(ordered)
    os.replace(directory / "runs.csv.part", directory / "runs.csv")
    numeric = {"run", "pair", "seed", "planner", "heading_error_deg", "axle_error_m", "mse_m2", "fmu_vs_native",
               "wall_s"}
    columns = {}
    for c in COLUMNS:
        values = [r[c] for r in ordered]
        columns[c] = [float(v) if v not in ("", None) else math.nan for v in values] if c in numeric else values
    for c in ("run", "pair", "seed", "planner"):
        columns[c] = [int(v) for v in columns[c]]
    pq.write_table(pa.table(columns), directory / "runs.parquet.part")
    os.replace(directory / "runs.parquet.part", directory / "runs.parquet")


class Progress:
    """A progress line on stderr: done / total, rate, time left."""

    def __init__(self, total, done):
        self.total, self.done, self.start, self.first = total, done, time.monotonic(), done

    def advance(self, n):
        self.done += n
        elapsed = time.monotonic() - self.start
        rate = (self.done - self.first) / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else math.inf
        bar = "#" * int(30 * self.done / max(self.total, 1))
        sys.stderr.write(f"\r[{bar:<30}] {self.done}/{self.total} runs, {rate:.1f} runs/s, {left:.0f} s left ")
        sys.stderr.flush()


def campaign(fmu_dir, posereg, out_dir, runs, workers=None, scheduler=None, batch=None, resume=False,
             cases=None, retries=2, on_batch=None):
    """Runs the campaign; returns (rows by run index, seconds)."""
    import dask
    from dask.distributed import Client, LocalCluster, as_completed
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = read_rows(out_dir / "runs.csv") if resume else {}
    todo = [c for c in (cases if cases is not None else suite_cases(posereg, runs)) if c["run"] not in rows]
    fmus = {name: (pathlib.Path(fmu_dir) / f"{name}.fmu").read_bytes() for name in ("PoseRegulator", "Unicycle")}
    started = time.monotonic()
    # the workers' statistical profiler samples the running task every 10 ms, holding the
    # GIL: it slowed each run by about a fifth (the nanny hands this config to the workers)
    dask.config.set({"distributed.worker.profile.enabled": False})
    if scheduler:
        client, cluster = Client(scheduler), None
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0")
        client = Client(cluster)
    try:
        n = len(client.scheduler_info()["workers"]) or 1
        size = batch or max(1, min(50, math.ceil(len(todo) / (4 * n))))
        fmus_future = client.scatter(fmus, broadcast=True)
        futures = [client.submit(run_batch, fmus_future, todo[i:i + size], retries=retries, pure=False)
                   for i in range(0, len(todo), size)]
        progress = Progress(len(todo) + len(rows), len(rows))
        for future in as_completed(futures):
            for row in future.result():
                rows[row["run"]] = row
            progress.advance(len(future.result()))
            write_rows(out_dir, rows)  # an interrupted campaign keeps every finished batch
            if on_batch:
                on_batch(rows, client)
        sys.stderr.write("\n")
    finally:
        client.close()
        if cluster:
            cluster.close()
    write_rows(out_dir, rows)
    return rows, time.monotonic() - started
