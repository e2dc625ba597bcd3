"""The figures say what they show: panels labelled by the tracked state, the wrapped angle on its
reference, the errors on their own log axes, the saturation and units on the overlays, the
Theta-hat norm labelled, a log axis labelled along its length."""

from __future__ import annotations

import math

import pytest

from adaptfuzz import simulate
from adaptfuzz.config.experiment import packaged_experiments
from adaptfuzz.plotting import _figure


@pytest.fixture
def figures(monkeypatch):
    """The figures drawn, kept open instead of saved."""
    kept = []
    # the modules first: one imported while _figure.save is replaced would keep the replacement
    for mod in ("experiment", "compare", "stability", "swingup"):
        monkeypatch.setattr(f"adaptfuzz.plotting.{mod}.save", lambda fig, path, dpi=110: kept.append(fig) or path)
    monkeypatch.setattr(_figure, "save", lambda fig, path, dpi=110: kept.append(fig) or path)
    return kept


def test_swing_up_fig6_labels_the_pole_and_wraps_its_angle(figures, tmp_path):
    from adaptfuzz.plotting.experiment import fig6

    r = simulate("swingup")
    fig6(r, tmp_path / "f.png")
    ax = figures[0].axes
    assert [a.get_ylabel() for a in ax[:2]] == ["angle [rad]", "angular velocity [rad/s]"]
    angle = ax[0].lines[0].get_ydata()
    assert "wrapped" in ax[0].lines[0].get_label()
    assert max(abs(v) for v in angle[-100:] if not math.isnan(v)) < 0.01   # upright on its reference 0, not near 2 pi
    assert [a.get_yscale() for a in ax[2:4]] == ["log", "log"]
    assert [a.get_ylabel() for a in ax[2:4]] == ["|e₁| [rad]", "|e₂| [rad/s]"]
    assert ax[4].get_ylabel() == "u [N]"


def test_overlays_show_the_saturation_and_units(figures, tmp_path):
    from adaptfuzz.reports import compare_figures
    from adaptfuzz.studies.compare import compare

    _, results = compare("paper", ["adaptive-fuzzy", "pid"], ["saturation"])
    compare_figures(results, tmp_path)
    ax = figures[0].axes
    assert ax[0].get_ylabel() == "tracking error |e₁| (log scale) [rad]" and ax[1].get_ylabel() == "applied input u [N]"
    assert ax[0].get_yscale() == "log"   # steady errors 4x apart stay apart under the transient
    texts = [t.get_text() for t in ax[1].texts]
    assert "actuator saturation ±10 N" in texts
    assert any("clipped at the limit" in t.get_text() for t in ax[1].get_legend().get_texts())
    assert ax[1].get_ylim()[1] > 10


def test_theta_norm_panel_is_labelled(figures, tmp_path):
    from adaptfuzz.plotting.stability import lyapunov

    lyapunov(simulate("paper"), tmp_path / "l.png")
    assert figures[0].axes[1].get_ylabel() == "||θ\u0302|| [N]"


def test_a_log_axis_within_a_decade_is_labelled_along_its_length():
    from adaptfuzz.plotting.montecarlo import _label_log

    fig, ax = _figure.subplots()
    ax.set_yscale("log")
    ax.plot([0, 1], [9.2e-4, 1.6e-3])
    _label_log(ax.yaxis, [9.2e-4, 1.6e-3])
    fig.canvas.draw()
    labels = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
    inside = [v for v in ax.yaxis.get_majorticklocs() if 9.2e-4 <= v <= 1.6e-3]
    assert len(inside) >= 3 and max(inside) > 1.3e-3 and len(labels) >= 3


@pytest.mark.parametrize("lo, hi, at_least", [(1e-8, 1.0, 4), (2e-3, 6e-3, 2), (9.2e-4, 1.6e-3, 2)])
def test_a_log_axis_is_labelled_in_plain_text_without_minor_ticks(lo, hi, at_least):
    fig, ax = _figure.subplots()
    _figure.log_axis(ax)
    ax.plot([0, 1], [lo, hi])
    fig.canvas.draw()
    inside = [v for v in ax.yaxis.get_majorticklocs() if lo <= v <= hi]
    labels = [t.get_text() for t in ax.get_yticklabels() if lo <= t.get_position()[1] <= hi]
    assert len(inside) >= at_least and all(labels) and not any("$" in t for t in labels)
    assert len(ax.yaxis.get_minorticklocs()) == 0


def test_log_tick_labels_read_as_powers_of_ten():
    assert [_figure._power(v) for v in (1e-3, 1.0, 10.0, 2e-3, 5e4, 0.0)] == ["10⁻³", "10⁰", "10¹", "2×10⁻³", "5×10⁴", ""]
    assert _figure.sub(12) == "₁₂" and _figure.sup(-4) == "⁻⁴"


def test_a_runs_figures_need_no_mathtext(monkeypatch, tmp_path):
    import matplotlib.mathtext
    from adaptfuzz.plotting.experiment import write_run

    def refuse(self, s, *args, **kwargs):
        raise AssertionError(f"mathtext parsed {s!r}")

    monkeypatch.setattr(matplotlib.mathtext.MathTextParser, "parse", refuse)
    names = sorted(p.name for p in write_run(simulate("paper"), tmp_path))
    assert names == ["fig6.png", "friction.png", "lyapunov.png", "membership.png", "theta.png"]


@pytest.mark.parametrize("name", ["paper", "swingup"])
def test_membership_with_fixed_margins_keeps_every_label_inside(figures, tmp_path, name):
    from adaptfuzz.plotting.experiment import membership

    r = simulate(name)
    membership(r.meta["fls"], tmp_path / "m.png", units=r.experiment.built.plant.state_units)
    fig = figures[0]
    box = fig.get_tightbbox(fig.canvas.get_renderer())
    w, h = fig.get_size_inches()
    assert box.x0 >= 0 and box.y0 >= 0 and box.x1 <= w and box.y1 <= h
    left, right = (a.get_window_extent() for a in fig.axes)
    assert right.x0 - left.x1 > 40   # the second axis's labels fit between the two (pixels)


def test_a_runs_figures_are_each_drawn_once(monkeypatch, tmp_path):
    """tight_layout leaves a placeholder layout engine behind, for which savefig would draw the
    whole figure once without output before drawing the file: save drops it."""
    from matplotlib.figure import Figure

    from adaptfuzz.plotting.experiment import write_run

    draws = []
    draw = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, renderer: draws.append(self) or draw(self, renderer))
    files = write_run(simulate("paper"), tmp_path)
    assert len(files) == 5 and len(draws) == 5 and len(set(map(id, draws))) == 5


@pytest.mark.slow
@pytest.mark.parametrize("name", packaged_experiments())
def test_the_layout_with_ticks_placed_once_is_tight_layouts(monkeypatch, tmp_path, name):
    """Every packaged experiment's run figures, byte for byte those laid out by matplotlib's own tight_layout."""
    from adaptfuzz.plotting import experiment, stability, swingup

    r = simulate(name)
    (tmp_path / "ours").mkdir()
    ours = experiment.write_run(r, tmp_path / "ours")
    for mod in (experiment, stability, swingup):
        monkeypatch.setattr(mod, "tight_layout", lambda fig: fig.tight_layout())
    (tmp_path / "theirs").mkdir()
    theirs = experiment.write_run(r, tmp_path / "theirs")
    assert [p.name for p in ours] == [p.name for p in theirs] and len(ours) >= 3
    for a, b in zip(ours, theirs):
        assert a.read_bytes() == b.read_bytes(), a.name
