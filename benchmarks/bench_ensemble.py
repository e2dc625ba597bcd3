"""The paper study at 64, 256 and 1,024 runs, side by side in one run: the core's ensemble, the
core's scalar loop on the same cores, the JAX version (benchmarks/peers/jax_paper.py: jit,
lax.scan, vmap, float64) and the hand-written C loop; writes its section of benchmarks/RESULTS.md.

    pip install '.[bench]' && python3 benchmarks/bench_ensemble.py [--sizes 64,256,1024] [--reps 3]

Each size runs the contenders interleaved, `reps` rounds, and keeps the median runs/s of each:
- ensemble: the study's batch (`adaptfuzz.simulation.run_chunk`, the path of `montecarlo` and
  `tune`) with ADAPTFUZZ_ENSEMBLE=1, 20 s paper runs with Theta-hat(0) random per run, metrics only;
- scalar: the same runs through `_core.simulate` one by one on a thread per core (the GIL
  released; each run's logs come back to Python, Theta-hat logged once);
- JAX vmap: all runs in one jitted call (compiled beforehand), on the same cores;
- C: benchmarks/c/paper_loop.c (-O2) on one core, its ns per step scaled to runs/s per core times
  the cores.
Instructions per run-step, where valgrind is installed: callgrind counts inside the core's batch
(`--toggle-collect`) for 16 short runs, ensemble and scalar, and the C loop's whole run.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE / "peers"))

import adaptfuzz  # noqa: E402
from adaptfuzz import _core  # noqa: E402
from adaptfuzz.simulation import run_chunk, run_inputs  # noqa: E402


def paper_runs(n: int, t_end: float | None = None):
    base = adaptfuzz.Experiment.load("paper")
    if t_end is not None:
        base = base.with_overrides({"simulation.t_end": t_end, "metrics.steady_from": t_end / 2})
    runs, windows = [], []
    for k in range(n):
        args, window = run_inputs(base.with_overrides({"controller.seed": 1000 + k}), thin=True)
        runs.append(args)
        windows.append(window)
    return runs, windows


def ensemble(runs, windows):
    os.environ["ADAPTFUZZ_ENSEMBLE"] = "1"
    run_chunk(runs, windows)


def scalar(runs, windows):
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as ex:
        list(ex.map(lambda r: _core.simulate(**r), runs))


def c_rate(cores: int):
    cc = shutil.which("cc") or shutil.which("gcc")
    if not cc:
        return None, None
    exe = Path(tempfile.mkdtemp()) / "paper_loop"
    subprocess.run([cc, "-O2", "-o", str(exe), str(HERE / "c" / "paper_loop.c"), "-lm"], check=True)
    out = subprocess.run([str(exe), "21", "20000"], capture_output=True, text=True, check=True).stdout.split()
    ns = float(out[4])   # median wall ns per step, Theta-hat logged once (as the study's runs)
    return cores * 1e9 / (ns * 20000), exe


def callgrind_per_step(code: str, toggle: str, steps: int):
    """Instructions per run-step inside `toggle` for the Python snippet `code`, by callgrind."""
    if not shutil.which("valgrind"):
        return None
    d = tempfile.mkdtemp()
    out = Path(d) / "cg.out"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", f"--toggle-collect={toggle}",
                    sys.executable, "-c", code], capture_output=True, check=True,
                   env={**os.environ, "RAYON_NUM_THREADS": "1"})
    m = re.search(r"^summary: (\d+)", out.read_text(), re.M) or re.search(r"^totals: (\d+)", out.read_text(), re.M)
    return int(m.group(1)) / steps if m else None


def instructions():
    n, t_end = 16, 2.0
    steps = n * int(round(t_end / 1e-3))
    pre = (f"import sys; sys.path.insert(0, {str(HERE)!r}); from bench_ensemble import paper_runs, ensemble, scalar; "
           f"from adaptfuzz import _core; runs, w = paper_runs({n}, {t_end}); ")
    ens = callgrind_per_step(pre + "ensemble(runs, w)", "*run_queue_avx2*", steps)
    sca = callgrind_per_step(pre + "[_core.simulate(**r) for r in runs]", "*closed_loop*simulate*", steps)
    c = None
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc and shutil.which("valgrind"):
        exe = Path(tempfile.mkdtemp()) / "paper_loop"
        subprocess.run([cc, "-O2", "-o", str(exe), str(HERE / "c" / "paper_loop.c"), "-lm"], check=True)
        out = Path(tempfile.mkdtemp()) / "cg.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--toggle-collect=main", str(exe), "1", "20000"],
                       capture_output=True, check=True)
        m = re.search(r"^(?:summary|totals): (\d+)", out.read_text(), re.M)
        c = int(m.group(1)) / 20000 if m else None
    return ens, sca, c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="64,256,1024")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--no-jax", action="store_true")
    ap.add_argument("--no-instructions", action="store_true")
    a = ap.parse_args()
    cores = os.cpu_count() or 1
    load = open("/proc/loadavg").read().split()[:3] if os.path.exists("/proc/loadavg") else ["?"] * 3
    jax_rate = None
    if not a.no_jax:
        try:
            import jax_paper
            jax_rate = jax_paper
        except ImportError:
            print("jax not installed (pip install '.[bench]'): the JAX column is left out")
    c, _ = c_rate(cores)
    rows = []
    for n in [int(s) for s in a.sizes.split(",")]:
        runs, windows = paper_runs(n)
        found = {"ensemble": [], "scalar": [], "jax": []}
        th = None
        if jax_rate is not None:
            import jax
            import jax.numpy as jnp
            th = jnp.asarray(jax_rate.theta0s(n))
            jax.block_until_ready(jax_rate.runs(th))   # compile outside the timing
        for _ in range(a.reps):
            for name, fn in (("ensemble", lambda: ensemble(runs, windows)), ("scalar", lambda: scalar(runs, windows))):
                t0 = time.perf_counter()
                fn()
                found[name].append(n / (time.perf_counter() - t0))
            if th is not None:
                t0 = time.perf_counter()
                jax.block_until_ready(jax_rate.runs(th))
                found["jax"].append(n / (time.perf_counter() - t0))
        med = {k: statistics.median(v) if v else None for k, v in found.items()}
        rows.append((n, med))
        print(n, {k: (round(v, 1) if v else None) for k, v in med.items()}, f"C {c:.1f}" if c else "")
    ins = (None, None, None) if a.no_instructions else instructions()
    fmt = lambda v: f"{v:,.0f}" if v else "n/a"  # noqa: E731
    lines = [f"Paper study, 20 s at 1 kHz, RK4, 25 rules, Theta-hat(0) random per run; {cores} cores, load "
             f"{' '.join(load)} at the start; medians of {a.reps} interleaved rounds (runs/s).", "",
             "| runs | ensemble | scalar loop | JAX vmap | C loop (per core x cores) | ensemble / scalar | ensemble / JAX |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    for n, m in rows:
        es, sc, jx = m["ensemble"], m["scalar"], m["jax"]
        lines.append(f"| {n:,} | {fmt(es)} | {fmt(sc)} | {fmt(jx)} | {fmt(c)} | {es / sc:.2f} | "
                     f"{(es / jx) if jx else float('nan'):.2f} |")
    lines += ["", f"Instructions per run-step (callgrind, one thread): ensemble {fmt(ins[0])}, scalar loop "
              f"{fmt(ins[1])}, C loop {fmt(ins[2])}."]
    from results import cpu_name, reproduce, write_section
    lines = [f"## Ensemble against JAX and C ({cpu_name()}, {time.strftime('%Y-%m-%d')})", ""] + lines
    lines += ["", *reproduce("pip install '.[bench]'", f"python3 benchmarks/bench_ensemble.py --sizes {a.sizes} --reps {a.reps}")]
    text = "\n".join(lines)
    print(text)
    write_section("Ensemble against JAX and C", text)


if __name__ == "__main__":
    main()
