"""The controls panel of the app's page: one set of widgets per control, grouped in tabs, and a
field for any other key (one ``dotted.key = value`` per line, as ``--set``)."""

from __future__ import annotations

import html
import math

from bokeh.layouts import column, row
from bokeh.models import CustomJSTickFormatter, Div, Select, Slider, TabPanel, Tabs, TextAreaInput, TextInput

from .controls import Control, controls_for, lookup, value_text
from .widgets import css

__all__ = ["ControlWidgets", "ControlsPanel"]


class ControlWidgets:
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
        self.message = Div(text="", visible=False, width=360, name=f"message:{ctl.key}", css_classes=css("message-" + ctl.key),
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
            self.select = Select(value=text, options=opts, width=240, name=ctl.key, css_classes=css(ctl.key))
            self.select.on_change("value", lambda a, o, n: self._changed(n))
            widgets.append(self.select)
        else:
            wide = ctl.kind in ("list", "table")
            self.field = TextInput(value=text, width=360 if wide else 120, name=ctl.key,
                                   placeholder=ctl.extra.get("placeholder", "default") if not text else "",
                                   css_classes=css(ctl.key))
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


class ControlsPanel:
    """The controls of an experiment, by group in tabs, and the field of any other key.

    Parameters
    ----------
    config : dict
        The experiment's table (its values fill the controls).
    units : list of str
        The plant's state units.
    input_unit : str
        The plant's input unit.
    on_text : callable
        ``on_text(key, text)``, called on each change of a control made in the page.
    on_free : callable
        ``on_free(text)``, called on each change of the field of other keys.
    """

    def __init__(self, config, units, input_unit, on_text, on_free):
        self.controls: dict[str, ControlWidgets] = {}
        groups: dict[str, list] = {}
        for ctl in controls_for(config, units, input_unit):
            w = ControlWidgets(ctl, value_text(lookup(config, ctl.key)), on_text)
            self.controls[ctl.key] = w
            groups.setdefault(ctl.group, []).append(w.layout)
        self.free = TextAreaInput(value="", rows=6, width=360, name="free",
                                  title="any key, one `dotted.key = value` per line (as --set)",
                                  placeholder="controller.design.q = [10.0, 1.0]\nsimulation.theta_every = 10")
        self.free.on_change("value", lambda a, o, n: on_free(n))
        self.free_message = Div(text="", visible=False, width=360, name="message:free",
                                styles={"color": "#b00020", "font-size": "12px"})
        panels = [TabPanel(child=column(*items), title=g) for g, items in groups.items()]
        panels.append(TabPanel(child=column(self.free, self.free_message), title="other keys"))
        self.tabs = Tabs(tabs=panels, width=390)

    def show(self, config) -> None:
        """Show an experiment's values in the controls, and no message.

        Parameters
        ----------
        config : dict
            The experiment's table, as it was built.
        """
        for k, w in self.controls.items():
            w.error(None)
            w.show(value_text(lookup(config, k)))
        self.free_message.visible = False

    def target(self, key: str | None, free_lines, last_key: str | None) -> str:
        """The control an error message belongs under.

        Parameters
        ----------
        key : str or None
            The dotted key the error names, if any.
        free_lines : list of str
            The lines of the field of other keys.
        last_key : str or None
            The control changed last.

        Returns
        -------
        str
            The key of the control whose key is the longest prefix of ``key``; "free" when a free
            line sets it; else ``last_key``, or "free" when there is none.
        """
        if key:
            best = [k for k in self.controls if key == k or key.startswith(k + ".") or key.startswith(k + "[")]
            if best:
                return max(best, key=len)
            if any(line.split("=", 1)[0].strip() and key.startswith(line.split("=", 1)[0].strip()) for line in free_lines):
                return "free"
        return last_key if last_key else "free"

    def error(self, message: str, target: str) -> None:
        """Show ``message`` under one control (or the field of other keys) and clear the others.

        Parameters
        ----------
        message : str
            The message.
        target : str
            A control's key, or "free".
        """
        for k, w in self.controls.items():
            w.error(message if k == target else None)
        self.free_message.text = html.escape(message) if target == "free" else ""
        self.free_message.visible = target == "free"
