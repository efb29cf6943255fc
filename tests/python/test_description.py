"""The FMUs pass fmpy's and fmutool's checks, carry exactly what the generator writes,
and expose the documented variables."""

import ctypes
import hashlib
import json
import math
import os
import pathlib
import subprocess
import sys
import zipfile

import pytest
from fmpy.validation import validate_fmu

from posereg.fmu import unpacked
from posereg.paths import FMUS, PLANT, POSEREG, REGULATOR, SENSOR

ALL = pytest.mark.parametrize("path", FMUS, ids=[p.stem for p in FMUS])

FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean fmi2SetString
fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate
fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus
fmi2GetStringStatus""".split()


def library(path):
    _, directory = unpacked(path)
    return ctypes.CDLL(str(pathlib.Path(directory) / "binaries" / "linux64" / f"{path.stem}.so"))


def test_the_three_fmus_are_found():
    assert sorted(p.stem for p in FMUS) == ["PoseRegulator", "PoseSensor", "Unicycle"]


@ALL
def test_fmpy_validate(path):
    assert validate_fmu(str(path)) == []
    fmpy = pathlib.Path(sys.executable).parent / "fmpy"
    r = subprocess.run([str(fmpy), "validate", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "No problems found" in r.stdout, r.stdout + r.stderr


@ALL
def test_fmutool_check(path):
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", str(path), "-check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No semantic error against the FMI-2 standard" in r.stdout


# the platforms `cargo xtask test` packed (all three unless it ran with --native)
PLATFORMS = os.environ.get("POSEREG_PLATFORMS", "linux64 win64 darwin64").split()
LIBRARY = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}


@ALL
def test_packed_content(path):
    binaries = [f"binaries/{p}/{path.stem}.{LIBRARY[p]}" for p in PLATFORMS]
    with zipfile.ZipFile(path) as z:
        assert sorted(z.namelist()) == sorted(["modelDescription.xml", "model.png", "documentation/index.html",
                                               "documentation/closed_loop.png",
                                               "documentation/licenses/LICENSE.txt"] + binaries)
        assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in z.infolist())
        description = z.read("modelDescription.xml")
    aarch64 = path.parent / "linux-aarch64" / path.name
    if PLATFORMS != ["linux64"]:
        with zipfile.ZipFile(aarch64) as z:  # the same FMU, with the aarch64 Linux library as linux64's
            assert z.read("modelDescription.xml") == description
            assert f"binaries/linux64/{path.stem}.so" in z.namelist()
            assert not any(n.startswith(("binaries/win64", "binaries/darwin64")) for n in z.namelist())


@ALL
def test_guid_is_a_digest_of_the_content(path):
    with zipfile.ZipFile(path) as z:
        xml = z.read("modelDescription.xml").decode()
    md, _ = unpacked(path)
    digest = hashlib.sha256(xml.replace(f'guid="{md.guid}"', 'guid=""', 1).encode()).hexdigest()
    h = digest[:32]
    assert md.guid == f"{{{h[:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:32]}}}"


@ALL
def test_value_references_are_unique(path):
    md, _ = unpacked(path)
    refs = [v.valueReference for v in md.modelVariables]
    assert len(refs) == len(set(refs))


@ALL
def test_exports_the_34_functions_and_nothing_else(path):
    library(path)  # it loads
    _, directory = unpacked(path)
    so = pathlib.Path(directory) / "binaries" / "linux64" / f"{path.stem}.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", "--extern-only", str(so)], capture_output=True, text=True,
                        check=True)
    assert len(FUNCTIONS) == 34 and sorted(line.split()[-1] for line in nm.stdout.splitlines()) == sorted(FUNCTIONS)


@ALL
def test_default_experiment_and_capabilities(path):
    md, _ = unpacked(path)
    e = md.defaultExperiment
    assert (float(e.startTime), float(e.stopTime), float(e.stepSize)) == (0.0, 32.0, 0.01)
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def descriptors():
    """Every parameter as the core's descriptors define it (`posereg parameters`)."""
    out = subprocess.run([str(POSEREG), "parameters"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


@pytest.mark.parametrize("path,scope", [(REGULATOR, "regulator"), (PLANT, "plant"), (SENSOR, "sensor")],
                         ids=["PoseRegulator", "Unicycle", "PoseSensor"])
def test_parameters_are_the_core_descriptors(path, scope):
    md, _ = unpacked(path)
    variables = {v.name: v for v in md.modelVariables}
    expected = [d for d in descriptors() if d["scope"] == scope]
    parameters = [v.name for v in md.modelVariables if v.causality == "parameter"]
    assert parameters == [d["name"] for d in expected], "the FMU's parameters, in order, are the descriptors'"
    for d in expected:
        v = variables[d["name"]]
        assert (v.type, v.description) == (d["type"], d["description"]), d["name"]
        assert v.variability == ("tunable" if d["tunable"] else "fixed"), d["name"]
        read = {"Real": float, "Integer": int, "String": str}[d["type"]]
        assert read(v.start) == d["default"], d["name"]
        if d["type"] == "String":
            assert d["format"] in v.description, "a text's description gives its entries' shape"
        elif d["type"] == "Real":
            assert (v.unit, v.displayUnit) == (d["unit"], d["display_unit"]), d["name"]
            for bound, value in (("min", v.min), ("max", v.max)):
                assert (None if value is None else float(value)) == d[bound], (d["name"], bound)
            if d["min_open"] or d["max_open"]:
                assert v.description.endswith(")") or "(" in v.description, "an open bound is stated in the description"
        elif "choices" in d:
            codes = [c[0] for c in d["choices"]]
            assert (int(v.min), int(v.max)) == (min(codes), max(codes)), d["name"]
            assert all(f"{code} {label}" in v.description for code, label in d["choices"]), d["name"]
        else:
            assert (int(v.min), int(v.max)) == (d["min"], d["max"]), d["name"]


def table(path):
    md, _ = unpacked(path)
    return {v.name: (v.type, v.causality, v.unit, v.start) for v in md.modelVariables}


def test_pose_regulator_inputs_and_outputs():
    t, plant = table(REGULATOR), table(PLANT)
    # the pose inputs start where the Unicycle starts by default: the defaults alone plan
    for n, unit in {"x": "m", "y": "m", "theta": "rad"}.items():
        assert t[n][:3] == ("Real", "input", unit) and float(t[n][3]) == float(plant[n + "0"][3])
    outputs = {"v": "m/s", "omega": "rad/s", "x_ref": "m", "y_ref": "m", "z1": "m", "z2": "m", "e1": "m", "e2": "m",
               "theta_error": "rad", "phi": "rad", "frame_angle": "rad", "path_length": "m", "direction": None,
               "family": None}
    for n, unit in outputs.items():
        assert t[n][1:3] == ("output", unit) and t[n][3] is None, n
    assert t["direction"][0] == t["family"][0] == "Integer"


def test_unicycle_inputs_and_outputs():
    t = table(PLANT)
    for n, unit in {"v": "m/s", "omega": "rad/s", "push_vx": "m/s", "push_vy": "m/s"}.items():
        assert t[n][:3] == ("Real", "input", unit) and float(t[n][3]) == 0.0, n
    for n, unit in {"x": "m", "y": "m", "theta": "rad"}.items():
        assert t[n][:3] == ("Real", "output", unit), n


def test_the_unicycle_starts_at_the_papers_start():
    t = table(PLANT)
    assert [float(t[n][3]) for n in ("x0", "y0", "theta0", "d1", "d2")] == [3, 2, math.pi, 0.1, -0.1]


def test_model_structure_lists_direct_feedthrough():
    md, _ = unpacked(REGULATOR)
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    assert deps["v"] == deps["omega"] == deps["e1"] == ["theta", "x", "y"]
    assert deps["x_ref"] == deps["family"] == []
    md, _ = unpacked(PLANT)
    assert all(u.dependencies == [] for u in md.outputs), "the plant's outputs are its state"
