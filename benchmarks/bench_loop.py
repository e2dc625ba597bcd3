"""The core's closed loop against the hand-written C loop of the same maths, per control step, and
write its section of benchmarks/RESULTS.md.

    python3 benchmarks/bench_loop.py [ROUNDS]     # needs cargo and cc; valgrind for instruction counts

Builds crates/core/examples/paper_loop.rs (the paper's loop through `simulate`, logs and monitors
included) and benchmarks/c/paper_loop.c (cc -O2), then runs them interleaved, ROUNDS times (default
7): the C loop and the core, each with Theta-hat logged on every row and on every 100th (the C loop
thinned the same way, so that each core row is compared with the C loop keeping the same logs: with
the 4 MB Theta-hat log gone, glibc hands the smaller logs' memory back between runs and each run
faults it in again, in both programs alike). Each run times 101
simulations of 20 s at 1 kHz and prints medians in thread CPU time and in wall time; the table gives
the median over the rounds of each run's median, and the median of the per-round ratios. With
valgrind, callgrind counts the instructions per control step (the difference between 6 and 1
simulations, over 5 x 20,000 steps): on a shared machine that count does not move with the load.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from results import cpu_name, reproduce, write_section  # noqa: E402

REPS = "101"


def build() -> tuple[Path, Path]:
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "adaptfuzz-core", "--example", "paper_loop"], cwd=ROOT, check=True)
    core = ROOT / "target" / "release" / "examples" / "paper_loop"
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        sys.exit("bench_loop: needs a C compiler (cc or gcc)")
    c = Path(tempfile.mkdtemp()) / "paper_loop_c"
    subprocess.run([cc, "-O2", "-o", str(c), str(HERE / "c" / "paper_loop.c"), "-lm"], check=True)
    return core, c


def run(cmd: list[str]) -> dict[str, float]:
    """One timing run: 'cpu MEDIAN BEST wall MEDIAN BEST CHECK' -> the four figures (ns per step)."""
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.split()
    return {"cpu": float(out[1]), "cpu_best": float(out[2]), "wall": float(out[4]), "wall_best": float(out[5])}


def instructions(cmd: list[str]) -> float | None:
    """Instructions per control step under callgrind: (I refs at 6 runs - at 1 run) / 100,000 steps."""
    if shutil.which("valgrind") is None:
        return None
    refs = []
    for reps in ("1", "6"):
        err = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", cmd[0], reps, *cmd[2:]],
                             capture_output=True, text=True, check=True).stderr
        line = next(x for x in err.splitlines() if "refs:" in x)
        refs.append(int(line.split("refs:")[1].replace(",", "")))
    return (refs[1] - refs[0]) / 100_000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rounds", nargs="?", type=int, default=7, help="interleaved rounds (default 7)")
    rounds = ap.parse_args().rounds
    core, c = build()
    runs = {"c": [str(c), REPS], "core": [str(core), REPS, "1"],
            "c_thin": [str(c), REPS, "100"], "core_thin": [str(core), REPS, "100"]}
    load0 = os.getloadavg()
    got: dict[str, list[dict[str, float]]] = {k: [] for k in runs}
    for _ in range(rounds):
        for k, cmd in runs.items():
            got[k].append(run(cmd))
    load1 = os.getloadavg()
    med = {k: {f: statistics.median(r[f] for r in v) for f in v[0]} for k, v in got.items()}
    ratio = {f: statistics.median(a[f] / b[f] for a, b in zip(got["core"], got["c"])) for f in ("cpu", "wall")}
    ratio_thin = {f: statistics.median(a[f] / b[f] for a, b in zip(got["core_thin"], got["c_thin"])) for f in ("cpu", "wall")}
    ins = {k: instructions(cmd) for k, cmd in runs.items()}

    def fmt_ins(k: str) -> str:
        return f"{ins[k]:.0f}" if ins[k] is not None else "n/a (no valgrind)"

    cpu = cpu_name()
    rows = [
        ("hand-written C loop (cc -O2)", med["c"], fmt_ins("c"), "1"),
        ("core `simulate`, every log", med["core"], fmt_ins("core"), f"{ratio['cpu']:.2f} / {ratio['wall']:.2f}"),
        ("C loop, Theta-hat every 100th row", med["c_thin"], fmt_ins("c_thin"), "1"),
        ("core, Theta-hat every 100th row (`theta_every = 100`)", med["core_thin"], fmt_ins("core_thin"),
         f"{ratio_thin['cpu']:.2f} / {ratio_thin['wall']:.2f} (to the C loop so thinned)"),
    ]
    ins_ratio = (f"{ins['core'] / ins['c']:.2f}, thinned {ins['core_thin'] / ins['c_thin']:.2f}"
                 if ins["c"] and ins["c_thin"] else "n/a")
    lines = [
        "## The core's closed loop against a tight C loop of the same maths",
        "",
        f"Machine: {cpu}, {os.cpu_count()} cores, shared (load average {load0[0]:.1f} before the runs, {load1[0]:.1f} after), "
        f"rustc release profile (opt-level 3, thin LTO), cc -O2. Date: {date.today().isoformat()}. "
        f"{rounds} interleaved rounds; in each, every program times 101 runs of the paper's loop (20 s at 1 kHz, "
        "pendulum with Stribeck friction, 25-rule adaptive FLS, RK4 x1, logs and monitors) and reports its median; "
        "the table gives the median of those medians (ns per control step) and the median of the per-round ratios. "
        "CPU time is the thread's (it leaves out the time other processes held the core, not their effect on the "
        "caches and the clock); the instruction counts (callgrind) do not move with the load.",
        "",
        "| loop | CPU ns/step | wall ns/step | best CPU ns/step | instructions/step | ratio to C (CPU / wall) |",
        "|---|---|---|---|---|---|",
        *[f"| {a} | {m['cpu']:.0f} | {m['wall']:.0f} | {m['cpu_best']:.0f} | {i} | {r} |" for a, m, i, r in rows],
        "",
        f"Instructions, core / C: {ins_ratio}.",
        "",
        *reproduce("python3 benchmarks/bench_loop.py            # cargo build of the example, cc of the C loop, then the rounds",
                   "cargo run --release -p adaptfuzz-core --example paper_loop -- 101 [THETA_EVERY]",
                   "cc -O2 -o paper_loop benchmarks/c/paper_loop.c -lm && ./paper_loop 101 [THETA_EVERY]"),
    ]

    section = "\n".join(lines)
    write_section("bench_loop", section)
    print(section)


if __name__ == "__main__":
    main()
