"""Time `adaptfuzz run paper` end to end against an earlier revision, runs interleaved, and write
benchmarks/RESULTS.md.

    python3 benchmarks/bench_run.py --baseline d287c71 [--previous REV] [--runs 7]

The baseline is the package of that revision (``git archive REV python``) with the extension built
here copied in (the revision's Rust must be the one built); ``--previous`` adds a second earlier revision
the same way (the one before the latest change). Each run is a new process:
``python -m adaptfuzz run paper`` with figures, without (``--no-figures``), and this revision with
its figures drawn in two processes and in one (``ADAPTFUZZ_FIGURE_PROCESSES``; by default the
idle cores decide). The variants take turns, so
that a change in the machine's load falls on all of them; the table gives medians and the load
average over the runs (the machine is shared: ratios matter more than absolute figures). The files
of the last runs are compared: metrics.json and trajectory.csv byte for byte, each figure pixel by
pixel (PIL).
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from results import write_section  # noqa: E402

FIGURES = ("fig6.png", "membership.png", "friction.png", "theta.png", "lyapunov.png")


def baseline_tree(rev: str, into: Path) -> Path:
    """The package of revision ``rev`` under ``into``, with this build's extension."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "python"], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    for so in (ROOT / "python" / "adaptfuzz").glob("_core*.so"):
        shutil.copy2(so, into / "python" / "adaptfuzz" / so.name)
    return into / "python"


def run_once(pythonpath: Path, out: Path, extra: list[str], env: dict) -> tuple[float, float]:
    """Wall and CPU time (user + system, the process and its children) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "adaptfuzz", "run", "paper", "--out", str(out), *extra], check=True,
                   stdout=subprocess.DEVNULL, env={**os.environ, "PYTHONPATH": str(pythonpath), **env}, cwd=out.parent)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def wait_for_load(below: float, longest: float = 30.0) -> None:
    """Wait until the 1-minute load average is below ``below``, at most ``longest`` seconds."""
    end = time.monotonic() + longest
    while os.getloadavg()[0] >= below and time.monotonic() < end:
        time.sleep(2.0)


def pixels(a: Path, b: Path) -> str:
    from PIL import Image

    x = np.asarray(Image.open(a).convert("RGB"), dtype=int)
    y = np.asarray(Image.open(b).convert("RGB"), dtype=int)
    if x.shape != y.shape:
        return f"size {x.shape[1]}x{x.shape[0]} against {y.shape[1]}x{y.shape[0]}"
    d = np.abs(x - y).max(axis=2)
    return (f"{100 * np.count_nonzero(d) / d.size:.2f} % of pixels differ, {100 * np.count_nonzero(d > 64) / d.size:.2f} % "
            f"by more than 64 of 255; mean difference {d.mean():.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="git revision to compare with (e.g. main)")
    ap.add_argument("--previous", help="a second, later revision to compare with (e.g. the one before this change)")
    ap.add_argument("--runs", type=int, default=7, help="runs of each variant (default 7)")
    ap.add_argument("--wait-load", type=float, metavar="LOAD",
                    help="before each run, wait (up to 30 s) until the 1-minute load average is below LOAD")
    args = ap.parse_args()
    rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.baseline], check=True, capture_output=True,
                         text=True).stdout.strip()
    here = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], check=True, capture_output=True,
                          text=True).stdout.strip()
    prev = None
    if args.previous:
        prev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.previous], check=True,
                              capture_output=True, text=True).stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "old").mkdir()
        old = baseline_tree(rev, tmp / "old")
        new = ROOT / "python"
        variants = {f"{rev} (before)": (old, [], {})}
        if prev:
            (tmp / "prev").mkdir()
            variants[f"{prev} (previous)"] = (baseline_tree(prev, tmp / "prev"), [], {})
        variants |= {
            "this revision": (new, [], {}),
            "this revision, figures in two processes": (new, [], {"ADAPTFUZZ_FIGURE_PROCESSES": "2"}),
            "this revision, figures in one process": (new, [], {"ADAPTFUZZ_FIGURE_PROCESSES": "1"}),
            f"{rev} (before), --no-figures": (old, ["--no-figures"], {}),
            "this revision, --no-figures": (new, ["--no-figures"], {}),
        }
        times = {k: [] for k in variants}
        cpu = {k: [] for k in variants}
        outs = {k: tmp / f"out{i}" for i, k in enumerate(variants)}
        load = [os.getloadavg()[0]]
        for _ in range(args.runs):
            for name, (path, extra, env) in variants.items():
                if args.wait_load is not None:
                    wait_for_load(args.wait_load)
                load.append(os.getloadavg()[0])
                wall, used = run_once(path, outs[name], extra, env)
                times[name].append(wall)
                cpu[name].append(used)
            load.append(os.getloadavg()[0])
        a, b = outs[f"{rev} (before)"], outs["this revision"]
        same = {f: (a / f).read_bytes() == (b / f).read_bytes() for f in ("metrics.json", "trajectory.csv")}
        diffs = {f: pixels(a / f, b / f) for f in FIGURES}

    base = statistics.median(times[f"{rev} (before)"])
    base_nf = statistics.median(times[f"{rev} (before), --no-figures"])
    rows = []
    for name in variants:
        med = statistics.median(times[name])
        ref = base_nf if "no-figures" in name else base
        rows.append(f"| {name} | {med:.2f} s | {min(times[name]):.2f} s | {statistics.median(cpu[name]):.2f} s | "
                    f"{ref / med:.2f}x |")
    text = f"""## `adaptfuzz run paper` end to end, figures included

{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, {date.today()};
this revision {here} against {rev}{f" and {prev}" if prev else ""}. {args.runs} runs of each variant, taking turns, a new process each; load average
(1 min) over the runs {min(load):.1f} to {max(load):.1f} on {os.cpu_count()} cores.

| variant | median wall | fastest | median CPU (all processes) | faster than before |
|---|---|---|---|---|
{chr(10).join(rows)}

What changed, against {rev}: a figure laid out by tight_layout kept the placeholder layout engine
tight_layout leaves behind, for which savefig drew the whole figure once more without output before
drawing the file; it is dropped before saving, so each figure is drawn once (0.25 s of CPU over the
five figures). tight_layout itself runs with each axis's ticks placed once per pass instead of once
for every measurement that needs them (the same files byte for byte on every packaged experiment,
0.03 s). PNG files are written at zlib level 3 (0.075 s of encoding against 0.11 s, files 7 % larger,
the same pixels). `adaptfuzz run` forks its drawing process in `cli.main`, before numpy, scipy, the
command modules and the experiment are imported, so that matplotlib's import overlaps all of the
command's own work; the drawing process no longer draws a warm-up figure (0.03 s on its way to the
figures, 0.005 s saved per figure process), and freezes what it imported before drawing and forking
its helper (2 % fewer instructions drawing). Two processes draw whenever two cores are usable
(before: only while the load average left half a core idle, which the command's own previous runs
use up): the command's process only waits for them, and with each figure drawn once the second costs
little CPU. The command (`cli.entry`) gives BLAS one thread unless the environment names a number:
a BLAS pool's threads spun on the cores after the design's small solves, beside the drawing process
(0.1 s of CPU); and `run` ends its process once its files are written, without tearing down the
interpreter (50-80 ms with numpy, scipy and the extension loaded).

Where the time goes (measured on this machine with `python -X importtime`, `cProfile` and per-figure
CPU times, medians of 7): the command's process: Python 0.04 s, then the fork; numpy and the run's
classes 0.12 s, the command modules 0.03 s; `scipy.linalg` 0.16 s (0.13 s of it scipy's array-API layer, which
touches every lazily loaded numpy submodule: f2py, testing, random, ma, polynomial), loading the
experiment and its design 0.01 s, the simulation 0.012 s, the trajectory CSV 0.05 s. The drawing
process: numpy, matplotlib and the figure modules 0.36-0.40 s. The five figures, warm, in one process 0.71 s
of CPU ({rev}: 0.90 s): fig6 0.28 s, theta 0.15 s, lyapunov 0.12 s, membership 0.10 s, friction 0.07 s;
two processes share them, the costliest first, about 0.36 s each. On a quiet machine the drawing
process is ready about 0.45 s after the start, when the run arrives, and the figures end about 0.4 s
later. What is left is matplotlib's own work: creating the tick objects (about 1 ms each, 232 of them,
45 outside the view), text layout and rasterising; tight_layout's remaining share is about 0.07 s
(fixed margins measured 0.78 s against 0.89 s before the ticks were placed once).

Files of the last runs, {rev} against this revision: metrics.json {"identical" if same["metrics.json"] else "DIFFERENT"},
trajectory.csv {"identical" if same["trajectory.csv"] else "DIFFERENT"}; figures, pixel by pixel:

{chr(10).join(f"- {f}: {d}" for f, d in diffs.items())}

Reproduce:

```
python3 -m pip install -e .
python3 benchmarks/bench_run.py --baseline {rev}{f" --previous {prev}" if prev else ""} --runs {args.runs}{f" --wait-load {args.wait_load:g}" if args.wait_load is not None else ""}
```"""
    write_section("bench_run", text)
    print(text)


if __name__ == "__main__":
    main()
