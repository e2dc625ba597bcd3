"""The time plots of the app's page: x1 and its reference, e1, e1 over the steady window, u and
V(t), with the previous run and the chosen baselines drawn over this run's curves."""

from __future__ import annotations

import html
import math

import numpy as np
from bokeh.models import (BoxAnnotation, CustomJS, CustomJSTickFormatter, HoverTool, Label, Legend, LegendItem,
                          ColumnDataSource, Range1d, Span)
from bokeh.plotting import figure

from .session import BASELINES, Run
from .widgets import BASELINE_COLORS, CURRENT, HEIGHT, PREVIOUS, WIDTH, fmt, label, set_data

__all__ = ["TimePlots", "CURVES", "columns", "round_range"]

#: The curves of a run drawn in the time plots, one per plot (the reference, "ref", is drawn with "x1").
CURVES = ("x1", "e1", "e1_steady", "u", "V")


#: A y tick label of at most 8 characters, padded to 8: plain numbers for ticks of magnitude
#: 0.01 .. 9999, else a mantissa and a power of ten shared by the axis (``-1.5e-3``).
_TICK_JS = """
const m = Math.max(...ticks.map(Math.abs));
const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : (m || 1);
const p = m > 0 ? Math.floor(Math.log10(m)) : 0;
let text;
if (tick == 0) {
    text = "0";
} else if (p >= -2 && p <= 3) {
    text = tick.toFixed(Math.min(6, Math.max(0, -Math.floor(Math.log10(step) + 1e-9))));
} else {
    const s = Math.pow(10, p);
    text = (tick / s).toFixed(Math.min(3, Math.max(0, -Math.floor(Math.log10(step / s) + 1e-9)))) + "e" + p;
}
return text.padStart(8);
"""
#: A log axis' tick label, ``1e-4``, padded to 6 characters.
_LOG_TICK_JS = """
const p = Math.log10(tick);
return (Math.abs(p - Math.round(p)) < 1e-6 ? "1e" + Math.round(p) : tick.toExponential(0).replace("+", "")).padStart(6);
"""


def columns(curves: dict | None, panels: tuple[str, ...] = CURVES) -> dict:
    """A run's curves as the columns of one source, ``{panel}_t`` and ``{panel}_y``, in float32
    and padded with NaN (which draws nothing) to the longest; None gives empty columns.

    One assignment of a source is one change in the page's message: a run's curves share a
    source. Single precision halves what is sent, and keeps 7 significant digits, more than a
    plot or its hover shows.

    Parameters
    ----------
    curves : dict of str to (array, array), or None
        Panel name to the curve's times and values (`adaptfuzz.app.session.Traces.curves`).
    panels : tuple of str, default CURVES
        The panels to take.

    Returns
    -------
    dict of str to numpy.ndarray
        The columns, name to a float32 array.
    """
    n = max((len(curves[p][0]) for p in panels), default=0) if curves is not None else 0
    out = {}
    for p in panels:
        t, y = curves[p] if curves is not None else ((), ())
        for c, v in (("t", t), ("y", y)):
            col = np.full(n, np.nan, dtype=np.float32)
            col[:len(v)] = v
            out[f"{p}_{c}"] = col
    return out


def round_range(lo: float, hi: float, decades: bool = False) -> tuple[float, float]:
    """Bounds that hold [lo, hi] with a margin, on a multiple of a 1-2-2.5-5 step.

    Parameters
    ----------
    lo, hi : float
        The values to hold.
    decades : bool, default False
        Bounds of whole numbers (the exponents of a log axis).

    Returns
    -------
    tuple of float
        The lower and upper bound.
    """
    span = hi - lo if hi > lo else max(abs(lo) * 0.2, 1e-12)
    lo, hi = lo - 0.04 * span, hi + 0.04 * span
    if decades:
        return float(math.floor(lo)), float(max(math.ceil(hi), math.floor(lo) + 1))
    raw = (hi - lo) / 8
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw * (1 - 1e-9))
    return float(f"{math.floor(lo / step) * step:.12g}"), float(f"{math.ceil(hi / step) * step:.12g}")




class TimePlots:
    """The time plots, their sources and legend.

    A run's curves are in one source; this run and the previous one in two slots that swap roles
    when a new run comes (the previous run's curves are in the page already: only the new run is
    sent); the reference and each baseline in a source of its own.

    Parameters
    ----------
    base : Experiment
        The experiment the page edits (built): its t_end and steady window.
    x1_name : str
        The name of the tracked state x1.
    units : list of str
        The plant's state units.
    input_unit : str
        The plant's input unit.
    """

    def __init__(self, base, x1_name: str, units, input_unit: str):
        u1 = units[0] if units else ""
        # a run's curves in one source; this run and the previous one in two slots that swap roles when
        # a new run comes (the previous run's curves are in the page already: only the new run is sent);
        # the reference and each baseline in a source of its own
        self.slots = [ColumnDataSource(columns(None), name=f"run-{k}") for k in "ab"]
        self.current = 0  # the slot of this run; the other holds the previous run
        self._roles_of = None  # the slot styled as this run's
        self.ref_src = ColumnDataSource(columns(None, ("ref",)), name="reference")
        self.src = {name: ColumnDataSource(columns(None), name=name) for name in BASELINES}
        tools = "xpan,xwheel_zoom,box_zoom,reset,save"
        t_end = float(base.built.settings.t_end)
        self.fig_x = figure(width=WIDTH, height=HEIGHT, title=f"{x1_name} and reference", tools=tools,
                            x_range=Range1d(0.0, t_end, bounds=(0.0, t_end)),
                            x_axis_label="t [s]", y_axis_label=f"{x1_name} x1 [{u1}]")
        shared = self.fig_x.x_range
        self.fig_e = figure(width=WIDTH, height=HEIGHT, title="tracking error e1 = x1 - x1*", tools=tools, x_range=shared,
                            x_axis_label="t [s]", y_axis_label=f"e1 [{u1}]")
        self.fig_es = figure(width=WIDTH, height=HEIGHT, title="e1 over the steady window (its own scale)", tools=tools,
                             x_range=Range1d(base.built.steady_from, t_end),
                             x_axis_label="t [s]", y_axis_label=f"e1 [{u1}]")
        self.fig_u = figure(width=WIDTH, height=HEIGHT, title="control input u (applied)", tools=tools, x_range=shared,
                            x_axis_label="t [s]", y_axis_label=f"u [{input_unit}]")
        self.fig_v = figure(width=WIDTH, height=HEIGHT, title="Lyapunov monitor V(t) = ½ Eᵀ P E", tools=tools,
                            x_range=shared, y_axis_type="log", x_axis_label="t [s]", y_axis_label="V")
        self.steady_box = BoxAnnotation(left=base.built.steady_from, fill_alpha=0.08, fill_color="green")
        self.fig_e.add_layout(self.steady_box)
        self.fig_e.add_layout(Label(x=base.built.steady_from, y=4, y_units="screen", text=" steady window", text_font_size="8pt",
                                    text_color="green"))
        self.steady_label = label()
        self.fig_es.add_layout(self.steady_label)
        self.time_span = Span(location=float(base.built.settings.t_end), dimension="height", line_color="#d62728", line_dash="dotted", line_width=1)
        self.overlays = []
        self.ranged = {}  # panel -> (its figure, the other curves its y range holds)
        figs = {"x1": self.fig_x, "e1": self.fig_e, "e1_steady": self.fig_es, "u": self.fig_u, "V": self.fig_v}
        self.slot_lines = {}
        legend = {}
        for panel, fig in figs.items():
            if panel != "e1_steady":
                fig.add_layout(self.time_span)
            for name in BASELINES:
                r = fig.line(f"{panel}_t", f"{panel}_y", source=self.src[name], color=BASELINE_COLORS[name], line_width=1.2,
                             alpha=0.8)
                self.overlays.append((name, r))
                if panel == "x1":
                    legend[name] = r
            if panel == "x1":
                legend["reference x1*"] = fig.line("ref_t", "ref_y", source=self.ref_src, color="black", line_dash="dashed",
                                                   line_width=1.2)
            # styled and layered by `_roles`: this run's line on top, the previous run's under the baselines
            self.slot_lines[panel] = [fig.line(f"{panel}_t", f"{panel}_y", source=src, color=CURRENT, line_width=1.6)
                                      for src in self.slots]
            fig.y_range = Range1d(-1.0, 1.0)  # set from this run's data: cheaper to draw than an automatic range
            # tick labels of a fixed number of characters in a monospace font: a new y range keeps the
            # axis' width, which would otherwise lay out the whole page again
            fig.yaxis.formatter = CustomJSTickFormatter(code=_LOG_TICK_JS if panel == "V" else _TICK_JS)
            fig.yaxis.major_label_text_font = "monospace"
            fig.yaxis.major_label_text_font_size = "8pt"
            fig.min_border_left = 60
            self.ranged[panel] = (fig, ["ref"] if panel == "x1" else [])
            # the line's name is its role (a new list of renderers would cost a walk of the document)
            fig.add_tools(HoverTool(renderers=self.slot_lines[panel], tooltips=[
                ("run", "$name"), ("t", f"@{panel}_t{{0.000}} s"), ("value", f"@{panel}_y{{0.0000e}}")]))
        # the legend is that of the first plot only: BokehJS rebuilds a legend's elements on every change
        # of its renderers' data, so the other plots have none (rather than a hidden one), and the entries
        # of the two runs show lines that draw nothing (their data never change); hiding one by a click
        # hides the line of that role in the first plot
        x1 = self.slot_lines["x1"]
        # (one point, which a line does not draw: BokehJS draws no legend entry for a glyph without data)
        self.role_lines = {"this run": self.fig_x.line([np.nan], [np.nan], color=CURRENT, line_width=1.6),
                           "previous run": self.fig_x.line([np.nan], [np.nan], color=PREVIOUS, line_width=1.3)}
        # (the lines are found by tag and role when clicked: a callback that referred to them would make
        # the legend depend on their data)
        for r in x1:
            r.tags = ["x1-run"]
        for role, r in self.role_lines.items():
            r.js_on_change("visible", CustomJS(args={"role": role}, code=(
                "for (const m of cb_obj.document.all_models) {"
                " if (m.tags.includes('x1-run') && m.name == role) m.visible = cb_obj.visible; }")))
        legend |= self.role_lines
        order = [*BASELINES, "previous run", "reference x1*", "this run"]
        self.legend_items = {label: LegendItem(label=label, renderers=[legend[label]]) for label in order}
        self.fig_x.add_layout(Legend(items=list(self.legend_items.values()), location="top_right", click_policy="hide",
                                     label_text_font_size="8pt", background_fill_alpha=0.6, spacing=0, padding=2))
        self.roles()

    def swap(self) -> None:
        """Make this run's slot the previous run's (its curves are in the page already)."""
        self.current = 1 - self.current
        for panel, lines in self.slot_lines.items():  # in the first plot, as its legend says
            lines[self.current].visible = self.role_lines["this run"].visible if panel == "x1" else True

    def draw(self, run: Run) -> list[str]:
        """Draw a run's curves, its reference and its baselines.

        Parameters
        ----------
        run : Run
            The run.

        Returns
        -------
        list of str
            A note (HTML) for each baseline that failed to build or did not end "ok".
        """
        cur = run.traces.curves
        set_data(self.slots[self.current], columns(cur))
        set_data(self.ref_src, columns(cur, ("ref",)))
        self.roles()
        notes = []
        for name in BASELINES:
            tr = run.baselines.get(name)
            set_data(self.src[name], columns(tr.curves if hasattr(tr, "curves") else None))
            if isinstance(tr, str):
                notes.append(f"{name}: {html.escape(tr)}")
            elif tr is not None and tr.status != "ok":
                notes.append(f"{name}: {tr.status}")
        return notes

    def draw_windows(self, run: Run, u1: str) -> float:
        """Set the time ranges and the steady window of a run, and its steady-state label.

        Parameters
        ----------
        run : Run
            The run.
        u1 : str
            The unit of x1.

        Returns
        -------
        float
            The run's last time (its t_end, or where it stopped).
        """
        b = run.experiment.built
        m = run.result.metrics
        self.steady_box.left = b.steady_from
        t_end = float(run.result.t[-1]) if len(run.result.t) else b.settings.t_end
        self.fig_es.x_range.start, self.fig_es.x_range.end = b.steady_from, t_end
        xr = self.fig_x.x_range
        if xr.bounds != (0.0, t_end):
            xr.bounds, xr.start, xr.end = (0.0, t_end), 0.0, t_end
        self.steady_label.text = f"t ≥ {b.steady_from:g} s: RMS {fmt(m['rms_e1_steady'])}, max |e1| {fmt(m['max_abs_e1_steady'])} {u1}"
        return t_end

    def show_overlays(self, chosen: set, previous: bool) -> None:
        """Show the chosen baselines and, when asked, the previous run, with their legend entries.

        Parameters
        ----------
        chosen : set of str
            The baselines to show.
        previous : bool
            Whether the previous run's lines are shown (the legend names it when there is one).
        """
        for name, r in self.overlays:
            r.visible = name in chosen
        for panel, lines in self.slot_lines.items():
            lines[1 - self.current].visible = previous and (panel != "x1" or self.role_lines["previous run"].visible)

    def show_legend(self, shown: set) -> None:
        """Keep the legend entries named in ``shown``, in their order.

        Parameters
        ----------
        shown : set of str
            The labels of the entries to keep.
        """
        items = [item for name, item in self.legend_items.items() if name in shown]
        if items != list(self.fig_x.legend[0].items):  # a new list of models costs a walk of the document
            self.fig_x.legend[0].items = items

    def autoscale(self, curves) -> None:
        """Each plot's y range holds this run (and the reference) on round bounds.

        A range is kept while the run fits in it and spans at least a third of it, so that a small
        change of a control redraws the curves on the same axes (the previous run is compared on
        them, and the plot's axes need no new layout in the page).

        Parameters
        ----------
        curves : dict of str to (array, array)
            This run's curves (`adaptfuzz.app.session.Traces.curves`).
        """
        for panel, (fig, extra) in self.ranged.items():
            ys = [curves[p][1] for p in [panel, *extra]]
            y = np.concatenate(ys) if ys else np.zeros(0)
            y = y[np.isfinite(y)]
            log = panel == "V"
            if log:
                y = np.log10(y[y > 0])
            if y.size == 0:
                continue
            lo, hi = float(y.min()), float(y.max())
            r = fig.y_range
            now = (math.log10(r.start), math.log10(r.end)) if log and r.start > 0 and r.end > 0 else (r.start, r.end)
            if now[0] <= lo and hi <= now[1] and (hi - lo) * 3 >= now[1] - now[0] and now[1] > now[0]:
                continue
            lo, hi = round_range(lo, hi, decades=log)
            if log:
                lo, hi = 10.0 ** lo, 10.0 ** hi
            r.start, r.end, r.reset_start, r.reset_end = lo, hi, lo, hi

    def roles(self) -> None:
        """Style the slots' lines by their roles: this run's in blue on top of the other lines, the
        previous run's in grey under them (drawn before the glyphs, with the grid); each is named by
        its role, which the hover tool shows."""
        if self._roles_of == self.current:  # (assigning a property its own value costs as much as a change)
            return
        self._roles_of = self.current
        for panel, lines in self.slot_lines.items():
            for k, r in enumerate(lines):
                now = k == self.current
                r.level, r.name = ("glyph", "this run") if now else ("underlay", "previous run")
                r.glyph.line_color, r.glyph.line_width = (CURRENT, 1.6) if now else (PREVIOUS, 1.3)
