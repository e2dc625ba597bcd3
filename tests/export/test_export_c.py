"""The C export: generated code compiled with -Wall -Wextra -Werror -pedantic and compared with the core."""

import copy
import os
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import _core
from adaptfuzz.cli import main
from adaptfuzz.errors import ExportError
from adaptfuzz.export.c import MODIFICATIONS, TNORMS, export_c

CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2"]
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler found (set CC or install cc/gcc/clang)")

STEPS = 2000

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include "PFX.h"

/* argv[1] = Ts; stdin: one row of PFX_N_INPUTS errors per control period.
 * stdout per row: u of PFX_step, PFX_output before the step, Theta-hat after it. */
int main(int argc, char **argv)
{
    PFX_state s;
    PFX_real e[PFX_N_INPUTS];
    double ts;
    int k, l;
    if (argc != 2) {
        fprintf(stderr, "usage: %s TS < errors\n", argv[0]);
        return 2;
    }
    ts = strtod(argv[1], NULL);
    PFX_init(&s);
    for (;;) {
        PFX_real y, u;
        for (k = 0; k < PFX_N_INPUTS; ++k) {
            double v;
            if (scanf("%lf", &v) != 1) {
                return 0;
            }
            e[k] = (PFX_real)v;
        }
        y = PFX_output(&s, e);
        u = PFX_step(&s, e, (PFX_real)ts);
        printf("%.17g %.17g", (double)u, (double)y);
        for (l = 0; l < PFX_N_RULES; ++l) {
            printf(" %.17g", (double)s.theta[l]);
        }
        printf("\n");
    }
}
"""


def compile_c(sources, exe, include):
    cmd = [CC, *CFLAGS, f"-I{include}", *map(str, sources), "-o", str(exe), "-lm"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, f"{shlex.join(cmd)}\n{r.stderr}"
    return exe


def build(controller_or_exp, d, prefix="afz", real="double", tunable=False):
    export_c(controller_or_exp, d, prefix=prefix, real=real, tunable=tunable)
    drv = d / f"driver_{prefix}.c"
    drv.write_text(DRIVER.replace("PFX_N_", prefix.upper() + "_N_").replace("PFX", prefix))
    return compile_c([d / f"{prefix}.c", drv], d / f"driver_{prefix}", d)


def run_c(exe, errors, ts):
    text = "\n".join(" ".join(f"{v:.17g}" for v in row) for row in errors) + "\n"
    r = subprocess.run([str(exe), f"{ts:.17g}"], input=text, capture_output=True, text=True, check=True)
    out = np.loadtxt(r.stdout.splitlines(), ndmin=2)
    return out[:, 0], out[:, 1], out[:, 2:]


def run_core(c, errors, ts):
    c.reset()
    us, thetas = [], []
    for row in errors:
        us.append(c.step(np.asarray(row), ts=ts))
        thetas.append(np.asarray(c.theta))
    return np.asarray(us), np.asarray(thetas)


def rel_err(a, b):
    scale = max(np.max(np.abs(b)), 1e-300)
    return float(np.max(np.abs(a - b)) / scale)


def assert_agree(exe, c, errors, ts):
    u_c, y_c, th_c = run_c(exe, errors, ts)
    u, th = run_core(c, errors, ts)
    assert len(u_c) == len(errors)
    # bit for bit: the same operations in the same order, each rounded on its own
    np.testing.assert_array_equal(u_c, u)
    np.testing.assert_array_equal(th_c, th)
    np.testing.assert_array_equal(y_c, u_c)  # output() is the u that step() returns
    return rel_err(u_c, u), rel_err(th_c, th)


def paper_errors(exp):
    """The paper loop's tracking errors (2000 periods), with breakpoints and far-out values mixed in."""
    res = adaptfuzz.simulate(exp.with_overrides({"simulation.t_end": STEPS * 1e-3 + 0.01, "metrics.steady_from": 0.0}))
    e = np.array(res.e[:STEPS], dtype=float)
    bps = [np.asarray(p.breakpoints) for p in exp.built.controller.controller.fls.partitions]
    for j, k in enumerate(range(50, STEPS, 97)):
        e[k] = [b[j % len(b)] for b in bps]
    e[1000] = [5.0, -7.0]
    e[1001] = [-5.0, 7.0]
    return e


def three_input_exp(tnorm="product", modification=None, breakpoints=False):
    """theorem1-order3's plant with the adaptive fuzzy controller on e_1, e_2, e_3."""
    cfg = tomllib.loads(resources.files("adaptfuzz").joinpath("experiments", "theorem1-order3.toml").read_text())
    fuzzy = {"tnorm": tnorm}
    if breakpoints:
        fuzzy["breakpoints"] = [[-1.0, -0.3, 0.0, 0.1, 1.0], [-2.0, 0.5, 2.0], [-3.0, -1.0, 0.0, 2.5]]
    else:
        fuzzy.update(sets=[5, 4, 3], spans=[1.0, 2.0, 3.0])
    cfg["controller"] = {"type": "adaptive-fuzzy", "gamma": 40.0, "b_hat": 1.5, "theta0": "random", "theta0_scale": 0.1, "seed": 3,
                         "design": {"poles": [-1.0, -1.5, -2.0], "q": [1.0, 1.0, 1.0]}, "fuzzy": fuzzy}
    if modification:
        cfg["controller"]["modification"] = copy.deepcopy(modification)
    cfg["simulation"]["mode"] = "sampled"
    return adaptfuzz.Experiment.from_dict(cfg, source="three-input")


def three_input_errors():
    k = np.arange(STEPS)[:, None]
    e = np.array([1.3, 2.6, 3.9]) * np.sin(k * np.array([0.011, 0.017, 0.023]) + np.array([0.0, 1.0, 2.0]))
    e[::101] = [[0.0, 0.0, 0.0]]
    e[7::113] = [[1.0, -2.0, 3.0]]
    e[::131, 1] = 0.5
    return e


def test_paper_agrees_with_the_core(tmp_path, record_property):
    exp = adaptfuzz.Experiment.load("paper")
    c = exp.built.controller.controller
    exe = build(exp, tmp_path)
    ru, rth = assert_agree(exe, c, paper_errors(exp), 1e-3)
    record_property("rel_err_u", ru)
    record_property("rel_err_theta", rth)
    print(f"paper: max relative difference u {ru:.3g}, theta {rth:.3g} over {STEPS} steps")


@pytest.mark.parametrize("tnorm", TNORMS)
def test_three_inputs_every_tnorm(tmp_path, tnorm):
    exp = three_input_exp(tnorm)
    exe = build(exp, tmp_path)
    ru, rth = assert_agree(exe, exp.built.controller.controller, three_input_errors(), 1e-3)
    print(f"3 inputs, {tnorm}: max relative difference u {ru:.3g}, theta {rth:.3g}")


def test_three_inputs_on_given_breakpoints(tmp_path):
    exp = three_input_exp("minimum", breakpoints=True)
    assert all(p.uniform_cell is None for p in exp.built.controller.controller.fls.partitions)
    exe = build(exp, tmp_path)
    assert_agree(exe, exp.built.controller.controller, three_input_errors(), 1e-3)


@pytest.mark.parametrize("n", [1, 5, 8])
def test_any_number_of_inputs_from_a_controller_object(tmp_path, n):
    sets = [2, 3, 4, 3, 2, 3, 2, 2][:n]
    parts = [_core.TriangularPartition.uniform(s, 0.5 + k) if k % 2 == 0 else _core.TriangularPartition(np.linspace(-1.0, 1.0, s) ** 3 + 0.01 * k)
             for k, s in enumerate(sets)]
    fls = _core.GridFls(parts, tnorm="minimum" if n == 5 else "product")
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, n))
    c = _core.AdaptiveFuzzyController(fls=fls, p=a @ a.T + n * np.eye(n), b_hat=0.7, gamma=rng.uniform(1.0, 20.0, fls.n_rules),
                                      theta0=rng.uniform(-1.0, 1.0, fls.n_rules))
    exe = build(c, tmp_path)
    assert "AFZ_TS" not in (tmp_path / "afz.h").read_text()
    k = np.arange(STEPS)[:, None]
    errors = 1.4 * np.sin(k * (0.01 + 0.003 * np.arange(n)) + np.arange(n))
    ru, rth = assert_agree(exe, c, errors, 1e-3)
    print(f"{n} inputs: max relative difference u {ru:.3g}, theta {rth:.3g}")


@pytest.mark.parametrize("mod", [
    {"type": "projection", "radius": 1.5},
    {"type": "box", "lower": -0.3, "upper": 0.25},
    {"type": "sigma", "sigma": 0.5},
    {"type": "switching-sigma", "sigma": 0.5, "threshold": 0.6},
    {"type": "e-modification", "nu": 0.3},
    {"type": "dead-zone", "width": 0.4},
], ids=lambda m: m["type"])
@pytest.mark.parametrize("tunable", [False, True], ids=["const", "tunable"])
def test_modifications_agree(tmp_path, mod, tunable):
    """Every modification of the law, its settings constant or fields of the state (the FMU's form)."""
    exp = three_input_exp("product", mod)
    c = exp.built.controller.controller
    exe = build(exp, tmp_path, tunable=tunable)
    errors = three_input_errors()
    assert_agree(exe, c, errors, 1e-2)
    _, th = run_core(c, errors, 1e-2)
    plain = three_input_exp("product")
    _, th_plain = run_core(plain.built.controller.controller, errors, 1e-2)
    assert np.max(np.abs(th - th_plain)) > 1e-6, "the modification never acted: a weak test"
    if mod["type"] == "box":
        assert th.min() >= -0.3 and th.max() <= 0.25


@pytest.mark.parametrize("kind", MODIFICATIONS)
def test_the_theta_update_is_written_once(tmp_path, kind):
    """One template holds the Theta-hat update: every exported variant has one update statement, and
    only the adaptive law's template writes it."""
    settings = {"projection": {"radius": 1.0}, "box": {"lower": -1.0, "upper": 1.0}, "sigma": {"sigma": 0.1},
                "switching-sigma": {"sigma": 0.1, "threshold": 1.0}, "e-modification": {"nu": 0.1},
                "dead-zone": {"width": 0.1}, "none": {}}[kind]
    mod = {"type": kind, **settings} if kind != "none" else None
    for tunable in (False, True):
        export_c(three_input_exp("product", mod), tmp_path, tunable=tunable)
        src = (tmp_path / "afz.c").read_text()
        assert len(re.findall(r"state->theta\[idx\[c\]\] \+?=", src)) == 1, (kind, tunable)
    templates = resources.files("adaptfuzz.export").joinpath("templates")
    writers = sorted(str(p.relative_to(templates)) for p in Path(str(templates)).rglob("*.[ch]")
                     if re.search(r"theta\[idx\[c\]\] \+?=", p.read_text()))
    assert writers == ["adaptive_law.c"]


STRICT = ["-Wconversion", "-Wsign-conversion", "-Wdouble-promotion", "-Wshadow", "-Wstrict-prototypes", "-Wmissing-prototypes",
          "-Wcast-qual", "-Wundef"]


@pytest.mark.parametrize("real", ["double", "float"])
def test_strict_warnings_of_embedded_builds(tmp_path, real):
    """The flags embedded projects add (MISRA-minded builds): the generated code stays clean. Only -Wfloat-equal
    is left out: the exact comparisons (a leakage of 0, the t-norms' cases) are the core's."""
    for tnorm in TNORMS:
        for mod in (None, {"type": "projection", "radius": 1.0}, {"type": "box", "lower": -1.0, "upper": 1.0},
                    {"type": "switching-sigma", "sigma": 0.1, "threshold": 1.0}, {"type": "e-modification", "nu": 0.1},
                    {"type": "dead-zone", "width": 0.1}):
            if mod is not None and tnorm not in ("product", "minimum"):
                continue
            export_c(three_input_exp(tnorm, mod), tmp_path, real=real)
            cmd = [CC, *CFLAGS, *STRICT, "-c", str(tmp_path / "afz.c"), "-o", str(tmp_path / "afz.o")]
            r = subprocess.run(cmd, capture_output=True, text=True)
            assert r.returncode == 0, f"{tnorm} {mod}: {shlex.join(cmd)}\n{r.stderr}"


def test_nan_input_returns_nan_and_keeps_theta(tmp_path):
    exp = adaptfuzz.Experiment.load("paper")
    c = exp.built.controller.controller
    exe = build(exp, tmp_path)
    errors = [[0.1, -0.2], [float("nan"), 0.3], [0.05, 0.1]]
    u_c, y_c, th_c = run_c(exe, errors, 1e-3)
    assert np.isnan(u_c[1]) and np.isnan(y_c[1])
    np.testing.assert_array_equal(th_c[1], th_c[0])
    c.reset()
    c.step(np.array(errors[0]), ts=1e-3)
    with pytest.raises(adaptfuzz.ParameterError, match="input 0 is NaN"):
        c.step(np.array(errors[1]), ts=1e-3)
    u = c.step(np.array(errors[2]), ts=1e-3)
    assert u_c[2] == u
    np.testing.assert_array_equal(th_c[2], c.theta)


def test_two_prefixes_link_into_one_program(tmp_path):
    paper = adaptfuzz.Experiment.load("paper")
    three = three_input_exp("minimum")
    export_c(paper, tmp_path, prefix="pend")
    export_c(three, tmp_path, prefix="order3")
    main_c = tmp_path / "main.c"
    main_c.write_text(r"""
#include <stdio.h>
#include "pend.h"
#include "order3.h"
int main(void)
{
    pend_state a;
    order3_state b;
    const double ea[PEND_N_INPUTS] = {0.1, -0.2};
    const double eb[ORDER3_N_INPUTS] = {0.3, -0.4, 0.5};
    double ua, ub;
    pend_init(&a);
    order3_init(&b);
    ua = pend_step(&a, ea, 1e-3);
    ub = order3_step(&b, eb, 1e-3);
    printf("%.17g %.17g %.17g %.17g\n", ua, ub, a.theta[0], b.theta[0]);
    return 0;
}
""")
    exe = compile_c([tmp_path / "pend.c", tmp_path / "order3.c", main_c], tmp_path / "both", tmp_path)
    got = [float(v) for v in subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()]
    ca, cb = paper.built.controller.controller, three.built.controller.controller
    ca.reset()
    cb.reset()
    want = [ca.step(np.array([0.1, -0.2]), ts=1e-3), cb.step(np.array([0.3, -0.4, 0.5]), ts=1e-3), ca.theta[0], cb.theta[0]]
    assert got == want
    # one translation unit holding both (the name-prefix macro keeps the static tables apart)
    unity = tmp_path / "unity.c"
    unity.write_text('#include "pend.c"\n#include "order3.c"\n' + main_c.read_text().split("\n", 1)[1].replace('#include "pend.h"\n#include "order3.h"\n', ""))
    exe = compile_c([unity], tmp_path / "unity", tmp_path)
    got = [float(v) for v in subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()]
    assert got == want


def test_float_variant_compiles_and_is_close(tmp_path):
    exp = adaptfuzz.Experiment.load("paper")
    exe = build(exp, tmp_path, prefix="afzf", real="float")
    assert "typedef float afzf_real;" in (tmp_path / "afzf.h").read_text()
    errors = paper_errors(exp)[:200]
    u_c, y_c, th_c = run_c(exe, errors, 1e-3)
    u, th = run_core(exp.built.controller.controller, errors, 1e-3)
    np.testing.assert_allclose(u_c, u, rtol=1e-4, atol=1e-4 * np.max(np.abs(u)))


def test_constants_round_trip(tmp_path):
    exp = adaptfuzz.Experiment.load("paper")
    c = exp.built.controller.controller
    export_c(exp, tmp_path)
    src = (tmp_path / "afz.c").read_text()
    body = src.split("AFZ_(theta0)[AFZ_N_RULES] = {", 1)[1].split("}", 1)[0]
    theta0 = np.array([float(v) for v in body.replace("\n", " ").split(",")])
    np.testing.assert_array_equal(theta0, c.theta0)  # %.17g: bit for bit
    assert "#define AFZ_TS 0.001" in (tmp_path / "afz.h").read_text()


def test_bad_prefix_is_named(tmp_path):
    exp = adaptfuzz.Experiment.load("paper")
    for bad in ("1abc", "my-ctl", "", "int", "_Reserved"):
        with pytest.raises(ExportError, match="prefix: ") as info:
            export_c(exp, tmp_path, prefix=bad)
        assert repr(bad) in str(info.value)
    assert not list(tmp_path.iterdir())


def test_unsupported_modification_and_controller_are_named(tmp_path):
    exp = three_input_exp("product", {"type": "dead-zone", "width": 0.1, "tau_f": 0.05})
    with pytest.raises(ExportError, match=r"controller.modification: the filtered dead zone \(dead-zone with tau_f = 0.05 > 0\) is not supported"):
        export_c(exp, tmp_path)
    with pytest.raises(ExportError, match='controller: the C export takes the adaptive fuzzy controller .* got CompanionPlant'):
        export_c(exp.built.plant.plant, tmp_path)
    with pytest.raises(ExportError, match="real: must be 'double' or 'float', got 'long double'"):
        export_c(adaptfuzz.Experiment.load("paper"), tmp_path, real="long double")


def test_every_core_tnorm_is_exported():
    # the core's list of t-norms, from its own error message
    with pytest.raises(adaptfuzz.ParameterError) as info:
        _core.GridFls([_core.TriangularPartition.uniform(3, 1.0)], tnorm="nope")
    listed = info.value.reason.split("expected one of ")[1]
    names = [n for n in re.findall(r"[a-z_]+", listed) if n not in ("and", "or")]
    assert names and set(names) <= set(TNORMS), names
    assert set(MODIFICATIONS) >= {"none", "projection", "box", "sigma", "e-modification"}


def test_the_template_engine_is_imported_by_a_render_only(tmp_path):
    """Importing the exports (as the command line does) costs no template engine; the first export loads it."""
    code = ("import sys, adaptfuzz, adaptfuzz.export, adaptfuzz.cli; assert 'jinja2' not in sys.modules, 'imported early'; "
            f"adaptfuzz.export.export_c(adaptfuzz.Experiment.load('paper'), {str(tmp_path)!r}); assert 'jinja2' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)


def test_cli_export(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["export", "c", "paper", "--out", str(out), "--prefix", "pend", "--set", "controller.gamma=500"]) == 0
    printed = capsys.readouterr().out
    assert str(out / "pend.h") in printed and str(out / "pend.c") in printed
    assert "500.0, 500.0" in (out / "pend.c").read_text()
    r = subprocess.run([CC, *CFLAGS, "-c", str(out / "pend.c"), "-o", str(out / "pend.o")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert main(["export", "c", "paper", "--out", str(out), "--prefix", "9lives"]) == 2
    err = capsys.readouterr().err
    assert "adaptfuzz: error: prefix: '9lives' is not a C identifier" in err and "Traceback" not in err
    assert main(["export", "c", "paper", "--out", str(out), "--set", "controller.modification.type=dead-zone",
                 "--set", "controller.modification.width=0.1", "--set", "controller.modification.tau_f=0.1"]) == 2
    assert "paper.toml: controller.modification: the filtered dead zone" in capsys.readouterr().err


def test_a_negative_b_hat_is_exported_and_agrees(tmp_path):
    # the sign of the control direction travels into E1 = b_hat * (last row of P) . e
    exp = adaptfuzz.Experiment.load("paper").with_overrides({"controller.b_hat": -1.0})
    c = exp.built.controller.controller
    assert c.b_hat == -1.0
    # (on the paper's pendulum, b > 0, that sign diverges: the errors are the paper run's)
    assert_agree(build(exp, tmp_path), c, paper_errors(adaptfuzz.Experiment.load("paper")), 1e-3)


def estimator_errors(n, steps=STEPS):
    """e_1 of the paper-encoder loop's shape (a slow sine with encoder-sized steps), with garbage
    in e_2 .. e_n, which a controller with an estimator must never read."""
    k = np.arange(steps)
    q = 2 * np.pi / 4096
    e1 = np.round(0.05 * np.sin(0.004 * k) * np.exp(-k / 800) / q) * q + 0.3 * (k == 700)
    e = np.full((steps, n), 1e300)
    e[:, 0] = e1
    e[1::7, 1:] = np.nan
    return e


@pytest.mark.parametrize("estimator", [{"type": "difference", "tau": 0.01}, {"type": "difference", "tau": 0.0},
                                       {"type": "high-gain", "epsilon": 0.005}, {"type": "high-gain", "epsilon": 0.01, "alpha": [3.0, 2.0]}])
def test_estimator_is_exported_identically(tmp_path, estimator):
    """u and Theta-hat of the C step equal the core's bit for bit in double, e_2 never read."""
    exp = adaptfuzz.Experiment.load("paper-encoder").with_overrides({"controller.estimator": estimator})
    c = exp.built.controller.controller
    exe = build(exp, tmp_path)
    errors = estimator_errors(2)
    u_c, _, th_c = run_c(exe, errors, 1e-3)
    u, th = run_core(c, errors, 1e-3)
    np.testing.assert_array_equal(u_c, u)
    np.testing.assert_array_equal(th_c, th)
    assert np.all(np.isfinite(u))


@pytest.mark.parametrize("estimator", [{"type": "difference", "tau": 0.05}, {"type": "high-gain", "epsilon": 0.05}])
def test_estimator_with_three_inputs_and_tunable_fields(tmp_path, estimator):
    exp = three_input_exp()
    cfg = copy.deepcopy(exp.config)
    cfg["controller"]["estimator"] = estimator
    exp = adaptfuzz.Experiment.from_dict(cfg, source="three-input")
    c = exp.built.controller.controller
    export_c(exp, tmp_path, tunable=True)
    drv = tmp_path / "driver_afz.c"
    drv.write_text(DRIVER.replace("PFX_N_", "AFZ_N_").replace("PFX", "afz"))
    exe = compile_c([tmp_path / "afz.c", drv], tmp_path / "driver_afz", tmp_path)
    errors = estimator_errors(3)
    errors[:, 0] *= 10
    u_c, _, th_c = run_c(exe, errors, 0.01)
    u, th = run_core(c, errors, 0.01)
    np.testing.assert_array_equal(u_c, u)
    np.testing.assert_array_equal(th_c, th)


def test_estimator_refuses_a_nan_e1_and_keeps_its_state(tmp_path):
    exp = adaptfuzz.Experiment.load("paper-encoder")
    exe = build(exp, tmp_path)
    errors = estimator_errors(2, 40)
    bad = errors.copy()
    bad[20, 0] = np.nan
    u_bad, _, th_bad = run_c(exe, bad, 1e-3)
    u, _, th = run_c(exe, np.delete(errors, 20, axis=0), 1e-3)
    assert np.isnan(u_bad[20])
    np.testing.assert_array_equal(th_bad[20], th_bad[19])
    # skipping the NaN sample is the same as never having seen it
    np.testing.assert_array_equal(np.delete(u_bad, 20), u)
    c = exp.built.controller.controller
    with pytest.raises(adaptfuzz.ParameterError, match=r"e: e_1 must be finite, got NaN"):
        c.step([np.nan, 0.0], ts=1e-3)


def test_estimator_refuses_a_period_too_long_for_the_observer(tmp_path):
    """A high-gain observer needs Ts < epsilon: the C step returns NaN, the core's raises."""
    c = adaptfuzz.Experiment.load("paper-encoder").with_overrides(
        {"controller.estimator": {"type": "high-gain", "epsilon": 0.005}}).built.controller.controller
    exe = build(c, tmp_path)
    u_c, _, th_c = run_c(exe, estimator_errors(2, 3), 0.005)
    assert np.all(np.isnan(u_c))
    np.testing.assert_array_equal(th_c, np.tile(c.theta0, (3, 1)))
    with pytest.raises(adaptfuzz.ParameterError, match=r"epsilon: must exceed the control period ts = 0.005 s"):
        c.step([0.0, 0.0], ts=0.005)
