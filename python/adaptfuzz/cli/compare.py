"""``adaptfuzz compare``: one experiment, several controllers, the packaged scenarios."""

from __future__ import annotations

from pathlib import Path

from ..config import ConfigError, Experiment
from ..config.paths import folder
from ..studies.compare import SCENARIOS, compare, inapplicable, write_table

__all__ = ["add_parser"]


def cmd_compare(args) -> int:
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    if not controllers:
        raise ConfigError("--controllers", "needs at least one controller name")
    exp = Experiment.load(args.experiment)
    if args.scenarios:
        scenarios = [s.strip() for s in args.scenarios.split(",")]
    else:
        scenarios = []
        for sc in SCENARIOS:
            missing = inapplicable(exp, sc)
            if missing:
                print(f"skipping scenario {sc!r}: it {missing}, which the plant of {exp.name!r} does not have")
            else:
                scenarios.append(sc)
    out = folder(Path(args.out) if args.out else Path("runs") / f"compare-{exp.name}", "--out")
    rows, results = compare(exp, controllers, scenarios)
    files = write_table(rows, out)
    if not args.no_figures:
        from ..reports import compare_figures

        files += compare_figures(results, out)
    print((out / "metrics.md").read_text())
    print(f"wrote {len(files)} files to {out}/")
    return 0


def add_parser(sub) -> None:
    """Add ``compare`` to the CLI's subparsers."""
    c = sub.add_parser("compare", help="run one experiment with several controllers under the packaged scenarios",
                       description="Run EXPERIMENT once per controller and scenario (nominal, mass+50%, friction-x3, noise, "
                                   "saturation); write metrics.csv, metrics.md and overlay figures.")
    c.add_argument("experiment", help="packaged name (e.g. paper, wang) or TOML path")
    c.add_argument("--controllers", required=True,
                   help="comma-separated: adaptive-fuzzy, hybrid, pid, lqr, sliding-mode, feedback-linearization, wang")
    c.add_argument("--scenarios", help="comma-separated subset of " + ",".join(SCENARIOS).replace("%", "%%") + " (default: every one that applies to the plant)")
    c.add_argument("--out", help="output folder (default: runs/compare-NAME)")
    c.add_argument("--no-figures", action="store_true")
    c.set_defaults(func=cmd_compare)
