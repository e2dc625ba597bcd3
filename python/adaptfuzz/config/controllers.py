"""``[controller]`` tables -> core controllers.

``type`` = ``adaptive-fuzzy`` (the paper's controller, eq. 14 and 16, on a grid fuzzy system),
``regressor-adaptive`` (Theorem 1), ``hybrid`` (adaptive fuzzy plus a linear term), and the
baselines ``pid``, ``lqr``, ``sliding-mode``, ``feedback-linearization``, ``wang`` (Wang 1994)
and ``swing-up`` (energy swing-up of a cart-pole with a balancing controller). ``adaptive-general``
(a fuzzy system from a file made adaptive) is in `adaptfuzz.config.fis`.

Model-based controllers (lqr, sliding-mode's default b_hat, feedback-linearization, swing-up) are
designed on ``[controller.model]`` (a plant table) when given, else on the experiment's plant:
giving the nominal plant there while the plant table is perturbed is how an experiment states
"plant parameters that differ from the nominal ones the controller was designed on".
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal

import numpy as np

from msgspec import field as msgspec_field

from .. import _core, design
from ..design import linearise, lqr
from ..errors import ConfigError, ParameterError
from .estimators import estimator
from .modifications import modification
from .plants import PlantBuild
from .registry import REGISTRY, register
from .schema import Table, key, nested
from .tables import Context, call_core, construct, table
from . import budgets, values
from .values import number, numbers

__all__ = ["ControllerBuild", "design_table", "grid_fls", "with_b_hat", "ADAPTIVE_FUZZY_KEYS", "DesignTable", "FuzzyTable",
           "AdaptiveFuzzyTable", "TNORMS", "MODIFICATION", "THETA0_SCALE", "SEED"]

#: The t-norms of a grid fuzzy system's rules (the core's names).
TNORMS = ("minimum", "product", "bounded_difference", "drastic_product", "einstein_product", "hamacher_product",
          "nilpotent_minimum")


class DesignTable(Table):
    """The error dynamics e_n' + k_n e_n + .. + k_1 e_1 (eq. 5) and P of A^T P + P A = -Q (eq. 8)."""

    method: Annotated[Literal["poles", "lqr"], key("how the gains are chosen (default poles, lqr when only lqr_q is given)")] = "poles"
    poles: Annotated[list[float], key("the closed-loop poles of the error dynamics, one per tracked state (default all -5)",
                                      unit="1/s")] = []
    q: Annotated[list[float], key("Q = diag(q) of the Lyapunov equation, one per tracked state (default all 1)")] = []
    lqr_q: Annotated[list[float | list[float]], key("the LQR state weight: a diagonal, or a matrix of rows (default all 1)")] = []
    lqr_r: Annotated[float, key("the LQR input weight", gt=0)] = 1.0


class FuzzyTable(Table):
    """The grid fuzzy system: triangular sets on each error, one rule per cell (Fig. 5, Table 1)."""

    sets: Annotated[int | list[int], key("triangular sets per input: a number, or one per input", ge=2)] = 5
    spans: Annotated[list[float], key("the half-width of each input's uniform partition, shoulders beyond (default all 1)",
                                      gt=0)] = []
    breakpoints: Annotated[list[list[float]], key("explicit partitions, one list of peaks per input (instead of sets and "
                                                  "spans)")] = []
    tnorm: Annotated[Literal[TNORMS], key("the t-norm of a rule's premises", noun="t-norm")] = "product"


_GAMMA = Annotated[float | list[float], key("the adaptation gain Gamma = gamma I: a number, or one per rule", gt=0)]
_B_HAT = Annotated[float, key("the estimate of the input gain b (B = [0 .. 0 b_hat]^T)")]
#: Keys that more than one controller's table declares alike (the literature's controllers too).
MODIFICATION = Annotated[dict, nested("modification", "the robust modification of the adaptation law; absent: none")]
_ESTIMATOR = Annotated[dict, nested("estimator", "estimates e_2 .. e_n from the measured e_1; absent: e is measured")]
THETA0_SCALE = Annotated[float, key("theta0 = \"random\": uniform on [-theta0_scale, theta0_scale]", unit="N", ge=0, le=1e300)]
SEED = Annotated[int, key("theta0 = \"random\": the seed of the draw", ge=0)]
_MODEL = Annotated[dict, nested("plant", "the design model (a plant table); absent: the experiment's plant")]


class AdaptiveFuzzyTable(Table):
    """The paper's adaptive fuzzy controller (eq. 14, 16) on a grid fuzzy system."""

    gamma: _GAMMA = 1000.0
    b_hat: _B_HAT = 1.0
    theta0: Annotated[Literal["zeros", "random", "table"] | list[float],
                      key("Theta-hat(0): \"zeros\", \"random\", \"table\" (Table 1 laid out) or one number per rule",
                          unit="N")] = "random"
    theta0_scale: THETA0_SCALE = 0.01
    seed: SEED = 0
    table: Annotated[list[list[float]], key("theta0 = \"table\": the rule table, rows e2, columns e1 (default Table 1)")] = []
    table_scale: Annotated[float, key("theta0 = \"table\": the factor on the table's cells")] = 1.0
    design: Annotated[DesignTable, key("the error dynamics and P")] = {}
    fuzzy: Annotated[FuzzyTable, key("the fuzzy system")] = {}
    modification: MODIFICATION = {}
    estimator: _ESTIMATOR = {}


class RegressorAdaptiveTable(Table):
    """Theorem 1's controller on a known regressor [1, f_1(x_1), .., f_n(x_n)] (docs/theory.md)."""

    functions: Annotated[list[str], key("the f_i the controller assumes (default the companion plant's)")] = []
    gamma: Annotated[float | list[float], key("the adaptation gain: a number, or one per parameter", gt=0)] = 10.0
    b_hat: Annotated[float, key("the estimate of b, nonzero, of its sign")] = 1.0
    theta0: Annotated[Literal["zeros"] | list[float], key("Theta-hat(0): \"zeros\" or [1/b, a_1/b, .., a_n/b]")] = "zeros"
    monitor: Annotated[bool, key("hand the plant's true parameters to the Lyapunov monitor when they match")] = True
    design: Annotated[DesignTable, key("the error dynamics and P")] = {}
    modification: MODIFICATION = {}


class PidTable(Table):
    """PID on the tracking error, with saturation and anti-windup."""

    kp: Annotated[float, key("proportional gain")]
    ki: Annotated[float, key("integral gain")] = 0.0
    kd: Annotated[float, key("derivative gain (on e_2, the error's rate)")] = 0.0
    u_max: Annotated[float, key("the saturation of the output", gt=0)] = math.inf
    tt: Annotated[float, key("anti-windup time constant", unit="s", gt=0)] = 0.1


class LqrTable(Table):
    """LQR on a linearisation of the design model, on the error or on the state."""

    q: Annotated[list[float], key("the state weights, one per tracked state (on = error) or plant state (default all 1)",
                                  ge=0)] = []
    r: Annotated[float, key("the input weight", gt=0)] = 1.0
    on: Annotated[Literal["error", "state"], key("act on the tracking error or on the state minus setpoint")] = "error"
    setpoint: Annotated[list[float], key("on = state: the operating point, one per plant state (default zeros)")] = []
    angles: Annotated[list[int], key("on = state: state indices wrapped after the subtraction (default the plant's angles)")] = []
    feedforward: Annotated[bool, key("on = error: add the model's feedforward on the reference")] = True
    model: _MODEL = {}


class SlidingModeTable(Table):
    """Sliding mode with a boundary layer."""

    # "lambda" is a Python keyword: the field is renamed on the file's side
    lambda_: Annotated[float | list[float], key("the surface's coefficients lambda_1 .. lambda_{n-1}")] = msgspec_field(
        default=5.0, name="lambda")
    k: Annotated[float, key("switching gain", gt=0)] = 30.0
    phi: Annotated[float, key("boundary-layer width", gt=0)] = 0.1
    b_hat: Annotated[float | None, key("estimate of the input gain, of its sign (default the model's linearised gain)")] = None
    model: _MODEL = {}


class FeedbackLinearizationTable(Table):
    """Feedback linearisation of the design model."""

    design: Annotated[DesignTable, key("the error dynamics")] = {}
    model: _MODEL = {}
    b_min: Annotated[float, key("the smallest |b(y)| divided by", gt=0)] = 1e-6


class WangTable(Table):
    """Wang's (1994) stable adaptive fuzzy controller with its supervisory term and projection."""

    centres: Annotated[list[list[float]], key("the Gaussian sets' centres, one list per input (instead of sets, span)")] = []
    widths: Annotated[list[float], key("with centres: one width per input", gt=0)] = []
    sets: Annotated[int, key("Gaussian sets per input, uniform on +-span", ge=2)] = 5
    span: Annotated[list[float], key("the half-width of each input's sets (default all pi/6)", gt=0)] = []
    design: Annotated[DesignTable, key("the error dynamics and P")] = {}
    gamma: Annotated[float, key("the adaptation gain", gt=0)] = 1000.0
    radius: Annotated[float, key("the projection's radius M_theta", unit="N", gt=0)] = 100.0
    f_upper: Annotated[float, key("the bound f^U on |f| of the supervisory term")] = 16.0
    b_lower: Annotated[float, key("the bound b_L on b of the supervisory term", gt=0)] = 1.1
    v_bar: Annotated[float, key("the supervisory term's threshold V-bar")] = 1.0
    theta0: Annotated[Literal["zeros", "random"] | list[float], key("Theta-hat(0): \"zeros\", \"random\" or one number "
                                                                  "per rule", unit="N")] = "zeros"
    theta0_scale: THETA0_SCALE = 0.01
    seed: SEED = 0
    on_error: Annotated[bool, key("the fuzzy system's inputs are the errors (true) or the state (false)")] = False


class HybridTable(AdaptiveFuzzyTable):
    """The adaptive fuzzy controller plus a linear term (kp, kd or an lqr table)."""

    kp: Annotated[float | None, key("the linear term's gain on e_1 (or give [linear])")] = None
    kd: Annotated[float, key("the linear term's gain on e_2")] = 0.0
    linear: Annotated[LqrTable, key("the linear term, an lqr table (instead of kp, kd)")] = {}


class SwingUpTable(Table):
    """Energy swing-up of a cart-pole, handing over to a balancing controller near upright."""

    k_energy: Annotated[float, key("energy gain")] = 30.0
    a_max: Annotated[float, key("bound on the cart acceleration asked for", unit="m/s^2", gt=0)] = 6.0
    kx: Annotated[float, key("cart-centring gain on position")] = 3.0
    kv: Annotated[float, key("cart-centring gain on velocity")] = 3.0
    switch_angle: Annotated[float, key("hand over below this wrapped angle", unit="rad", gt=0)] = 0.5
    release_angle: Annotated[float, key("swing again above this one (>= switch_angle)", unit="rad", gt=0)] = 0.8
    model: Annotated[dict, nested("plant", "the nominal cart-pole (default the experiment's plant)")] = {}
    balance: Annotated[dict, nested("controller", "the balancing controller")]


@dataclass
class ControllerBuild:
    """A controller and what its builder records of the design.

    Parameters
    ----------
    controller : adaptfuzz.controllers.Controller
        The core controller.
    meta : dict, optional
        The design: gains, P, Q, A, E1 weights, the fuzzy system, the true parameters of a
        matched plant (``theta_true``); the figures and `Result.meta` read it.
    """

    controller: Any
    meta: dict = field(default_factory=dict)


def design_table(tbl: dict, path: str, ctx: Context, n: int) -> design.ErrorDynamics:
    """The error dynamics of a ``[controller.design]`` table.

    Gains by pole placement (``poles``, default all at -5) or LQR (``lqr_q``, ``lqr_r``), P from
    ``q`` (default identity). B is designed with b_hat = 1: the gains and P do not depend on it;
    `with_b_hat` gives the controller's own.

    Parameters
    ----------
    tbl : dict
        The design table (``method``, ``poles``, ``q``, ``lqr_q``, ``lqr_r``).
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.
    n : int
        The order of the error dynamics (the number of tracked states).

    Returns
    -------
    adaptfuzz.design.ErrorDynamics
        Gains, A, B, Q and P.

    Raises
    ------
    ConfigError
        When a key is unknown, the method is neither "poles" nor "lqr", or the design fails
        (poles not in the left half-plane, Q not positive definite).
    """
    method = tbl.get("method", "poles" if "poles" in tbl or "lqr_q" not in tbl else "lqr")
    q = numbers(f"{path}.q", tbl["q"], ctx) if "q" in tbl else None
    try:
        if method == "poles":
            poles = numbers(f"{path}.poles", tbl.get("poles", [-5.0] * n), ctx)
            return design.error_dynamics(n, poles=poles, q=q)
        if method == "lqr":
            lq = tbl.get("lqr_q", [1.0] * n)
            lq = numbers(f"{path}.lqr_q", lq, ctx) if not (lq and isinstance(lq[0], list)) else [numbers(f"{path}.lqr_q", r, ctx) for r in lq]
            return design.error_dynamics(n, lqr_q=lq, lqr_r=number(f"{path}.lqr_r", tbl.get("lqr_r", 1.0), ctx), q=q)
    except design.DesignError as exc:
        raise ctx.error(f"{path}.{exc.field}", exc.reason) from None
    except ConfigError:
        raise
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ctx.error(path, f"no design from these values: {' '.join(str(exc).split())}") from None
    raise ctx.error(f"{path}.method", f"unknown method {method!r}; expected 'poles' or 'lqr'")


def with_b_hat(dyn: design.ErrorDynamics, b_hat: float) -> design.ErrorDynamics:
    """``dyn`` with the controller's own input matrix.

    Parameters
    ----------
    dyn : adaptfuzz.design.ErrorDynamics
        Error dynamics designed with b_hat = 1.
    b_hat : float
        The controller's estimate of the input gain (once the core has accepted it).

    Returns
    -------
    adaptfuzz.design.ErrorDynamics
        A copy with B = [0 .. 0 b_hat]^T.
    """
    return dataclasses.replace(dyn, b=design.input_matrix(dyn.gains.size, b_hat))


def grid_fls(tbl: dict, path: str, ctx: Context, n: int):
    """The grid fuzzy system of a ``[controller.fuzzy]`` table.

    Parameters
    ----------
    tbl : dict
        The table: ``sets`` (an integer, or one per input) uniform on ``spans``, or explicit
        ``breakpoints`` (one list per input); ``tnorm`` (default "product").
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.
    n : int
        The number of inputs.

    Returns
    -------
    adaptfuzz.fuzzy.GridFls
        The fuzzy system.

    Raises
    ------
    ConfigError
        When a key is unknown or the core refuses a partition.
    """
    parts = []
    if "breakpoints" in tbl and ("sets" in tbl or "spans" in tbl):
        both = " and ".join(k for k in ("sets", "spans") if k in tbl)
        raise ctx.error(f"{path}.breakpoints", f"conflicts with {both}: breakpoints give the sets themselves; keep one")
    if "breakpoints" in tbl:
        bps = tbl["breakpoints"]
        if not isinstance(bps, list) or len(bps) != n:
            raise ctx.error(f"{path}.breakpoints", f"must be a list of {n} lists (one per input)")
        for i, b in enumerate(bps):
            key = f"{path}.breakpoints[{i}]"
            try:
                parts.append(_core.TriangularPartition(breakpoints=numbers(key, b, ctx)))
            except ParameterError as exc:
                raise ctx.error(key, exc.reason) from None
    else:
        sets = tbl.get("sets", 5)
        sets = [sets] * n if isinstance(sets, int) and not isinstance(sets, bool) else sets
        if not isinstance(sets, list) or len(sets) != n or not all(isinstance(s, int) and not isinstance(s, bool) for s in sets):
            raise ctx.error(f"{path}.sets", f"must be an integer or a list of {n} integers, got {tbl.get('sets')!r}")
        if any(s < 2 for s in sets):
            raise ctx.error(f"{path}.sets", f"must be >= 2, got {min(sets)}")
        budgets.check_rules(sets, f"{path}.sets", ctx)
        spans = numbers(f"{path}.spans", tbl.get("spans", [1.0] * n), ctx, n)
        for i, (s, sp) in enumerate(zip(sets, spans)):
            try:
                parts.append(_core.TriangularPartition.uniform(s, sp))
            except ParameterError as exc:
                key = {"sets": "sets", "span": "spans"}.get(exc.field, exc.field)
                raise ctx.error(f"{path}.{key}[{i}]" if isinstance(tbl.get(key), list) else f"{path}.{key}", exc.reason) from None
    return call_core(_core.GridFls, {"partitions": parts, "tnorm": tbl.get("tnorm", "product")}, path, ctx)


def _theta_table(tbl: dict, path: str, ctx: Context, n: int, rules: int):
    """Theta-hat(0) from a 2-input rule table laid out as the paper's Table 1."""
    if n != 2:
        raise ctx.error(f"{path}.theta0", "a rule table initialises 2-input systems only")
    scale = number(f"{path}.table_scale", tbl.get("table_scale", 1.0), ctx)
    try:
        theta = design.table_to_theta(tbl.get("table", design.TABLE1), scale=scale)
    except design.DesignError as exc:
        raise ctx.error(f"{path}.{exc.field}", exc.reason) from None
    if theta.size != rules:
        raise ctx.error(f"{path}.table", f"has {theta.size} cells but the fuzzy system has {rules} rules")
    return theta


#: The keys of an adaptive-fuzzy table (a hybrid's adaptive part).
ADAPTIVE_FUZZY_KEYS = ["type", *AdaptiveFuzzyTable.__struct_fields__]


@register("controller", "adaptive-fuzzy", AdaptiveFuzzyTable)
def adaptive_fuzzy(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    b_hat = number(f"{path}.b_hat", tbl.get("b_hat", 1.0), ctx)
    dyn = design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n)
    fls = grid_fls(table(tbl, f"{path}.fuzzy", ctx), f"{path}.fuzzy", ctx, n)
    r = fls.n_rules
    theta0 = values.theta0(tbl, path, ctx, r, default="random", kinds=("zeros", "random", "table"),
                           named={"table": lambda: _theta_table(tbl, path, ctx, n, r)})
    gamma = values.number_or_list(f"{path}.gamma", tbl.get("gamma", 1000.0), ctx)
    mod = modification(table(tbl, f"{path}.modification", ctx), f"{path}.modification", ctx)
    est = estimator(table(tbl, f"{path}.estimator", ctx), f"{path}.estimator", ctx)
    c = call_core(_core.AdaptiveFuzzyController, {"fls": fls, "p": dyn.p, "b_hat": b_hat, "gamma": gamma, "theta0": theta0,
                                                   "modification": mod, **({"estimator": est} if est is not None else {})}, path, ctx)
    dyn = with_b_hat(dyn, b_hat)
    return ControllerBuild(c, {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q, "A": dyn.a, "e1_weights": dyn.e1_weights, "fls": fls})


@register("controller", "regressor-adaptive", RegressorAdaptiveTable)
def regressor_adaptive(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    """Theorem 1's controller (docs/theory.md), with the plant's true parameters handed to its
    Lyapunov monitor when the plant is a companion-form plant with the same functions."""
    n = len(pb.tracked)
    plant = pb.plant
    matched = isinstance(plant, _core.CompanionPlant)
    if "functions" in tbl:
        functions = tbl["functions"]
        if not isinstance(functions, list) or not all(isinstance(f, str) for f in functions):
            raise ctx.error(f"{path}.functions", f"must be a list of names, got {functions!r}")
    elif matched:
        functions = list(plant.functions)
    else:
        raise ctx.error(f"{path}.functions", "missing (the plant is not a companion-form plant, so name the f_i the controller assumes)")
    if len(functions) != n:
        raise ctx.error(f"{path}.functions", f"must have {n} names (one per tracked state), got {len(functions)}")
    b_hat = number(f"{path}.b_hat", tbl.get("b_hat", 1.0), ctx)
    if not (np.isfinite(b_hat) and b_hat != 0):
        raise ctx.error(f"{path}.b_hat", f"must be nonzero, with the sign of b, got {b_hat:g}")
    # The error dynamics and P do not depend on b-hat's sign; the core puts the sign into E1.
    dyn = with_b_hat(design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n), abs(b_hat))
    theta0 = values.theta0(tbl, path, ctx, n + 1, default="zeros", kinds=("zeros",), hint=" ([1/b, a_1/b, .., a_n/b])")
    gamma = values.number_or_list(f"{path}.gamma", tbl.get("gamma", 10.0), ctx)
    monitor = values.boolean(f"{path}.monitor", tbl.get("monitor", True), ctx)
    truth = None
    if monitor and matched and list(plant.functions) == list(functions):
        truth = np.asarray(plant.true_parameters)
    mod = modification(table(tbl, f"{path}.modification", ctx), f"{path}.modification", ctx)
    c = call_core(_core.RegressorAdaptiveController, {
        "functions": functions, "gains": dyn.gains, "p": dyn.p, "b_hat": b_hat, "gamma": gamma,
        "theta0": theta0, "modification": mod, "true_parameters": truth}, path, ctx)
    meta = {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q, "A": dyn.a, "e1_weights": np.sign(b_hat) * dyn.e1_weights}
    if truth is not None:
        meta["theta_true"] = truth
    return ControllerBuild(c, meta)


# ---------------------------------------------------------------- baselines

def model(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> PlantBuild:
    """The design model: [controller.model] (a plant table) or the experiment's plant."""
    mt = tbl.get("model")
    if mt is None:
        return pb
    if not isinstance(mt, dict):
        raise ctx.error(f"{path}.model", f"must be a plant table, got {mt!r}")
    return REGISTRY.build("plant", mt, f"{path}.model", ctx)


def _tracked_linearisation(mb: PlantBuild, pb: PlantBuild):
    a, b = linearise(mb.frictionless())
    tr = pb.tracked
    return a[np.ix_(tr, tr)], b[tr]


@register("controller", "pid", PidTable)
def pid(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    return ControllerBuild(construct(_core.Pid, tbl, path, ctx), {})


@register("controller", "lqr", LqrTable)
def lqr_controller(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    on = tbl.get("on", "error")
    mb = model(tbl, path, ctx, pb)
    r = number(f"{path}.r", tbl.get("r", 1.0), ctx)
    if not r > 0:
        raise ctx.error(f"{path}.r", f"must be > 0, got {r:g}")
    if on == "error":
        a, b = _tracked_linearisation(mb, pb)
        n = len(pb.tracked)
        q = numbers(f"{path}.q", tbl.get("q", [1.0] * n), ctx, n)
        ff = None
        chain = np.allclose(a[:-1], np.eye(n)[1:]) and np.allclose(b[:-1], 0.0)
        if tbl.get("feedforward", True) and chain and abs(b[-1, 0]) > 0:
            # x_n' = a . x + b u: u_ff = (x*^(n) - a . x*) / b makes x* a trajectory of the model
            ff = np.concatenate([-a[-1] / b[-1, 0], [1.0 / b[-1, 0]]])
        setpoint = None
        angles = []
    elif on == "state":
        n = mb.plant.dim
        setpoint = numbers(f"{path}.setpoint", tbl.get("setpoint", [0.0] * n), ctx, n)
        smooth = mb.frictionless()   # drops LuGre states too: their gains are 0
        m = smooth.dim
        a, b = linearise(smooth, setpoint[:m])
        q = numbers(f"{path}.q", tbl.get("q", [1.0] * m), ctx, m)
        angles = tbl.get("angles", list(mb.angles))
        ff = None
    else:
        raise ctx.error(f"{path}.on", f"must be 'error' or 'state', got {on!r}")
    if any(v < 0 for v in q):
        raise ctx.error(f"{path}.q", f"must be >= 0, got {q}")
    try:
        gains = lqr(a, b, q, r)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ctx.error(f"{path}.q", f"no stabilising Riccati solution on the linearisation: {exc}") from None
    if on == "state" and len(gains) < len(setpoint):
        gains = np.concatenate([gains, np.zeros(len(setpoint) - len(gains))])
    kw = {"gains": gains, "setpoint": setpoint, "angles": angles, "feedforward": ff}
    c = call_core(_core.Lqr, kw, path, ctx)
    return ControllerBuild(c, {"gains": gains, "A": a, "B": b})


@register("controller", "sliding-mode", SlidingModeTable)
def sliding_mode(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    if "b_hat" in tbl:
        b_hat = number(f"{path}.b_hat", tbl["b_hat"], ctx)
    else:
        _, b = _tracked_linearisation(model(tbl, path, ctx, pb), pb)
        b_hat = float(b[-1, 0])
        if b_hat == 0:
            raise ctx.error(f"{path}.b_hat", "missing, and the model's linearised input gain on the last tracked state is 0 "
                            "(the input does not act on it directly): give b_hat")
    lam = tbl.get("lambda", 5.0)
    lam = numbers(f"{path}.lambda", lam, ctx) if isinstance(lam, list) else [number(f"{path}.lambda", lam, ctx)]
    kw = {"lambda_": lam, "k": number(f"{path}.k", tbl.get("k", 30.0), ctx), "phi": number(f"{path}.phi", tbl.get("phi", 0.1), ctx),
          "b_hat": b_hat}
    try:
        c = _core.SlidingMode(**kw)
    except ParameterError as exc:
        raise ctx.error(f"{path}.{exc.field}", exc.reason) from None
    return ControllerBuild(c, {"b_hat": b_hat})


@register("controller", "feedback-linearization", FeedbackLinearizationTable)
def feedback_linearization(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n)
    mb = model(tbl, path, ctx, pb)
    c = call_core(_core.FeedbackLinearization, {"model": mb.plant, "gains": dyn.gains, "state": pb.tracked[-1],
                                                "b_min": number(f"{path}.b_min", tbl.get("b_min", 1e-6), ctx)}, path, ctx)
    return ControllerBuild(c, {"gains": dyn.gains})


@register("controller", "wang", WangTable)
def wang(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    if "centres" in tbl and ("sets" in tbl or "span" in tbl):
        both = " and ".join(k for k in ("sets", "span") if k in tbl)
        raise ctx.error(f"{path}.centres", f"conflicts with {both}: centres give the sets themselves; keep one")
    if "centres" in tbl:
        if not isinstance(tbl["centres"], list):
            raise ctx.error(f"{path}.centres", f"must be a list of lists (one per input), got {tbl['centres']!r}")
        centres = [numbers(f"{path}.centres[{i}]", c, ctx) for i, c in enumerate(tbl["centres"])]
        budgets.check_rules([len(c) for c in centres], f"{path}.centres", ctx)
        if "widths" not in tbl:
            raise ctx.error(f"{path}.widths", "missing (one width per input)")
        widths = numbers(f"{path}.widths", tbl["widths"], ctx, len(centres))
    else:
        sets = tbl.get("sets", 5)
        span = numbers(f"{path}.span", tbl.get("span", [math.pi / 6] * n), ctx, n)
        if not isinstance(sets, int) or isinstance(sets, bool) or sets < 2:
            raise ctx.error(f"{path}.sets", f"must be an integer >= 2, got {sets!r}")
        budgets.check_rules([sets] * n, f"{path}.sets", ctx)
        centres = [list(np.linspace(-s, s, sets)) for s in span]
        widths = [s / (sets - 1) for s in span]  # half the spacing: pi/24 for 5 sets on +-pi/6 (Wang)
    dyn = design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n)
    rules = int(np.prod([len(c) for c in centres]))
    theta0 = values.theta0(tbl, path, ctx, rules, default="zeros")
    kw = {"centres": centres, "widths": widths, "p": dyn.p, "gains": dyn.gains,
          "gamma": number(f"{path}.gamma", tbl.get("gamma", 1000.0), ctx),
          "radius": number(f"{path}.radius", tbl.get("radius", 100.0), ctx),
          "f_upper": number(f"{path}.f_upper", tbl.get("f_upper", 16.0), ctx),
          "b_lower": number(f"{path}.b_lower", tbl.get("b_lower", 1.1), ctx),
          "v_bar": number(f"{path}.v_bar", tbl.get("v_bar", 1.0), ctx),
          "theta0": theta0, "on_error": values.boolean(f"{path}.on_error", tbl.get("on_error", False), ctx)}
    c = call_core(_core.WangController, kw, path, ctx)
    return ControllerBuild(c, {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q})


@register("controller", "hybrid", HybridTable)
def hybrid(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    if "estimator" in tbl:
        # the linear term reads the measured state: an estimate inside the fuzzy part alone would
        # leave it on the unmeasured velocity
        raise ctx.error(f"{path}.estimator", "the hybrid's linear term reads the measured state; use type = \"adaptive-fuzzy\" with an estimator")
    inner = adaptive_fuzzy({k: v for k, v in tbl.items() if k in ADAPTIVE_FUZZY_KEYS}, path, ctx, pb)
    if "linear" in tbl:
        lt = tbl["linear"]
        if not isinstance(lt, dict):
            raise ctx.error(f"{path}.linear", "must be an lqr table")
        lin = lqr_controller({"type": "lqr", **lt}, f"{path}.linear", ctx, pb).controller
    else:
        if "kp" not in tbl:
            raise ctx.error(f"{path}.kp", "missing (or give a [linear] lqr table)")
        lin = call_core(_core.Lqr, {"gains": [number(f"{path}.kp", tbl["kp"], ctx), number(f"{path}.kd", tbl.get("kd", 0.0), ctx)]},
                        path, ctx)
    c = call_core(_core.Hybrid, {"adaptive": inner.controller, "linear": lin}, path, ctx)
    return ControllerBuild(c, inner.meta)


@register("controller", "swing-up", SwingUpTable)
def swing_up(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    keys = ["type", "k_energy", "a_max", "kx", "kv", "switch_angle", "release_angle", "model", "balance"]
    mb = model(tbl, path, ctx, pb)
    if not mb.has_cart:
        raise ctx.error(f"{path}.model" if "model" in tbl else "plant.type", "swing-up needs a cartpole plant")
    bt = table(tbl, f"{path}.balance", ctx, required=True)
    bal = REGISTRY.build("controller", bt, f"{path}.balance", ctx, pb)
    kw = {k: number(f"{path}.{k}", tbl[k], ctx) for k in keys[1:7] if k in tbl and k != "model"}
    c = call_core(_core.SwingUp, {"model": mb.plant, "balance": bal.controller, **kw}, path, ctx)
    return ControllerBuild(c, dict(bal.meta))
