"""Both FMUs pass fmpy's and fmutool's checks, carry exactly what the generator writes,
and expose the documented variables."""

import ctypes
import hashlib
import math
import pathlib
import subprocess
import sys
import zipfile

import pytest
from fmpy.validation import validate_fmu

from cosim import PLANT, REGULATOR, TARGET, unpacked

FMUS = {"PoseRegulator": (REGULATOR, "pose-regulator-description"), "Unicycle": (PLANT, "unicycle-description")}
ALL = pytest.mark.parametrize("name", FMUS)

FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean fmi2SetString
fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate
fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus
fmi2GetStringStatus""".split()


@ALL
def test_fmpy_validate(name):
    assert validate_fmu(str(FMUS[name][0])) == []
    fmpy = pathlib.Path(sys.executable).parent / "fmpy"
    r = subprocess.run([str(fmpy), "validate", str(FMUS[name][0])], capture_output=True, text=True)
    assert r.returncode == 0 and "No problems found" in r.stdout, r.stdout + r.stderr


@ALL
def test_fmutool_check(name):
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", str(FMUS[name][0]), "-check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No semantic error against the FMI-2 standard" in r.stdout


@ALL
def test_packed_description_is_the_generators(name):
    path, binary = FMUS[name]
    generated = subprocess.run([str(TARGET / "release" / binary)], capture_output=True, text=True, check=True).stdout
    with zipfile.ZipFile(path) as z:
        assert z.read("modelDescription.xml").decode() == generated
        assert sorted(z.namelist()) == sorted(["modelDescription.xml", f"binaries/linux64/{name}.so"])
        assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in z.infolist())


@ALL
def test_guid_is_a_digest_of_the_content(name):
    with zipfile.ZipFile(FMUS[name][0]) as z:
        xml = z.read("modelDescription.xml").decode()
    md, _ = unpacked(FMUS[name][0])
    digest = hashlib.sha256(xml.replace(f'guid="{md.guid}"', 'guid=""', 1).encode()).hexdigest()
    h = digest[:32]
    assert md.guid == f"{{{h[:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:32]}}}"


@ALL
def test_value_references_are_unique(name):
    md, _ = unpacked(FMUS[name][0])
    refs = [v.valueReference for v in md.modelVariables]
    assert len(refs) == len(set(refs))


@ALL
def test_exports_all_34_functions(name):
    _, directory = unpacked(FMUS[name][0])
    library = ctypes.CDLL(str(pathlib.Path(directory) / "binaries" / "linux64" / f"{name}.so"))
    missing = [f for f in FUNCTIONS if not hasattr(library, f)]
    assert len(FUNCTIONS) == 34 and missing == []


@ALL
def test_default_experiment_and_capabilities(name):
    md, _ = unpacked(FMUS[name][0])
    e = md.defaultExperiment
    assert (float(e.startTime), float(e.stopTime), float(e.stepSize)) == (0.0, 32.0, 0.01)
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def table(name):
    md, _ = unpacked(FMUS[name][0])
    return {v.name: (v.type, v.causality, v.unit, v.start) for v in md.modelVariables}


def test_pose_regulator_variables():
    t = table("PoseRegulator")
    expected_parameters = {
        "controller": ("Integer", None, "1"), "kp": ("Real", "1/s", "1.5"), "ki": ("Real", "1/s2", "1.5"),
        "k1": ("Real", None, "0.6"), "k2": ("Real", None, "0.03"), "l": ("Real", "m", "0.1"),
        "tau": ("Real", "s", "30"), "x_goal": ("Real", "m", "0"), "y_goal": ("Real", "m", "0"),
        "theta_goal": ("Real", "rad", "0"), "direction_mode": ("Integer", None, "0"), "target": ("Integer", None, "1"),
        "time_law": ("Integer", None, "0"), "phi_step": ("Real", "rad", "0.17453292519943295"),
        "lookahead": ("Real", "1", "0.1"), "length_factor": ("Real", "1", "2"),
        "v_max": ("Real", "m/s", "0"), "omega_max": ("Real", "rad/s", "0"),
    }
    for n, (ty, unit, start) in expected_parameters.items():
        assert t[n][:3] == (ty, "parameter", unit), n
        assert float(t[n][3]) == float(start), n
    for n, unit in {"x": "m", "y": "m", "theta": "rad"}.items():
        assert t[n][:3] == ("Real", "input", unit) and float(t[n][3]) == 0.0
    outputs = {"v": "m/s", "omega": "rad/s", "x_ref": "m", "y_ref": "m", "z1": "m", "z2": "m", "e1": "m", "e2": "m",
               "phi": "rad", "path_length": "m", "direction": None, "family": None}
    for n, unit in outputs.items():
        assert t[n][1:3] == ("output", unit) and t[n][3] is None, n
    assert t["direction"][0] == t["family"][0] == "Integer"
    assert math.isclose(float(t["phi_step"][3]), math.radians(10), rel_tol=1e-15)


def test_unicycle_variables():
    t = table("Unicycle")
    starts = {"x0": 3, "y0": 2, "theta0": math.pi, "d1": 0.1, "d2": -0.1, "d1_amp": 0, "d1_freq": 0, "d2_amp": 0,
              "d2_freq": 0, "v_max": 0, "omega_max": 0}
    units = {"x0": "m", "y0": "m", "theta0": "rad", "d1": "m/s", "d2": "rad/s", "d1_amp": "m/s", "d1_freq": "Hz",
             "d2_amp": "rad/s", "d2_freq": "Hz", "v_max": "m/s", "omega_max": "rad/s"}
    for n, start in starts.items():
        assert t[n][:3] == ("Real", "parameter", units[n]) and float(t[n][3]) == start, n
    for n, unit in {"v": "m/s", "omega": "rad/s", "push_vx": "m/s", "push_vy": "m/s"}.items():
        assert t[n][:3] == ("Real", "input", unit) and float(t[n][3]) == 0.0, n
    for n, unit in {"x": "m", "y": "m", "theta": "rad"}.items():
        assert t[n][:3] == ("Real", "output", unit), n


def test_model_structure_lists_direct_feedthrough():
    md, _ = unpacked(REGULATOR)
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    assert deps["v"] == deps["omega"] == deps["e1"] == ["theta", "x", "y"]
    assert deps["x_ref"] == deps["family"] == []
    md, _ = unpacked(PLANT)
    assert all(u.dependencies == [] for u in md.outputs), "the plant's outputs are its state"
