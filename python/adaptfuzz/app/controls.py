"""The controls of the app: which experiment keys it offers, with their meaning, unit and range.

A control edits one dotted key of the experiment. Its text is read exactly as ``adaptfuzz run
--set KEY=TEXT`` reads it (a TOML value; a bare word is a string), so a value means and fails the
same way in the app and on the command line. An empty text leaves the experiment's own value.

Which keys a table takes, and the entries of a choice, come from the tables' declaration
(`adaptfuzz.config.schema`); this module adds only how the page presents a key (its label and a
slider's range).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import msgspec.inspect as mi

from ..config.documents import SimulationTable
from ..config.registry import REGISTRY
from ..config.schema import Field, choices, fields

__all__ = ["Control", "controls_for", "value_text", "lookup"]

#: Robust modifications of the adaptation law (docs/theory.md) with starting parameters.
MODIFICATION_TEMPLATES: dict[str, str] = {
    "none (pure gradient law)": '{type = "none"}',
    "projection on a ball": '{type = "projection", radius = 100.0}',
    "box projection": '{type = "box", lower = -100.0, upper = 100.0}',
    "sigma": '{type = "sigma", sigma = 0.01}',
    "switching sigma": '{type = "switching-sigma", sigma = 0.01, threshold = 100.0}',
    "e-modification": '{type = "e-modification", nu = 0.01}',
    "dead zone": '{type = "dead-zone", width = 0.001, tau_f = 0.0}',
}
SIGNAL_TEMPLATES: dict[str, str] = {
    "sine": '{type = "sine", amplitude = 0.5, omega = 1.0}',
    "step": '{type = "step", time = 1.0, after = 0.5}',
    "constant": '{type = "constant", value = 0.0}',
    "sine + step": '{type = "sum", parts = [{type = "sine", amplitude = 0.5, omega = 2.0}, {type = "step", time = 10.0, after = 0.5}]}',
}


def _declared(table: dict, kind: str) -> dict[str, Field]:
    """The declared keys of a table of a registered kind (by its ``type``), or {}."""
    schema = REGISTRY.schema(kind, table.get("type", REGISTRY.default_type(kind))) if isinstance(table.get("type", ""), str) else None
    return {f.name: f for f in fields(schema)} if schema is not None else {}


def _sub(f: Field | None) -> dict[str, Field]:
    """The declared keys of a sub-table key (``design``, ``fuzzy``)."""
    if f is None or not isinstance(f.type, mi.StructType):
        return {}
    return {g.name: g for g in fields(f.type.cls)}


@dataclass
class Control:
    """One experiment key in the app: what it means and how it is edited.

    Parameters
    ----------
    key : str
        The dotted key of the experiment (``controller.gamma``).
    label : str
        What the key means, as the page names it.
    unit : str, optional
        Its unit (``"rad/s"``); empty for a dimensionless value (default).
    kind : str, default "number"
        "number" or "integer" (a field, with a slider when ``low`` and ``high`` are given),
        "list" or "table" (a field holding a TOML value), or "choice" (a menu of ``options``).
    low, high : float, optional
        The slider's range, in ``unit``. The field takes any value and the experiment's
        validation decides; `controls_for` widens the range to hold the experiment's own value.
    log : bool, default False
        Put the slider on a log scale (``low`` must then be > 0).
    options : tuple of str, optional
        The entries of a "choice".
    group : str, optional
        The tab the control sits in ("controller", "plant", "signals", "loop").
    hint : str, optional
        A note on the value it takes.
    extra : dict, optional
        ``"templates"``: name to TOML value that a menu fills the field with;
        ``"placeholder"``: the text an empty field shows (default "default").
    """

    key: str
    label: str
    unit: str = ""
    kind: str = "number"
    low: float | None = None
    high: float | None = None
    log: bool = False
    options: tuple[str, ...] = ()
    group: str = ""
    hint: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def title(self) -> str:
        unit = f" [{self.unit}]" if self.unit else ""
        rng = ""
        if self.low is not None and self.high is not None:
            rng = f", {_fmt(self.low)} .. {_fmt(self.high)}" + (" (log)" if self.log else "")
        return f"{self.label}{unit}{rng}  ({self.key})"


def _fmt(v: float) -> str:
    return f"{v:g}"


def lookup(config: dict, key: str):
    """The value at a dotted key of a configuration.

    Parameters
    ----------
    config : dict
        A configuration, as `adaptfuzz.Experiment.config` holds it.
    key : str
        A dotted key (``plant.friction.fc``); its parts name nested tables.

    Returns
    -------
    object or None
        The value, or None when a part of the key is absent or names no table.

    Examples
    --------
    >>> from adaptfuzz.app.controls import lookup
    >>> lookup({"plant": {"mc": 1.0}}, "plant.mc"), lookup({"plant": {"mc": 1.0}}, "plant.l")
    (1.0, None)
    """
    node = config
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def value_text(value) -> str:
    """A configuration value as the text of a field, which reads back as the same value.

    The text is a TOML value as ``--set`` reads it: a string is written bare (a bare word reads
    as a string), a float keeps its digits (``repr``; ``inf``, ``-inf``, ``nan``), a list or a
    table is written inline with its strings quoted.

    Parameters
    ----------
    value : object
        A value of a configuration, or None.

    Returns
    -------
    str
        The text; empty for None (an empty field keeps the experiment's own value).

    Examples
    --------
    >>> from adaptfuzz.app.controls import value_text
    >>> value_text(0.1), value_text([-5, -5.0]), value_text({"type": "sine", "omega": 1.0})
    ('0.1', '[-5, -5.0]', '{type = "sine", omega = 1.0}')
    """
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("inf" if value > 0 else ("-inf" if value < 0 else "nan"))
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list):
        return "[" + ", ".join(_inline(v) for v in value) + "]"
    if isinstance(value, dict):
        return _inline(value)
    return str(value)


def _inline(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_inline(v)}" for k, v in value.items()) + "}"
    return value_text(value)


_MODE = next(f for f in fields(SimulationTable) if f.name == "mode")


def _units(config: dict, plant_units: list[str], input_unit: str) -> dict[str, str]:
    u1 = plant_units[0] if plant_units else ""
    return {"x1": u1, "lists": ", ".join(plant_units), "u": input_unit}


def controls_for(config: dict, state_units: list[str], input_unit: str) -> list[Control]:
    """The controls offered for an experiment: the keys that matter for its plant, controller,
    signals and loop.

    Keys the experiment does not set are offered too where they apply (their field is empty and
    the default holds until a value is typed). A slider's range is widened to hold the
    experiment's own value.

    Parameters
    ----------
    config : dict
        The experiment's configuration (`adaptfuzz.Experiment.config`).
    state_units : list of str
        The unit of each plant state, in order; the first is that of the reference and the
        settling band, all of them name the units of the spans, x(0) and the sensor settings.
    input_unit : str
        The unit of the plant input u (of the saturation and rate limit).

    Returns
    -------
    list of Control
        The controls, by group: controller, plant, signals, loop.
    """
    u = _units(config, state_units, input_unit)
    out: list[Control] = []
    ctl = config.get("controller", {}) if isinstance(config.get("controller"), dict) else {}
    cf = _declared(ctl, "controller")
    # an adaptive law's table: its consequents and the filtered error's gain (Wang's has its own bounds instead)
    fuzzy_law = "theta0" in cf and "b_hat" in cf and "design" in cf and "functions" not in cf

    g = "controller"
    if "gamma" in cf and "functions" not in cf:
        out.append(Control("controller.gamma", "adaptation gain gamma (Gamma = gamma I)", "", "number", 1.0, 1e5, True, group=g))
    if fuzzy_law:
        out.append(Control("controller.b_hat", "input gain estimate b_hat", "", "number", 0.05, 20.0, True, group=g))
    if "theta0_scale" in cf and "table" in cf:
        out.append(Control("controller.theta0", "Theta-hat(0)", "", "choice", options=choices(cf["theta0"]), group=g))
        out.append(Control("controller.theta0_scale", "Theta-hat(0) random scale", u["u"], "number", 0.0, 1.0, group=g))
        out.append(Control("controller.seed", "Theta-hat(0) seed", "", "integer", group=g))
    df = _sub(cf.get("design"))
    if df and "functions" not in cf and "model" not in cf:
        design = ctl.get("design", {}) if isinstance(ctl.get("design"), dict) else {}
        if "lqr_q" in design or design.get("method") == "lqr":
            out.append(Control("controller.design.lqr_q", "LQR state weights", "", "list", group=g,
                               hint="one weight per error state, or a matrix"))
            out.append(Control("controller.design.lqr_r", "LQR input weight", "", "number", 1e-4, 1e2, True, group=g))
        else:
            out.append(Control("controller.design.poles", "error-dynamics poles (eq. 5)", df["poles"].unit, "list", group=g,
                               hint="negative reals, one per error state, e.g. [-5, -5]"))
        out.append(Control("controller.design.q", "Q = diag(q) of A^T P + P A = -Q (eq. 8)", "", "list", group=g))
    ff = _sub(cf.get("fuzzy"))
    if ff:
        out.append(Control("controller.fuzzy.sets", "fuzzy sets per input", "", "integer", 2, 15, group=g))
        out.append(Control("controller.fuzzy.spans", "input spans (e1, e2, ..)", u["lists"], "list", group=g,
                           hint="half-width of each input's partition; shoulders beyond"))
        out.append(Control("controller.fuzzy.tnorm", "t-norm", "", "choice", options=choices(ff["tnorm"]), group=g))
    for k, label, hi in (("kp", "linear term kp", 200.0), ("kd", "linear term kd", 50.0)):
        if k in cf and "linear" in cf:
            out.append(Control(f"controller.{k}", label, cf[k].unit, "number", 0.0, hi, group=g))
    if "radius" in cf:
        out.append(Control("controller.radius", "projection radius |Theta-hat|", "", "number", 1.0, 1e4, True, group=g))
    if "modification" in cf and "gamma" in cf and "functions" not in cf:
        out.append(Control("controller.modification", "robust modification (table)", "", "table", group=g,
                           hint="pick a kind to fill in its parameters, then edit them",
                           extra={"templates": MODIFICATION_TEMPLATES, "placeholder": "none: the pure gradient law"}))

    g = "plant"
    plant = config.get("plant", {}) if isinstance(config.get("plant"), dict) else {}
    pf = _declared(plant, "plant")
    masses = {"mc": ("cart mass mc", 0.1, 10.0), "mp": ("pole mass mp", 0.01, 2.0),
              "l": ("pole half-length l", 0.05, 2.0), "g": ("gravity g", 0.0, 20.0)}
    for k, (label, lo, hi) in masses.items():
        if k in pf:
            out.append(Control(f"plant.{k}", label, pf[k].unit, "number", lo, hi, group=g))
    for fk in (f.name for f in pf.values() if f.kind == "friction"):
        if isinstance(plant.get(fk), dict) or (fk == "friction" and plant.get("type") == "pendulum"):
            linear = fk == "wheel_friction"
            fu, vu = ("N", "m/s") if linear else ("N m", "rad/s")
            name = fk.replace("_", " ")
            out += [Control(f"plant.{fk}.fc", f"{name}: Coulomb fc", fu, "number", 0.0, 0.5, group=g),
                    Control(f"plant.{fk}.fv", f"{name}: viscous fv", f"{fu} s/{vu.split('/')[0]}", "number", 0.0, 0.5, group=g),
                    Control(f"plant.{fk}.fs", f"{name}: static excess fs", fu, "number", 0.0, 0.5, group=g),
                    Control(f"plant.{fk}.vs", f"{name}: Stribeck velocity vs", vu, "number", 0.001, 1.0, True, group=g)]

    g = "signals"
    ref = config.get("reference", {}) if isinstance(config.get("reference"), dict) else {}
    if ref.get("type") == "sine":
        out += [Control("reference.amplitude", "reference amplitude", u["x1"], "number", 0.0, 1.5, group=g),
                Control("reference.omega", "reference frequency omega", "rad/s", "number", 0.0, 10.0, group=g)]
    elif ref.get("type") == "constant":
        out.append(Control("reference.value", "reference value", u["x1"], "number", -1.5, 1.5, group=g))
    elif ref.get("type") == "step":
        out += [Control("reference.time", "reference step time", "s", "number", 0.0, 20.0, group=g),
                Control("reference.after", "reference after the step", u["x1"], "number", -1.5, 1.5, group=g)]
    out.append(Control("reference", "reference signal (table)", "", "table", group=g,
                       hint='e.g. {type = "sine", amplitude = "pi/6", omega = 1.0}', extra={"templates": SIGNAL_TEMPLATES}))
    out.append(Control("disturbance", "disturbance (table)", "", "table", group=g,
                       hint='added to the last state\'s derivative; {type = "constant", value = 0.0} for none',
                       extra={"templates": SIGNAL_TEMPLATES}))
    out.append(Control("initial.x0", "initial state x(0)", u["lists"], "list", group=g))

    g = "loop"
    out += [Control("sensor.noise_std", "measurement noise std per state", u["lists"], "list", group=g),
            Control("sensor.quantum", "measurement quantum per state", u["lists"], "list", group=g),
            Control("sensor.seed", "noise seed", "", "integer", group=g),
            Control("actuator.saturation", "actuator saturation |u| <=", u["u"], "number", 0.5, 1000.0, True, group=g,
                    extra={"placeholder": "none"}),
            Control("actuator.rate_limit", "actuator rate limit", f"{u['u']}/s", "number", 1.0, 1e6, True, group=g),
            Control("actuator.delay", "actuator delay", "control periods", "integer", 0, 50, group=g),
            Control("simulation.ts", "control period Ts", "s", "number", 1e-4, 0.05, True, group=g),
            Control("simulation.substeps", "RK4 steps per period", "", "integer", 1, 20, group=g),
            Control("simulation.t_end", "duration", "s", "number", 1.0, 60.0, group=g),
            Control("simulation.mode", "time mode", "", "choice", options=choices(_MODE), group=g),
            Control("metrics.steady_from", "steady window from", "s", "number", 0.0, 30.0, group=g),
            Control("metrics.settling_band", "settling band |e1| <=", u["x1"], "number", 1e-4, 0.1, True, group=g)]
    for c in out:  # a slider's range holds the experiment's own value
        v = lookup(config, c.key)
        if c.low is None or isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            continue
        if v > c.high:
            c.high = float(2 * v if c.log else v + 0.5 * (v - c.low))
        if v < c.low and not (c.log and v <= 0):
            c.low = float(v / 2 if c.log else v - 0.5 * (c.high - v))
    return out
