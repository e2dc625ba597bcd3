"""The figures say what they show: panels labelled by the tracked state, the wrapped angle on its
reference, the errors on their own log axes, the saturation and units on the overlays, the
Theta-hat norm labelled, a log axis labelled along its length."""

from __future__ import annotations

import math

import pytest

from adaptfuzz import simulate
from adaptfuzz.plotting import _figure


@pytest.fixture
def figures(monkeypatch):
    """The figures drawn, kept open instead of saved."""
    kept = []
    monkeypatch.setattr(_figure, "save", lambda fig, path, dpi=110: kept.append(fig) or path)
    for mod in ("experiment", "compare", "stability"):
        monkeypatch.setattr(f"adaptfuzz.plotting.{mod}.save", lambda fig, path, dpi=110: kept.append(fig) or path)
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
    assert [a.get_ylabel() for a in ax[2:4]] == ["$|e_1|$ [rad]", "$|e_2|$ [rad/s]"]
    assert ax[4].get_ylabel() == "u [N]"


def test_overlays_show_the_saturation_and_units(figures, tmp_path):
    from adaptfuzz.studies.compare import compare, write_figures

    _, results = compare("paper", ["adaptive-fuzzy", "pid"], ["saturation"])
    write_figures(results, tmp_path)
    ax = figures[0].axes
    assert ax[0].get_ylabel() == "tracking error $e_1$ [rad]" and ax[1].get_ylabel() == "applied input $u$ [N]"
    texts = [t.get_text() for t in ax[1].texts]
    assert "actuator saturation ±10 N" in texts
    assert any("clipped at the limit" in t.get_text() for t in ax[1].get_legend().get_texts())
    assert ax[1].get_ylim()[1] > 10


def test_theta_norm_panel_is_labelled(figures, tmp_path):
    from adaptfuzz.plotting.stability import lyapunov

    lyapunov(simulate("paper"), tmp_path / "l.png")
    assert figures[0].axes[1].get_ylabel() == "||Θ̂|| [N]"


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
