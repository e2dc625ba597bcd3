"""The input sets panel of the app's page: the membership functions of e1, e2 and e3."""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, Range1d
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

from .widgets import HEIGHT, SET_LABELS_5, WIDTH, input_name, set_data

__all__ = ["SetsPanel"]


class SetsPanel:
    """The input sets of e1, e2 and e3, one plot each (the third hidden for two inputs)."""

    def __init__(self):
        self.mf_src = [ColumnDataSource({"xs": [], "ys": [], "label": [], "color": []}, name=f"sets-{i}") for i in range(3)]
        self.fig_mf = []
        for i, src in enumerate(self.mf_src):
            f = figure(width=WIDTH - 80, height=HEIGHT - 30, title=f"input sets of e{i + 1}", tools="save,reset",
                       x_axis_label=f"e{i + 1}", y_axis_label="membership", y_range=Range1d(-0.05, 1.12), visible=i < 2,
                       toolbar_location=None)
            f.multi_line("xs", "ys", color="color", legend_field="label", source=src, line_width=1.5)
            f.legend.orientation = "horizontal"
            f.legend.location = "top_center"
            f.legend.label_text_font_size = "8pt"
            f.legend.padding = 0
            f.legend.background_fill_alpha = 0.5
            self.fig_mf.append(f)

    def draw(self, fls, system, units) -> None:
        """Draw the sets of the first three inputs of a grid fuzzy system or of a fuzzy-system file.

        Parameters
        ----------
        fls : GridFls or None
            The grid fuzzy system.
        system : FuzzySystem or None
            The fuzzy system of a file (when there is no grid).
        units : list of str
            The plant's state units (those of e1, e2, ...).
        """
        palette = Category10_10
        for f in self.fig_mf:
            f.visible = False
        if fls is not None:
            for i, p in enumerate(list(fls.partitions)[:3]):
                bp = np.asarray(p.breakpoints)
                pad = 0.25 * (bp[-1] - bp[0])
                x = np.linspace(bp[0] - pad, bp[-1] + pad, 401)
                labels = SET_LABELS_5 if len(p) == 5 else [f"A{j + 1}" for j in range(len(p))]
                set_data(self.mf_src[i], {"xs": [x] * len(p), "ys": [np.asarray(p.membership(j, x)) for j in range(len(p))],
                                          "label": list(labels), "color": [palette[j % 10] for j in range(len(p))]})
                unit = units[i] if i < len(units) else ""
                self.fig_mf[i].xaxis.axis_label = f"e{i + 1} [{unit}]"
                self.fig_mf[i].title.text = f"input sets of e{i + 1} ({len(p)} sets, shoulders beyond)"
                self.fig_mf[i].visible = True
        elif system is not None:
            for i, v in enumerate(list(system.inputs)[:3]):
                lo, hi = v.range
                x = np.linspace(lo, hi, 401)
                terms = list(v.terms)
                set_data(self.mf_src[i], {"xs": [x] * len(terms), "ys": [np.asarray(system.membership(v.name, t, x)) for t in terms],
                                          "label": terms, "color": [palette[j % 10] for j in range(len(terms))]})
                unit = units[i] if i < len(units) else ""
                self.fig_mf[i].xaxis.axis_label = f"{input_name(v.name, i)} [{unit}]"
                self.fig_mf[i].title.text = f"sets of {v.name} ({system.name})"
                self.fig_mf[i].visible = True
