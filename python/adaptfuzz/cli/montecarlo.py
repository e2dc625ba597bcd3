"""``adaptfuzz montecarlo``: a Monte Carlo robustness study into SQLite, with a summary and figures.

"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

from .common import add_out

__all__ = ["add_parser", "print_summary"]


def _fmt(v) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4g}"


def print_summary(name: str, s: dict, file=None) -> None:
    file = sys.stdout if file is None else file
    c = s["counts"]
    other = ", ".join(f"{n} {k}" for k, n in sorted(c.items()) if k != "ok")
    print(f"{name}: {s['runs']} runs, {s['ok']} held ({100 * s['success_rate']:.1f} %)" + (f", {other}" if other else ""), file=file)
    v = s.get("verdicts")
    if v is not None:
        crit = ", ".join(f"{k} <= {b:.4g}" for k, b in s.get("criteria", {}).items()) or "no [metrics] bounds: held = pass"
        print(f"  verdict: {v['pass']} pass, {v['fail']} fail ({crit})", file=file)
    from ..metrics import KEYS

    print(f"  {'metric (runs that held)':<24} {'5 %':>10} {'50 %':>10} {'95 %':>10}", file=file)
    for k in KEYS:
        q = s["quantiles"][k]
        print(f"  {k:<24} {_fmt(q['5%']):>10} {_fmt(q['50%']):>10} {_fmt(q['95%']):>10}", file=file)
    w = s["worst"]
    if w is not None:
        params = ", ".join(f"{k} = {_fmt(v) if isinstance(v, float) else v}" for k, v in w["params"].items())
        print(f"  worst held run: #{w['run']}, {s['worst_metric']} = {_fmt(w[s['worst_metric']])} ({params})", file=file)
    f = s["first_failure"]
    if f is not None:
        params = ", ".join(f"{k} = {_fmt(v) if isinstance(v, float) else v}" for k, v in f["params"].items())
        print(f"  first failure: #{f['run']}, diverged at t = {f['diverged_at']:.4g} s, {f['reason']} ({params})", file=file)


#: Runs drawn in the figures at most (every k-th run of a larger study).
FIGURE_ROWS = 200_000


def cmd_montecarlo(args) -> int:
    from ..config import ConfigError
    from ..studies import montecarlo
    from .common import output_folder, study_output

    for opt, v, low in (("--runs", args.runs, 1), ("--chunk", args.chunk, 1), ("--seed", args.seed, 0)):
        if v is not None and v < low:
            raise ConfigError(opt, f"must be {'> 0' if low else '>= 0'}, got {v}")
    mc = montecarlo.load(args.experiment, study=args.study, overrides=args.set, runs=args.runs, seed=args.seed)
    name, source = study_output(args, "montecarlo")
    out = output_folder(args, name, "montecarlo", source)
    db = Path(args.db) if args.db else out / "montecarlo.db"
    tracker = montecarlo.Progress(bar=not args.quiet, name=name)
    t0 = time.perf_counter()
    try:
        from ..studies.executors import scheduler

        with scheduler(args.scheduler) as executor:
            info = montecarlo.run(mc, db, progress=tracker, chunk=args.chunk, executor=executor)
    except KeyboardInterrupt as exc:
        saved = getattr(exc, "saved", None)
        saved = montecarlo.saved_runs(db, mc.runs) if saved is None else saved
        print(f"adaptfuzz: interrupted: {saved} of {mc.runs} runs are saved in {db}; run the same command again to resume",
              file=sys.stderr)
        return 130
    dt = time.perf_counter() - t0
    s = montecarlo.summarize_db(db, runs=mc.runs)
    print_summary(name, s)
    rate = f", {info['ran'] / dt:.1f} runs/s" if info["ran"] and dt > 0 else ""
    print(f"ran {info['ran']} runs in {dt:.2f} s{rate} ({info['done']} already in {db})")
    if tracker.verdicts:
        print("  verdicts of these runs: " + ", ".join(f"{n} {v}" for v, n in sorted(tracker.verdicts.items())))
    files = [db]
    if not args.no_figures:
        _, rows = montecarlo.read_rows(db, runs=mc.runs, max_rows=FIGURE_ROWS)
        title = name if len(rows) >= s["runs"] else f"{name} (every {-(-s['runs'] // len(rows))}th run)"
        from ..metrics import units
        from ..reports import montecarlo_figures

        plant = mc.base.built.plant
        files += montecarlo_figures(rows, out, title=title, log_keys=mc.log_keys,
                                    units=units([plant.state_units[i] for i in plant.tracked], plant.input_unit))
    p = out / "summary.json"
    p.write_text(montecarlo.summary_json(s))
    files.append(p)
    for f in files:
        print(f"  {f}")
    return 0


def add_parser(sub) -> None:
    m = sub.add_parser("montecarlo", help="Monte Carlo robustness study: seeded draws of uncertain parameters into SQLite",
                       description="Run N seeded draws of the [montecarlo.vary] keys of an experiment (or of --study FILE.toml), "
                                   "append one row per run to a SQLite database as each chunk finishes (re-running resumes), "
                                   "print the success rate and metric quantiles and write figures.")
    m.add_argument("experiment", help="packaged experiment (paper), packaged study (paper-montecarlo) or TOML path")
    m.add_argument("--study", metavar="FILE.toml", help="the [montecarlo] table from this file (or packaged study) instead")
    m.add_argument("--runs", type=int, help="number of runs (default: the study's)")
    m.add_argument("--seed", type=int, help="study seed (default: the study's)")
    m.add_argument("--db", metavar="PATH", help="SQLite database (default: OUT/montecarlo.db); an existing one is resumed")
    add_out(m, "runs/NAME: the study's NAME for a study, EXPERIMENT-STUDY with --study, EXPERIMENT-montecarlo "
               "for an experiment's own [montecarlo] table")
    m.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a key of the base experiment, e.g. "
                   "--set controller.gamma=500 (repeatable)")
    m.add_argument("--chunk", type=int, help="runs per committed chunk, one task each on a cluster (default: 16 per core)")
    m.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run the chunks on the workers of this Dask scheduler "
                   "(extra adaptfuzz[dask]); only this process writes the database")
    m.add_argument("--no-figures", action="store_true", help="database and summary only")
    m.add_argument("--quiet", action="store_true", help="no progress bar")
    m.set_defaults(func=cmd_montecarlo)
