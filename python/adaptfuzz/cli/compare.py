"""``adaptfuzz compare``: one experiment, several controllers, the packaged scenarios."""

from __future__ import annotations

from ..config import ConfigError
from .common import add_out, add_set, experiment_of, name_of, output_folder, source_of
from ..studies.compare import SCENARIOS, compare, inapplicable, write_table

__all__ = ["add_parser"]


#: The columns of the printed table: (metric key, heading). metrics.md and metrics.csv hold them all.
SHOWN = (("rms_e1_steady", "steady RMS e1"), ("max_abs_e1_steady", "steady max |e1|"), ("max_abs_u", "max |u|"),
         ("settling_time", "settling"), ("chatter_u", "chatter"))


def terminal_table(rows, exp, width: int | None = None) -> str:
    """The comparison as a table of the main metrics with their units, as wide as the terminal at most.

    Columns are left out from the right while the table is wider than ``width`` (default: the
    terminal's width, 80 when it is not known); scenario, controller and result always stay.
    """
    import shutil

    from ..metrics import units

    width = shutil.get_terminal_size((80, 24)).columns if width is None else width
    b = exp.built.plant
    unit = units([b.state_units[i] for i in b.tracked], b.input_unit)
    cols = [("scenario", "", lambda r: r["scenario"]), ("controller", "", lambda r: r["controller"]),
            ("result", "", lambda r: r["status"] if r["status"] != "ok" else r.get("verdict", "ok"))]
    for key, head in SHOWN:
        cols.append((head, unit.get(key, ""), lambda r, key=key: "-" if r[key] is None else f"{r[key]:.3g}"))
    while True:
        heads = [h for h, _, _ in cols]
        units_row = [f"[{u}]" if u else "" for _, u, _ in cols]
        body = [[f(r) for _, _, f in cols] for r in rows]
        w = [max(len(x) for x in [heads[j], units_row[j], *(b[j] for b in body)]) for j in range(len(cols))]
        if sum(w) + 2 * (len(w) - 1) <= width or len(cols) <= 3:
            break
        cols.pop()

    def line(cells):
        return "  ".join(c.ljust(w[j]) if j < 3 else c.rjust(w[j]) for j, c in enumerate(cells)).rstrip()

    return "\n".join([line(heads), line(units_row), *(line(b) for b in body)]) + (
        "\nresult: pass = held and met the experiment's [metrics] bounds; fail = held, outside them; "
        "diverged = lost")


def cmd_compare(args) -> int:
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    if not controllers:
        raise ConfigError("--controllers", "needs at least one controller name")
    exp = experiment_of(args)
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
    out = output_folder(args, f"{name_of(args.experiment)}-compare", "compare", source_of(args.experiment))
    rows, results = compare(exp, controllers, scenarios)
    files = write_table(rows, out)
    if not args.no_figures:
        from ..reports import compare_figures

        files += compare_figures(results, out)
    print(terminal_table(rows, exp))
    print(f"wrote {len(files)} files to {out}/ (every metric of every run: {out / 'metrics.md'})")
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
    add_set(c)
    add_out(c, "runs/NAME-compare")
    c.add_argument("--no-figures", action="store_true", help="write metrics.csv and metrics.md only, no overlay figures")
    c.set_defaults(func=cmd_compare)
