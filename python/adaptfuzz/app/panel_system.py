"""The fuzzy-system panel of the app's page (a .fis or .fll controller of two inputs): its
surface with Theta-hat(t), and a rule viewer."""

from __future__ import annotations

import numpy as np
from bokeh.layouts import row
from bokeh.models import ColorBar, ColumnDataSource, DataTable, LinearColorMapper, TableColumn
from bokeh.plotting import figure

from .widgets import HEIGHT, WIDTH, input_name, label

__all__ = ["SystemPanel"]


class SystemPanel:
    """The surface of a fuzzy system of two inputs and its rules, hidden for any other controller.

    Parameters
    ----------
    input_unit : str
        The plant's input unit (that of the surface).
    """

    def __init__(self, input_unit: str):
        self.surface_mapper = LinearColorMapper(palette="Viridis256", low=-1, high=1)
        self.surface_src = ColumnDataSource({"img": [], "x": [], "y": [], "dw": [], "dh": []}, name="surface")
        self.fig_surface = figure(width=WIDTH + 60, height=HEIGHT + 60, title="fuzzy part Theta-hat(t)ᵀ psi(e) over (e1, e2)",
                                  tools="save,reset", toolbar_location=None)
        self.fig_surface.image(image="img", x="x", y="y", dw="dw", dh="dh", color_mapper=self.surface_mapper,
                               source=self.surface_src)
        self.surface_dot = ColumnDataSource({"x": [], "y": []})
        self.surface_label = label()
        self.fig_surface.add_layout(self.surface_label)
        self.fig_surface.scatter("x", "y", source=self.surface_dot, size=9, color="red", line_color="white")
        self.fig_surface.add_layout(ColorBar(color_mapper=self.surface_mapper, width=8, title=f"[{input_unit}]"), "right")
        self.rules_src = ColumnDataSource({"rule": [], "firing": [], "theta": []}, name="rules")
        self.rules = DataTable(source=self.rules_src, width=WIDTH + 180, height=HEIGHT + 60, index_position=None,
                               columns=[TableColumn(field="rule", title="rule", width=330),
                                        TableColumn(field="firing", title="firing at e(t)", width=80),
                                        TableColumn(field="theta", title=f"Theta-hat(t) [{input_unit}]", width=100)])
        self.system_row = row(self.fig_surface, self.rules, visible=False)

    def show(self, system) -> None:
        """Show the panel for a fuzzy system of two inputs, else hide it.

        Parameters
        ----------
        system : FuzzySystem or None
            The fuzzy system of the run's controller file.
        """
        self.system_row.visible = system is not None and len(system.inputs) == 2

    def draw(self, system, theta, r, t_k, units) -> None:
        """Draw the surface at Theta-hat, the error at that time, and each rule's firing and consequent.

        Parameters
        ----------
        system : FuzzySystem
            The fuzzy system of the file (two inputs).
        theta : numpy.ndarray
            Theta-hat at time ``t_k``.
        r : Result
            The run's result.
        t_k : float
            The time.
        units : list of str
            The plant's state units.
        """
        ins = list(system.inputs)
        (a0, a1), (b0, b1) = ins[0].range, ins[1].range
        n = 41
        A, B = np.meshgrid(np.linspace(a0, a1, n), np.linspace(b0, b1, n))
        Z = np.empty(A.size)
        for i, (a, b) in enumerate(zip(A.ravel(), B.ravel())):
            w = np.asarray(system.firing([a, b]))
            s = w.sum()
            Z[i] = float(w @ theta / s) if s > 0 else np.nan
        Z = Z.reshape(A.shape)
        self.surface_src.data = {"img": [Z], "x": [a0], "y": [b0], "dw": [a1 - a0], "dh": [b1 - b0]}
        if np.isfinite(Z).any():
            self.surface_mapper.low, self.surface_mapper.high = float(np.nanmin(Z)), float(np.nanmax(Z)) + 1e-12
        fs = self.fig_surface
        fs.x_range.start, fs.x_range.end, fs.y_range.start, fs.y_range.end = a0, a1, b0, b1
        fs.xaxis.axis_label = f"{input_name(ins[0].name, 0)} [{units[0] if units else ''}]"
        fs.yaxis.axis_label = f"{input_name(ins[1].name, 1)} [{units[1] if len(units) > 1 else ''}]"
        k = int(np.clip(np.searchsorted(r.t, t_k), 0, len(r.t) - 1))
        e = [float(r.e[k, 0]), float(r.e[k, 1])]
        self.surface_dot.data = {"x": [e[0]], "y": [e[1]]}
        self.surface_label.text = f"t = {t_k:.3f} s (dot: e(t))"
        w = np.asarray(system.firing(e))
        psi = w / w.sum() if w.sum() > 0 else w
        self.rules_src.data = {"rule": list(system.rules), "firing": [f"{v:.3f}" for v in psi],
                               "theta": [f"{v:.4g}" for v in theta]}
