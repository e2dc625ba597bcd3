"""The FMU export: fmpy validates it and runs it; u and Theta-hat equal the core's, bit for bit in double."""

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz.cli import main
from adaptfuzz.errors import ExportError
from adaptfuzz.export.fmu import export_fmu, platform_folder, shared_flags

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (pip install 'adaptfuzz[fmu]')")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler found (set CC or install cc/gcc/clang)")

STEPS = 2500
TS = 1e-3
# The float build against the core over the same inputs: the measured largest |u_float - u| / max |u| is
# 3.4e-7 and |Theta_float - Theta| / max |Theta| 5.7e-6 over 2500 periods (docs/export.md); the test allows 1e-4.
FLOAT_RTOL = 1e-4


@pytest.fixture(scope="module")
def paper():
    exp = adaptfuzz.Experiment.load("paper").with_overrides(
        {"simulation.t_end": STEPS * TS, "metrics.steady_from": 0.0})
    return exp, adaptfuzz.simulate(exp)


@pytest.fixture(scope="module")
def fmus(paper, tmp_path_factory):
    exp, _ = paper
    d = tmp_path_factory.mktemp("fmu")
    out = {key: export_fmu(exp, d / key, inputs=inputs, real=real)
           for key, inputs, real in [("state", "state", "double"), ("error", "error", "double"), ("float", "state", "float")]}
    out.update({key + "3": export_fmu(exp, d / (key + "3"), inputs=key, fmi="3") for key in ("state", "error")})
    return out


class Fmu:
    """One instance of an FMU file through fmpy's FMI 2.0 or 3.0 wrapper."""

    def __init__(self, path, tmp, name="instance", start=0.0, params=None):
        self.md = read_model_description(str(path))
        self.v3 = self.md.fmiVersion.startswith("3")
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        unzip = extract(str(path), unzipdir=str(tmp))
        kind = FMU3Slave if self.v3 else FMU2Slave
        self.slave = kind(guid=self.md.guid, unzipDirectory=unzip,
                          modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        if self.v3:
            self.slave.enterInitializationMode(startTime=start)
        else:
            self.slave.setupExperiment(startTime=start)
            self.slave.enterInitializationMode()
        if params:
            self.set(params)
        self.slave.exitInitializationMode()
        if self.v3:
            self.n_rules = int([v for v in self.md.modelVariables if v.name == "theta"][0].dimensions[0].start)
        else:
            self.n_rules = sum(1 for v in self.md.modelVariables if v.name.startswith("theta["))
            self.theta_vr = [self.vr[f"theta[{i + 1}]"] for i in range(self.n_rules)]

    def set(self, values: dict):
        vrs, vals = [self.vr[k] for k in values], [float(v) for v in values.values()]
        (self.slave.setFloat64 if self.v3 else self.slave.setReal)(vrs, vals)

    def u(self):
        return (self.slave.getFloat64 if self.v3 else self.slave.getReal)([self.vr["u"]])[0]

    def theta(self):
        if self.v3:
            return np.asarray(self.slave.getFloat64([self.vr["theta"]], nValues=self.n_rules))
        return np.asarray(self.slave.getReal(self.theta_vr))

    def save(self):
        return self.slave.getFMUState() if self.v3 else self.slave.getFMUstate()

    def restore(self, state):
        (self.slave.setFMUState if self.v3 else self.slave.setFMUstate)(state)

    def free(self, state):
        (self.slave.freeFMUState if self.v3 else self.slave.freeFMUstate)(state)

    def serialize(self, state):
        return (self.slave.serializeFMUState if self.v3 else self.slave.serializeFMUstate)(state)

    def deserialize(self, blob):
        return (self.slave.deserializeFMUState if self.v3 else self.slave.deSerializeFMUstate)(blob)

    def run(self, inputs: list[dict], t0, h=TS):
        """Set each row of inputs and step by h; u and Theta-hat after each step."""
        us, ths = [], []
        for k, row in enumerate(inputs):
            self.set(row)
            self.slave.doStep(currentCommunicationPoint=t0 + k * h, communicationStepSize=h)
            us.append(self.u())
            ths.append(self.theta())
        return np.asarray(us), np.asarray(ths)

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def state_inputs(res, rows):
    return [{"x1": res.x[k, 0], "x2": res.x[k, 1], "xref1": res.x_ref[k, 0], "xref2": res.x_ref[k, 1]} for k in rows]


def error_inputs(res, rows):
    return [{"e1": res.e[k, 0], "e2": res.e[k, 1]} for k in rows]


def test_validation_finds_no_problem(fmus):
    for path in fmus.values():
        assert validate_fmu(str(path)) == [], path


def test_archive_carries_sources_and_this_platforms_binary(fmus):
    with zipfile.ZipFile(fmus["state"]) as z:
        names = set(z.namelist())
    assert {"modelDescription.xml", "sources/paper.c", "sources/paper.h", "sources/paper_fmi2.c"} <= names
    folder, suffix = platform_folder()
    assert f"binaries/{folder}/paper{suffix}" in names
    md = read_model_description(str(fmus["state"]))
    assert md.fmiVersion == "2.0" and md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.defaultExperiment.stepSize == "0.001" or float(md.defaultExperiment.stepSize) == TS
    causal = {v.name: v.causality for v in md.modelVariables}
    assert [k for k, c in causal.items() if c == "input"] == ["x1", "x2", "xref1", "xref2"]
    assert [k for k, c in causal.items() if c == "output"] == ["u"]
    tunable = {v.name for v in md.modelVariables if v.variability == "tunable"}
    assert tunable == {"b_hat", "gamma"}
    err = read_model_description(str(fmus["error"]))
    assert [v.name for v in err.modelVariables if v.causality == "input"] == ["e1", "e2"]


def test_fmi3_archive_has_arrays_and_a_build_description(fmus):
    with zipfile.ZipFile(fmus["state3"]) as z:
        names = set(z.namelist())
    folder, suffix = platform_folder("3")
    assert {"modelDescription.xml", "sources/buildDescription.xml", "sources/paper_fmi3.c",
            f"binaries/{folder}/paper{suffix}"} <= names
    md = read_model_description(str(fmus["state3"]))
    assert md.fmiVersion == "3.0" and md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    theta = [v for v in md.modelVariables if v.name == "theta"][0]
    assert theta.causality == "local" and int(theta.dimensions[0].start) == 25
    assert [v.name for v in md.modelVariables if v.causality == "independent"] == ["time"]
    assert [v.name for v in md.modelVariables if v.causality == "input"] == ["x1", "x2", "xref1", "xref2"]


@pytest.mark.parametrize("key", ["state", "error", "state3", "error3"])
def test_paper_inputs_give_the_cores_u_and_theta_bit_for_bit(paper, fmus, key, tmp_path):
    exp, res = paper
    rows = range(STEPS)
    inputs = state_inputs(res, rows) if key.startswith("state") else error_inputs(res, rows)
    fmu = Fmu(fmus[key], tmp_path, params=inputs[0])  # the inputs at t0 set in initialisation mode
    assert fmu.u() == res.u_cmd[0]  # after initialisation: what the first period will return
    u, theta = fmu.run(inputs, 0.0)
    fmu.close()
    np.testing.assert_array_equal(u, res.u_cmd[:STEPS])
    np.testing.assert_array_equal(theta, res.theta[1:STEPS + 1])  # Result logs Theta-hat before each update


def test_float_build_within_its_stated_bound(paper, fmus, tmp_path):
    _, res = paper
    fmu = Fmu(fmus["float"], tmp_path)
    u, theta = fmu.run(state_inputs(res, range(STEPS)), 0.0)
    fmu.close()
    rel_u = np.max(np.abs(u - res.u_cmd[:STEPS])) / np.max(np.abs(res.u_cmd[:STEPS]))
    rel_th = np.max(np.abs(theta - res.theta[1:STEPS + 1])) / np.max(np.abs(res.theta[1:STEPS + 1]))
    print(f"float FMU over {STEPS} paper periods: max |du|/max|u| = {rel_u:.3g}, max |dtheta|/max|theta| = {rel_th:.3g}")
    assert 0 < rel_u < FLOAT_RTOL and rel_th < FLOAT_RTOL


@pytest.mark.parametrize("key", ["state", "state3"])
def test_state_save_restore_and_serialization_resume_identically(paper, fmus, tmp_path, key):
    _, res = paper
    a = Fmu(fmus[key], tmp_path / "a", "a")
    a.run(state_inputs(res, range(1000)), 0.0)
    saved = a.save()
    blob = a.serialize(saved)
    tail = state_inputs(res, range(1000, 1600))
    u1, th1 = a.run(tail, 1.0)
    a.restore(saved)
    u2, th2 = a.run(tail, 1.0)
    np.testing.assert_array_equal(u2, u1)
    np.testing.assert_array_equal(th2, th1)
    np.testing.assert_array_equal(u1, res.u_cmd[1000:1600])
    a.free(saved)
    # a second instance, fresh from instantiation, takes the serialized state and continues the same way
    b = Fmu(fmus[key], tmp_path / "b", "b")
    state = b.deserialize(blob)
    b.restore(state)
    b.free(state)
    u3, th3 = b.run(tail, 1.0)
    np.testing.assert_array_equal(u3, u1)
    np.testing.assert_array_equal(th3, th1)
    with pytest.raises(Exception):
        b.deserialize(blob[:-1])
    a.close()
    b.close()


@pytest.mark.parametrize("key", ["state", "state3"])
def test_two_instances_in_one_process_are_independent(paper, fmus, tmp_path, key):
    _, res = paper
    a = Fmu(fmus[key], tmp_path / "a", "a")
    b = Fmu(fmus[key], tmp_path / "b", "b", params={"gamma": 500.0})
    ua, ub = [], []
    for k, row in enumerate(state_inputs(res, range(STEPS))):
        b.set({"x1": 0.3, "x2": -1.0, "xref1": 0.0, "xref2": 0.0})
        b.slave.doStep(k * TS, TS)
        a.set(row)
        a.slave.doStep(k * TS, TS)
        ua.append(a.u())
        ub.append(b.u())
    np.testing.assert_array_equal(ua, res.u_cmd[:STEPS])
    assert not np.array_equal(a.theta(), b.theta())
    a.close()
    b.close()


@pytest.mark.parametrize("key", ["error", "error3"])
def test_larger_step_runs_several_controller_periods_on_held_inputs(paper, fmus, tmp_path, key):
    exp, res = paper
    m, blocks = 5, 300
    fmu = Fmu(fmus[key], tmp_path)
    inputs = error_inputs(res, range(0, m * blocks, m))
    u, theta = fmu.run(inputs, 0.0, h=m * TS)
    fmu.close()
    c = exp.built.controller.controller
    c.reset()
    us, ths = [], []
    for k in range(0, m * blocks, m):
        for _ in range(m):
            last = c.step(np.asarray(res.e[k]), ts=TS)
        us.append(last)
        ths.append(np.asarray(c.theta))
    np.testing.assert_array_equal(u, us)
    np.testing.assert_array_equal(theta, ths)


@pytest.mark.parametrize("key", ["error", "error3"])
def test_tunable_gamma_and_b_hat_match_a_core_controller_with_those_values(paper, fmus, tmp_path, key):
    exp, res = paper
    k_switch = 700
    fmu = Fmu(fmus[key], tmp_path)
    u1, _ = fmu.run(error_inputs(res, range(k_switch)), 0.0)
    th = fmu.theta()
    fmu.set({"gamma": 800.0, "b_hat": 1.5})  # between steps: a tunable parameter
    u2, th2 = fmu.run(error_inputs(res, range(k_switch, STEPS)), k_switch * TS)
    np.testing.assert_array_equal(u1, res.u_cmd[:k_switch])
    # the core controller with those values, started from the FMU's Theta-hat at the switch
    tuned = exp.with_overrides({"controller.gamma": 800.0, "controller.b_hat": 1.5, "controller.theta0": th.tolist()})
    c = tuned.built.controller.controller
    c.reset()
    us, ths = [], []
    for k in range(k_switch, STEPS):
        us.append(c.step(np.asarray(res.e[k]), ts=TS))
        ths.append(np.asarray(c.theta))
    np.testing.assert_array_equal(u2, us)
    np.testing.assert_array_equal(th2, ths)
    assert not np.array_equal(u2, res.u_cmd[k_switch:STEPS])
    # out-of-range and fixed values are refused
    with pytest.raises(Exception):
        fmu.set({"gamma": -1.0})
    with pytest.raises(Exception):
        fmu.set({"b_hat": 0.0})
    # the sign of the control direction: a negative b_hat is taken and used as the core uses it
    th3 = fmu.theta()
    fmu.set({"b_hat": -1.5})
    u3, _ = fmu.run(error_inputs(res, [STEPS - 1]), STEPS * TS)
    c = tuned.with_overrides({"controller.b_hat": -1.5, "controller.theta0": th3.tolist()}).built.controller.controller
    c.reset()
    assert u3[0] == c.step(np.asarray(res.e[STEPS - 1]), ts=TS)
    with pytest.raises(Exception):
        fmu.set({"Ts": 0.002})
    with pytest.raises(Exception):
        fmu.set({"theta" if fmu.v3 else "theta[1]": 0.0})
    fmu.close()


#: A setting of each exported modification under which it acts on the paper run (Theta-hat leaves the
#: unmodified run's by more than 1 within 2.5 s, and the run stays finite).
PAPER_MODIFICATIONS = [
    {"type": "projection", "radius": 30.0},
    {"type": "box", "lower": -20.0, "upper": 20.0},
    {"type": "sigma", "sigma": 0.02},
    {"type": "switching-sigma", "sigma": 0.5, "threshold": 20.0},
    {"type": "e-modification", "nu": 0.05},
    {"type": "dead-zone", "width": 0.02},
]


@pytest.mark.parametrize("fmi", ["2", "3"])
@pytest.mark.parametrize("mod", PAPER_MODIFICATIONS, ids=lambda m: m["type"])
def test_every_modification_gives_the_cores_u_and_theta_bit_for_bit(paper, tmp_path, mod, fmi):
    """The FMU runs the C export's adaptive law with its settings as tunable fields: under each
    modification, u and Theta-hat equal the core loop's."""
    exp, plain = paper
    modified = exp.with_overrides({f"controller.modification.{k}": v for k, v in mod.items()})
    res = adaptfuzz.simulate(modified)
    assert res.status == "ok"
    assert np.max(np.abs(res.theta[:STEPS] - plain.theta[:STEPS])) > 1.0, "the modification never acted: a weak test"
    inputs = state_inputs(res, range(STEPS))
    fmu = Fmu(export_fmu(modified, tmp_path / "fmu", inputs="state", fmi=fmi), tmp_path / "x", params=inputs[0])
    u, theta = fmu.run(inputs, 0.0)
    fmu.close()
    np.testing.assert_array_equal(u, res.u_cmd[:STEPS])
    np.testing.assert_array_equal(theta, res.theta[1:STEPS + 1])


def test_modification_parameters_are_tunable(paper, tmp_path):
    exp, _ = paper
    boxed = exp.with_overrides({"controller.modification.type": "projection", "controller.modification.radius": 30.0})
    md = read_model_description(str(export_fmu(boxed, tmp_path, name="proj", inputs="error")))
    params = {v.name: v for v in md.modelVariables if v.variability == "tunable"}
    assert set(params) == {"b_hat", "gamma", "radius"} and float(params["radius"].start) == 30.0


@pytest.mark.parametrize("key", ["state", "state3"])
def test_fmi_sources_match_the_standards_headers(fmus, tmp_path, key):
    """The sources compile cleanly, and the self-declared FMI types and prototypes agree with fmpy's copy of the
    standard's headers."""
    headers = Path(fmpy.__file__).parent / "c-code"
    version = "3" if key.endswith("3") else "2"
    assert (headers / f"fmi{version}Functions.h").is_file(), "fmpy ships the FMI headers in c-code/"
    with zipfile.ZipFile(fmus[key]) as z:
        z.extractall(tmp_path)
    src = tmp_path / "sources"
    strict = ["-Wshadow", "-Wstrict-prototypes"]  # not with the standard's headers: fmi3 declares two callbacks as ()
    for extra, file in ((strict, "paper.c"), (strict, f"paper_fmi{version}.c"),
                        (["-DPAPER_FMI_HEADERS", f"-I{headers}"], f"paper_fmi{version}.c")):
        cmd = [CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-c",
               *extra, f"-I{src}", str(src / file), "-o", str(tmp_path / "fmi.o")]
        r = subprocess.run(cmd, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("key", ["state", "state3"])
def test_binary_exports_every_function_of_the_standard_and_nothing_else(fmus, tmp_path, key):
    import re

    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) not found")
    version = "3" if key.endswith("3") else "2"
    header = (Path(fmpy.__file__).parent / "c-code" / f"fmi{version}Functions.h").read_text()
    standard = set(re.findall(rf"FMI{version}_Export fmi{version}\w+TYPE\s+(fmi{version}\w+);", header))
    if version == "2":  # FMI 2.0 asks a co-simulation FMU for the common and co-simulation functions only
        standard -= {"fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
                     "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
                     "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates"}
    assert len(standard) == {"2": 34, "3": 75}[version]
    with zipfile.ZipFile(fmus[key]) as z:
        so = [n for n in z.namelist() if n.startswith("binaries/")][0]
        z.extract(so, tmp_path)
    out = subprocess.run([nm, "-D", "--defined-only", str(tmp_path / so)], capture_output=True, text=True, check=True).stdout
    assert {line.split()[-1] for line in out.splitlines() if " T " in line} == standard


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_cli_writes_named_fmu_with_error_inputs(tmp_path, capsys, fmi):
    assert main(["export", "fmu", "paper", "--out", str(tmp_path), "--inputs", "error", "--prefix", "pend", "--fmi", fmi]) == 0
    path = tmp_path / "pend.fmu"
    assert capsys.readouterr().out.strip() == str(path)
    md = read_model_description(str(path))
    assert md.fmiVersion.startswith(fmi) and md.coSimulation.modelIdentifier == "pend"
    assert [v.name for v in md.modelVariables if v.causality == "input"] == ["e1", "e2"]
    assert [v.name for v in md.modelVariables if v.causality == "output"] == ["u"]
    assert validate_fmu(str(path)) == []


def test_same_experiment_gives_the_same_archive(paper, tmp_path):
    exp, _ = paper
    a, b = export_fmu(exp, tmp_path / "a"), export_fmu(exp, tmp_path / "b")
    assert a.read_bytes() == b.read_bytes()


def test_cli_reports_export_errors(tmp_path, capsys):
    assert main(["export", "fmu", "paper", "--out", str(tmp_path), "--prefix", "9lives"]) == 2
    assert "prefix: '9lives' is not a C identifier" in capsys.readouterr().err


def test_errors_name_the_setting(paper, tmp_path, monkeypatch):
    exp, _ = paper
    with pytest.raises(ExportError, match=r"^inputs: must be one of state, error, position, got 'speed'$"):
        export_fmu(exp, tmp_path, inputs="speed")
    with pytest.raises(ExportError, match=r"^inputs: 'position' needs a controller that estimates e_2 .. e_n: give the experiment "
                                          r"a \[controller.estimator\] table$"):
        export_fmu(exp, tmp_path, inputs="position")
    with pytest.raises(ExportError, match=r"^fmi: FMI version '1' is not written; supported: 2, 3$"):
        export_fmu(exp, tmp_path, fmi="1")
    with pytest.raises(ExportError, match=r"^controller: the C export takes the adaptive fuzzy controller"):
        export_fmu(adaptfuzz.Experiment.load("wang"), tmp_path)
    with pytest.raises(ExportError, match=r"^experiment: the FMU export takes an Experiment"):
        export_fmu(exp.built.controller.controller, tmp_path)
    monkeypatch.setenv("CC", "no-such-compiler-adaptfuzz")
    with pytest.raises(ExportError, match=r"^CC: the C compiler 'no-such-compiler-adaptfuzz' named by \$CC is not found$"):
        export_fmu(exp, tmp_path)
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(ExportError, match=r"^cc: no C compiler found"):
        export_fmu(exp, tmp_path)
    # without a compiler the sources-only FMU is still written
    path = export_fmu(exp, tmp_path, build=False)
    with zipfile.ZipFile(path) as z:
        assert not any(n.startswith("binaries/") for n in z.namelist())


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_sources_only_fmu_builds_elsewhere_from_its_sources(paper, tmp_path, fmi):
    """What a user on another platform does: compile sources/ as the FMU's build description lists them."""
    exp, res = paper
    path = export_fmu(exp, tmp_path / "src", build=False, inputs="error", fmi=fmi)
    unzip = tmp_path / "unzipped"
    with zipfile.ZipFile(path) as z:
        z.extractall(unzip)
    md = read_model_description(str(path))
    files = [f for f in md.buildConfigurations[0].sourceFileSets[0].sourceFiles]
    assert files == ["paper.c", f"paper_fmi{fmi}.c"]
    folder, suffix = platform_folder(fmi)
    target = unzip / "binaries" / folder
    target.mkdir(parents=True)
    subprocess.run([CC, *shared_flags(suffix), *(str(unzip / "sources" / f) for f in files),
                    "-o", str(target / f"paper{suffix}"), "-lm"], check=True)
    rebuilt = tmp_path / "rebuilt.fmu"
    with zipfile.ZipFile(rebuilt, "w") as z:
        for p in unzip.rglob("*"):
            if p.is_file():
                z.write(p, p.relative_to(unzip).as_posix())
    fmu = Fmu(rebuilt, tmp_path / "run")
    u, _ = fmu.run(error_inputs(res, range(500)), 0.0)
    fmu.close()
    np.testing.assert_array_equal(u, res.u_cmd[:500])


SANITIZED_MASTER = {"2": r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...)
{
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

/* argv[1]: doubles, 4 per period (x1 x2 xref1 xref2); stdout: u per period */
int main(int argc, char **argv)
{
    const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    const fmi2ValueReference in[4] = {1, 2, 3, 4}, out[1] = {0};
    fmi2Component c = fmi2Instantiate("a", fmi2CoSimulation, "", "", &cb, fmi2False, fmi2False);
    fmi2FMUstate s = NULL, s2 = NULL;
    double row[4], u, t = 0.0;
    size_t size;
    fmi2Byte *blob;
    FILE *f = fopen(argv[1], "rb");
    (void)argc;
    if (c == NULL || f == NULL || fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        fmi2EnterInitializationMode(c) != fmi2OK || fmi2ExitInitializationMode(c) != fmi2OK) {
        return 2;
    }
    while (fread(row, sizeof row, 1, f) == 1) {
        if (fmi2SetReal(c, in, 4, row) != fmi2OK || fmi2DoStep(c, t, 1e-3, fmi2True) != fmi2OK || fmi2GetReal(c, out, 1, &u) != fmi2OK) {
            return 3;
        }
        printf("%.17g\n", u);
        t += 1e-3;
    }
    /* state round trip through bytes, and the refusals */
    if (fmi2GetFMUstate(c, &s) != fmi2OK || fmi2SerializedFMUstateSize(c, s, &size) != fmi2OK) {
        return 4;
    }
    blob = (fmi2Byte *)malloc(size);
    if (blob == NULL || fmi2SerializeFMUstate(c, s, blob, size) != fmi2OK || fmi2DeSerializeFMUstate(c, blob, size, &s2) != fmi2OK ||
        fmi2DeSerializeFMUstate(c, blob, size - 1, &s2) == fmi2OK || fmi2SetFMUstate(c, s2) != fmi2OK || fmi2SetReal(c, out, 1, &u) == fmi2OK) {
        return 5;
    }
    free(blob);
    fmi2FreeFMUstate(c, &s);
    fmi2FreeFMUstate(c, &s2);
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    fclose(f);
    return 0;
}
""", "3": r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env; (void)status; (void)category; (void)message;
}

/* argv[1]: doubles, 4 per period (x1 x2 xref1 xref2); stdout: u per period */
int main(int argc, char **argv)
{
    const fmi3ValueReference in[4] = {1, 2, 3, 4}, out[1] = {0}, theta[1] = {THETA_VR};
    fmi3Instance c = fmi3InstantiateCoSimulation("a", "", "", fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, NULL, logger, NULL);
    fmi3FMUState s = NULL, s2 = NULL;
    double row[4], u, th[N_RULES], t = 0.0, last;
    fmi3Boolean ev, term, early;
    size_t size;
    fmi3Byte *blob;
    FILE *f = fopen(argv[1], "rb");
    (void)argc;
    if (c == NULL || f == NULL || fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) != fmi3OK ||
        fmi3ExitInitializationMode(c) != fmi3OK) {
        return 2;
    }
    while (fread(row, sizeof row, 1, f) == 1) {
        if (fmi3SetFloat64(c, in, 4, row, 4) != fmi3OK || fmi3DoStep(c, t, 1e-3, fmi3True, &ev, &term, &early, &last) != fmi3OK ||
            fmi3GetFloat64(c, out, 1, &u, 1) != fmi3OK || fmi3GetFloat64(c, theta, 1, th, N_RULES) != fmi3OK) {
            return 3;
        }
        printf("%.17g\n", u);
        t += 1e-3;
    }
    if (fmi3GetFloat64(c, theta, 1, th, N_RULES - 1) == fmi3OK || fmi3GetFMUState(c, &s) != fmi3OK ||
        fmi3SerializedFMUStateSize(c, s, &size) != fmi3OK) {
        return 4;
    }
    blob = (fmi3Byte *)malloc(size);
    if (blob == NULL || fmi3SerializeFMUState(c, s, blob, size) != fmi3OK || fmi3DeserializeFMUState(c, blob, size, &s2) != fmi3OK ||
        fmi3DeserializeFMUState(c, blob, size - 1, &s2) == fmi3OK || fmi3SetFMUState(c, s2) != fmi3OK) {
        return 5;
    }
    free(blob);
    fmi3FreeFMUState(c, &s);
    fmi3FreeFMUState(c, &s2);
    fmi3Terminate(c);
    fmi3FreeInstance(c);
    fclose(f);
    return 0;
}
"""}


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not found (Debian package gcc): the sanitizers need it")
@pytest.mark.parametrize("fmi", ["2", "3"])
def test_fmi_functions_run_clean_under_the_sanitizers(paper, tmp_path, fmi):
    """A C master drives the FMU's sources built with -fsanitize=address,undefined: no error, no leak, the core's u."""
    exp, res = paper
    path = export_fmu(exp, tmp_path / "fmu", build=False, fmi=fmi)
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path / "x")
    src = tmp_path / "x" / "sources"
    md = read_model_description(str(path))
    theta_vr = [v.valueReference for v in md.modelVariables if v.name in ("theta", "theta[1]")][0]
    (src / "master.c").write_text(SANITIZED_MASTER[fmi].replace("THETA_VR", str(theta_vr)).replace("N_RULES", "25"))
    exe = tmp_path / "master"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-std=c99", "-O1", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                    "-DPAPER_FMI_HEADERS", f"-I{headers}", f"-I{src}", str(src / "paper.c"), str(src / f"paper_fmi{fmi}.c"),
                    str(src / "master.c"), "-o", str(exe), "-lm"], check=True)
    rows = np.column_stack([res.x[:STEPS], res.x_ref[:STEPS]])
    (tmp_path / "in.bin").write_bytes(np.ascontiguousarray(rows, dtype=float).tobytes())
    r = subprocess.run([str(exe), str(tmp_path / "in.bin")], capture_output=True, text=True,
                       env=dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="halt_on_error=1"))
    assert r.returncode == 0 and r.stderr == "", r.stderr
    np.testing.assert_array_equal(np.array(r.stdout.split(), dtype=float), res.u_cmd[:STEPS])


@pytest.fixture(scope="module")
def encoder():
    """The paper-encoder run, and the angle its controller measured at each period (quantised)."""
    exp = adaptfuzz.Experiment.load("paper-encoder").with_overrides(
        {"simulation.t_end": STEPS * TS, "metrics.steady_from": 0.0})
    res = adaptfuzz.simulate(exp)
    sensor = exp.built.sensor
    sensor.reset()
    y1 = np.array([sensor.measure(res.x[k])[0] for k in range(STEPS)])
    return exp, res, y1


@pytest.mark.parametrize("inputs,fmi", [("position", "2"), ("position", "3"), ("error", "2")])
def test_position_inputs_give_the_cores_u_and_theta_bit_for_bit(encoder, tmp_path, inputs, fmi):
    """With an estimator in the controller, the FMU's inputs are x1 and xref1 alone ("position"),
    or e1 .. en with e2 never read ("error"); u and Theta-hat equal the loop's bit for bit."""
    exp, res, y1 = encoder
    path = export_fmu(exp, tmp_path / "fmu", inputs=inputs, fmi=fmi)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    assert names == (["x1", "xref1"] if inputs == "position" else ["e1", "e2"])
    if inputs == "position":
        rows = [{"x1": y1[k], "xref1": res.x_ref[k, 0]} for k in range(STEPS)]
    else:
        rows = [{"e1": y1[k] - res.x_ref[k, 0], "e2": 1e3 * (-1) ** k} for k in range(STEPS)]
    fmu = Fmu(path, tmp_path / "x", params=rows[0])
    assert fmu.u() == res.u_cmd[0]
    u, theta = fmu.run(rows[:1500], 0.0)
    saved = fmu.save()
    u_tail, th_tail = fmu.run(rows[1500:], 1.5)
    fmu.restore(saved)  # the estimator's memory is part of the FMU state
    u_again, th_again = fmu.run(rows[1500:], 1.5)
    fmu.free(saved)
    fmu.close()
    np.testing.assert_array_equal(np.concatenate([u, u_tail]), res.u_cmd[:STEPS])
    np.testing.assert_array_equal(np.concatenate([theta, th_tail]), res.theta[1:STEPS + 1])
    np.testing.assert_array_equal(u_again, u_tail)
    np.testing.assert_array_equal(th_again, th_tail)
