"""``adaptfuzz fis``: show, evaluate, convert, plot and fit MATLAB .fis / fuzzylite .fll / FCL systems.

"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from .. import io
from ..errors import AdaptfuzzError, ConfigError, ParameterError
from .common import add_out, output_folder

__all__ = ["add_parser", "explain"]

FILE_HELP = "a fuzzy system file: MATLAB .fis, fuzzylite .fll or FCL .fcl (by extension)"


def _load(args):
    return io.read_system(args.file, resolution=args.resolution, semantics=args.semantics)


def _guard(func):
    """The command, with the plain ValueErrors of numpy's and the readers' parsing of its
    arguments turned into ParameterErrors, which `adaptfuzz.cli.main` reports like every other
    bad input (as it does a file that cannot be read)."""
    def run(args):
        try:
            return func(args)
        except AdaptfuzzError:
            raise
        except ValueError as exc:
            raise ParameterError(str(exc)) from None
    return run


def _fmt_params(t):
    return t["text"] if t["kind"] == "Function" else " ".join(f"{p:g}" for p in t["params"])


@_guard
def cmd_show(args) -> int:
    s = _load(args)
    spec = s.spec()
    print(f"{spec['name'] or Path(args.file).stem}: {s.kind}, {len(spec['inputs'])} inputs, "
          f"{len(spec['outputs'])} outputs, {s.n_rules} rules")
    for v in spec["inputs"]:
        extra = "" if v["fuzzifier"] == "singleton" else f", fuzzifier {v['fuzzifier']}"
        print(f"input {v['name']} [{v['range'][0]:g}, {v['range'][1]:g}]{extra}")
        for t in v["terms"]:
            print(f"  {t['name']}: {t['kind']} {_fmt_params(t)}")
    for v in spec["outputs"]:
        print(f"output {v['name']} [{v['range'][0]:g}, {v['range'][1]:g}], defuzzifier {v['defuzzifier']}, "
              f"aggregation {v['aggregation'] or 'none'}, default {v['default']:g}")
        for t in v["terms"]:
            print(f"  {t['name']}: {t['kind']} {_fmt_params(t)}")
    for k, b in enumerate(spec["rule_blocks"]):
        print(f"rule block {b['name'] or k + 1}: conjunction {b['conjunction'] or 'none'}, disjunction "
              f"{b['disjunction'] or 'none'}, implication {b['implication'] or 'none'}, activation {b['activation']}")
        for r in b["rules"]:
            print(f"  {r}")
    return 0


def _rows_from_csv(path: str, n: int) -> np.ndarray:
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    rows = []
    for k, ln in enumerate(lines, start=1):
        cells = [c.strip() for c in ln.split(",")]
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if k == 1:
                continue  # a header
            raise ValueError(f"{path}:{k}: not a row of numbers: {ln!r}") from None
        if len(vals) != n:
            raise ValueError(f"{path}:{k}: {len(vals)} values, the system has {n} inputs")
        rows.append(vals)
    return np.array(rows, dtype=float).reshape(-1, n)


@_guard
def cmd_eval(args) -> int:
    s = _load(args)
    n = len(s.inputs)
    rows = []
    for text in args.input or []:
        try:
            vals = [float(c) for c in text.split(",")]
        except ValueError:
            raise ValueError(f"--input {text!r}: expected {n} comma-separated numbers") from None
        if len(vals) != n:
            raise ValueError(f"--input {text!r}: {len(vals)} values, the system has {n} inputs")
        rows.append(vals)
    X = np.array(rows, dtype=float).reshape(-1, n)
    if args.csv:
        X = np.vstack([X, _rows_from_csv(args.csv, n)])
    if len(X) == 0:
        raise ValueError("give --input V1,V2,... or --csv FILE")
    if args.explain:
        if len(X) != 1:
            raise ValueError(f"--explain: give one input row, got {len(X)}")
        sys.stdout.write(explain(s, X[0]))
        return 0
    Y = s.evaluate(X)
    header = [v.name for v in s.inputs] + [v.name for v in s.outputs]
    text = ",".join(header) + "\n" + "\n".join(",".join(f"{v:.10g}" for v in row) for row in np.hstack([X, Y])) + "\n"
    if args.out:
        Path(args.out).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def _nearest_firing(system, x, rule: int, points: int = 401):
    """The smallest move of one input that makes ``rule`` fire at ``x``: (input, value, move), or None.

    Each input in turn is swept over its range at ``points`` values, the others held at ``x``.
    """
    best = None
    for i, v in enumerate(system.inputs):
        lo, hi = v.range
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
            continue
        grid = np.linspace(lo, hi, points)
        X = np.tile(np.asarray(x, dtype=float), (points, 1))
        X[:, i] = grid
        fired = system.evaluate(X, detail=True)["firing"][:, rule] > 0
        if not fired.any():
            continue
        k = np.flatnonzero(fired)[np.argmin(np.abs(grid[fired] - x[i]))]
        move = abs(grid[k] - x[i])
        if best is None or move / (hi - lo) < best[3]:
            best = (v.name, float(grid[k]), float(move), move / (hi - lo))
    return best


def explain(system, x) -> str:
    """The rule table of one input row: each term's degree, the rules by firing strength, the outputs.

    When no rule fired for an output, the rules writing it are ranked by how little one input would
    have to move for them to fire (each input swept over its range, the others held).

    Parameters
    ----------
    system : FuzzySystem
        The system.
    x : array_like
        One input row.

    Returns
    -------
    str
        The table, as lines of text.
    """
    d = system.evaluate(np.asarray(x, dtype=float), detail=True)
    out = []
    for v, xi in zip(system.inputs, x):
        degrees = ", ".join(f"{t} {m:.4g}" for t, m in zip(v.terms, d["membership"][v.name][0]))
        out.append(f"input {v.name} = {xi:g}: {degrees}")
    act, fir = d["activation"][0], d["firing"][0]
    order = sorted(range(len(d["rules"])), key=lambda r: (-fir[r], -np.nan_to_num(act[r], nan=-1.0), r))
    out.append("")
    out.append(f"{'rule':>4}  {'firing':>8}  {'activation':>10}  text")
    for r in order:
        out.append(f"{r + 1:>4}  {fir[r]:>8.4g}  {act[r]:>10.4g}  {d['rules'][r]}")
    out.append("")
    writes = system.rule_terms()
    for k, v in enumerate(system.outputs):
        y = d["y"][0, k]
        if not d["fell_back"][0, k]:
            active = ", ".join(f"{t} {w:.4g}" for t, w in zip(v.terms, d["term_degree"][v.name][0]) if w > 0)
            out.append(f"output {v.name} = {y:.6g} (activated terms: {active})")
            continue
        out.append(f"output {v.name} = {y:.6g}: no rule fired, its no-rule-fired value "
                   f"({system.no_rule_fired[k]}); the rules that came closest:")
        close = []
        for r, (_, cons) in enumerate(writes):
            if any(o == v.name for o, _ in cons):
                near = _nearest_firing(system, x, r)
                close.append((np.inf if near is None else near[3], r, near))
        for _, r, near in sorted(close, key=lambda c: (c[0], c[1]))[:5]:
            how = ("no single input moves it to fire" if near is None
                   else f"fires with {near[0]} = {near[1]:.4g} (a move of {near[2]:.4g})")
            out.append(f"  rule {r + 1}: {how}: {d['rules'][r]}")
    return "\n".join(out) + "\n"


@_guard
def cmd_convert(args) -> int:
    s = io.read_system(args.source, resolution=args.resolution, semantics=args.semantics)
    io.write_system(s, args.target)
    print(f"{args.source} -> {args.target}")
    return 0


@_guard
def cmd_plot(args) -> int:
    from ..plotting.fuzzy import plot_system
    s = _load(args)
    x = None
    if args.input is not None:
        try:
            x = [float(c) for c in args.input.split(",")] if args.input.strip() else []
        except ValueError:
            raise ConfigError("--input", f"expected numbers separated by commas, got {args.input!r}") from None
        if len(x) != len(s.inputs):
            raise ConfigError("--input", f"{args.input!r}: {len(x)} values, the system has {len(s.inputs)} inputs")
    out = output_folder(args, f"{Path(args.file).stem}-fis", "fis plot", str(Path(args.file).resolve()))
    for p in plot_system(s, out, points=args.points, x=x):
        print(p)
    return 0


def _initial(text: str, X, y, order: int, seed: int, resolution, names=None):
    """--init: a .fis / .fll file, grid[:SETS[,SETS...]] or fcm[:CLUSTERS]; ``names``: the CSV
    header's column names (inputs, then the output) for a new system."""
    from .. import fit

    kind, _, arg = text.partition(":")
    named = {"names": names[:-1], "output": names[-1]} if names else {}
    try:
        if kind == "grid":
            sets = [int(v) for v in arg.split(",")] if arg else 3
            return fit.grid_system(X, y, sets=sets[0] if isinstance(sets, list) and len(sets) == 1 else sets, order=order, **named)
        if kind == "fcm":
            return fit.cluster_system(X, y, clusters=int(arg) if arg else 3, order=order, seed=seed, **named)
    except ValueError as exc:
        raise ValueError(f"--init {text}: {exc}") from None
    system = io.read_system(text, resolution=resolution)
    if len(system.inputs) != X.shape[1]:
        raise ValueError(f"--init {text}: {len(system.inputs)} inputs, the data has {X.shape[1]} input columns")
    return fit.least_squares(system, X, y, order=order)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


@_guard
def cmd_fit(args) -> int:
    from .. import fit

    first = next((ln for ln in Path(args.data).read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    n = len(first.split(","))
    if n < 2:
        raise ValueError(f"{args.data}: needs at least two columns (inputs, then the output)")
    rows = _rows_from_csv(args.data, n)
    cells = [c.strip() for c in first.split(",")]
    header = None
    if not all(_is_number(c) for c in cells):
        header = cells if all(c.isidentifier() for c in cells) and len(set(cells)) == n else None
    if not 0 <= args.held_out < 1:
        raise ValueError(f"--held-out: a fraction in [0, 1), got {args.held_out}")
    order = np.random.default_rng(args.seed).permutation(len(rows))
    k = int(round(args.held_out * len(rows)))
    train, held = rows[order[k:]], rows[order[:k]]
    X, y = train[:, :-1], train[:, -1]
    start = _initial(args.init, X, y, args.order, args.seed, args.resolution, header)
    fitted = start if args.budget == 0 else fit.fit_memberships(start, X, y, order=args.order, budget=args.budget, seed=args.seed)
    out = Path(args.out) if args.out else Path(args.data).with_suffix(".fll")
    io.write_system(fitted, out)
    span = float(np.ptp(rows[:, -1])) or 1.0

    def report(name, s):
        parts = [f"training RMS {fit.rms(s, X, y):.4g} ({100 * fit.rms(s, X, y) / span:.2f} % of the output range)"]
        if len(held):
            e = fit.rms(s, held[:, :-1], held[:, -1])
            parts.append(f"held-out RMS {e:.4g} ({100 * e / span:.2f} %)")
        print(f"{name}: " + ", ".join(parts))

    report("start (least squares)", start)
    report("fitted", fitted)
    from ..plotting.fit import fit_report
    figure = fit_report(start, fitted, X, y, out.with_name(out.stem + "-fit.png"),
                        held=(held[:, :-1], held[:, -1]) if len(held) else None, title=f"{Path(args.data).name}: {args.init} -> {out.name}")
    print(out)
    print(figure)
    return 0


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``fis`` command (show / eval / convert / plot) to ``sub``, the subparsers of the
    main parser."""
    f = sub.add_parser("fis", help="fuzzy systems from MATLAB .fis / fuzzylite .fll / FCL files",
                       description="Read, evaluate, convert and plot MATLAB .fis, fuzzylite .fll and FCL systems.")
    fsub = f.add_subparsers(dest="fis_command", required=True, metavar="ACTION", help="what to do with the system")
    res = dict(type=int, default=None, help="samples of integral defuzzifiers (a .fis: default 101 with matlab "
                                            "semantics, 100 with fuzzylite's; a .fcl: its own or 100)")
    sem = dict(choices=["matlab", "fuzzylite"], default=None,
               help="how a .fis is meant: MATLAB's evalfis (the default) or fuzzylite's reading")

    s = fsub.add_parser("show", help="print a system's variables, terms and rules", description="Print a system.")
    s.add_argument("file", help=FILE_HELP)
    s.add_argument("--resolution", **res)
    s.add_argument("--semantics", **sem)
    s.set_defaults(func=cmd_show)

    e = fsub.add_parser("eval", help="evaluate at given inputs (CSV to stdout)", description="Evaluate a system.")
    e.add_argument("file", help=FILE_HELP)
    e.add_argument("--input", action="append", metavar="V1,V2,...", help="one row of inputs (repeatable)")
    e.add_argument("--csv", help="a CSV file of input rows (an optional header line)")
    e.add_argument("--out", help="write the CSV here instead of stdout")
    e.add_argument("--explain", action="store_true",
                   help="print the rule table of one --input row (term degrees, rules by firing strength, outputs)")
    e.add_argument("--resolution", **res)
    e.add_argument("--semantics", **sem)
    e.set_defaults(func=cmd_eval)

    c = fsub.add_parser("convert", help="convert among .fis, .fll and .fcl (by extension)", description="Convert a system.")
    c.add_argument("source", help="the system to read: " + FILE_HELP)
    c.add_argument("target", help="the file to write, its format by its extension (.fis, .fll or .fcl)")
    c.add_argument("--resolution", **res)
    c.add_argument("--semantics", **sem)
    c.set_defaults(func=cmd_convert)

    p = fsub.add_parser("plot", help="plot every variable's sets, the control surface, the rule viewer and the rule coverage", description="Plot a system.")
    p.add_argument("file", help=FILE_HELP)
    add_out(p, "runs/NAME-fis", "folder for the PNG files")
    p.add_argument("--points", type=int, default=41, help="grid points per axis of the surface (default 41)")
    p.add_argument("--input", metavar="V1,V2,...", help="the input row of the rule viewer (default: the middle of each range)")
    p.add_argument("--resolution", **res)
    p.add_argument("--semantics", **sem)
    p.set_defaults(func=cmd_plot)

    t = fsub.add_parser("fit", help="fit a Takagi-Sugeno system to data (least squares and CMA-ES)",
                        description="Fit a Takagi-Sugeno system to DATA.csv (input columns, then the output; an optional "
                                    "header naming them): consequents by least squares, input sets by CMA-ES; write .fis or .fll and a "
                                    "report figure (fit against data, sets before and after).")
    t.add_argument("data", metavar="DATA.csv", help="the data: one column per input, then the output; an optional header")
    t.add_argument("--init", required=True, metavar="SYSTEM",
                   help="the start: a .fis / .fll file (its inputs and rules), grid[:SETS[,SETS..]] or fcm[:CLUSTERS]")
    t.add_argument("--out", metavar="FILE", help="the fitted system, .fis or .fll by extension (default DATA.fll)")
    t.add_argument("--order", type=int, choices=(0, 1), default=1, help="consequents: 0 constant, 1 linear (default)")
    t.add_argument("--budget", type=int, default=1000, help="CMA-ES candidate evaluations for the sets (0: least squares only)")
    t.add_argument("--held-out", type=float, default=0.2, help="fraction of the rows held out for the report (default 0.2)")
    t.add_argument("--seed", type=int, default=0, help="seed of the split, the clustering and CMA-ES")
    t.add_argument("--resolution", **res)
    t.set_defaults(func=cmd_fit)
    return f
