"""Throughput of a Monte Carlo study against the core's own rate, measured in one run.

    python benchmarks/bench_studies.py [--rounds 3] [--runs 400] [--before DIR]

Each round, for each revision (this tree, and with ``--before`` the Python sources of another
revision, e.g. ``git archive main python | tar -x -C /tmp/before`` with this tree's compiled core copied
into it), times in fresh processes:

- the core alone: the median time of one ``_core.simulate`` of the study's runs (their experiments
  built beforehand), before and after the study, averaged: t_core;
- ``adaptfuzz montecarlo paper-montecarlo --runs N`` end to end, its runs/s as the command prints it;
- the core's batch of 64 of those runs at 1 and at 2 threads (RAYON_NUM_THREADS), for the speed-up
  that a chunk gets from the threads.

The revisions alternate within each round, so that the load of the machine falls on both alike; the
figures are medians over the rounds. The ratio is runs/s / (threads / t_core): 1 is the core's own
rate on every thread, with no cost outside it. The database's bytes per row are stated too.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import write_section  # noqa: E402

CORE = r"""
import json, os, sys, time
from adaptfuzz import _core
from adaptfuzz.studies import montecarlo
mc = montecarlo.load("paper-montecarlo", runs=64)
exps = [mc.experiment(i) for i in range(64)]
def args(e):
    b = e.built
    return dict(plant=b.plant.plant, controller=b.controller.controller, reference=b.reference, x0=b.x0,
                settings=b.settings, disturbance=b.disturbance, sensor=b.sensor, actuator=b.actuator)
runs = [args(e) for e in exps]
if sys.argv[1] == "one":
    ts = []
    for a in runs[:24]:
        t = time.perf_counter(); _core.simulate(**a); ts.append(time.perf_counter() - t)
    ts.sort()
    print(json.dumps({"t_core": ts[len(ts) // 2]}))
else:
    t = time.perf_counter(); _core.simulate_batch(runs); dt = time.perf_counter() - t
    print(json.dumps({"batch": dt}))
"""


def env_for(src: Path | None, threads: int | None = None) -> dict:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    if threads is not None:
        env["RAYON_NUM_THREADS"] = str(threads)
    return env


def core(src, mode, threads=None) -> dict:
    out = subprocess.run([sys.executable, "-c", CORE, mode], env=env_for(src, threads), capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def study(src, runs: int) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "mc.db"
        out = subprocess.run([sys.executable, "-m", "adaptfuzz", "montecarlo", "paper-montecarlo", "--runs", str(runs), "--quiet",
                              "--no-figures", "--db", str(db), "--out", tmp], env=env_for(src), capture_output=True, text=True,
                             check=True)
        rate = float(re.search(r"([0-9.]+) runs/s", out.stdout).group(1))
        return rate, db.stat().st_size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--runs", type=int, default=400)
    ap.add_argument("--before", type=Path, help="the python/ folder of another revision, with the same compiled core")
    ap.add_argument("--no-write", action="store_true", help="print only")
    a = ap.parse_args()
    threads = int(os.environ.get("RAYON_NUM_THREADS") or os.cpu_count() or 1)
    revisions = {"this tree": None, **({"before": a.before} if a.before else {})}
    got: dict = {name: {"ratio": [], "rate": [], "t_core": [], "bytes": [], "speedup": [], "ratio_eff": []} for name in revisions}
    for r in range(a.rounds):
        for name, src in revisions.items():
            before = core(src, "one")["t_core"]
            rate, size = study(src, a.runs)
            t_core = (before + core(src, "one")["t_core"]) / 2     # the core's time on both sides of the study
            one, two = core(src, "batch", 1)["batch"], core(src, "batch", 2)["batch"]
            g = got[name]
            g["t_core"].append(t_core)
            g["rate"].append(rate)
            g["ratio"].append(rate / (threads / t_core))
            g["bytes"].append(size / a.runs)
            g["speedup"].append(one / two)
            g["ratio_eff"].append(rate / (one / two / t_core))
            print(f"round {r + 1} {name}: t_core {1e3 * t_core:.2f} ms, {rate:.1f} runs/s, ratio {g['ratio'][-1]:.2f}, "
                  f"batch 2 threads / 1 thread {one / two:.2f}x, {size / a.runs:.0f} B/row", flush=True)
    med = {n: {k: statistics.median(v) for k, v in g.items()} for n, g in got.items()}
    lines = [
        "## Monte Carlo studies against the core's own rate",
        "",
        f"`python benchmarks/bench_studies.py --rounds {a.rounds} --runs {a.runs}"
        + (" --before DIR" if a.before else "") + f"` ({platform.machine()}, {os.cpu_count()} cores, "
        f"{threads} core threads, Python {platform.python_version()}, {datetime.date.today().isoformat()}; medians of "
        f"{a.rounds} interleaved rounds on a machine shared with other work).",
        "",
        f"Ratio = runs/s of `adaptfuzz montecarlo paper-montecarlo --runs {a.runs}` / ({threads} / time of one core "
        "simulate of the same experiment); 1 is the core's own rate on every thread.",
        "",
        "The core's own batch of 64 runs at 2 threads against 1 thread shows how much of a second core the machine "
        "gave; the last ratio counts that many threads instead of 2.",
        "",
        "| revision | one core simulate | study | ratio | 64 runs, 2 threads vs 1 | ratio to the threads measured | "
        "database per row |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for n, m in med.items():
        lines.append(f"| {n} | {1e3 * m['t_core']:.2f} ms | {m['rate']:.1f} runs/s | {m['ratio']:.2f} | {m['speedup']:.2f}x | "
                     f"{m['ratio_eff']:.2f} | {m['bytes']:.0f} B |")
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        write_section("bench_studies", text)


if __name__ == "__main__":
    main()
