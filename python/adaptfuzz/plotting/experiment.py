"""Figures of one run: Fig. 6 (response), Fig. 5 (input sets), Fig. 3 (friction), Theta-hat."""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np

from ._figure import DIMENSIONLESS, HAT, figure, label, log_axis, margins, plot, save, sub, subplots, tight_layout

SET_LABELS_5 = ("NL", "NS", "Z", "PS", "PL")


def fig6(result, path):
    """Fig. 6 of the paper: (a) the first tracked state and its reference, (b) the second, (c) the tracking errors, (d) the control input.

    Panel (c) draws |e1| and |e2| on their own log axes, the steady window shaded and the
    experiment's bounds drawn. A tracked angle whose error is wrapped is drawn as reference +
    wrapped error, so that an upright pole after a turn sits on its reference.

    Parameters
    ----------
    result : Result
        The run; state names and units come from its experiment's plant.
    path : str or Path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    exp = result.experiment
    b = exp.built.plant if exp is not None else None
    tr = b.tracked if b else list(range(result.e.shape[1]))
    names = [b.state_names[i] for i in tr] if b else [f"x{j + 1}" for j in range(len(tr))]
    units = [b.state_units[i] for i in tr] if b else [""] * len(tr)
    wrap = set(b.wrap) if b else set()
    t = result.t
    fig = figure((11, 8))
    outer = fig.add_gridspec(2, 2, height_ratios=[1.0, 1.15])
    top = [fig.add_subplot(outer[0, 0]), fig.add_subplot(outer[0, 1])]
    errs = outer[1, 0].subgridspec(2, 1, hspace=0.08)
    ax_e = [fig.add_subplot(errs[0])]
    ax_e.append(fig.add_subplot(errs[1], sharex=ax_e[0]))
    ax_u = fig.add_subplot(outer[1, 1], sharex=top[1])
    for j, a in enumerate(top[: len(tr)]):
        y = result.x_ref[:, j] + result.e[:, j] if j in wrap else result.x[:, tr[j]]
        if j in wrap and y.size > 1:   # no vertical line where the wrapped angle jumps by 2 pi
            y = y.copy()
            y[1:][np.abs(np.diff(y)) > np.pi] = np.nan
        note = " (wrapped to the reference ± π)" if j in wrap else ""
        plot(a, t, y, label=f"{names[j]} x{sub(j + 1)}{note}", lw=1.4)
        plot(a, t, result.x_ref[:, j], "--", label=f"reference x{sub(j + 1)}*", lw=1.2)
        a.set_ylabel(label(names[j], units[j]))
        a.set_title(f"({'ab'[j]}) {names[j]}", pad=22)
        a.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), fontsize=8, ncol=2, frameon=False)
        a.grid(alpha=0.3)
        a.set_xlabel("time [s]")
    steady = exp.built.steady_from if exp is not None else None
    bounds = exp.built.criteria if exp is not None else {}
    for j, a in enumerate(ax_e):
        if j >= result.e.shape[1]:
            a.axis("off")
            continue
        ae = np.abs(result.e[:, j])
        pos = ae > 0
        log_axis(a)
        plot(a, t[pos], ae[pos], lw=1.0, color=f"C{j}")
        a.set_ylabel(label(f"|e{sub(j + 1)}|", units[j]))
        if steady is not None and len(t) and steady < t[-1]:
            a.axvspan(steady, t[-1], color="0.9", zorder=0, label="steady window" if j == 0 else None)
        if j == 0 and "max_abs_e1_steady" in bounds:
            a.axhline(bounds["max_abs_e1_steady"], color="C3", lw=0.9, ls=":", label="bound max_abs_e1_steady")
        a.grid(alpha=0.3)
        if j == 0:   # the title names the window and the bound: a legend would sit on the error curve
            marks = [m for m, drawn in (("shaded: steady window", steady is not None and len(t) and steady < t[-1]),
                                        ("dotted: bound max_abs_e1_steady", "max_abs_e1_steady" in bounds)) if drawn]
            a.set_title("(c) tracking errors (log scale)" + (f"\n{'; '.join(marks)}" if marks else ""),
                        fontsize=10 if not marks else 9)
            a.tick_params(labelbottom=False)
    ax_e[-1].set_xlabel("time [s]")
    plot(ax_u, t, result.u, lw=1.0, color="C3")
    unit = b.input_unit if b else ""
    ax_u.set_title("(d) control input u")
    ax_u.set_ylabel(label("u", unit))
    ax_u.set_xlabel("time [s]")
    ax_u.grid(alpha=0.3)
    status = "" if result.ok else f"  (diverged at t = {result.diverged_at:.3f} s)"
    m = result.metrics
    fig.suptitle(f"{exp.name if exp else ''}: steady RMS |e1| = {m['rms_e1_steady']:.2e}{' ' + units[0] if units[0] else ''}, "
                 f"max |u| = {m['max_abs_u']:.1f}{' ' + unit if unit else ''}, verdict {result.verdict}{status}", fontsize=11)
    tight_layout(fig)
    return save(fig, path)


def membership(fls, path, names=("e1", "e2"), units=("rad", "rad/s")):
    """Fig. 5 of the paper: the input sets of a grid fuzzy system.

    Parameters
    ----------
    fls : GridFls
        The grid system.
    path : str or Path
        The PNG file to write.
    names : sequence of str, default ("e1", "e2")
        The inputs' names.
    units : sequence of str, default ("rad", "rad/s")
        The inputs' units.

    Returns
    -------
    Path
        ``path``.
    """
    parts = fls.partitions
    fig, ax = subplots(1, len(parts), figsize=(5 * len(parts), 3.2), squeeze=False)
    for i, p in enumerate(parts):
        bp = p.breakpoints
        lo, hi = bp[0], bp[-1]
        pad = 0.25 * (hi - lo)
        x = np.linspace(lo - pad, hi + pad, 801)
        labels = SET_LABELS_5 if len(p) == 5 else [f"A{j + 1}" for j in range(len(p))]
        for j in range(len(p)):
            ax[0, i].plot(x, p.membership(j, x), label=labels[j])
        name = names[i] if i < len(names) else f"e{i + 1}"
        unit = units[i] if i < len(units) else ""
        ax[0, i].set_xlabel(label(name, unit))
        ax[0, i].set_ylabel(f"membership {DIMENSIONLESS}")
        # the legend in a band above the sets' plateau (membership <= 1), so that no shoulder is hidden
        ax[0, i].set_ylim(-0.05, 1.42)
        ax[0, i].set_yticks([0.0, 0.25, 0.5, 0.75, 1.0])
        ax[0, i].set_title(f"input sets of {name}")
        ax[0, i].legend(fontsize=8, ncol=len(p), loc="upper center", borderaxespad=0.3, columnspacing=1.2)
        ax[0, i].grid(alpha=0.3)
    # the y axis is membership (0 to 1) whatever the sets: the margins tight_layout finds, fixed
    margins(fig, left=0.67, right=0.15, bottom=0.58, top=0.36, wgap=0.67)
    return save(fig, path)


def friction(model, path, vmax: float = 1.0, v_unit: str = "rad/s", f_unit: str = "N m", title: str = "hinge friction (eq. 25)"):
    """Fig. 3 of the paper: friction force against velocity.

    Parameters
    ----------
    model : StribeckFriction, TanhFriction or LuGreFriction
        The friction model; its ``force(v)`` is drawn.
    path : str or Path
        The PNG file to write.
    vmax : float, default 1.0
        Velocity range drawn, [-vmax, vmax].
    v_unit, f_unit : str
        Units of the axes (default "rad/s" and "N m").
    title : str
        The figure's title.

    Returns
    -------
    Path
        ``path``.
    """
    v = np.linspace(-vmax, vmax, 2001)
    v = v[v != 0.0]
    f = model.force(v)
    fig, ax = subplots(figsize=(6, 3.8))
    ax.plot(v[v < 0], f[v < 0], color="C0")
    ax.plot(v[v > 0], f[v > 0], color="C0")
    ax.plot([0], [0], "o", color="C0", mfc="white", label="F(0) = 0 (sign(0) = 0)")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel(label("velocity", v_unit))
    ax.set_ylabel(label("friction", f_unit))
    per_v = f"{f_unit} s/{v_unit[:-2]}" if v_unit.endswith("/s") else f"{f_unit}/({v_unit})"
    ax.set_title(f"{title}\nFc = {model.fc:g} {f_unit}, Fv = {model.fv:g} {per_v}, Fs = {model.fs:g} {f_unit}, "
                 f"vs = {model.vs:g} {v_unit}", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    tight_layout(fig)
    return save(fig, path)


def theta(result, path):
    """Theta-hat over time (one line per rule) and its final values on the rule grid.

    Parameters
    ----------
    result : Result
        A run of an adaptive controller.
    path : str or Path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    th = result.theta
    exp = result.experiment
    unit = exp.built.plant.input_unit if exp is not None else ""   # a consequent is a command, in u's unit
    fig, ax = subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [2, 1]})
    plot(ax[0], result.theta_t, th, lw=0.8)
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel(label(f"θ{HAT}ₗ", unit))
    ax[0].set_title(f"consequents θ{HAT}ₗ ({th.shape[1]} rules)")
    ax[0].grid(alpha=0.3)
    fls = result.meta.get("fls")
    if fls is not None and fls.n_inputs == 2:
        n1, n2 = (len(p) for p in fls.partitions)
        grid = result.theta_final.reshape(n1, n2).T
        im = ax[1].imshow(grid, origin="lower", cmap="coolwarm", aspect="auto",
                          vmin=-np.abs(grid).max(), vmax=np.abs(grid).max())
        ax[1].set_xlabel("e1 set")
        ax[1].set_ylabel("e2 set")
        if n1 == 5:
            ax[1].set_xticks(range(5), SET_LABELS_5)
        if n2 == 5:
            ax[1].set_yticks(range(5), SET_LABELS_5)
        ax[1].set_title(f"final θ{HAT} per rule")
        fig.colorbar(im, ax=ax[1], label=label(f"final θ{HAT}ₗ", unit))
    else:
        ax[1].plot(result.theta_final, "o")
        ax[1].set_xlabel(f"rule l {DIMENSIONLESS}")
        ax[1].set_ylabel(label(f"final θ{HAT}ₗ", unit))
        ax[1].set_title(f"final θ{HAT}")
    tight_layout(fig)
    return save(fig, path)


def run_figures(result, out: Path) -> list[tuple[Path, Callable[[], Path]]]:
    """Every figure a run supports, each with the call that draws it, in the order `write_run` draws them.

    Parameters
    ----------
    result : Result
        The run.
    out : Path
        The folder the figures go to.

    Returns
    -------
    list of (Path, callable)
        The file of each figure and a function of no arguments that draws it there and returns the file.
    """
    from .stability import figures as stability_figures
    from .swingup import swingup_strip

    out = Path(out)
    jobs = [(out / "fig6.png", partial(fig6, result, out / "fig6.png"))]
    fls = result.meta.get("fls")
    b = result.experiment.built.plant if result.experiment is not None else None
    if fls is not None:
        units = b.state_units if b is not None else []
        jobs.append((out / "membership.png", partial(
            membership, fls, out / "membership.png", names=[f"e{i + 1}" for i in range(fls.n_inputs)],
            units=[units[i] if i < len(units) else "" for i in range(fls.n_inputs)])))
    if b is not None and b.friction is not None:
        jobs.append((out / "friction.png", partial(friction, b.friction, out / "friction.png")))
    if result.theta.shape[1] > 0:
        jobs.append((out / "theta.png", partial(theta, result, out / "theta.png")))
    if b is not None and b.has_cart:
        jobs.append((out / "frames.png", partial(swingup_strip, result, out / "frames.png")))
    return jobs + stability_figures(result, out)


def write_run(result, out: Path) -> list[Path]:
    """Every figure a run supports, into a folder.

    fig6.png; membership.png (grid fuzzy systems); friction.png (plants with friction); theta.png
    (adaptive controllers); frames.png (a cart-pole); and the stability monitors' figures
    (`adaptfuzz.plotting.stability.write`). `adaptfuzz.plotting.parallel.FigureProcesses` draws
    the same figures side by side.

    Parameters
    ----------
    result : Result
        The run.
    out : Path
        The folder (it must exist).

    Returns
    -------
    list of Path
        The files written.

    Examples
    --------
    >>> import adaptfuzz, tempfile
    >>> from pathlib import Path
    >>> from adaptfuzz.plotting.experiment import write_run
    >>> files = write_run(adaptfuzz.simulate("paper"), Path(tempfile.mkdtemp()))
    >>> sorted(p.name for p in files)[:3]
    ['fig6.png', 'friction.png', 'lyapunov.png']
    """
    return [draw() for _, draw in run_figures(result, out)]
