"""The page without a browser: a Bokeh document driven as the server drives it, with a worker
that the test releases by hand, so that superseding, bad values and the .fis views are checked."""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import pytest

pytest.importorskip("bokeh", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")
pytest.importorskip("tomli_w", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")

from bokeh.document import Document  # noqa: E402

from adaptfuzz import Experiment, io, simulate
from adaptfuzz.app.view import AppView
from adaptfuzz.app.widgets import CURRENT
from adaptfuzz.fuzzy import system_from_grid


class HeldExecutor:
    """Runs a job only when the test says so."""

    def __init__(self):
        self.jobs = []

    def submit(self, fn, *args):
        f = Future()
        self.jobs.append((f, fn, args))
        return f

    def run_next(self):
        f, fn, args = self.jobs.pop(0)
        f.set_result(fn(*args))


class Page:
    def __init__(self, exp):
        self.doc = Document()
        self.ticks = []
        self.doc.add_next_tick_callback = self.ticks.append
        self.ex = HeldExecutor()
        self.view = AppView(self.doc, exp, self.ex, {})

    def settle(self):
        """Run the waiting jobs and deliver their results, as the server's loop does."""
        while self.ex.jobs or self.ticks:
            if self.ex.jobs:
                self.ex.run_next()
            while self.ticks:
                self.ticks.pop(0)()

    def seq(self):
        return self.view.run_info.data["seq"][0]


def short():
    return Experiment.load("paper").with_overrides({"simulation.t_end": 6.0, "metrics.steady_from": 3.0})


def test_a_newer_change_supersedes_the_waiting_one():
    page = Page(short())
    v = page.view
    page.settle()
    assert page.seq() == 1
    gamma = v.panel.controls["controller.gamma"]
    gamma.field.value = "100"       # runs at once (the worker is free) ...
    gamma.field.value = "200"       # ... these two wait; the second replaces the first
    gamma.field.value = "300"
    assert len(page.ex.jobs) == 1
    page.settle()
    assert page.seq() == 4 and v.superseded == 2
    r = simulate(short().with_overrides(["controller.gamma=300"]))
    assert v.run.result.metrics == r.metrics
    assert v.panel.controls["controller.gamma"].slider.value == pytest.approx(np.log10(300.0))


def test_a_bad_value_is_shown_beside_its_control_and_a_good_one_recovers():
    page = Page(short())
    v = page.view
    page.settle()
    good = v.run
    v.panel.controls["controller.fuzzy.spans"].field.value = "[0.5]"
    page.settle()
    w = v.panel.controls["controller.fuzzy.spans"]
    assert w.message.visible and w.message.text == "paper.toml: controller.fuzzy.spans: expected 2 values, got 1"
    assert v.run is good and v.status.visible
    v.panel.free.value = "controller.nonsense = 1"  # a bad free line: shown under the free field
    page.settle()
    assert v.panel.free_message.visible and "controller.nonsense: unknown key" in v.panel.free_message.text
    v.panel.free.value = ""
    w.field.value = "[0.6, 2.0]"
    page.settle()
    assert not w.message.visible and not v.status.visible and not v.panel.free_message.visible
    assert v.run.experiment.config["controller"]["fuzzy"]["spans"] == [0.6, 2.0]


def test_a_fis_controller_shows_its_surface_and_rules(tmp_path):
    base = Experiment.load("paper")
    g = base.built.controller.controller
    io.write_fis(system_from_grid(g.fls, g.theta0), tmp_path / "ctl.fis")
    cfg = short().config
    cfg["controller"] = {"type": "adaptive-general", "system": "ctl.fis", "gamma": 3000.0, "design": cfg["controller"]["design"]}
    (tmp_path / "exp.toml").write_text(__import__("tomli_w").dumps(cfg))
    exp = Experiment.load(str(tmp_path / "exp.toml"))
    page = Page(exp)
    page.settle()
    v = page.view
    assert v.system.system_row.visible and v.theta.fig_theta_bars.visible and not v.theta.fig_theta.visible
    assert len(v.system.rules_src.data["rule"]) == 25
    img = v.system.surface_src.data["img"][0]
    assert img.shape == (41, 41) and np.isfinite(img).all()
    # the surface is Theta-hat(t)^T psi: at the end of the run, its value at e(t) is the fuzzy part of u
    r = v.run.result
    theta = r.theta[-1]
    w = np.asarray(exp.built.controller.meta["system"].firing([float(r.e[-1, 0]), float(r.e[-1, 1])]))
    psi = np.asarray([float(x) for x in v.system.rules_src.data["firing"]])
    np.testing.assert_allclose(psi, w / w.sum(), atol=5e-4)
    assert [float(x) for x in v.system.rules_src.data["theta"]] == pytest.approx(theta, rel=1e-3, abs=1e-6)
    # the settings it downloads name the system file absolutely: they run from anywhere
    name, _, body = v.download("experiment.toml")
    assert name == "paper-app.toml" and str((tmp_path / "ctl.fis").resolve()) in body
    other = tmp_path / "elsewhere"
    other.mkdir()
    (other / "copy.toml").write_text(body)
    assert simulate(Experiment.load(str(other / "copy.toml"))).metrics == r.metrics


def test_baseline_overlay_and_previous_run():
    page = Page(short())
    v = page.view
    page.settle()
    v.panel.controls["controller.gamma"].field.value = "500"
    page.settle()
    assert np.isfinite(v.plots.slots[1 - v.plots.current].data["e1_y"]).sum() > 0
    v.baseline_box.active = [0, 1]  # pid, lqr
    page.settle()
    assert np.isfinite(v.plots.src["pid"].data["u_y"]).sum() > 0 and np.isfinite(v.plots.src["lqr"].data["u_y"]).sum() > 0
    assert v.metrics.metrics_src.data["pid"][0] == "ok" and v.metrics.metrics_src.data["wang"][0] == ""
    labels = [item.label.value for item in v.plots.fig_x.legend[0].items]
    assert {"pid", "lqr", "previous run", "this run"} <= set(labels) and "wang" not in labels


def test_runs_take_turns_in_two_slots_and_a_pinned_run_stays():
    page = Page(short())
    v = page.view
    page.settle()
    gamma = v.panel.controls["controller.gamma"].field
    first, m0 = v.plots.slots[v.plots.current].data, v.run.traces.metrics
    gamma.value = "500"
    page.settle()
    # the run before is drawn from the data the page holds already: its slot was not assigned again
    assert v.plots.slots[1 - v.plots.current].data is first
    lines = v.plots.slot_lines["e1"]
    assert (lines[v.plots.current].level, lines[v.plots.current].name, lines[v.plots.current].glyph.line_color) == ("glyph", "this run", CURRENT)
    assert (lines[1 - v.plots.current].level, lines[1 - v.plots.current].name) == ("underlay", "previous run")
    r = simulate(short().with_overrides(["controller.gamma=500"]))
    e1 = v.plots.slots[v.plots.current].data["e1_y"]
    assert e1.dtype == np.float32 and np.nanmax(np.abs(e1)) == np.float32(np.max(np.abs(r.e[:, 0])))
    v.pin_prev.active = True  # the next run replaces this one; the pinned one stays
    now = v.plots.current
    gamma.value = "700"
    page.settle()
    assert v.plots.current == now and v.plots.slots[1 - now].data is first
    table = v.metrics.metrics_src.data
    assert table["previous"][table["metric"].index("rms_e1_steady")] == f"{m0['rms_e1_steady']:.4g}"


class _Session:
    """The parts of a Bokeh server session that sending a redraw as one message uses."""

    def __init__(self, conns, writes):
        self._subscribed_connections = conns
        self._pending_writes = writes
        self._current_patch_connection = None
        self.one_by_one = []

    def _document_patched(self, event):
        self.one_by_one.append(event)


class _Event:
    setter = None


def test_a_redraw_goes_as_one_message_or_as_bokeh_sends_it():
    from adaptfuzz.app.messages import send_together

    class Conn:
        class protocol:  # noqa: N801 - Bokeh's attribute name
            @staticmethod
            def create(kind, events):
                return (kind, tuple(events))

        def __init__(self):
            self.sent = []
            self._socket = self

        def send_message(self, message):
            self.sent.append(message)
            return message

    events = [_Event(), _Event()]
    a, b = Conn(), Conn()
    s = _Session({a, b}, [])
    send_together(s, s._subscribed_connections, events)
    assert a.sent == b.sent == [("PATCH-DOC", tuple(events))] and len(s._pending_writes) == 2
    assert s.one_by_one == []
    # a connection without the socket it is written through, or no document lock: Bokeh's own way
    s = _Session({object()}, [])
    send_together(s, s._subscribed_connections, events)
    assert s.one_by_one == events and s._pending_writes == []
    s = _Session({a}, None)
    send_together(s, s._subscribed_connections, events)
    assert s.one_by_one == events
