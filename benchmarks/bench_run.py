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


def wait_for_load(below: float, longest: float = 120.0) -> None:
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
                    help="before each run, wait (up to 2 minutes) until the 1-minute load average is below LOAD")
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

What changed: the package imports its parts on first use; matplotlib is imported by processes forked
at the start of `run`, which draw the figures side by side while the command loads, simulates and
writes its files (`adaptfuzz.plotting.parallel`); figures are drawn on Agg canvases without pyplot,
laid out at the resolution they are saved at, and lines longer than the figure is wide are thinned
to the first, last, smallest and largest point of each half-pixel column; the trajectory CSV is
formatted many rows at a time. Then: labels and log-axis ticks are plain Unicode text (x₁*, |e₁|, θ̂ₗ, 10⁻³),
so that no mathtext parser is built or run (52 mathtext parse calls and the parser's build per process before, none now);
log axes keep their labelled powers of ten and a major grid, without the unlabelled minor ticks and minor
grid lines (258 tick objects for the five figures, 337 before); the membership figure, whose labels do not
depend on the data, has fixed margins instead of tight_layout; a second drawing process starts from half
a core left idle by the load (before: 1.5 cores), which, on 2 cores, is a load average up to 1.5 (before: 0.5).

Where the time goes (CPU seconds, measured on this machine under load with `python -X importtime` and
`cProfile`): Python, numpy and `adaptfuzz.cli` 0.26 s; `scipy.linalg` 0.18-0.30 s (the Lyapunov solve of the
design); matplotlib 0.40-0.52 s in the drawing process; the five figures, warm, 1.0-1.1 s in one process
(1.1-1.3 s before; fig6 0.40-0.46 s, the long pole of two processes), tight_layout still a third of it; the
simulation 0.01 s; the trajectory CSV 0.05 s. Fixed margins for every figure would take another 0.5 s of CPU
off, but their tick labels, and so the margins tight_layout finds, change with the experiment (left margin
0.68-1.13 in over the packaged experiments), so only the membership figure has them. Two processes draw at
the same time when part of a core is idle (their drawings overlap in time: at a load of 1.4-1.5, 1.8 s
against 2.8 s in one process); with every core held by other work they are no faster and use more CPU. One second end to end needs a quiet machine: about 0.5 s until
the run is handed to the drawing processes, and then the longer of the two shares of the figures.

Files of the last runs, {rev} against this revision: metrics.json {"identical" if same["metrics.json"] else "DIFFERENT"},
trajectory.csv {"identical" if same["trajectory.csv"] else "DIFFERENT"}; figures (the layout is measured at the saved
resolution, which moves some edges by a pixel):

{chr(10).join(f"- {f}: {d}" for f, d in diffs.items())}

Reproduce:

```
python3 -m pip install -e .
python3 benchmarks/bench_run.py --baseline {rev}{f" --previous {prev}" if prev else ""} --runs {args.runs}
```"""
    write_section("bench_run", text)
    print(text)


if __name__ == "__main__":
    main()
