"""The exported C as deployed: sanitizers, no allocation, no recursion, stack use; and on a Cortex-M4F.

Host checks (any gcc): the generated code built with -fsanitize=address,undefined runs clean over the
test vectors, its object file references no allocator, its call graph (-fcallgraph-info=su) has no
cycle and a bounded static stack.

Target checks (Debian packages gcc-arm-none-eabi, libnewlib-arm-none-eabi, qemu-system-arm): the
code cross-compiled for a Cortex-M4F (-Os, hard float) in double and float, flash and RAM measured,
and run under QEMU's mps2-an386 board with semihosting over 20,000 logged errors: u identical to the
core's in double, within a measured bound in float, and the instructions per controller step counted
through QEMU's -icount clock (tests/export/mcu/ holds the startup, linker script and driver).
Run with ``pytest -s tests/export/test_export_mcu.py`` to see the figures.
"""

import os
import re
import shutil
import subprocess
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz.export.c import TNORMS, export_c

# slow: sanitizer builds and QEMU runs of 20,000 steps each (`-m "not slow"` leaves them out; CI runs them)
pytestmark = pytest.mark.slow

HERE = Path(__file__).parent / "mcu"
HOST_CC = shutil.which("gcc")
ARM_CC = shutil.which("arm-none-eabi-gcc")
ARM_SIZE = shutil.which("arm-none-eabi-size")
QEMU = shutil.which("qemu-system-arm")
CPU = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]
ARM_FLAGS = ["-std=c99", "-Os", *CPU, "-ffunction-sections", "-fdata-sections", "-Wall", "-Wextra", "-Werror", "-pedantic"]
STEPS = 20000
CAL_PASSES = 1_000_000
# float on the target against the core's double over the 20 s runs: the measured largest
# |u_float - u| / max |u| is 7.3e-7 (paper), 6.9e-7 (3 inputs, 125 rules), 1.4e-6 (encoder, filtered
# difference) and 3.1e-6 (encoder, high-gain observer), docs/export.md.
FLOAT_RTOL = 1e-5
FORBIDDEN = {"malloc", "calloc", "realloc", "free", "aligned_alloc", "posix_memalign", "alloca", "__builtin_alloca"}


def _newlib_ok() -> bool:
    if ARM_CC is None:
        return False
    r = subprocess.run([ARM_CC, *CPU, "-print-file-name=librdimon.a"], capture_output=True, text=True)
    return os.path.isabs(r.stdout.strip())


ARM_MISSING = ("Cortex-M toolchain missing: install the Debian packages gcc-arm-none-eabi, libnewlib-arm-none-eabi and "
               "qemu-system-arm (apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)")
needs_arm = pytest.mark.skipif(not (_newlib_ok() and ARM_SIZE and QEMU), reason=ARM_MISSING)
needs_gcc = pytest.mark.skipif(HOST_CC is None, reason="gcc not found (Debian package gcc): the sanitizers and "
                                                       "-fcallgraph-info need GCC")


def run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
    return r.stdout


# -- the configurations and their logged errors -------------------------------------------------

def three_input_exp(modification=None, tnorm="product"):
    """theorem1-order3's plant under the adaptive fuzzy controller on e1, e2, e3: 5 x 5 x 5 = 125 rules."""
    cfg = tomllib.loads(resources.files("adaptfuzz").joinpath("experiments", "theorem1-order3.toml").read_text())
    cfg["controller"] = {"type": "adaptive-fuzzy", "gamma": 40.0, "b_hat": 1.5, "theta0": "random", "theta0_scale": 0.1,
                         "seed": 3, "design": {"poles": [-1.0, -1.5, -2.0], "q": [1.0, 1.0, 1.0]},
                         "fuzzy": {"sets": [5, 5, 5], "spans": [1.0, 2.0, 3.0], "tnorm": tnorm}}
    if modification:
        cfg["controller"]["modification"] = dict(modification)
    cfg["simulation"].update(mode="sampled", t_end=STEPS * 1e-3)
    cfg["metrics"]["steady_from"] = 10.0
    return adaptfuzz.Experiment.from_dict(cfg, source="order3-125")


def encoder_exp(estimator=None):
    """The paper experiment measured by a 4096-count encoder alone (paper-encoder): e2 estimated in the controller
    (its filtered difference, or the given estimator table)."""
    exp = adaptfuzz.Experiment.load("paper-encoder")
    return exp if estimator is None else exp.with_overrides({"controller.estimator": estimator})


@pytest.fixture(scope="module")
def configs():
    """name -> (experiment, its 20 s of logged tracking errors, Ts)."""
    out = {}
    for name, exp in (("paper", adaptfuzz.Experiment.load("paper")), ("order3-125", three_input_exp()),
                      ("encoder", encoder_exp()), ("encoder-high-gain", encoder_exp({"type": "high-gain", "epsilon": 0.005}))):
        res = adaptfuzz.simulate(exp)
        assert res.ok
        out[name] = (exp, np.ascontiguousarray(res.e[:STEPS], dtype=float), float(exp.built.settings.ts))
    return out


def core_u(exp, errors, ts):
    c = exp.built.controller.controller
    c.reset()
    return np.array([c.step(np.asarray(row), ts=ts) for row in errors])


# -- host: sanitizers, allocation, recursion, stack ---------------------------------------------

HOST_DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include "PFX.h"

/* argv: Ts, input file of doubles (PFX_N_INPUTS per period), output file (u per period, double). */
int main(int argc, char **argv)
{
    PFX_state s;
    double row[PFX_N_INPUTS];
    PFX_real e[PFX_N_INPUTS];
    FILE *in, *out;
    double ts;
    int k;
    if (argc != 4 || (in = fopen(argv[2], "rb")) == NULL || (out = fopen(argv[3], "wb")) == NULL) {
        return 2;
    }
    ts = strtod(argv[1], NULL);
    PFX_init(&s);
    while (fread(row, sizeof row, 1, in) == 1) {
        double u;
        for (k = 0; k < PFX_N_INPUTS; ++k) {
            e[k] = (PFX_real)row[k];
        }
        u = (double)PFX_step(&s, e, (PFX_real)ts);
        if (fwrite(&u, sizeof u, 1, out) != 1) {
            return 3;
        }
    }
    fclose(in);
    return fclose(out) == 0 ? 0 : 3;
}
"""


def with_edge_rows(errors):
    """The errors with breakpoints, far-out values, infinities and NaN rows mixed in."""
    e = errors.copy()
    n = e.shape[1]
    e[100] = 1e300
    e[101] = -1e300
    e[102] = np.inf
    e[103] = -np.inf
    e[104] = np.nan
    e[105, n - 1] = np.nan
    e[106] = 0.0
    return e[:200] if len(e) > 200 else e


def sanitized(exp, tmp, real):
    export_c(exp, tmp, prefix="afz", real=real)
    (tmp / "driver.c").write_text(HOST_DRIVER.replace("PFX_N_", "AFZ_N_").replace("PFX", "afz"))
    exe = tmp / "driver"
    run([HOST_CC, "-std=c99", "-O1", "-g", "-fno-omit-frame-pointer", "-fsanitize=address,undefined",
         "-fsanitize=float-cast-overflow,float-divide-by-zero", "-fno-sanitize-recover=all", "-Wall", "-Wextra",
         "-Werror", f"-I{tmp}", tmp / "afz.c", tmp / "driver.c", "-o", exe, "-lm"])
    return exe


SANITIZED_CASES = [("paper", None, "product")] + [("order3-125", {"type": m, **s}, "product") for m, s in [
    ("projection", {"radius": 5.0}), ("box", {"lower": -1.0, "upper": 1.0}), ("sigma", {"sigma": 0.1}),
    ("switching-sigma", {"sigma": 0.1, "threshold": 1.0}), ("e-modification", {"nu": 0.1}),
    ("dead-zone", {"width": 0.05})]] + [("order3-125", None, t) for t in TNORMS if t != "product"]


@needs_gcc
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("case", SANITIZED_CASES, ids=lambda c: f"{c[0]}-{(c[1] or {}).get('type', 'none')}-{c[2]}")
def test_sanitizers_run_clean(configs, tmp_path, case, real):
    name, mod, tnorm = case
    exp, errors, ts = configs[name]
    if mod or tnorm != "product":
        exp = three_input_exp(mod, tnorm)
    exe = sanitized(exp, tmp_path, real)
    e = np.concatenate([with_edge_rows(errors), errors[:3000]])
    (tmp_path / "in.bin").write_bytes(e.tobytes())
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1",
               UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1")
    r = subprocess.run([str(exe), f"{ts:.17g}", str(tmp_path / "in.bin"), str(tmp_path / "out.bin")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0 and "runtime error" not in r.stderr and "AddressSanitizer" not in r.stderr, r.stderr
    u = np.frombuffer((tmp_path / "out.bin").read_bytes())
    assert len(u) == len(e) and np.isnan(u[104]) and np.isnan(u[105])
    if real == "double" and mod is None and tnorm == "product":
        # the sanitized build computes what the core does (up to the first infinite error, which
        # leaves Theta-hat non-finite in both)
        np.testing.assert_array_equal(u[:100], core_u(exp, e[:100], ts))


@needs_gcc
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("estimator", [{"type": "difference", "tau": 0.01}, {"type": "high-gain", "epsilon": 0.005}],
                         ids=lambda e: e["type"])
def test_sanitizers_run_clean_with_the_error_estimator(tmp_path, estimator, real):
    """The encoder experiment's controller (e2 estimated from e1) over its logged errors with far-out,
    infinite and NaN rows mixed in: clean under the sanitizers; a non-finite e1 returns NaN and the
    run goes on as the core's does (the core refuses that step and keeps its state)."""
    exp = adaptfuzz.Experiment.load("paper-encoder").with_overrides(
        {"controller.estimator": estimator, "simulation.t_end": 3.0, "metrics.steady_from": 1.0})
    res = adaptfuzz.simulate(exp)
    assert res.ok
    errors = np.ascontiguousarray(res.e[:3000], dtype=float)
    exe = sanitized(exp, tmp_path, real)
    e = np.concatenate([with_edge_rows(errors), errors])
    (tmp_path / "in.bin").write_bytes(e.tobytes())
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1",
               UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1")
    r = subprocess.run([str(exe), "0.001", str(tmp_path / "in.bin"), str(tmp_path / "out.bin")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0 and "runtime error" not in r.stderr and "AddressSanitizer" not in r.stderr, r.stderr
    u = np.frombuffer((tmp_path / "out.bin").read_bytes())
    assert len(u) == len(e) and np.isnan(u[102:105]).all() and np.isfinite(u[105])  # row 105: NaN in e2 only, unread
    if real == "double":
        c = exp.built.controller.controller
        c.reset()
        want = []
        for row in e:
            try:
                want.append(c.step(row, ts=1e-3))
            except adaptfuzz.ParameterError:
                want.append(np.nan)
        np.testing.assert_array_equal(u, want)


def callgraph(ci_text: str):
    """(frames, edges) of a -fcallgraph-info=su file: bytes and kind per function, caller -> callees."""
    frames, edges = {}, {}
    for m in re.finditer(r'node: \{ title: "([^"]+)" label: "([^"]*)"', ci_text):
        title, label = m.group(1), m.group(2)
        su = re.search(r"(\d+) bytes \(([a-z,]+)\)", label)
        frames[title] = (int(su.group(1)), su.group(2)) if su else (0, "external")
    for m in re.finditer(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', ci_text):
        edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges


def worst_stack(frames, edges, root, path=()):
    """Largest sum of frames along a call path from root; AssertionError on a cycle (recursion)."""
    assert root not in path, f"recursion: {' -> '.join((*path, root))}"
    below = [worst_stack(frames, edges, c, (*path, root)) for c in edges.get(root, ())]
    return frames.get(root, (0, ""))[0] + max(below, default=0)


def stack_report(obj_dir: Path, prefix="afz"):
    frames, edges = callgraph((obj_dir / f"{prefix}.ci").read_text())
    kinds = {k for _, k in frames.values()}
    assert kinds <= {"static", "external"}, f"dynamic stack frames: {frames}"
    entries = [f for f in frames if f.endswith(("_step", "_output", "_init")) and f.startswith(prefix)]
    assert len(entries) == 3, frames
    return {f.removeprefix(prefix + "_"): worst_stack(frames, edges, f) for f in entries}, frames


def undefined_symbols(nm, obj):
    out = run([nm, "-u", obj])
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


@needs_gcc
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("mod", [None, {"type": "projection", "radius": 5.0}, {"type": "switching-sigma", "sigma": 0.1, "threshold": 1.0}])
def test_no_allocation_no_recursion_static_stack_on_the_host(tmp_path, mod, real):
    exp = three_input_exp(mod)
    export_c(exp, tmp_path, prefix="afz", real=real)
    run([HOST_CC, "-std=c99", "-O2", "-c", "-fstack-usage", "-fcallgraph-info=su", tmp_path / "afz.c", "-o", tmp_path / "afz.o"],
        cwd=tmp_path)
    und = undefined_symbols(shutil.which("nm") or "nm", tmp_path / "afz.o")
    assert not und & FORBIDDEN, und
    assert und <= {"sqrt", "sqrtf", "fabs", "fabsf", "copysign", "copysignf"}, und
    stack, _ = stack_report(tmp_path)
    su = (tmp_path / "afz.su").read_text()
    assert "dynamic" not in su, su
    print(f"host x86-64 gcc -O2, 3 inputs 125 rules, {(mod or {}).get('type', 'none')}, {real}: worst stack bytes {stack}")
    assert 0 < stack["step"] < 1024


# -- Cortex-M4F --------------------------------------------------------------------------------

def arm_object(exp, d: Path, real):
    """The controller compiled for the M4F: sizes (text, data, bss) and the worst stack per function."""
    export_c(exp, d, prefix="afz", real=real)
    run([ARM_CC, *ARM_FLAGS, "-c", "-fstack-usage", "-fcallgraph-info=su", d / "afz.c", "-o", d / "afz.o"], cwd=d)
    text, data, bss = map(int, run([ARM_SIZE, d / "afz.o"]).splitlines()[1].split()[:3])
    und = undefined_symbols(shutil.which("arm-none-eabi-nm") or "arm-none-eabi-nm", d / "afz.o")
    stack, _ = stack_report(d)
    return {"text": text, "data": data, "bss": bss, "undefined": und, "stack": stack}


SIZE_MAIN = r"""
#include "afz.h"

static afz_state ctl;
volatile afz_real measured[AFZ_N_INPUTS];
volatile afz_real command;

void reset_handler(void);
__attribute__((section(".vectors"), used)) static void (*const vectors[2])(void) = {
    (void (*)(void))0x20400000u, reset_handler,
};

void reset_handler(void)
{
    afz_real e[AFZ_N_INPUTS];
    int k;
    *(volatile unsigned int *)0xE000ED88u |= 0xFu << 20; /* FPU on */
    INIT;
    for (;;) {
        for (k = 0; k < AFZ_N_INPUTS; ++k) {
            e[k] = measured[k];
        }
        command = STEP;
    }
}
"""


def image_size(d: Path, with_controller: bool):
    """text, data, bss of a minimal M4F image that runs the controller in a loop (or only the loop)."""
    name = "with" if with_controller else "without"
    init, step = ("afz_init(&ctl)", "afz_step(&ctl, e, AFZ_TS)") if with_controller else ("(void)ctl", "e[0]")
    (d / f"{name}.c").write_text(SIZE_MAIN.replace("INIT", init).replace("STEP", step))
    elf = d / f"{name}.elf"
    srcs = [d / f"{name}.c"] + ([d / "afz.c"] if with_controller else [])
    run([ARM_CC, *ARM_FLAGS, "-nostartfiles", "--specs=nano.specs", "-T", HERE / "mps2_an386.ld", f"-I{d}", *srcs,
         "-Wl,--gc-sections", "-lm", "-o", elf])
    return tuple(map(int, run([ARM_SIZE, elf]).splitlines()[1].split()[:3]))


def vectors_h(errors, ts) -> str:
    rows = ",\n".join("    {" + ", ".join(f"{v:.17g}" for v in row) + "}" for row in errors)
    return (f"/* {len(errors)} periods of logged tracking errors */\n#define N_STEPS {len(errors)}\n#define TS {ts:.17g}\n"
            f"#define CAL_PASSES {CAL_PASSES}u\nstatic const afz_real errors[N_STEPS][AFZ_N_INPUTS] = {{\n{rows}\n}};\n")


def run_on_qemu(exp, errors, ts, d: Path, real):
    export_c(exp, d, prefix="afz", real=real)
    (d / "vectors.h").write_text(vectors_h(errors, ts))
    (d / "bench.c").write_text((HERE / "bench_main.c").read_text().replace("PFX_N_", "AFZ_N_").replace("PFX", "afz"))
    elf = d / "bench.elf"
    run([ARM_CC, *ARM_FLAGS, "-nostartfiles", "--specs=nano.specs", "--specs=rdimon.specs", "-T", HERE / "mps2_an386.ld",
         f"-I{d}", HERE / "startup.c", d / "bench.c", d / "afz.c", "-Wl,--gc-sections", "-lm", "-o", elf])
    out = run([QEMU, "-M", "mps2-an386", "-cpu", "cortex-m4", "-nographic", "-monitor", "none", "-serial", "none",
               "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel", elf], timeout=300)
    lines = out.splitlines()
    cal = lines[0].split()
    ticks = lines[1].split()
    assert cal[0] == "calibration" and ticks[0] == "ticks" and int(ticks[1]) == len(errors), lines[:2]
    words = lines[2:2 + len(errors)]
    assert lines[2 + len(errors)].startswith("fnv1a ")
    dtype, width = (np.dtype(">u8"), 16) if real == "double" else (np.dtype(">u4"), 8)
    assert all(len(w) == width for w in words)
    raw = bytes.fromhex("".join(words))
    h = 1469598103934665603
    for b in raw:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    assert f"{h:016x}" == lines[2 + len(errors)].split()[1], "semihosting output corrupted"
    u = np.frombuffer(raw, dtype=dtype).view(">f8" if real == "double" else ">f4").astype(float)
    insn_per_tick = 2 * int(cal[1]) / int(cal[2])
    per_step = (int(ticks[2]) - int(ticks[3])) * insn_per_tick / len(errors)
    return u, per_step, insn_per_tick, lines[2 + len(errors)].split()[1]


@needs_arm
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("name", ["paper", "order3-125", "encoder", "encoder-high-gain"])
def test_cortex_m4f_sizes_and_stack(configs, tmp_path, name, real):
    exp, _, _ = configs[name]
    obj = arm_object(exp, tmp_path, real)
    assert obj["data"] == 0 and obj["bss"] == 0  # tables are const (flash); the state is the caller's
    assert not obj["undefined"] & FORBIDDEN, obj["undefined"]
    with_c, without = image_size(tmp_path, True), image_size(tmp_path, False)
    flash = (with_c[0] + with_c[1]) - (without[0] + without[1])
    c = exp.built.controller.controller
    w = 8 if real == "double" else 4
    state = int(c.fls.n_rules) * w
    if c.estimator is not None:  # est_prev (n - 1), est_x (n) and the int est_started, padded to the real's alignment
        n = int(c.fls.n_inputs)
        state += (2 * n - 1) * w + max(4, w)
    ram = (with_c[1] + with_c[2]) - (without[1] + without[2])
    print(f"\nM4F {name} {real}: object text+data {obj['text'] + obj['data']} B, linked flash increment {flash} B "
          f"(with the soft-float and libm routines it pulls in), RAM data+bss {ram} B (the state: {state} B), "
          f"worst stack bytes {obj['stack']}, undefined {sorted(obj['undefined'])}")
    assert ram == state
    assert flash >= obj["text"] and obj["stack"]["step"] < 512


@needs_arm
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("name", ["paper", "order3-125", "encoder", "encoder-high-gain"])
def test_cortex_m4f_under_qemu_matches_the_core(configs, tmp_path, name, real):
    exp, errors, ts = configs[name]
    u, per_step, ipt, fnv = run_on_qemu(exp, errors, ts, tmp_path, real)
    ref = core_u(exp, errors, ts)
    assert len(u) == STEPS
    rel = float(np.max(np.abs(u - ref)) / np.max(np.abs(ref)))
    print(f"\nM4F under QEMU {name} {real}: {STEPS} steps, max |u - u_core| / max |u_core| = {rel:.3g}, "
          f"checksum {fnv}, {per_step:.1f} instructions per step ({ipt:.2f} instructions per SysTick tick)")
    if real == "double":
        np.testing.assert_array_equal(u, ref)
    else:
        assert 0 < rel < FLOAT_RTOL
    assert 50 < per_step < 20000
