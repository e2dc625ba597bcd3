"""The app's page (Bokeh): controls on the left, linked plots, metrics and downloads on the right.

Every change of a control becomes a request; requests run one at a time on a worker thread (the
core releases the GIL, so the server's event loop stays free), and a request made while one runs
replaces any that waits, so that only the newest settings are simulated and drawn.

The page is made of panels, one module each: the controls (`panel_controls`), the time plots
(`panel_time`), Theta-hat (`panel_theta`), the input sets (`panel_sets`), a fuzzy-system file's
surface and rules (`panel_system`) and the metrics (`panel_metrics`). This module lays them out
with the verdict, the overlay and download buttons, and runs the requests.
"""

from __future__ import annotations

import html
import secrets
import time
import traceback
from functools import partial

from bokeh.core.property.validation import validate
from bokeh.layouts import column, row
from bokeh.models import Button, Checkbox, CheckboxGroup, ColumnDataSource, CustomJS, Div

from ..errors import AdaptfuzzError, ConfigError
from .messages import one_message
from .panel_controls import ControlsPanel
from .panel_metrics import MetricsPanel
from .panel_sets import SetsPanel
from .panel_system import SystemPanel
from .panel_theta import ThetaPanel
from .panel_time import TimePlots
from .session import BASELINES, Edits, Run, experiment_toml, run_experiment, trajectory_csv, verdict
from .widgets import WIDTH, css

__all__ = ["AppView"]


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
        exp = self.base
        title = html.escape(f"adaptfuzz · {exp.name}")
        desc = html.escape(str(exp.config.get("description", "")))
        self.header = Div(text=f"<h2 style='margin:4px 0'>{title}</h2><div style='color:#555'>{desc} "
                               f"<span style='color:#999'>({html.escape(str(exp.source))})</span></div>", width=1150)
        # a Div is laid out again on any change, so the verdict changes only with the verdict; the
        # run counter and timings live in a source that nothing draws (the browser test reads it)
        self.verdict = Div(text="running…", name="verdict", width=1150, height=28)
        # requested and sent: the clock times (ms since the epoch) of the request and of the redraw
        # ready to send, for timing the path from the page to the server and back; current: the name
        # of the source of this run's curves
        self.run_info = ColumnDataSource({"seq": [0], "build_ms": [0.0], "core_ms": [0.0], "server_ms": [0.0],
                                          "draw_ms": [0.0], "superseded": [0], "requested": [0.0], "sent": [0.0],
                                          "current": ["run-a"]},
                                         name="run_info")
        self.status = Div(text="", name="status", width=1150, visible=False,
                          styles={"color": "#b00020", "font-size": "13px"})
        self.panel = ControlsPanel(exp.config, self.units, self.input_unit, self._on_text, self._on_free)

        # overlay and downloads
        self.show_prev = Checkbox(label="overlay the previous run (grey)", active=True, name="show_previous")
        self.pin_prev = Checkbox(label="keep it (pin as reference)", active=False, name="pin_previous")
        self.baseline_box = CheckboxGroup(labels=list(BASELINES), active=[], inline=True, name="baselines",
                                          css_classes=css("baselines"))
        self.show_prev.on_change("active", lambda a, o, n: self._at_once(self._overlay_visibility))
        self.baseline_box.on_change("active", lambda a, o, n: self.request())
        self.dl_toml = Button(label="⤓ settings (.toml)", width=160, name="download_toml", button_type="primary",
                              css_classes=css("download-toml"))
        self.dl_csv = Button(label="⤓ trajectory (.csv)", width=160, name="download_csv", css_classes=css("download-csv"))
        js = ("const a = document.createElement('a'); a.href = 'download/' + file + '?token=' + token; "
              "a.download = ''; document.body.appendChild(a); a.click(); a.remove();")
        self.dl_toml.js_on_click(CustomJS(args={"token": self.token, "file": "experiment.toml"}, code=js))
        self.dl_csv.js_on_click(CustomJS(args={"token": self.token, "file": "trajectory.csv"}, code=js))

        self.plots = TimePlots(exp, self.x1_name, self.units, self.input_unit)
        self.theta = ThetaPanel(exp, self.input_unit)
        self.theta.time.on_change("value", lambda a, o, n: self._at_once(self._draw_time))
        self.theta.time.js_link("value", self.plots.time_span, "location")
        self.sets = SetsPanel()
        self.system = SystemPanel(self.input_unit)
        self.metrics = MetricsPanel()

        p, t, m = self.plots, self.theta, self.metrics
        overlay = column(Div(text="<b>overlay</b>", margin=(0, 5)), self.show_prev, self.pin_prev,
                         Div(text="baselines (same plant and signals):", margin=(0, 5)), self.baseline_box)
        downloads = column(Div(text="<b>download</b>", margin=(0, 5)), self.dl_toml, self.dl_csv)
        right = column(self.header, self.verdict, self.status, row(overlay, downloads),
                       row(p.fig_x, p.fig_e, p.fig_es),
                       row(p.fig_u, p.fig_v, column(t.fig_theta, t.fig_theta_bars, t.time)),
                       column(m.metrics_note, m.metrics), row(*self.sets.fig_mf),
                       self.system.system_row)
        self.header.tags = [self.run_info]  # in the document (a bare source as a root stalls the page's loading)
        self.doc.add_root(row(self.panel.tabs, right))
        self.doc.js_on_event("document_ready", CustomJS(code=_PAGE_JS))
        self.doc.title = f"adaptfuzz app: {exp.name}"

    def _at_once(self, draw) -> None:
        """Call ``draw()``, its changes sent to the page as one message (see `one_message`)."""
        with one_message(self.doc), validate(False):
            draw()

    # ------------------------------------------------------------------ edits and runs

    def _on_text(self, key: str, text: str) -> None:
        before = list(self.edits.free)
        self.edits.set(key, text)
        self.last_key = key
        if self.edits.free != before:  # a free line for the same key gives way to the control
            self._free_quiet = True
            try:
                self.panel.free.value = "\n".join(self.edits.free)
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
        with one_message(self.doc):  # the page applies the redraw at once and paints each plot once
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
                                  "current": [self.plots.slots[self.plots.current].name]}

    def _show_error(self, exc) -> None:
        msg = str(exc) if isinstance(exc, AdaptfuzzError) else f"internal error: {type(exc).__name__}: {exc}"
        key = getattr(exc, "key", None) if isinstance(exc, ConfigError) else None
        self.panel.error(msg, self.panel.target(key, self.edits.free, self.last_key))
        self.status.text = "not run: " + html.escape(msg) + " — the plots show the last run that built."
        self.status.visible = True

    # ------------------------------------------------------------------ drawing

    def _draw(self, run: Run, snapshot: Edits) -> None:
        exp = run.experiment
        # the previous run is that of the settings before (a change of the overlays alone keeps it)
        if self.run is not None and not self.pin_prev.active and self.run.edits != run.edits:
            self.previous = self.run.traces
            self.plots.swap()
        self.run = run
        self.edits.assigned = dict(snapshot.assigned)
        self.edits.settle(exp)
        self.panel.show(exp.config)
        self.status.visible = False

        notes = self.plots.draw(run)
        self._overlay_visibility()
        t_end = self.plots.draw_windows(run, self.units[0] if self.units else "")
        ok, sentence = verdict(run.result)
        color = "#1b7f3b" if ok else "#b00020"
        notes_html = "".join(f" &nbsp; <span style='color:#b00020;font-size:12px'>baseline {n}</span>" for n in notes)
        text = f"<span style='font-size:16px;color:{color};font-weight:bold'>{html.escape(sentence)}</span>{notes_html}"
        if self.verdict.text != text:
            self.verdict.text = text
        self.plots.autoscale(run.traces.curves)
        self.metrics.draw(run, self.previous if self.show_prev.active else None)

        slider = self.theta.time
        slider.end = max(t_end, 1e-3)
        if slider.value > slider.end:
            slider.value = slider.end
        self._draw_sets(run)
        self._draw_time()

    def _overlay_visibility(self) -> None:
        chosen = {self.baseline_box.labels[i] for i in self.baseline_box.active}
        self.plots.show_overlays(chosen, self.show_prev.active)
        shown = {"this run", "reference x1*", *chosen} | ({"previous run"} if self.show_prev.active and self.previous else set())
        self.plots.show_legend(shown)

    def _draw_sets(self, run: Run) -> None:
        meta = run.result.meta
        fls, system = meta.get("fls"), meta.get("system")
        # a grid partition is known by its repr (kind and breakpoints): sets that did not change are not
        # computed and compared again (a fuzzy-system file's sets are, each run)
        key = tuple(repr(p) for p in fls.partitions) if fls is not None else None
        if key is None or key != self._sets_key:
            self._sets_key = key
            self.sets.draw(fls, system, self.units)
            self.theta.draw_grid(run, fls)
            self.system.show(system)
        self.theta.scale(run.result.theta)

    def _draw_time(self) -> None:
        if self.run is None:
            return
        at = self.theta.draw_at(self.run)
        system = self.run.result.meta.get("system")
        if at is not None and system is not None and len(system.inputs) == 2:
            theta, t_k = at
            self.system.draw(system, theta, self.run.result, t_k, self.units)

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
