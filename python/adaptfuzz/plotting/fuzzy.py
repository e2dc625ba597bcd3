"""Figures of general fuzzy systems: the sets of a variable, the control surface of two inputs, the rule
viewer of one input row and the output over the inputs with the places no rule covers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..config.budgets import check_grid
from ..errors import ConfigError, ParameterError
from ._figure import DIMENSIONLESS, NO_UNIT, label

__all__ = ["variable_sets", "surface", "rule_viewer", "coverage", "plot_system"]


def _variable(system, name):
    for v in list(system.inputs) + list(system.outputs):
        if v.name == name:
            return v
    raise ParameterError(f"variable: no variable {name!r}; the system has "
                     f"{', '.join(v.name for v in list(system.inputs) + list(system.outputs))}")


def variable_sets(system, name: str, path: str | Path | None = None, points: int = 501):
    """Plot every term of a variable of a fuzzy system over the variable's range.

    Crisp consequent terms (Constant, Linear, Function) have no set: Constants are drawn as spikes at
    their value, the others are listed in the title.

    Parameters
    ----------
    system : FuzzySystem
        The system.
    name : str
        The input or output variable's name.
    path : str or Path, optional
        A PNG file to write the figure to.
    points : int, default 501
        Samples over the range.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        When the system has no variable ``name``.
    """
    v = _variable(system, name)
    lo, hi = v.range
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
        raise ParameterError(f"variable {name!r}: range [{lo}, {hi}] cannot be plotted")
    x = np.linspace(lo, hi, points)
    spec = system.spec()
    terms = {t["name"]: t for var in spec["inputs"] + spec["outputs"] if var["name"] == name for t in var["terms"]}
    fig = Figure(figsize=(6.4, 3.2), constrained_layout=True)
    ax = fig.add_subplot()
    crisp = []
    for tname in v.terms:
        t = terms[tname]
        if t["kind"] == "Constant":
            ax.vlines(t["params"][0], 0, 1, linestyles="--", label=f"{tname} = {t['params'][0]:g}")
        elif t["kind"] in ("Linear", "Function"):
            crisp.append(f"{tname} ({t['kind']})")
        else:
            ax.plot(x, system.membership(name, tname, x), label=tname)
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.02, 1.05)
    ax.set_xlabel(label(name, ""))
    ax.set_ylabel(f"membership {DIMENSIONLESS}")
    ax.set_title(f"{system.name}: {name}" + (f"  [crisp: {', '.join(crisp)}]" if crisp else ""))
    drawn = len(ax.get_legend_handles_labels()[0])
    if drawn:
        ax.legend(fontsize="small", ncol=min(drawn, 5), loc="upper center", bbox_to_anchor=(0.5, -0.25))
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def _check_points(points) -> None:
    """A surface's grid: at least 2 points per axis, and points^2 within the grid budget."""
    if not isinstance(points, (int, np.integer)) or isinstance(points, bool) or points < 2:
        raise ConfigError("--points", f"must be an integer >= 2 (grid points per axis), got {points!r}")
    check_grid(int(points) ** 2, "--points", per_axis=True)


def surface(system, path: str | Path | None = None, inputs=(0, 1), output: int = 0, points: int = 41, fixed=None):
    """The control surface of one output over two inputs, the other inputs held fixed.

    Parameters
    ----------
    system : FuzzySystem
        A system with at least two inputs.
    path : str or Path, optional
        A PNG file to write the figure to.
    inputs : tuple of (int, int), default (0, 1)
        The indices of the two inputs spanning the surface.
    output : int, default 0
        The output's index.
    points : int, default 41
        Samples per input.
    fixed : array_like, optional
        Values of every input (those of ``inputs`` are replaced); default the middle of each range.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        When the system has fewer than two inputs or an index is out of range.
    """
    ins = list(system.inputs)
    if len(ins) < 2:
        raise ParameterError("surface: needs a system with at least 2 inputs")
    i, j = inputs
    if not (0 <= i < len(ins) and 0 <= j < len(ins)) or i == j:
        raise ParameterError(f"inputs: two different input indices below {len(ins)}, got {inputs}")
    if not 0 <= output < len(system.outputs):
        raise ParameterError(f"output: index below {len(system.outputs)}, got {output}")
    _check_points(points)
    base = np.array([0.5 * (v.range[0] + v.range[1]) for v in ins] if fixed is None else fixed, dtype=float)
    a = np.linspace(*ins[i].range, points)
    b = np.linspace(*ins[j].range, points)
    A, B = np.meshgrid(a, b)
    X = np.tile(base, (A.size, 1))
    X[:, i] = A.ravel()
    X[:, j] = B.ravel()
    Z = system.evaluate(X)[:, output].reshape(A.shape)
    fig = Figure(figsize=(6.0, 4.8), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(A, B, np.ma.masked_invalid(Z), cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel(label(ins[i].name, ""))
    ax.set_ylabel(label(ins[j].name, ""))
    ax.set_zlabel(label(system.outputs[output].name, ""))
    ax.set_title(f"{system.name}: {system.outputs[output].name}")
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def _term_curve(system, var, term, x):
    """Membership of a term over x, or None for a crisp consequent (Constant, Linear, Function)."""
    spec = system.spec()
    kind = next(t["kind"] for v in spec["inputs"] + spec["outputs"] if v["name"] == var for t in v["terms"] if t["name"] == term)
    if kind in ("Constant", "Linear", "Function"):
        return None
    return system.membership(var, term, x)


def rule_viewer(system, x, path: str | Path | None = None, points: int = 201, max_rules: int = 40):
    """MATLAB's rule viewer (plotrule) for one input row: a row per rule, a column per variable.

    An input cell shows the term the rule reads on that input, filled up to the input's degree, with
    the input marked; an output cell the term the rule writes, implied by the rule's firing strength
    (clipped, or scaled under product implication; a crisp consequent as a bar of that height at its
    value). The last row shows each output's aggregated set (or its activated terms) and its value.

    Parameters
    ----------
    system : FuzzySystem
        The system.
    x : array_like
        One input row.
    path : str or Path, optional
        A PNG file to write the figure to.
    points : int, default 201
        Samples per variable range.
    max_rules : int, default 40
        Rules drawn at most (the first ones); the title says when some were left out.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        When x does not have one value per input.
    """
    x = np.asarray(x, dtype=float).ravel()
    ins, outs = list(system.inputs), list(system.outputs)
    if len(x) != len(ins):
        raise ParameterError(f"x: {len(x)} values, the system has {len(ins)} inputs")
    d = system.evaluate(x, detail=True)
    terms = system.rule_terms()
    shown = min(len(terms), max_rules)
    implication = {}
    spec = system.spec()
    k = 0
    for b in spec["rule_blocks"]:
        for _ in b["rules"]:
            implication[k] = b["implication"]
            k += 1
    variables = ins + outs
    fig = Figure(figsize=(1.9 * len(variables) + 1.2, 0.55 * (shown + 1) + 1.4), constrained_layout=True)
    axes = fig.subplots(shown + 1, len(variables), squeeze=False, sharex="col")
    grids = {v.name: np.linspace(*v.range, points) for v in variables if np.all(np.isfinite(v.range))}
    for r in range(shown):
        props, cons = terms[r]
        fire = d["firing"][0, r]
        for c, v in enumerate(variables):
            ax = axes[r, c]
            ax.set_yticks([])
            ax.set_ylim(0, 1.05)
            g = grids.get(v.name)
            used = [t for n, t in props if n == v.name and t is not None] if c < len(ins) else [t for n, t in cons if n == v.name]
            if g is None or not used:
                continue
            for t in used:
                curve = _term_curve(system, v.name, t, g)
                if c < len(ins):
                    ax.plot(g, curve, color="0.35", lw=0.8)
                    ax.fill_between(g, 0, np.minimum(curve, d["membership"][v.name][0, v.terms.index(t)]), color="gold", alpha=0.8)
                elif curve is None:
                    z = d["term_value"][v.name][0, v.terms.index(t)]
                    if np.isfinite(z):
                        ax.vlines(z, 0, fire, color="tab:blue", lw=3)
                else:
                    ax.plot(g, curve, color="0.35", lw=0.8)
                    implied = curve * fire if implication.get(r) == "AlgebraicProduct" else np.minimum(curve, fire)
                    ax.fill_between(g, 0, implied, color="tab:blue", alpha=0.7)
            if c < len(ins):
                ax.axvline(x[c], color="tab:red", lw=1)
        axes[r, 0].set_ylabel(f"{r + 1}", rotation=0, ha="right", va="center", fontsize="small")
    last = axes[shown]
    for c, v in enumerate(variables):
        ax = last[c]
        ax.set_yticks([])
        if c < len(ins):
            ax.axis("off")
            ax.set_title(f"{v.name} = {x[c]:.4g}", fontsize="small", y=0.2)
            continue
        o = c - len(ins)
        y = d["y"][0, o]
        if v.name in d["aggregated"]:
            ax.fill_between(d["grid"][v.name], 0, d["aggregated"][v.name][0], color="tab:blue", alpha=0.7)
            ax.set_ylim(0, 1.05)
        else:
            z, w = d["term_value"][v.name][0], d["term_degree"][v.name][0]
            ax.vlines(z[np.isfinite(z)], 0, w[np.isfinite(z)], color="tab:blue", lw=3)
            ax.set_ylim(0, 1.05)
        if np.isfinite(y):
            ax.axvline(y, color="tab:red", lw=1.5)
        ax.set_xlabel(f"{v.name} = {y:.4g} {NO_UNIT}" + (" (no rule fired)" if d["fell_back"][0, o] else ""), fontsize="small")
    for c, v in enumerate(variables):
        axes[0, c].set_title(v.name, fontsize="small")
        lo, hi = v.range
        if c >= len(ins) and v.name not in d["aggregated"]:
            # crisp consequents may lie outside the output's range: show them and the output
            z = np.append(d["term_value"][v.name][0], d["y"][0, c - len(ins)])
            z = z[np.isfinite(z)]
            if len(z):
                lo, hi = min(lo, z.min()), max(hi, z.max())
                pad = 0.05 * (hi - lo) if hi > lo else 1.0
                lo, hi = lo - pad, hi + pad
        if np.isfinite(lo) and np.isfinite(hi) and lo < hi:
            axes[0, c].set_xlim(lo, hi)
    fig.suptitle(f"{system.name or 'system'}: rules at " + ", ".join(f"{v.name} = {xi:.4g}" for v, xi in zip(ins, x))
                 + (f" (first {shown} of {len(terms)} rules)" if shown < len(terms) else ""), fontsize="medium")
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def coverage(system, path: str | Path | None = None, inputs=(0, 1), output: int = 0, points: int = 81, fixed=None):
    """An output over one or two inputs, with the places where no rule fired marked.

    With two or more inputs, a map of the output over two of them (the others held at ``fixed``) with
    the uncovered samples hatched in red; with one input, the output curve with the uncovered spans
    shaded. There the output took its no-rule-fired value.

    Parameters
    ----------
    system : FuzzySystem
        The system.
    path : str or Path, optional
        A PNG file to write the figure to.
    inputs : tuple of (int, int), default (0, 1)
        The two inputs of the map (ignored with one input).
    output : int, default 0
        The output's index.
    points : int, default 81
        Samples per input.
    fixed : array_like, optional
        Values of every input (those plotted are replaced); default the middle of each range.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        When an index is out of range.
    """
    ins = list(system.inputs)
    if not 0 <= output < len(system.outputs):
        raise ParameterError(f"output: index below {len(system.outputs)}, got {output}")
    name = system.outputs[output].name
    base = np.array([0.5 * (v.range[0] + v.range[1]) for v in ins] if fixed is None else fixed, dtype=float)
    fig = Figure(figsize=(6.4, 4.6) if len(ins) >= 2 else (6.4, 3.4), constrained_layout=True)
    ax = fig.add_subplot()
    if len(ins) == 1:
        a = np.linspace(*ins[0].range, points)
        d = system.evaluate(a[:, None], detail=True)
        y, gap = d["y"][:, output], d["fell_back"][:, output]
        ax.plot(a, np.where(gap, np.nan, y), color="tab:blue", label=name)
        step = a[1] - a[0]
        for k in np.flatnonzero(gap):
            ax.axvspan(a[k] - step / 2, a[k] + step / 2, color="tab:red", alpha=0.25, lw=0)
        if gap.any():
            ax.plot(a[gap], np.zeros(gap.sum()), "|", color="tab:red", ms=12, mew=2, transform=ax.get_xaxis_transform(),
                    clip_on=False, label="no rule fired")
            ax.legend(fontsize="small", loc="best")
        ax.set_xlabel(label(ins[0].name, ""))
        ax.set_ylabel(label(name, ""))
        ax.set_xlim(*ins[0].range)
        share = gap.mean()
    else:
        i, j = inputs
        if not (0 <= i < len(ins) and 0 <= j < len(ins)) or i == j:
            raise ParameterError(f"inputs: two different input indices below {len(ins)}, got {inputs}")
        a, b = np.linspace(*ins[i].range, points), np.linspace(*ins[j].range, points)
        A, B = np.meshgrid(a, b)
        X = np.tile(base, (A.size, 1))
        X[:, i], X[:, j] = A.ravel(), B.ravel()
        d = system.evaluate(X, detail=True)
        Z = d["y"][:, output].reshape(A.shape)
        gap = d["fell_back"][:, output].reshape(A.shape)
        mesh = ax.pcolormesh(A, B, np.ma.masked_where(gap | ~np.isfinite(Z), Z), cmap="viridis", shading="nearest")
        fig.colorbar(mesh, ax=ax, label=label(name, ""))
        if gap.any():
            ax.contourf(A, B, gap.astype(float), levels=[0.5, 1.5], colors="none", hatches=["xxx"])
            ax.contour(A, B, gap.astype(float), levels=[0.5], colors="tab:red", linewidths=1.2)
        ax.set_xlabel(label(ins[i].name, ""))
        ax.set_ylabel(label(ins[j].name, ""))
        share = gap.mean()
    ax.set_title(f"{system.name or 'system'}: {name}; no rule fired on {100 * share:.1f} % of the samples (hatched)")
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def plot_system(system, out: str | Path, points: int = 41, x=None) -> list[Path]:
    """Every variable's sets, each output's surface (two or more inputs), the rule viewer and the coverage maps, as PNG files.

    Parameters
    ----------
    system : FuzzySystem
        The system.
    out : str or Path
        The folder (created if absent): sets_<variable>.png and surface_<output>.png.
    points : int, default 41
        Samples per input of the surfaces.
    x : array_like, optional
        The input row of the rule viewer (rules.png); default the middle of each input's range.

    Returns
    -------
    list of Path
        The files written: sets_<variable>.png, surface_<output>.png (two or more inputs),
        rules.png and coverage_<output>.png.
    """
    if len(system.inputs) >= 2:
        _check_points(points)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for v in list(system.inputs) + list(system.outputs):
        p = out / f"sets_{v.name}.png"
        variable_sets(system, v.name, p)
        written.append(p)
    if len(system.inputs) >= 2:
        for k, o in enumerate(system.outputs):
            p = out / f"surface_{o.name}.png"
            surface(system, p, output=k, points=points)
            written.append(p)
    if x is None:
        x = [0.5 * (v.range[0] + v.range[1]) for v in system.inputs]
    p = out / "rules.png"
    rule_viewer(system, x, p)
    written.append(p)
    for k, o in enumerate(system.outputs):
        p = out / f"coverage_{o.name}.png"
        coverage(system, p, output=k, points=2 * points - 1)
        written.append(p)
    return written
