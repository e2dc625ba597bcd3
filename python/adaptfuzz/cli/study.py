"""``adaptfuzz study gamma``: the adaptation-gain sweep."""

from __future__ import annotations

import numpy as np

from ..config.budgets import check_runs
from ..errors import ConfigError
from .common import add_out, add_set, experiment_of, name_of, output_folder, source_of

__all__ = ["add_parser"]


def cmd_gamma(args) -> int:
    from ..studies import gamma

    for opt, v in (("--min", args.min), ("--max", args.max)):
        if not (np.isfinite(v) and v > 0):
            raise ConfigError(opt, f"must be a finite gain > 0, got {v:g}")
    if not args.min < args.max:
        raise ConfigError("--min", f"must be below --max = {args.max:g}, got {args.min:g}")
    if args.points < 2:
        raise ConfigError("--points", f"must be >= 2, got {args.points}")
    check_runs(args.points, "--points")
    exp = experiment_of(args)
    gammas = np.geomspace(args.min, args.max, args.points)
    out = output_folder(args, f"{name_of(args.experiment)}-gamma", "study gamma", source_of(args.experiment))
    study = gamma.gamma_sweep(exp, gammas, theta0=args.theta0, progress=not args.quiet, csv_path=out / "gamma_sweep.csv")
    from ..reports import gamma_figure

    files = gamma.write_gamma_study(study, out, figure=gamma_figure)
    print(f"smallest gamma that holds the pendulum (theta0 = {args.theta0}): {study['gamma_min']}")
    for f in [out / "gamma_sweep.csv", *files]:
        print(f"  {f}")
    return 0


def add_parser(sub) -> None:
    s = sub.add_parser("study", help="parameter studies", description="Parameter studies.")
    ssub = s.add_subparsers(dest="study_command", required=True, metavar="STUDY", help="the study to run")
    g = ssub.add_parser("gamma", help="steady error against the adaptation gain; the smallest gamma that holds",
                        description="Sweep gamma on a log grid, record status and steady RMS error, find the smallest gamma "
                                    "that holds the pendulum, and plot RMS error against gamma.")
    g.add_argument("experiment", nargs="?", default="paper", help="packaged name or TOML path (default: paper)")
    g.add_argument("--min", type=float, default=1.0, help="smallest gamma of the grid (default 1)")
    g.add_argument("--max", type=float, default=1e5, help="largest gamma of the grid (default 1e5)")
    g.add_argument("--points", type=int, default=41, help="gammas on the log grid from --min to --max (default 41)")
    g.add_argument("--theta0", default="zeros", choices=["zeros", "random", "config"], help="Theta-hat(0) (default zeros)")
    add_set(g)
    add_out(g, "runs/NAME-gamma")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    g.set_defaults(func=cmd_gamma)
