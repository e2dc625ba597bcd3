"""Embedded C export of the adaptive fuzzy controller (docs/export.md).

``export_c(experiment_or_controller, out_dir, prefix="afz")`` writes ``<prefix>.h`` and
``<prefix>.c``: C99, no allocation, no globals but ``static const`` tables, a state struct the caller
owns (Theta-hat), and three functions that reproduce the core's sampled-data step
(crates/core/src/control/adaptive_fuzzy.rs ``step``) operation for operation, so that a C compiler
without floating-point contraction (the default of ``-std=c99``) gives the core's numbers bit for bit.

Every number comes from the core objects' getters (``controller.fls.partitions[i].breakpoints``,
``controller.p``, ``b_hat``, ``gamma``, ``theta0``, ``modification``); this module gathers them and
the templates ``templates/controller.h`` and ``templates/controller.c`` (with ``adaptive_law.c``,
``estimator.c`` and ``tnorms/``) print them.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from ..errors import ExportError
from .render import render, template_names

__all__ = ["export_c", "ExportError", "TNORMS", "MODIFICATIONS", "TUNABLE", "check_prefix", "controller_of", "estimator_of"]

#: The t-norms the export supports (every t-norm of ``GridFls``): the product, and one C expression in a
#: and b per file of templates/tnorms/ (the operations of crates/core/src/fuzzy/norm.rs).
TNORMS = ("product", *template_names("tnorms"))
#: The modifications of the adaptation law the export supports (the filtered dead zone, tau_f > 0, is refused).
MODIFICATIONS = ("none", "projection", "box", "sigma", "switching-sigma", "e-modification", "dead-zone")
#: Settings of each modification that ``tunable=True`` moves into the state struct (``lower`` and ``upper``
#: hold one value per rule, the others one value).
TUNABLE = {"none": (), "projection": ("radius",), "box": ("lower", "upper"), "sigma": ("sigma",),
           "switching-sigma": ("sigma", "threshold"), "e-modification": ("nu",), "dead-zone": ("width",)}

_C_KEYWORDS = set("""auto break case char const continue default do double else enum extern float for goto if inline int
long register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while _Bool
_Complex _Imaginary""".split())


def check_prefix(prefix) -> str:
    """Check the name prefix of the generated C.

    Parameters
    ----------
    prefix : str
        The prefix of every generated name.

    Returns
    -------
    str
        ``prefix``, when it is a C identifier that is neither a keyword nor reserved.

    Raises
    ------
    ExportError
        Otherwise.
    """
    if not isinstance(prefix, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", prefix):
        raise ExportError("prefix", f"{prefix!r} is not a C identifier (letters, digits and _, not starting with a digit)")
    if prefix in _C_KEYWORDS or prefix.startswith("__") or re.match(r"_[A-Z]", prefix):
        raise ExportError("prefix", f"{prefix!r} is a C keyword or a name reserved to the implementation")
    return prefix


class _Real:
    """Literals and maths functions of the chosen floating type."""

    def __init__(self, real: str):
        if real not in ("double", "float"):
            raise ExportError("real", f"must be 'double' or 'float', got {real!r}")
        self.name = real
        self.f = "f" if real == "float" else ""

    def lit(self, x: float) -> str:
        x = float(x)
        if math.isinf(x):
            return ("-" if x < 0 else "") + ("HUGE_VALF" if self.f else "HUGE_VAL")
        if math.isnan(x):
            raise ExportError("constant", "a constant is NaN")
        s = f"{x:.9g}" if self.f else f"{x:.17g}"
        if not any(ch in s for ch in ".e"):
            s += ".0"
        return s + self.f

    def rows(self, rows) -> str:
        """One line per row (the breakpoints of one input)."""
        lines = [", ".join(self.lit(v) for v in np.asarray(row, dtype=float)) for row in rows]
        return "{\n    " + ",\n    ".join(lines) + "\n}"

    def table(self, values, per_line: int = 4) -> str:
        items = [self.lit(v) for v in np.asarray(values, dtype=float).ravel()]
        lines = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
        return "{\n    " + ",\n    ".join(lines) + "\n}"


def controller_of(obj):
    """The controller to export, and what is known of it.

    Parameters
    ----------
    obj : Experiment or AdaptiveFuzzyController
        An experiment (its controller and control period) or a controller.

    Returns
    -------
    controller : AdaptiveFuzzyController
        The controller.
    ts : float or None
        The control period, s (None for a bare controller).
    source : str
        A description of where it came from, for the generated comment.
    """
    built = getattr(obj, "built", None)
    if built is not None:
        c = built.controller.controller
        return c, float(built.settings.ts), f"experiment {obj.name!r} ({obj.source or 'Python'})"
    return obj, None, "a controller object"


def _modification(c):
    m = c.modification
    kind, settings = m.kind, dict(m.settings)
    if kind == "dead-zone" and settings["tau_f"] > 0:
        raise ExportError("controller.modification", f"the filtered dead zone (dead-zone with tau_f = {settings['tau_f']:g} > 0) is not "
                                                     f"supported by the C export; supported: {', '.join(MODIFICATIONS)} (dead-zone with tau_f = 0)")
    if kind not in MODIFICATIONS:
        raise ExportError("controller.modification", f"{kind!r} is not supported by the C export; supported: {', '.join(MODIFICATIONS)}")
    return kind, settings


def estimator_of(c):
    """The controller's error estimator as the export prints it.

    A high-gain observer's condition Ts < epsilon is checked by the generated step, as by the
    core's (an experiment file is refused earlier, when it is read).

    Parameters
    ----------
    c : AdaptiveFuzzyController
        The controller.

    Returns
    -------
    tuple or None
        None without an estimator; ``("difference", tau)`` or ``("high-gain", epsilon, gains)``
        with the observer's gains alpha_i / epsilon^i as the core computed them.
    """
    est = getattr(c, "estimator", None)
    if est is None:
        return None
    settings = dict(est.settings)
    if est.kind == "difference":
        return ("difference", float(settings["tau"]))
    return ("high-gain", float(settings["epsilon"]), [float(g) for g in np.asarray(c.estimator_gains, dtype=float)])


def export_c(experiment_or_controller, out_dir, prefix: str = "afz", *, real: str = "double", tunable: bool = False) -> list[Path]:
    """Write ``<prefix>.h`` and ``<prefix>.c`` for the adaptive fuzzy controller into ``out_dir``.

    Parameters
    ----------
    experiment_or_controller : Experiment or AdaptiveFuzzyController
        A built experiment (its controller and control period Ts) or the controller itself.
    out_dir : path
        Created if missing.
    prefix : str
        A C identifier prefixed to every exported name (``<prefix>_step``, ``<prefix>_state``,
        ``<PREFIX>_N_RULES``) so that several exported controllers link into one program.
    real : {"double", "float"}
        The floating type of the generated code; only "double" reproduces the core exactly.
    tunable : bool
        False (the default): b_hat, Gamma and the modification's settings are ``static const``.
        True: they are fields of ``<prefix>_state`` (``b_hat``, ``gamma[]`` and the names of
        ``TUNABLE[kind]``), set to the design's values by ``<prefix>_init`` and changeable between
        steps; the arithmetic is the same, so the numbers are too.

    Returns
    -------
    list of Path
        The header and the source file.

    Raises
    ------
    ExportError
        A controller other than the adaptive fuzzy one, an unsupported modification (the filtered
        dead zone), a prefix that is not a C identifier, or a bad ``real``.
    """
    prefix = check_prefix(prefix)
    r = _Real(real)
    c, ts, origin = controller_of(experiment_or_controller)
    if type(c).__name__ != "AdaptiveFuzzyController":
        raise ExportError("controller", f"the C export takes the adaptive fuzzy controller (type = \"adaptive-fuzzy\"), got {type(c).__name__}")
    fls = c.fls
    tnorm = fls.tnorm
    if tnorm not in TNORMS:
        raise ExportError("controller.fuzzy.tnorm", f"{tnorm!r} is not supported by the C export; supported: {', '.join(TNORMS)}")
    kind, settings = _modification(c)
    n, n_rules = int(fls.n_inputs), int(fls.n_rules)
    if n_rules >= 2**31:
        raise ExportError("controller.fuzzy", f"{n_rules} rules do not fit the generated code's int indices")
    parts = fls.partitions
    bps = [np.asarray(p.breakpoints, dtype=float) for p in parts]
    unif = [p.uniform_cell for p in parts]
    strides = [1] * n
    for k in range(n - 2, -1, -1):
        strides[k] = strides[k + 1] * len(bps[k + 1])
    est = estimator_of(c)
    P = prefix.upper()
    values = dict(
        prefix=prefix, P=P, R=f"{prefix}_real", N=f"{P}_N_INPUTS", real=r.name, f=r.f, n=n, n_rules=n_rules,
        corners=1 << n, ts=ts, origin=origin, tnorm=tnorm, product=tnorm == "product", kind=kind, settings=settings,
        tunable=tunable, per_rule=_PER_RULE, modification_fields=TUNABLE[kind],
        tunable_fields=("b_hat", "gamma", *TUNABLE[kind]), ZERO=r.lit(0.0), ONE=r.lit(1.0), TWO=r.lit(2.0),
        lit=r.lit, table=r.table, rows=r.rows, ints=_ints,
        breakpoints=bps, first=np.cumsum([0] + [len(b) for b in bps[:-1]]).tolist(), sets=[len(b) for b in bps],
        uniform=[1 if u is not None else 0 for u in unif], x0=[u[0] if u is not None else 0.0 for u in unif],
        inv_dx=[u[1] if u is not None else 0.0 for u in unif], strides=strides,
        p_row=np.asarray(c.p, dtype=float).reshape(n, n)[n - 1], b_hat=float(c.b_hat),
        gamma=np.asarray(c.gamma, dtype=float), theta0=np.asarray(c.theta0, dtype=float),
        est=est is not None, **_estimator_values(est))
    from ..version import __version__ as version  # noqa: PLC0415

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{prefix}.h", out / f"{prefix}.c"]
    paths[0].write_text(render("controller.h", version=version, **values))
    paths[1].write_text(render("controller.c", **values))
    return paths


#: The settings that hold one value per rule (the others hold one value).
_PER_RULE = ("gamma", "lower", "upper")


def _ints(values) -> str:
    return "{" + ", ".join(str(int(x)) for x in values) + "}"


def _estimator_values(est) -> dict:
    """What the templates print of the error estimator (`estimator_of`)."""
    if est is None:
        return {"est_kind": None, "est_words": ""}
    if est[0] == "difference":
        return {"est_kind": "difference", "est_tau": est[1], "est_words": f"a filtered difference, tau = {est[1]:g} s"}
    return {"est_kind": "high-gain", "est_eps": est[1], "est_gain": est[2], "est_words": f"a high-gain observer, epsilon = {est[1]:g} s"}
