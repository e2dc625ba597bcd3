"""``adaptfuzz tune``: CMA-ES tuning of an experiment's keys over scenarios, into SQLite, with the
tuned experiment, a summary, a before/after table and figures."""

from __future__ import annotations

import math

from .common import add_out

__all__ = ["add_parser"]


def _fmt(v) -> str:
    return "inf" if v is None else f"{v:.4g}"      # summary.json writes a non-finite value as null


def cmd_tune(args) -> int:
    from ..config import ConfigError
    from ..studies import tune

    if args.budget is not None and args.budget < 1:
        raise ConfigError("--budget", f"must be >= 1 (simulations), got {args.budget}")
    tn = tune.load(args.experiment, args.study, budget=args.budget, seed=args.seed)
    from .common import output_folder, study_output

    name, source = study_output(args, "tune")
    out = output_folder(args, name, "tune", source)
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=tn.budget, desc=name, unit="sim")

    def progress(info):
        bar.n = min(info["evaluations"], tn.budget)
        best = f"{info['best']:.4g}" if math.isfinite(info["best"]) else "none feasible"
        bar.set_postfix_str(f"generation {info['generation']} (restart {info['restart']}), best {best}")

    from ..studies.executors import scheduler

    with scheduler(args.scheduler) as executor:
        try:
            res = tune.run(tn, out / "tune.db", progress=progress if bar is not None else None, executor=executor)
        finally:
            if bar is not None:
                bar.close()
        tune.evaluate_held_out(res, executor=executor)
    from ..reports import TUNE_FIGURES

    files = tune.write_outputs(res, out, TUNE_FIGURES)
    s = res.summary()
    b, st = s["tuned"], s["start"]
    print(f"{name}: {res.evaluations} simulations, {res.generations} generations, {s['restarts']} restarts")
    print(f"  objective ({s['objective']}) on the {tn.n_training} training scenarios: start "
          f"{_fmt(st['training']['objective'])}, tuned {_fmt(b['training']['objective'])}"
          + (f", reference {_fmt(s['reference']['training']['objective'])}" if "reference" in s else ""))
    for k, v in b["params"].items():
        print(f"  {k} = {v:.6g} (start {st['params'][k]:.6g})")
    if res.held_out:
        print((out / "tune-heldout.md").read_text().rstrip())
    for f in [out / "tune.db", *files]:
        print(f"  {f}")
    return 0


def add_parser(sub) -> None:
    t = sub.add_parser("tune", help="tune an experiment's keys with CMA-ES, robust over scenarios, under constraints",
                       description="Search the [tune.parameters] of an experiment (or of --study FILE.toml) with CMA-ES over "
                                   "its training scenarios, committing every generation to OUT/tune.db (re-running resumes), "
                                   "then compare start, tuned and reference on held-out scenarios and write OUT/tuned.toml, "
                                   "OUT/summary.json, a before/after table and figures.")
    t.add_argument("experiment", help="packaged study (paper-literal-tune), packaged experiment or TOML path")
    t.add_argument("--study", metavar="FILE.toml", help="the [tune] table from this file (or packaged study) instead")
    t.add_argument("--budget", type=int, help="simulations to spend (candidates x training scenarios; default: the study's)")
    t.add_argument("--seed", type=int, help="CMA-ES seed (default: the study's)")
    add_out(t, "runs/NAME: the study's NAME for a study, EXPERIMENT-STUDY with --study, EXPERIMENT-tune for an "
               "experiment's own [tune] table; an existing tune.db there is resumed")
    t.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="simulate each generation's scenarios on the workers of "
                   "this Dask scheduler (extra adaptfuzz[dask]); only this process writes the database")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.set_defaults(func=cmd_tune)
