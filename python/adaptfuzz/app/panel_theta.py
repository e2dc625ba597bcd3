"""The Theta-hat panel of the app's page: the consequents over the rule grid (two inputs) or per
rule, at the time of its slider (which the rule viewer and the surface share)."""

from __future__ import annotations

import math

import numpy as np
from bokeh.models import BasicTicker, ColorBar, ColumnDataSource, FixedTicker, LinearColorMapper, Slider
from bokeh.palettes import RdBu11
from bokeh.plotting import figure

from .session import Run
from .widgets import CURRENT, HEIGHT, SET_LABELS_5, WIDTH, label

__all__ = ["ThetaPanel"]


class ThetaPanel:
    """Theta-hat over the rule grid or per rule, and the time slider.

    Parameters
    ----------
    base : Experiment
        The experiment the page edits (built): its t_end.
    input_unit : str
        The plant's input unit (that of Theta-hat).
    """

    def __init__(self, base, input_unit: str):
        self.theta_mapper = LinearColorMapper(palette=list(reversed(RdBu11)), low=-1, high=1)
        self.theta_src = ColumnDataSource({"img": [], "x": [], "y": [], "dw": [], "dh": []}, name="theta-grid")
        self.theta_labels = ColumnDataSource({"x": [], "y": [], "text": [], "color": []})
        self.fig_theta = figure(width=WIDTH, height=HEIGHT + 70, title=f"Theta-hat over the rule grid [{input_unit}]", tools="save,reset",
                                x_axis_label="e1 set", y_axis_label="e2 set", toolbar_location=None)
        self.fig_theta.image(image="img", x="x", y="y", dw="dw", dh="dh", color_mapper=self.theta_mapper,
                             source=self.theta_src)
        self.fig_theta.text("x", "y", text="text", source=self.theta_labels, text_align="center", text_baseline="middle",
                            text_font_size="8pt", color="color")
        # below the grid, horizontal: new tick labels of a new run's scale keep the bar's height, so a
        # redraw does not lay out the page again (as a vertical bar's changing width would)
        self.fig_theta.add_layout(ColorBar(color_mapper=self.theta_mapper, height=8, orientation="horizontal",
                                           ticker=BasicTicker(desired_num_ticks=7), padding=2,
                                           title=f"Theta-hat [{input_unit}]", title_standoff=2), "below")
        self.fig_theta.grid.visible = False
        self.theta_label = label(x=-0.45, x_units="data", y_units="data", background_fill_alpha=0.0, text_font_style="bold")
        self.fig_theta.add_layout(self.theta_label)
        self.theta_xticks, self.theta_yticks = FixedTicker(ticks=[]), FixedTicker(ticks=[])
        self.fig_theta.xaxis.ticker = self.theta_xticks
        self.fig_theta.yaxis.ticker = self.theta_yticks
        self.theta_bars = ColumnDataSource({"rule": [], "theta": []}, name="theta-bars")
        self.fig_theta_bars = figure(width=WIDTH, height=HEIGHT + 40, title="Theta-hat per rule", tools="save,reset",
                                     x_axis_label="rule", y_axis_label=f"Theta-hat [{input_unit}]", visible=False)
        self.theta_bars_label = label()
        self.fig_theta_bars.add_layout(self.theta_bars_label)
        self.fig_theta_bars.vbar(x="rule", top="theta", width=0.8, source=self.theta_bars, color=CURRENT)
        self.time = Slider(start=0.0, end=float(base.built.settings.t_end), value=float(base.built.settings.t_end), step=0.01,
                           width=WIDTH - 20, title="time t for Theta-hat, rules and surface [s]", name="time")

    def scale(self, theta) -> None:
        """Set the colour scale to the largest |Theta-hat| of a run.

        Parameters
        ----------
        theta : numpy.ndarray
            The run's Theta-hat history (rows of logged times).
        """
        th = theta
        # the largest |Theta-hat| over the run (fmin and fmax pass over NaNs without copying the history)
        lim = max(-float(np.fmin.reduce(th, axis=None)), float(np.fmax.reduce(th, axis=None))) if th.size else 1.0
        if not math.isfinite(lim):
            lim = float(np.nanmax(np.abs(th))) if np.isfinite(th).any() else 1.0
        self.theta_mapper.low, self.theta_mapper.high = -max(lim, 1e-12), max(lim, 1e-12)

    def draw_grid(self, run: Run, fls) -> None:
        """Lay out the grid of Theta-hat for a grid fuzzy system of two inputs, else the bars.

        Parameters
        ----------
        run : Run
            The run.
        fls : GridFls or None
            Its grid fuzzy system (None for a fuzzy-system file).
        """
        grid = fls is not None and fls.n_inputs == 2
        self.fig_theta.visible = grid
        self.fig_theta_bars.visible = not grid and run.result.theta.shape[1] > 0
        if grid:
            n1, n2 = (len(p) for p in fls.partitions)
            ax = self.fig_theta
            ax.x_range.start, ax.x_range.end = -0.5, n1 - 0.5
            ax.y_range.start, ax.y_range.end = -0.5, n2 - 0.5 + 0.6  # a strip above the grid for the time
            self.theta_label.y = n2 - 0.5 + 0.1
            self.theta_xticks.ticks = list(range(n1))
            self.theta_yticks.ticks = list(range(n2))
            ax.xaxis.major_label_overrides = {j: (SET_LABELS_5[j] if n1 == 5 else f"A{j + 1}") for j in range(n1)}
            ax.yaxis.major_label_overrides = {j: (SET_LABELS_5[j] if n2 == 5 else f"A{j + 1}") for j in range(n2)}

    def draw_at(self, run: Run):
        """Draw Theta-hat at the slider's time.

        Parameters
        ----------
        run : Run
            The run.

        Returns
        -------
        tuple or None
            Theta-hat at that time and the time it was logged, or None when the run logged none.
        """
        r = run.result
        if r.theta.shape[0] == 0:
            return None
        k = int(np.clip(np.searchsorted(r.theta_t, self.time.value, side="right") - 1, 0, len(r.theta_t) - 1))
        theta = np.asarray(r.theta[k])
        t_k = float(r.theta_t[k])
        fls = r.meta.get("fls")
        if fls is not None and fls.n_inputs == 2:
            n1, n2 = (len(p) for p in fls.partitions)
            img = theta.reshape(n1, n2).T
            self.theta_src.data = {"img": [img], "x": [-0.5], "y": [-0.5], "dw": [n1], "dh": [n2]}
            jj, ii = np.meshgrid(range(n1), range(n2))
            self.theta_labels.data = {"x": jj.ravel().astype(float), "y": ii.ravel().astype(float),
                                      "text": [f"{v:.2g}" for v in img.ravel()],
                                      "color": ["white" if abs(v) > 0.6 * self.theta_mapper.high else "black" for v in img.ravel()]}
            self.theta_label.text = f"t = {t_k:.3f} s"
        else:
            self.theta_bars.data = {"rule": np.arange(1, theta.size + 1), "theta": theta}
            self.theta_bars_label.text = f"t = {t_k:.3f} s"
        return theta, t_k
