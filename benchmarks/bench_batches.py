"""Throughput of simulate_many and of a tuning batch against the core's own rate, in one process.

    python benchmarks/bench_batches.py [--rounds 5] [--runs 200]

Each round times, interleaved: one core ``simulate`` of each of 24 of the runs (median: t_core),
``simulate_many`` of the runs' experiments (built beforehand, full Results, ``keep=False``), the same
with Theta-hat logged every 1000th period, and
the tuning batch (`adaptfuzz.studies.tune.evaluate_configs`: configurations in, each built,
validated and run in the core, metrics only out). The ratio is runs/s / (threads / t_core).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import write_section  # noqa: E402

from adaptfuzz import _core, simulate_many  # noqa: E402
from adaptfuzz.simulation import run_inputs  # noqa: E402
from adaptfuzz.studies import montecarlo, tune  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    threads = int(os.environ.get("RAYON_NUM_THREADS") or os.cpu_count() or 1)
    mc = montecarlo.load("paper-montecarlo", runs=a.runs)
    exps = [mc.experiment(i) for i in range(a.runs)]
    thinned = [e.with_overrides({"simulation.theta_every": 1000}) for e in exps]
    items = [(e.config, e.source) for e in exps]
    load0 = os.getloadavg()[0]
    got = {"simulate_many": [], "simulate_many, theta_every = 1000": [], "tuning batch": []}
    cores = []
    for r in range(a.rounds):
        ts = []
        for e in exps[:24]:
            args, _ = run_inputs(e)
            t = time.perf_counter()
            _core.simulate(**args)
            ts.append(time.perf_counter() - t)
        t_core = statistics.median(ts)
        cores.append(t_core)
        t = time.perf_counter()
        simulate_many(exps, keep=False)
        got["simulate_many"].append(a.runs / (time.perf_counter() - t) / (threads / t_core))
        t = time.perf_counter()
        simulate_many(thinned, keep=False)
        got["simulate_many, theta_every = 1000"].append(a.runs / (time.perf_counter() - t) / (threads / t_core))
        t = time.perf_counter()
        tune.evaluate_configs(items)
        got["tuning batch"].append(a.runs / (time.perf_counter() - t) / (threads / t_core))
        print(f"round {r + 1}: t_core {1e3 * t_core:.2f} ms, " + ", ".join(f"{k} {v[-1]:.2f}" for k, v in got.items()), flush=True)
    load1 = os.getloadavg()[0]
    lines = ["## simulate_many and the tuning batch against the core's own rate", "",
             f"`python benchmarks/bench_batches.py --rounds {a.rounds} --runs {a.runs}` ({os.cpu_count()} cores, {threads} core "
             f"threads, load average {load0:.1f} before and {load1:.1f} after; {a.runs} runs of paper-montecarlo, medians of "
             f"{a.rounds} interleaved rounds). Ratio = runs/s / ({threads} / time of one core simulate, "
             f"{1e3 * statistics.median(cores):.2f} ms).", "",
             "| batch | what it returns | ratio |", "|---|---|---:|",
             f"| `simulate_many(experiments)` | full Results (logs, metrics, verdict) | {statistics.median(got['simulate_many']):.2f} |",
             f"| `simulate_many`, Theta-hat logged every 1000th period (`simulation.theta_every`) | full Results, Theta-hat "
             f"thinned | {statistics.median(got['simulate_many, theta_every = 1000']):.2f} |",
             f"| tuning batch (`tune.evaluate_configs`) | configurations built, validated and run; metrics only | "
             f"{statistics.median(got['tuning batch']):.2f} |"]
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        write_section("bench_batches", text)


if __name__ == "__main__":
    main()
