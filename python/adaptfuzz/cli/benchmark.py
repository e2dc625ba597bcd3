"""``adaptfuzz benchmark``: controllers x plants x scenarios, each cell a Monte Carlo study, into
one table (DIR/table.csv) with its figures; ``--list`` names the packaged suites.

"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .common import add_out, output_folder

__all__ = ["add_parser"]


def cmd_benchmark(args) -> int:
    from ..config import ConfigError
    from ..studies import benchmark

    if args.list:
        for name in benchmark.packaged_suites():
            print(name)
        return 0
    if args.suite is None:
        raise ConfigError("SUITE", "missing: name a suite (adaptfuzz benchmark --list) or a TOML file")
    if args.runs is not None and args.runs < 1:
        raise ConfigError("--runs", f"must be > 0, got {args.runs}")
    suite = benchmark.load(args.suite, runs=args.runs)
    packaged = args.suite in benchmark.packaged_suites()
    name = args.suite if packaged else Path(args.suite).stem
    source = f"packaged:{args.suite}" if packaged else str(Path(args.suite).resolve())
    out = output_folder(args, f"{name}-benchmark", "benchmark", source)
    t0 = time.perf_counter()

    def report(i, row):
        if not args.quiet:
            print(f"[{i + 1}/{len(suite.cells)}] {row['plant']} / {row['controller']} / {row['scenario']}: pass {100 * row['pass_rate']:.0f} %, "
                  f"rms e1 {row['rms_e1_steady']:.3g}", file=sys.stderr)

    rows = benchmark.run(suite, out, on_cell=report)
    if args.no_figures:
        figures = []
    else:
        from ..plotting.benchmark import write_figures

        figures = write_figures(rows, out)
    print(f"{suite.name}: {len(rows)} cells x {suite.runs} runs in {time.perf_counter() - t0:.1f} s -> {out / 'table.csv'}"
          + (f", {', '.join(f.name for f in figures)}" if figures else ""))
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("benchmark", help="controllers x plants x scenarios, Monte Carlo per cell, into one table",
                       description="Run a benchmark suite: each cell (plant, controller, scenario) a Monte Carlo study over initial "
                                   "states and noise seeds, resumable; writes DIR/table.csv and the figures.")
    p.add_argument("suite", nargs="?", metavar="SUITE", help="a packaged suite (see --list) or a TOML file")
    p.add_argument("--list", action="store_true", help="name the packaged suites and exit")
    add_out(p, "runs/NAME-benchmark")
    p.add_argument("--runs", type=int, metavar="N", help="Monte Carlo runs per cell (default the suite's)")
    p.add_argument("--no-figures", action="store_true", help="write the table only")
    p.add_argument("--quiet", action="store_true", help="no line per cell")
    p.set_defaults(func=cmd_benchmark)
