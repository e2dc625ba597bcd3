"""Time the paper experiment side by side in one run and write benchmarks/RESULTS.md.

    python3 benchmarks/bench_paper.py            # after `pip install .`; compiles benchmarks/c/paper_loop.c with cc -O2

Compares: the core closed loop per control step (criterion figures if `cargo bench` was run,
else the Python-level figure), the hand-written C loop of the same maths, adaptfuzz.simulate()
from Python, the plain Python/numpy loop (tests/reference_loop.py), and `adaptfuzz run paper` end to
end with figures. Medians of repeated runs; this machine is shared, so ratios matter more than
absolute figures.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "tests"))   # the plain Python loop is the tests' reference oracle

import adaptfuzz  # noqa: E402
import reference_loop  # noqa: E402


def median_time(fn, reps):
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), min(ts)


def c_loop():
    cc = shutil.which("cc") or shutil.which("gcc")
    if not cc:
        return None
    exe = Path(tempfile.mkdtemp()) / "paper_loop"
    subprocess.run([cc, "-O2", "-o", str(exe), str(HERE / "c" / "paper_loop.c"), "-lm"], check=True)
    # "cpu MEDIAN BEST wall MEDIAN BEST CHECKSUM": the median in wall time, as the other rows
    out = subprocess.run([str(exe), "101"], capture_output=True, text=True, check=True).stdout.split()
    return float(out[4]), float(out[5])


def criterion(group, name):
    p = ROOT / "target" / "criterion" / group / name / "new" / "estimates.json"
    if not p.exists():
        return None
    return json.loads(p.read_text())["median"]["point_estimate"]  # ns per iteration


def main():
    exp = adaptfuzz.Experiment.load("paper")
    steps = exp.built.settings.n_steps
    adaptfuzz.simulate(exp)  # warm up
    sim_med, sim_min = median_time(lambda: adaptfuzz.simulate(exp), 31)
    b = exp.built
    core_med, core_min = median_time(lambda: adaptfuzz._core.simulate(
        plant=b.plant.plant, controller=b.controller.controller, reference=b.reference, x0=b.x0,
        settings=b.settings, disturbance=b.disturbance, sensor=b.sensor, actuator=b.actuator), 31)
    batch = [exp.with_overrides({"controller.seed": s}) for s in range(16)]
    seq_med, _ = median_time(lambda: [adaptfuzz.simulate(e) for e in batch], 5)
    par_med, _ = median_time(lambda: adaptfuzz.simulate_many(batch), 5)
    np_med, _ = median_time(lambda: reference_loop.run_numpy(exp), 3)
    py_med, _ = median_time(lambda: reference_loop.run(exp), 3)
    c = c_loop()
    with tempfile.TemporaryDirectory() as d:
        run_med, _ = median_time(lambda: subprocess.run([sys.executable, "-m", "adaptfuzz", "run", "paper", "--out", d],
                                                        check=True, capture_output=True), 5)
    crit_loop = criterion("closed_loop", "paper_20s_1kHz_rk4x1")
    crit_fls = criterion("grid_fls", "output_25_rules/1024")
    crit_step = criterion("grid_fls", "controller_step/1024")

    per_step_core = (crit_loop / steps) if crit_loop else core_med * 1e9 / steps
    rows = [
        ("core closed loop per control step (RK4 x1, logs)", f"{per_step_core:.0f} ns", "criterion" if crit_loop else "from Python"),
        ("hand-written C loop, same maths (cc -O2)", f"{c[0]:.0f} ns" if c else "n/a", "median of 101"),
        ("ratio core / C", f"{per_step_core / c[0]:.2f}" if c else "n/a", ""),
        ("core simulate(), 20 s at 1 kHz, raw binding call", f"{core_med * 1e3:.2f} ms", "median of 31"),
        ("adaptfuzz.simulate(paper) incl. metrics", f"{sim_med * 1e3:.2f} ms", "median of 31"),
        ("plain numpy loop, same maths (`reference_loop.run_numpy`)", f"{np_med * 1e3:.0f} ms", "median of 3"),
        ("speed-up simulate() vs the numpy loop", f"{np_med / sim_med:.0f}x", ""),
        ("scalar Python loop on floats, same maths (`reference_loop.run`)", f"{py_med * 1e3:.0f} ms", "median of 3"),
        ("speed-up simulate() vs the scalar Python loop", f"{py_med / sim_med:.0f}x", ""),
        ("16 seeds one by one (simulate in a loop)", f"{seq_med * 1e3:.1f} ms", "median of 5"),
        (f"16 seeds in parallel (simulate_many, {os.cpu_count()} cores)", f"{par_med * 1e3:.1f} ms", f"{seq_med / par_med:.2f}x faster"),
        ("`adaptfuzz run paper` end to end (figures)", f"{run_med:.2f} s", "median of 5, new process each"),
    ]
    if crit_fls:
        rows.append(("grid FLS evaluation, 2 inputs, 25 rules", f"{crit_fls / 1024:.1f} ns", "criterion"))
    if crit_step:
        rows.append(("adaptive FLS controller step (u and update)", f"{crit_step / 1024:.1f} ns", "criterion"))

    from results import cpu_name, reproduce, write_section

    cpu = cpu_name()
    lines = [
        f"Machine: {cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {__import__('numpy').__version__}. "
        f"Date: {date.today().isoformat()}. Shared, noisy machine: read the ratios.",
        "",
        "## The paper experiment (Section 4): 20 s at 1 kHz, one RK4 substep per control period",
        "",
        "| what | median | note |",
        "|---|---|---|",
        *[f"| {a} | {b_} | {n} |" for a, b_, n in rows],
        "",
        *reproduce("python3 -m pip install .", "cargo bench -p adaptfuzz-core --bench closed_loop", "python3 benchmarks/bench_paper.py"),
        "",
    ]

    section = "\n".join(lines)
    write_section("bench_paper", section)
    print(section)


if __name__ == "__main__":
    main()
