"""Every figure the project draws, read as a reader would: each axis with numeric tick labels
(colour bars too) has a unit (``[rad]``, ``[N]``, ``[count]``), says it is dimensionless, or says
that no unit is known (a plant that states none, a fuzzy system or data read from a file: "(unit
not given)") or that the value is in the experiment file's SI units; and no legend sits on the
data (its box, in display coordinates, holds no plotted point). An axis of categories (set names,
configurations) has no unit.

The figures are made by the commands and functions a user calls, on small runs, and caught where
they are saved; the test fails when a figure function of adaptfuzz.plotting made no figure here,
so that a new one is read too."""

from __future__ import annotations

import ast
import inspect
import re
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

import adaptfuzz
from adaptfuzz import plotting
from adaptfuzz.cli import main

UNIT = re.compile(r"\[[^\]]+\]|\(dimensionless\)|\(unit not given\)|SI unit")
NUMBER = re.compile(r"^[\s\u2212+-]*[0-9.]")
PLOTTING = Path(plotting.__file__).parent
TIPPER = Path(__file__).resolve().parents[1] / "data" / "matlab" / "tipper.fis"

# slow: makes every figure of the project once (runs, studies, a tuning, fuzzy systems), about a minute
pytestmark = pytest.mark.slow


def figure_functions() -> set[str]:
    """module.function of every function of adaptfuzz.plotting that saves a figure."""
    names = set()
    for path in PLOTTING.glob("*.py"):
        if path.name.startswith("_") or path.name == "parallel.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                calls = {getattr(c.func, "id", getattr(c.func, "attr", None)) for c in ast.walk(node) if isinstance(c, ast.Call)}
                if {"save", "savefig"} & calls:
                    names.add(f"{path.stem}.{node.name}")
    return names


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """(module.function, figure) of every figure saved while the project's figures are made."""
    kept: list[tuple[str, Figure]] = []
    real = Figure.savefig

    def catch(fig, *args, **kwargs):
        for frame in inspect.stack()[1:]:
            mod = frame.frame.f_globals.get("__name__", "")
            if mod.startswith("adaptfuzz.plotting.") and not mod.endswith("._figure"):
                kept.append((f"{mod.rsplit('.', 1)[1]}.{frame.function}", fig))
                break
        return real(fig, *args, **kwargs)

    mp = pytest.MonkeyPatch()
    mp.setattr(Figure, "savefig", catch)
    tmp = tmp_path_factory.mktemp("figures")
    mp.chdir(tmp)
    try:
        _make_every_figure(tmp)
    finally:
        mp.undo()
    return kept


def _make_every_figure(tmp: Path) -> None:
    from adaptfuzz.plotting.experiment import write_run
    from adaptfuzz.reports import theta_norms
    from adaptfuzz.studies.variants import write_variants

    for name, sets in (("paper", {}), ("theorem1", {"simulation.t_end": 20.0, "metrics.steady_from": 10.0}), ("swingup", {})):
        exp = adaptfuzz.Experiment.load(name).with_overrides(sets) if sets else name
        (tmp / name).mkdir()
        write_run(adaptfuzz.simulate(exp), tmp / name)
    drift = adaptfuzz.Experiment.load("drift").with_overrides({"simulation.t_end": 20.0, "metrics.steady_from": 10.0})
    (tmp / "drift").mkdir()
    write_variants(drift, tmp / "drift", figure=theta_norms)
    from adaptfuzz.plotting.benchmark import write_figures as benchmark_figures

    # a benchmark table's rows as `adaptfuzz.studies.benchmark.run` gives them (its columns the figures read)
    rows = [{"controller": c, "plant": p, "scenario": sc, "pass_rate": rate, "rms_e1_steady": err, "u2_integral": effort}
            for c, rate, err, effort in (("adaptive-fuzzy", 1.0, 8e-4, 120.0), ("mrac", 0.5, 3e-2, 40.0))
            for p in ("pendulum", "van-der-pol") for sc in ("nominal", "sensor noise")]
    (tmp / "benchmark").mkdir()
    benchmark_figures(rows, tmp / "benchmark")
    fast = ["--set", "simulation.t_end=8"]
    assert main(["compare", "paper", "--controllers", "adaptive-fuzzy,pid,lqr", "--scenarios", "nominal,saturation", *fast]) == 0
    assert main(["study", "gamma", "--points", "5", "--min", "100", "--max", "10000", "--quiet", *fast]) == 0
    assert main(["montecarlo", "paper-montecarlo", "--runs", "24", "--quiet", *fast]) == 0
    cfg = tomllib.loads(resources.files("adaptfuzz").joinpath("experiments", "studies", "paper-literal-tune.toml").read_text())
    cfg["tune"]["scenarios"].update(training=3, held_out=4)
    cfg["tune"].update(population=4)
    cfg["name"] = "small-tune"
    from adaptfuzz.studies.tune import dumps_toml

    (tmp / "small-tune.toml").write_text(dumps_toml(cfg))
    assert main(["tune", str(tmp / "small-tune.toml"), "--budget", "40", "--quiet"]) == 0
    assert main(["fis", "plot", str(TIPPER), "--points", "11"]) == 0
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (120, 2))
    data = np.column_stack([x, np.sin(2 * x[:, 0]) + x[:, 1] ** 2])
    np.savetxt(tmp / "data.csv", data, delimiter=",", header="a,b,y", comments="")
    assert main(["fis", "fit", str(tmp / "data.csv"), "--init", "grid:3", "--budget", "0"]) == 0


def test_every_figure_function_is_read(drawn):
    made = {name for name, _ in drawn}
    assert figure_functions() <= made, f"not drawn here: {sorted(figure_functions() - made)}"


def _draw(fig):
    """Draw ``fig`` on an Agg canvas (a figure made without one gets one) and return the renderer."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _labelled_axes(fig):
    """(axes, 'x' or 'y', label) of every axis of ``fig`` that shows tick labels."""
    _draw(fig)
    for ax in fig.axes:
        if not ax.get_visible() or not ax.axison:
            continue
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            shown = [t for t in axis.get_ticklabels() if t.get_visible() and t.get_text().strip()]
            numeric = any(NUMBER.match(t.get_text()) for t in shown)
            if shown and numeric and axis.get_visible():
                yield ax, which, axis.get_label_text()


def test_every_axis_has_a_unit_or_says_it_is_dimensionless(drawn):
    missing = []
    for name, fig in drawn:
        for ax, which, label in _labelled_axes(fig):
            if not UNIT.search(label):
                missing.append(f"{name}: {ax.get_title() or fig.get_suptitle() or '(axes)'}: {which} axis {label!r}")
    assert not missing, "axes without a unit:\n" + "\n".join(sorted(set(missing)))


def _points(ax) -> np.ndarray:
    """The data points of the axes' lines and scatters in display coordinates."""
    pts = []
    for line in ax.get_lines():
        if not isinstance(line, Line2D) or line.get_transform() != ax.transData or not line.get_visible():
            continue
        xy = np.column_stack([np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float)])
        pts.append(xy[np.isfinite(xy).all(axis=1)])
    for c in ax.collections:
        if isinstance(c, PathCollection) and c.get_offset_transform() == ax.transData and len(c.get_offsets()):
            xy = np.asarray(c.get_offsets(), dtype=float)
            pts.append(xy[np.isfinite(xy).all(axis=1)])
    return ax.transData.transform(np.vstack(pts)) if pts else np.empty((0, 2))


def test_no_legend_covers_data(drawn):
    covered = []
    for name, fig in drawn:
        renderer = _draw(fig)
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None or not legend.get_visible():
                continue
            box = legend.get_window_extent(renderer)
            pts = _points(ax)
            inside = (pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)
            if inside.any():
                covered.append(f"{name}: {ax.get_title() or '(axes)'}: {int(inside.sum())} of {len(pts)} points under the legend")
    assert not covered, "legends on the data:\n" + "\n".join(covered)
