"""The app's page (Bokeh): controls on the left, linked plots, metrics and downloads on the right.

Every change of a control becomes a request; requests run one at a time on a worker thread (the
core releases the GIL, so the server's event loop stays free), and a request made while one runs
replaces any that waits, so that only the newest settings are simulated and drawn.
"""

from __future__ import annotations

import html
import math
import secrets
import time
import traceback
from contextlib import contextmanager
from functools import partial

import numpy as np
from bokeh.core.property.validation import validate
from bokeh.layouts import column, row
from bokeh.models import (BasicTicker, BoxAnnotation, Button, Checkbox, CheckboxGroup, ColorBar, ColumnDataSource,
                          CustomJS, CustomJSTickFormatter, DataTable, Div, FixedTicker, HoverTool, Label, Legend, LegendItem,
                          LinearColorMapper,
                          Range1d, Select, Slider, Span, TableColumn, TabPanel, Tabs, TextAreaInput,
                          TextInput)
from bokeh.palettes import Category10_10, RdBu11
from bokeh.plotting import figure

from ..errors import AdaptfuzzError, ConfigError
from .controls import Control, controls_for, lookup, value_text
from ..metrics import KEYS as METRIC_KEYS
from .session import BASELINES, Edits, Run, experiment_toml, run_experiment, trajectory_csv, verdict

__all__ = ["AppView"]

SET_LABELS_5 = ("NL", "NS", "Z", "PS", "PL")
#: The curves of a run drawn in the time plots, one per plot (the reference, "ref", is drawn with "x1").
CURVES = ("x1", "e1", "e1_steady", "u", "V")
WIDTH, HEIGHT = 380, 250   # three plots and the 390 px control tabs within 1,600 px
CURRENT, PREVIOUS = "#1f5fbf", "#9a9a9a"
BASELINE_COLORS = dict(zip(BASELINES, [Category10_10[i] for i in (1, 2, 3, 4, 6)]))


#: Two shortcuts of BokehJS (3.x) run in the page when its document is ready (each does nothing on
#: a BokehJS without the part it replaces):
#:
#: - BokehJS rewrites the style sheet that places each renderer of a plot on every paint, even with
#:   the same text, and each rewrite makes the browser recompute the page's styles when the next
#:   renderer reads one: a redraw of the plots then cost a style pass per renderer. An unchanged
#:   sheet is left alone.
#: - Every colour, width, font... of a glyph, axis or text is first looked up as a CSS variable of
#:   its element (``--bk-text-color``...), with one computed style per look-up, and each of them
#:   recomputes the styles that a change left stale. Neither Bokeh's style sheets nor this page set
#:   such variables, so the look-up always comes back empty: it is skipped.
_PAGE_JS = """
const dom = Bokeh.require("core/dom");
const proto = dom && dom.InlineStyleSheet ? dom.InlineStyleSheet.prototype : null;
if (proto != null && typeof proto._update === "function" && !proto._af_same_css) {
    const update = proto._update;
    proto._update = function (css) { if (this.el.textContent !== css) update.call(this, css); };
    proto._af_same_css = true;
}
const visual = Bokeh.require("core/visuals/visual");
const vproto = visual && visual.VisualProperties ? visual.VisualProperties.prototype : null;
if (vproto != null && typeof vproto._get_css_value === "function") {
    vproto._get_css_value = function (name) { return ""; };
}
"""


#: Rewrites the cells of a DataTable (``table``) whose value changed, when its source's data
#: change keeps the number of rows; else redraws the grid as BokehJS does.
_TABLE_CELLS_JS = """
const view = Bokeh.index.find_one(table);
if (view == null) return;
const grid = view.grid;
const rows = grid.getDataLength();
view.data.init(table.source, table.view);
if (grid.getDataLength() !== rows || view._af_cells == null) {
    view.updateGrid();
    view._af_cells = [];
}
const columns = grid.getColumns();
const seen = view._af_cells;
for (let r = 0; r < grid.getDataLength(); r++) {
    const item = view.data.getItem(r);
    const was = seen[r] ?? (seen[r] = []);
    for (let c = 0; c < columns.length; c++) {
        const v = item[columns[c].field];
        if (was[c] !== v) {
            if (c in was) grid.updateCell(r, c);
            was[c] = v;
        }
    }
}
"""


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


@contextmanager
def _one_message(doc):
    """Send the changes made inside to the page as one message.

    Bokeh's server sends a message per changed property, even under ``doc.hold``, and the page
    applies each in its own task and may paint its plots between two of them: a redraw painted
    some plots two or three times. A PATCH-DOC message of Bokeh's protocol holds a list of
    changes; here the session's handler of document changes collects them while they are made
    (held, so that Bokeh combines repeated changes of a property), and they go to each
    connection of the session as one message. Outside a server session (a bare document, as in
    the tests), or with a Bokeh server whose session has none of these parts, the changes go
    as Bokeh sends them.

    Parameters
    ----------
    doc : bokeh.document.Document
        The document, changed inside the block (by a callback that holds its lock, as a
        next-tick callback does).
    """
    session = getattr(getattr(doc, "session_context", None), "_session", None)
    conns = getattr(session, "_subscribed_connections", None)
    if session is None or conns is None or not hasattr(session, "_pending_writes"):
        doc.hold("combine")
        try:
            yield
        finally:
            doc.unhold()
        return
    events = []
    session._document_patched = events.append  # shadows the method that sends one message per change
    doc.hold("combine")
    try:
        yield
    finally:
        try:
            doc.unhold()  # hands the held changes to the handler above
        finally:
            del session._document_patched
        _send_together(session, conns, events)


def _send_together(session, conns, events) -> None:
    """Send a session's document changes ``events`` to each of its connections ``conns`` as one
    PATCH-DOC message; through Bokeh's own handler, a message per change, when the session is
    not under the document's lock or its connections lack the parts used here."""
    writes = session._pending_writes
    messages = []
    if writes is not None:
        try:
            for conn in list(conns):
                # a change the page itself made is not echoed to it (as Bokeh does)
                mine = [e for e in events if not (e.setter is session and conn is session._current_patch_connection)]
                if mine:
                    messages.append((conn._socket.send_message, conn.protocol.create("PATCH-DOC", mine)))
        except AttributeError:
            writes = None
    if writes is None:
        for e in events:
            session._document_patched(e)
        return
    for send, message in messages:
        writes.append(send(message))


def _columns(curves: dict | None, panels: tuple[str, ...] = CURVES) -> dict:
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


def _set_data(src: ColumnDataSource, data: dict) -> None:
    """Replace a source's data unless it holds the same already.

    Every assignment of ``data`` is sent to the browser and redrawn there, so an unchanged curve
    is left alone: same columns, and in each the same shape, kind and values (NaNs equal).

    Parameters
    ----------
    src : bokeh.models.ColumnDataSource
        The source.
    data : dict
        Its new columns, name to array or list.
    """
    old = src.data
    if old.keys() == data.keys() and all(_same(old[k], data[k]) for k in data):
        return
    src.data = data


def _round_range(lo: float, hi: float, decades: bool = False) -> tuple[float, float]:
    """Bounds that hold [lo, hi] with a margin, on a multiple of a 1-2-2.5-5 step (of whole
    numbers with ``decades``: the exponents of a log axis)."""
    span = hi - lo if hi > lo else max(abs(lo) * 0.2, 1e-12)
    lo, hi = lo - 0.04 * span, hi + 0.04 * span
    if decades:
        return float(math.floor(lo)), float(max(math.ceil(hi), math.floor(lo) + 1))
    raw = (hi - lo) / 8
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw * (1 - 1e-9))
    return float(f"{math.floor(lo / step) * step:.12g}"), float(f"{math.ceil(hi / step) * step:.12g}")


def _same(a, b) -> bool:
    try:
        a, b = np.asarray(a), np.asarray(b)
    except ValueError:
        return False
    return a.shape == b.shape and a.dtype.kind == b.dtype.kind and bool(np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))


def _input_name(name: str, i: int) -> str:
    """A fuzzy system's input i, which the controller feeds with e(i+1)."""
    return name if name == f"e{i + 1}" else f"{name} = e{i + 1}"


def _label(**kw) -> Label:
    """A text in a plot's lower-left corner, on a translucent white box.

    Changing its text repaints the plot only (a title's change would lay the page out again).

    Parameters
    ----------
    **kw
        Properties of `bokeh.models.Label` that replace the defaults (``x``, ``y`` in screen
        pixels, ``text``, ``text_font_size``...).

    Returns
    -------
    bokeh.models.Label
        The label, to add to a plot.
    """
    opts = dict(x=4, y=4, x_units="screen", y_units="screen", text="", text_font_size="9pt", background_fill_color="white",
                background_fill_alpha=0.75)
    opts.update(kw)
    return Label(**opts)


def _css(name: str) -> list[str]:
    """The CSS classes a widget carries in the page, for tests and styling.

    Parameters
    ----------
    name : str
        A name, usually a dotted key.

    Returns
    -------
    list of str
        One class, ``af-`` and the name with every character that is not a letter or a digit
        replaced by ``-``.

    Examples
    --------
    >>> from adaptfuzz.app.view import _css
    >>> _css("controller.design.poles")
    ['af-controller-design-poles']
    """
    return ["af-" + "".join(c if c.isalnum() else "-" for c in name)]


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, float) and math.isinf(v):
        return "∞"
    return f"{v:.4g}"


class _ControlWidgets:
    """The widgets of one control: a title, a slider and/or a field, and its message.

    A "choice" is a menu; any other kind a field, with a slider beside it when the control has
    a range (on a log scale for a ``log`` control), and a menu of templates when it has some.
    Moving the slider writes the field; every change of the field or menu is passed on.

    Parameters
    ----------
    ctl : Control
        The control.
    text : str
        Its initial text (the experiment's own value; empty when it sets none).
    on_text : callable
        ``on_text(key, text)``, called with the control's key and text on each change made in
        the page (not on `show`).
    """

    def __init__(self, ctl: Control, text: str, on_text):
        self.ctl = ctl
        self.title = Div(text=f"<b>{html.escape(ctl.label)}</b>" + (f" [{html.escape(ctl.unit)}]" if ctl.unit else "")
                         + f" <span style='color:#777'>{html.escape(ctl.key)}"
                         + (f", {ctl.low:g} .. {ctl.high:g}" + (" log" if ctl.log else "") if ctl.low is not None else "")
                         + "</span>", width=360, margin=(6, 5, 0, 5))
        self.message = Div(text="", visible=False, width=360, name=f"message:{ctl.key}", css_classes=_css("message-" + ctl.key),
                           styles={"color": "#b00020", "font-size": "12px"}, margin=(0, 5, 2, 5))
        self.slider = None
        self.select = None
        self.template = None
        self.field = None
        self._quiet = False
        self._shown = ""  # the message's text
        self._on_text = on_text
        widgets = []
        if ctl.kind == "choice":
            opts = list(ctl.options)
            if text and text not in opts:
                opts.insert(0, text)
            if not text:
                opts.insert(0, "")
            self.select = Select(value=text, options=opts, width=240, name=ctl.key, css_classes=_css(ctl.key))
            self.select.on_change("value", lambda a, o, n: self._changed(n))
            widgets.append(self.select)
        else:
            wide = ctl.kind in ("list", "table")
            self.field = TextInput(value=text, width=360 if wide else 120, name=ctl.key,
                                   placeholder=ctl.extra.get("placeholder", "default") if not text else "",
                                   css_classes=_css(ctl.key))
            self.field.on_change("value", lambda a, o, n: self._changed(n))
            if ctl.low is not None and ctl.high is not None and ctl.kind in ("number", "integer"):
                lo, hi = (math.log10(ctl.low), math.log10(ctl.high)) if ctl.log else (ctl.low, ctl.high)
                step = 1 if ctl.kind == "integer" else (hi - lo) / 400
                fmt = CustomJSTickFormatter(code="return Number(Math.pow(10, tick).toPrecision(3)).toString()") if ctl.log else None
                kw = {"format": fmt} if fmt is not None else {}
                self.slider = Slider(start=lo, end=hi, value=self._slider_value(text, lo, hi), step=step, width=220,
                                     show_value=False, title=None, name=f"slider:{ctl.key}", **kw)
                self.slider.on_change("value", lambda a, o, n: self._slid(n))
                widgets = [row(self.slider, self.field)]
            else:
                widgets.append(self.field)
            if ctl.extra.get("templates"):
                names = list(ctl.extra["templates"])
                self.template = Select(value="", options=[""] + names, width=240, name=f"template:{ctl.key}")
                self.template.on_change("value", lambda a, o, n: self._template(n))
                widgets.insert(0, row(Div(text="fill in:", width=50), self.template))
        self.layout = column(self.title, *widgets, self.message, margin=(0, 0, 4, 0))

    def _slider_value(self, text, lo, hi):
        try:
            v = float(text)
        except ValueError:
            return lo
        if self.ctl.log:
            v = math.log10(v) if v > 0 else lo
        return min(max(v, lo), hi)

    def _slid(self, v):
        if self._quiet:
            return
        value = 10 ** v if self.ctl.log else v
        text = str(int(round(value))) if self.ctl.kind == "integer" else f"{value:.4g}"
        if "." not in text and "e" not in text and self.ctl.kind != "integer":
            text += ".0"
        self.field.value = text  # the field's callback requests the run

    def _template(self, name):
        if self._quiet or not name:
            return
        self.field.value = self.ctl.extra["templates"][name]

    def _changed(self, text):
        if self._quiet:
            return
        if self.slider is not None:
            self._quiet = True
            try:
                self.slider.value = self._slider_value(text, self.slider.start, self.slider.end)
            finally:
                self._quiet = False
        self._on_text(self.ctl.key, text)

    def show(self, text: str) -> None:
        """Display a value without passing it on as a change.

        Parameters
        ----------
        text : str
            The text to show in the field or menu (added to the menu's options when it is not
            one); the slider follows it, clamped to its range, and the template menu is reset.
        """
        # each assignment, even of the value a property holds, costs a walk of Bokeh's machinery, and
        # a page has dozens of controls: only what differs is assigned
        self._quiet = True
        try:
            if self.select is not None:
                if text not in self.select.options:
                    self.select.options = [text] + [o for o in self.select.options if o != text]
                if self.select.value != text:
                    self.select.value = text
            else:
                if self.field.value != text:
                    self.field.value = text
                if self.slider is not None:
                    v = self._slider_value(text, self.slider.start, self.slider.end)
                    if self.slider.value != v:
                        self.slider.value = v
            if self.template is not None and self.template.value != "":
                self.template.value = ""
        finally:
            self._quiet = False

    def error(self, message: str | None) -> None:
        """Show a message under the control, or hide it.

        Parameters
        ----------
        message : str or None
            The message (shown as plain text, in red); None or empty hides it.
        """
        text = html.escape(message) if message else ""
        if text != self._shown:  # (reading a property costs nearly as much as assigning it)
            self._shown = text
            self.message.text = text
            self.message.visible = bool(message)


class AppView:
    """One browser tab: its document, its edits and its runs.

    It lays out the page on ``doc``, registers itself in ``registry`` under a random token (the
    download routes find it there; it is removed when the session ends), and requests a first
    run of the experiment.

    Parameters
    ----------
    doc : bokeh.document.Document
        The tab's document.
    base : Experiment
        The experiment the tab edits (built).
    executor : concurrent.futures.Executor
        Where the runs are simulated, off the server's event loop.
    registry : dict
        Token to view, shared by the tabs of a server.
    """

    def __init__(self, doc, base, executor, registry: dict):
        self.doc = doc
        self.base = base
        self.edits = Edits(base)
        self.executor = executor
        self.token = secrets.token_urlsafe(16)
        registry[self.token] = self
        doc.on_session_destroyed(lambda ctx: registry.pop(self.token, None))
        self.seq = 0
        self.busy = False
        self.pending = None
        self.superseded = 0
        self.run: Run | None = None
        self.previous = None
        self.last_key = None
        self._free_quiet = False
        self._sets_key = None
        plant = base.built.plant
        self.units = list(plant.state_units)
        self.input_unit = plant.input_unit
        self.x1_name = plant.state_names[plant.tracked[0]] if plant.state_names else "x1"
        self._build()
        self.request()

    # ------------------------------------------------------------------ layout

    def _build(self):
        u1 = self.units[0] if self.units else ""
        exp = self.base
        title = html.escape(f"adaptfuzz · {exp.name}")
        desc = html.escape(str(exp.config.get("description", "")))
        self.header = Div(text=f"<h2 style='margin:4px 0'>{title}</h2><div style='color:#555'>{desc} "
                               f"<span style='color:#999'>({html.escape(str(exp.source))})</span></div>", width=1200)
        # one box for the verdict and the run's timings: each change of a text lays the page out again
        # a Div is laid out again on any change, so the verdict changes only with the verdict; the
        # run counter and timings live in a source that nothing draws (the browser test reads it)
        self.verdict = Div(text="running…", name="verdict", width=1200, height=28)
        # requested and sent: the clock times (ms since the epoch) of the request and of the redraw
        # ready to send, for timing the path from the page to the server and back; current: the name
        # of the source of this run's curves
        self.run_info = ColumnDataSource({"seq": [0], "build_ms": [0.0], "core_ms": [0.0], "server_ms": [0.0],
                                          "draw_ms": [0.0], "superseded": [0], "requested": [0.0], "sent": [0.0],
                                          "current": ["run-a"]},
                                         name="run_info")
        self.status = Div(text="", name="status", width=1200, visible=False,
                          styles={"color": "#b00020", "font-size": "13px"})

        # controls, by group
        self.controls: dict[str, _ControlWidgets] = {}
        groups: dict[str, list] = {}
        for ctl in controls_for(exp.config, self.units, self.input_unit):
            w = _ControlWidgets(ctl, value_text(lookup(exp.config, ctl.key)), self._on_text)
            self.controls[ctl.key] = w
            groups.setdefault(ctl.group, []).append(w.layout)
        self.free = TextAreaInput(value="", rows=6, width=360, name="free",
                                  title="any key, one `dotted.key = value` per line (as --set)",
                                  placeholder="controller.design.q = [10.0, 1.0]\nsimulation.theta_every = 10")
        self.free.on_change("value", lambda a, o, n: self._on_free(n))
        self.free_message = Div(text="", visible=False, width=360, name="message:free",
                                styles={"color": "#b00020", "font-size": "12px"})
        panels = [TabPanel(child=column(*items), title=g) for g, items in groups.items()]
        panels.append(TabPanel(child=column(self.free, self.free_message), title="other keys"))
        self.tabs = Tabs(tabs=panels, width=390)

        # overlay and downloads
        self.show_prev = Checkbox(label="overlay the previous run (grey)", active=True, name="show_previous")
        self.pin_prev = Checkbox(label="keep it (pin as reference)", active=False, name="pin_previous")
        self.baseline_box = CheckboxGroup(labels=list(BASELINES), active=[], inline=True, name="baselines",
                                          css_classes=_css("baselines"))
        self.show_prev.on_change("active", lambda a, o, n: self._at_once(self._overlay_visibility))
        self.baseline_box.on_change("active", lambda a, o, n: self.request())
        self.dl_toml = Button(label="⤓ settings (.toml)", width=160, name="download_toml", button_type="primary",
                              css_classes=_css("download-toml"))
        self.dl_csv = Button(label="⤓ trajectory (.csv)", width=160, name="download_csv", css_classes=_css("download-csv"))
        js = ("const a = document.createElement('a'); a.href = 'download/' + file + '?token=' + token; "
              "a.download = ''; document.body.appendChild(a); a.click(); a.remove();")
        self.dl_toml.js_on_click(CustomJS(args={"token": self.token, "file": "experiment.toml"}, code=js))
        self.dl_csv.js_on_click(CustomJS(args={"token": self.token, "file": "trajectory.csv"}, code=js))

        # time plots
        # a run's curves in one source; this run and the previous one in two slots that swap roles when
        # a new run comes (the previous run's curves are in the page already: only the new run is sent);
        # the reference and each baseline in a source of its own
        self.slots = [ColumnDataSource(_columns(None), name=f"run-{k}") for k in "ab"]
        self.current = 0  # the slot of this run; the other holds the previous run
        self._roles_of = None  # the slot styled as this run's
        self.ref_src = ColumnDataSource(_columns(None, ("ref",)), name="reference")
        self.src = {name: ColumnDataSource(_columns(None), name=name) for name in BASELINES}
        tools = "xpan,xwheel_zoom,box_zoom,reset,save"
        t_end = float(exp.built.settings.t_end)
        self.fig_x = figure(width=WIDTH, height=HEIGHT, title=f"{self.x1_name} and reference", tools=tools,
                            x_range=Range1d(0.0, t_end, bounds=(0.0, t_end)),
                            x_axis_label="t [s]", y_axis_label=f"{self.x1_name} x1 [{u1}]")
        shared = self.fig_x.x_range
        self.fig_e = figure(width=WIDTH, height=HEIGHT, title="tracking error e1 = x1 - x1*", tools=tools, x_range=shared,
                            x_axis_label="t [s]", y_axis_label=f"e1 [{u1}]")
        self.fig_es = figure(width=WIDTH, height=HEIGHT, title="e1 over the steady window (its own scale)", tools=tools,
                             x_range=Range1d(exp.built.steady_from, t_end),
                             x_axis_label="t [s]", y_axis_label=f"e1 [{u1}]")
        self.fig_u = figure(width=WIDTH, height=HEIGHT, title="control input u (applied)", tools=tools, x_range=shared,
                            x_axis_label="t [s]", y_axis_label=f"u [{self.input_unit}]")
        self.fig_v = figure(width=WIDTH, height=HEIGHT, title="Lyapunov monitor V(t) = ½ Eᵀ P E", tools=tools,
                            x_range=shared, y_axis_type="log", x_axis_label="t [s]", y_axis_label="V")
        self.steady_box = BoxAnnotation(left=exp.built.steady_from, fill_alpha=0.08, fill_color="green")
        self.fig_e.add_layout(self.steady_box)
        self.fig_e.add_layout(Label(x=exp.built.steady_from, y=4, y_units="screen", text=" steady window", text_font_size="8pt",
                                    text_color="green"))
        self.steady_label = _label()
        self.fig_es.add_layout(self.steady_label)
        self.time_span = Span(location=float(exp.built.settings.t_end), dimension="height", line_color="#d62728", line_dash="dotted", line_width=1)
        self.overlays = []
        self.autoscale = {}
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
            self.autoscale[panel] = (fig, ["ref"] if panel == "x1" else [])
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
        self._roles()

        # Theta-hat over the rule grid, with a time slider shared by the rule viewer and the surface
        self.theta_mapper = LinearColorMapper(palette=list(reversed(RdBu11)), low=-1, high=1)
        self.theta_src = ColumnDataSource({"img": [], "x": [], "y": [], "dw": [], "dh": []}, name="theta-grid")
        self.theta_labels = ColumnDataSource({"x": [], "y": [], "text": [], "color": []})
        self.fig_theta = figure(width=WIDTH, height=HEIGHT + 70, title=f"Theta-hat over the rule grid [{self.input_unit}]", tools="save,reset",
                                x_axis_label="e1 set", y_axis_label="e2 set", toolbar_location=None)
        self.fig_theta.image(image="img", x="x", y="y", dw="dw", dh="dh", color_mapper=self.theta_mapper,
                             source=self.theta_src)
        self.fig_theta.text("x", "y", text="text", source=self.theta_labels, text_align="center", text_baseline="middle",
                            text_font_size="8pt", color="color")
        # below the grid, horizontal: new tick labels of a new run's scale keep the bar's height, so a
        # redraw does not lay out the page again (as a vertical bar's changing width would)
        self.fig_theta.add_layout(ColorBar(color_mapper=self.theta_mapper, height=8, orientation="horizontal",
                                           ticker=BasicTicker(desired_num_ticks=7), padding=2,
                                           title=f"Theta-hat [{self.input_unit}]", title_standoff=2), "below")
        self.fig_theta.grid.visible = False
        self.theta_label = _label(x=-0.45, x_units="data", y_units="data", background_fill_alpha=0.0, text_font_style="bold")
        self.fig_theta.add_layout(self.theta_label)
        self.theta_xticks, self.theta_yticks = FixedTicker(ticks=[]), FixedTicker(ticks=[])
        self.fig_theta.xaxis.ticker = self.theta_xticks
        self.fig_theta.yaxis.ticker = self.theta_yticks
        self.theta_bars = ColumnDataSource({"rule": [], "theta": []}, name="theta-bars")
        self.fig_theta_bars = figure(width=WIDTH, height=HEIGHT + 40, title="Theta-hat per rule", tools="save,reset",
                                     x_axis_label="rule", y_axis_label=f"Theta-hat [{self.input_unit}]", visible=False)
        self.theta_bars_label = _label()
        self.fig_theta_bars.add_layout(self.theta_bars_label)
        self.fig_theta_bars.vbar(x="rule", top="theta", width=0.8, source=self.theta_bars, color=CURRENT)
        self.time = Slider(start=0.0, end=float(exp.built.settings.t_end), value=float(exp.built.settings.t_end), step=0.01,
                           width=WIDTH - 20, title="time t for Theta-hat, rules and surface [s]", name="time")
        self.time.on_change("value", lambda a, o, n: self._at_once(self._draw_time))
        self.time.js_link("value", self.time_span, "location")

        # membership functions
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

        # a .fis/.fll system: its surface with Theta-hat(t) and a rule viewer
        self.surface_mapper = LinearColorMapper(palette="Viridis256", low=-1, high=1)
        self.surface_src = ColumnDataSource({"img": [], "x": [], "y": [], "dw": [], "dh": []}, name="surface")
        self.fig_surface = figure(width=WIDTH + 60, height=HEIGHT + 60, title="fuzzy part Theta-hat(t)ᵀ psi(e) over (e1, e2)",
                                  tools="save,reset", toolbar_location=None)
        self.fig_surface.image(image="img", x="x", y="y", dw="dw", dh="dh", color_mapper=self.surface_mapper,
                               source=self.surface_src)
        self.surface_dot = ColumnDataSource({"x": [], "y": []})
        self.surface_label = _label()
        self.fig_surface.add_layout(self.surface_label)
        self.fig_surface.scatter("x", "y", source=self.surface_dot, size=9, color="red", line_color="white")
        self.fig_surface.add_layout(ColorBar(color_mapper=self.surface_mapper, width=8, title=f"[{self.input_unit}]"), "right")
        self.rules_src = ColumnDataSource({"rule": [], "firing": [], "theta": []}, name="rules")
        self.rules = DataTable(source=self.rules_src, width=WIDTH + 180, height=HEIGHT + 60, index_position=None,
                               columns=[TableColumn(field="rule", title="rule", width=330),
                                        TableColumn(field="firing", title="firing at e(t)", width=80),
                                        TableColumn(field="theta", title=f"Theta-hat(t) [{self.input_unit}]", width=100)])
        self.system_row = row(self.fig_surface, self.rules, visible=False)
        self.metrics_src = ColumnDataSource({c: [] for c in ["metric", "current", "change", "previous", *BASELINES]},
                                            name="metrics-table")
        # the columns keep these widths (the table does not fit them to its width: that rewrote its style
        # sheet on every redraw); a baseline's column holds a value of 4 significant digits
        cols = [TableColumn(field="metric", title="metric", width=136), TableColumn(field="current", title="this run", width=66),
                TableColumn(field="change", title="vs previous", width=66), TableColumn(field="previous", title="previous", width=66)]
        cols += [TableColumn(field=n, title={"feedback-linearization": "fb-lin.", "sliding-mode": "sliding"}.get(n, n), width=62)
                 for n in BASELINES]
        self.metrics_cols = {c.field: c for c in cols}
        self.metrics = DataTable(source=self.metrics_src, columns=cols, width=sum(c.width for c in cols) + 4,
                                 height=25 * (len(METRIC_KEYS) + 3) + 4,
                                 index_position=None, sortable=False, reorderable=False, name="metrics", autosize_mode="none",
                                 css_classes=_css("metrics"))
        # new data of the same length leave the table's row indices as they were, so BokehJS does not
        # redraw its rows; the cells whose text changed are rewritten in place, which costs far less
        # than re-rendering the table (or its rows, whose new elements all need their styles)
        self.metrics_src.js_on_change("data", CustomJS(args={"table": self.metrics}, code=_TABLE_CELLS_JS))
        self.metrics_note = Div(text="<b>metrics</b> (steady: t ≥ steady_from; lower is better for each; baselines when chosen)",
                                width=sum(c.width for c in cols),
                                styles={"color": "#555", "font-size": "11px"})

        overlay = column(Div(text="<b>overlay</b>", margin=(0, 5)), self.show_prev, self.pin_prev,
                         Div(text="baselines (same plant and signals):", margin=(0, 5)), self.baseline_box)
        downloads = column(Div(text="<b>download</b>", margin=(0, 5)), self.dl_toml, self.dl_csv)
        right = column(self.header, self.verdict, self.status, row(overlay, downloads),
                       row(self.fig_x, self.fig_e, self.fig_es),
                       row(self.fig_u, self.fig_v, column(self.fig_theta, self.fig_theta_bars, self.time)),
                       column(self.metrics_note, self.metrics), row(self.fig_mf[0], self.fig_mf[1], self.fig_mf[2]),
                       self.system_row)
        self.header.tags = [self.run_info]  # in the document (a bare source as a root stalls the page's loading)
        self.doc.add_root(row(self.tabs, right))
        self.doc.js_on_event("document_ready", CustomJS(code=_PAGE_JS))
        self.doc.title = f"adaptfuzz app: {exp.name}"

    def _at_once(self, draw) -> None:
        """Call ``draw()``, its changes sent to the page as one message (see `_one_message`)."""
        with _one_message(self.doc), validate(False):
            draw()

    # ------------------------------------------------------------------ edits and runs

    def _on_text(self, key: str, text: str) -> None:
        before = list(self.edits.free)
        self.edits.set(key, text)
        self.last_key = key
        if self.edits.free != before:  # a free line for the same key gives way to the control
            self._free_quiet = True
            try:
                self.free.value = "\n".join(self.edits.free)
            finally:
                self._free_quiet = False
        self.request()

    def _on_free(self, text: str) -> None:
        if self._free_quiet:
            return
        self.edits.set_free(text)
        self.last_key = "free"
        self.request()

    def request(self) -> None:
        """Ask for a run of the current edits; a request waiting behind a running one is replaced."""
        self.seq += 1
        snapshot = Edits(self.base, dict(self.edits.assigned), list(self.edits.free))
        chosen = [self.baseline_box.labels[i] for i in self.baseline_box.active]
        if self.pending is not None:
            self.superseded += 1
        self.pending = (self.seq, snapshot, chosen, (time.perf_counter(), time.time()))
        if not self.busy:
            self._launch()

    def _launch(self) -> None:
        seq, snapshot, chosen, t_req = self.pending
        self.pending = None
        self.busy = True
        fut = self.executor.submit(self._job, snapshot, chosen)
        fut.add_done_callback(lambda f: self.doc.add_next_tick_callback(partial(self._done, seq, snapshot, f, t_req)))

    @staticmethod
    def _job(snapshot: Edits, chosen):
        try:
            return "ok", run_experiment(snapshot, chosen, points=2 * WIDTH)
        except AdaptfuzzError as exc:
            return "error", exc
        except Exception as exc:  # the page must survive anything a value can provoke
            traceback.print_exc()
            return "error", exc

    def _done(self, seq, snapshot, fut, t_req) -> None:
        self.busy = False
        if self.pending is not None:  # a newer request is waiting: this result is stale
            self.superseded += 1
            self._launch()
            return
        kind, value = fut.result()
        t0 = time.perf_counter()
        with _one_message(self.doc):  # the page applies the redraw at once and paints each plot once
            with validate(False):  # the values are made here, of the right types: Bokeh's checks cost more than the draw
                if kind == "error":
                    self._show_error(value)
                else:
                    self._draw(value, snapshot)
            ok = kind == "ok"
            now = time.perf_counter()
            # last in the message: the browser applies it after the data of this run
            self.run_info.data = {"seq": [seq], "build_ms": [value.build_ms if ok else 0.0],
                                  "core_ms": [value.sim_ms if ok else 0.0], "server_ms": [(now - t_req[0]) * 1e3],
                                  "requested": [t_req[1] * 1e3], "sent": [(t_req[1] + now - t_req[0]) * 1e3],
                                  "draw_ms": [(now - t0) * 1e3], "superseded": [self.superseded],
                                  "current": [self.slots[self.current].name]}

    def _show_error(self, exc) -> None:
        msg = str(exc) if isinstance(exc, AdaptfuzzError) else f"internal error: {type(exc).__name__}: {exc}"
        key = getattr(exc, "key", None) if isinstance(exc, ConfigError) else None
        target = None
        if key:
            best = [k for k in self.controls if key == k or key.startswith(k + ".") or key.startswith(k + "[")]
            if best:
                target = max(best, key=len)
            elif any(line.split("=", 1)[0].strip() and key.startswith(line.split("=", 1)[0].strip()) for line in self.edits.free):
                target = "free"
        if target is None:
            target = self.last_key if self.last_key else "free"
        for k, w in self.controls.items():
            w.error(msg if k == target else None)
        self.free_message.text = html.escape(msg) if target == "free" else ""
        self.free_message.visible = target == "free"
        self.status.text = "not run: " + html.escape(msg) + " — the plots show the last run that built."
        self.status.visible = True

    # ------------------------------------------------------------------ drawing

    def _draw(self, run: Run, snapshot: Edits) -> None:
        exp = run.experiment
        # the previous run is that of the settings before (a change of the overlays alone keeps it)
        if self.run is not None and not self.pin_prev.active and self.run.edits != run.edits:
            self.previous = self.run.traces
            # this run's slot becomes the previous run's, with its curves in the page already
            self.current = 1 - self.current
            for panel, lines in self.slot_lines.items():  # in the first plot, as its legend says
                lines[self.current].visible = self.role_lines["this run"].visible if panel == "x1" else True
        self.run = run
        self.edits.assigned = dict(snapshot.assigned)
        self.edits.settle(exp)
        for k, w in self.controls.items():
            w.error(None)
            w.show(value_text(lookup(exp.config, k)))
        self.free_message.visible = False
        self.status.visible = False

        cur = run.traces.curves
        _set_data(self.slots[self.current], _columns(cur))
        _set_data(self.ref_src, _columns(cur, ("ref",)))
        self._roles()
        notes = []
        for name in BASELINES:
            tr = run.baselines.get(name)
            _set_data(self.src[name], _columns(tr.curves if hasattr(tr, "curves") else None))
            if isinstance(tr, str):
                notes.append(f"{name}: {html.escape(tr)}")
            elif tr is not None and tr.status != "ok":
                notes.append(f"{name}: {tr.status}")
        self._overlay_visibility()

        b = exp.built
        u1 = self.units[0] if self.units else ""
        m = run.result.metrics
        self.steady_box.left = b.steady_from
        t_end = float(run.result.t[-1]) if len(run.result.t) else b.settings.t_end
        self.fig_es.x_range.start, self.fig_es.x_range.end = b.steady_from, t_end
        xr = self.fig_x.x_range
        if xr.bounds != (0.0, t_end):
            xr.bounds, xr.start, xr.end = (0.0, t_end), 0.0, t_end
        self.steady_label.text = f"t ≥ {b.steady_from:g} s: RMS {_fmt(m['rms_e1_steady'])}, max |e1| {_fmt(m['max_abs_e1_steady'])} {u1}"
        ok, sentence = verdict(run.result)
        color = "#1b7f3b" if ok else "#b00020"
        notes_html = "".join(f" &nbsp; <span style='color:#b00020;font-size:12px'>baseline {n}</span>" for n in notes)
        text = f"<span style='font-size:16px;color:{color};font-weight:bold'>{html.escape(sentence)}</span>{notes_html}"
        if self.verdict.text != text:
            self.verdict.text = text
        self._autoscale(cur)
        self._metrics_table(run)

        self.time.end = max(t_end, 1e-3)
        if self.time.value > self.time.end:
            self.time.value = self.time.end
        self._draw_sets(run)
        self._draw_time()

    def _autoscale(self, curves) -> None:
        """Each plot's y range holds this run (and the reference) on round bounds.

        A range is kept while the run fits in it and spans at least a third of it, so that a small
        change of a control redraws the curves on the same axes (the previous run is compared on
        them, and the plot's axes need no new layout in the page).
        """
        for panel, (fig, extra) in self.autoscale.items():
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
            lo, hi = _round_range(lo, hi, decades=log)
            if log:
                lo, hi = 10.0 ** lo, 10.0 ** hi
            r.start, r.end, r.reset_start, r.reset_end = lo, hi, lo, hi

    def _roles(self) -> None:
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

    def _overlay_visibility(self) -> None:
        chosen = {self.baseline_box.labels[i] for i in self.baseline_box.active}
        for name, r in self.overlays:
            r.visible = name in chosen
        for panel, lines in self.slot_lines.items():
            lines[1 - self.current].visible = self.show_prev.active and (panel != "x1" or self.role_lines["previous run"].visible)
        shown = {"this run", "reference x1*", *chosen} | ({"previous run"} if self.show_prev.active and self.previous else set())
        items = [item for label, item in self.legend_items.items() if label in shown]
        if items != list(self.fig_x.legend[0].items):  # a new list of models costs a walk of the document
            self.fig_x.legend[0].items = items

    def _metrics_table(self, run: Run) -> None:
        prev = self.previous if self.show_prev.active else None
        data = {"metric": ["status", *METRIC_KEYS, "build + core [ms]"],
                "current": [run.traces.status] + [_fmt(run.traces.metrics.get(k)) for k in METRIC_KEYS]
                + [f"{run.build_ms:.0f} + {run.sim_ms:.0f}"]}
        change = [""]
        for k in METRIC_KEYS:
            now, was = run.traces.metrics.get(k), (prev.metrics.get(k) if prev is not None else None)
            if now is None or was is None or not (math.isfinite(now) and math.isfinite(was)) or was == 0 or now == was:
                change.append("")
            else:
                change.append(f"{'▼' if now < was else '▲'} {abs(now / was - 1) * 100:.3g} %")
        data["change"] = change + [""]
        data["previous"] = ([prev.status] + [_fmt(prev.metrics.get(k)) for k in METRIC_KEYS] + [""]) if prev is not None else [""] * (len(METRIC_KEYS) + 2)
        for n in BASELINES:
            tr = run.baselines.get(n)
            if hasattr(tr, "curves"):
                data[n] = [tr.status] + [_fmt(tr.metrics.get(k)) for k in METRIC_KEYS] + [""]
            else:
                data[n] = (["error"] if isinstance(tr, str) else [""]) + [""] * (len(METRIC_KEYS) + 1)
        _set_data(self.metrics_src, data)

    def _draw_sets(self, run: Run) -> None:
        meta = run.result.meta
        fls, system = meta.get("fls"), meta.get("system")
        # a grid partition is known by its repr (kind and breakpoints): sets that did not change are not
        # computed and compared again (a fuzzy-system file's sets are, each run)
        key = tuple(repr(p) for p in fls.partitions) if fls is not None else None
        if key is None or key != self._sets_key:
            self._sets_key = key
            self._draw_membership(fls, system)
            self._draw_theta_grid(run, fls, system)
        th = run.result.theta
        # the largest |Theta-hat| over the run (fmin and fmax pass over NaNs without copying the history)
        lim = max(-float(np.fmin.reduce(th, axis=None)), float(np.fmax.reduce(th, axis=None))) if th.size else 1.0
        if not math.isfinite(lim):
            lim = float(np.nanmax(np.abs(th))) if np.isfinite(th).any() else 1.0
        self.theta_mapper.low, self.theta_mapper.high = -max(lim, 1e-12), max(lim, 1e-12)

    def _draw_membership(self, fls, system) -> None:
        palette = Category10_10
        for f in self.fig_mf:
            f.visible = False
        if fls is not None:
            for i, p in enumerate(list(fls.partitions)[:3]):
                bp = np.asarray(p.breakpoints)
                pad = 0.25 * (bp[-1] - bp[0])
                x = np.linspace(bp[0] - pad, bp[-1] + pad, 401)
                labels = SET_LABELS_5 if len(p) == 5 else [f"A{j + 1}" for j in range(len(p))]
                _set_data(self.mf_src[i], {"xs": [x] * len(p), "ys": [np.asarray(p.membership(j, x)) for j in range(len(p))],
                                          "label": list(labels), "color": [palette[j % 10] for j in range(len(p))]})
                unit = self.units[i] if i < len(self.units) else ""
                self.fig_mf[i].xaxis.axis_label = f"e{i + 1} [{unit}]"
                self.fig_mf[i].title.text = f"input sets of e{i + 1} ({len(p)} sets, shoulders beyond)"
                self.fig_mf[i].visible = True
        elif system is not None:
            for i, v in enumerate(list(system.inputs)[:3]):
                lo, hi = v.range
                x = np.linspace(lo, hi, 401)
                terms = list(v.terms)
                _set_data(self.mf_src[i], {"xs": [x] * len(terms), "ys": [np.asarray(system.membership(v.name, t, x)) for t in terms],
                                          "label": terms, "color": [palette[j % 10] for j in range(len(terms))]})
                unit = self.units[i] if i < len(self.units) else ""
                self.fig_mf[i].xaxis.axis_label = f"{_input_name(v.name, i)} [{unit}]"
                self.fig_mf[i].title.text = f"sets of {v.name} ({system.name})"
                self.fig_mf[i].visible = True

    def _draw_theta_grid(self, run: Run, fls, system) -> None:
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
        self.system_row.visible = system is not None and len(system.inputs) == 2

    def _draw_time(self) -> None:
        run = self.run
        if run is None:
            return
        r = run.result
        if r.theta.shape[0] == 0:
            return
        k = int(np.clip(np.searchsorted(r.theta_t, self.time.value, side="right") - 1, 0, len(r.theta_t) - 1))
        theta = np.asarray(r.theta[k])
        t_k = float(r.theta_t[k])
        meta = r.meta
        fls, system = meta.get("fls"), meta.get("system")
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
        if system is not None and len(system.inputs) == 2:
            self._draw_system(system, theta, r, t_k)

    def _draw_system(self, system, theta, r, t_k) -> None:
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
        fs.xaxis.axis_label = f"{_input_name(ins[0].name, 0)} [{self.units[0] if self.units else ''}]"
        fs.yaxis.axis_label = f"{_input_name(ins[1].name, 1)} [{self.units[1] if len(self.units) > 1 else ''}]"
        k = int(np.clip(np.searchsorted(r.t, t_k), 0, len(r.t) - 1))
        e = [float(r.e[k, 0]), float(r.e[k, 1])]
        self.surface_dot.data = {"x": [e[0]], "y": [e[1]]}
        self.surface_label.text = f"t = {t_k:.3f} s (dot: e(t))"
        w = np.asarray(system.firing(e))
        psi = w / w.sum() if w.sum() > 0 else w
        self.rules_src.data = {"rule": list(system.rules), "firing": [f"{v:.3f}" for v in psi],
                               "theta": [f"{v:.4g}" for v in theta]}

    # ------------------------------------------------------------------ downloads

    def download(self, file: str) -> tuple[str, str, str]:
        """A download of the plotted run.

        Parameters
        ----------
        file : str
            "experiment.toml" (the settings, `experiment_toml`) or "trajectory.csv"
            (`trajectory_csv`).

        Returns
        -------
        name : str
            The file name offered, after the experiment (``paper-app.toml``).
        content_type : str
            Its MIME type.
        body : str
            Its text.

        Raises
        ------
        LookupError
            When no run has been drawn yet, or ``file`` is neither of the two.
        """
        if self.run is None:
            raise LookupError("no run yet")
        exp = self.run.experiment
        if file == "experiment.toml":
            return f"{exp.name}-app.toml", "application/toml", experiment_toml(exp, self.run.edits)
        if file == "trajectory.csv":
            return f"{exp.name}-trajectory.csv", "text/csv", trajectory_csv(self.run.result)
        raise LookupError(file)
