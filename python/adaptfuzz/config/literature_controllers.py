"""``[controller]`` tables of the adaptive-control literature's controllers -> core controllers.

``type`` = ``mrac`` (model reference adaptive control, Lyapunov rule, sigma-modification and
projection), ``l1`` (L1 adaptive control), ``rbf-nn`` (Sanner & Slotine's Gaussian network),
``wang-indirect`` (Wang's indirect adaptive fuzzy controller) or ``observer-fuzzy`` (output
feedback through an observer of the error). Each designs its error dynamics (or reference model)
from ``[controller.design]`` as the paper's controller does (`design_table`: poles, Q).

Grid keys of the Gaussian controllers: ``centres`` and ``widths`` (one list and one width per
input), or ``sets`` (default 5) uniform on +-``span`` (one per input) with widths equal to the
spacing, so that neighbouring sets cross at exp(-1/4).

Each table is declared (type, unit, default, range and description of every key) by the class
registered with its builder.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from msgspec import field as msgspec_field

from .. import _core
from . import budgets, values
from .controllers import MODIFICATION, SEED, THETA0_SCALE, ControllerBuild, DesignTable, design_table
from .modifications import modification
from .plants import PlantBuild
from .registry import register
from .schema import Table, key
from .tables import Context, call_core, table
from .values import number, numbers

__all__ = ["MracTable", "L1Table", "RbfNetworkTable", "WangIndirectTable", "ObserverFuzzyTable"]

_DESIGN = Annotated[DesignTable, key("the error dynamics (reference model) and P")]
_GAMMA = Annotated[float | list[float], key("the adaptation rate: a number, or one per parameter", gt=0)]
_B_SIGN = Annotated[float, key("the sign of the input gain, 1 or -1")]
_CENTRES = Annotated[list[list[float]], key("the Gaussian sets' centres, one list per input (instead of sets, span)")]
_WIDTHS = Annotated[list[float], key("with centres: one width per input", gt=0)]
_SETS = Annotated[int, key("Gaussian sets per input, uniform on +-span, their widths the spacing", ge=2)]


def _span(default: str):
    return Annotated[list[float], key(f"the half-width of each input's sets (default {default})", gt=0)]


class _GridTable(Table):
    """The Gaussian grid keys of a network or fuzzy controller (see the module's docstring)."""

    centres: _CENTRES = []
    widths: _WIDTHS = []
    sets: _SETS = 5


class MracTable(Table):
    """Model reference adaptive control: the Lyapunov rule on [K_x, K_r], sigma-modification and projection."""

    gamma: _GAMMA = 10.0
    theta0: Annotated[Literal["zeros"] | list[float], key("Theta-hat(0): \"zeros\" or [K_x, K_r], n + 1 numbers")] = "zeros"
    b_sign: _B_SIGN = 1.0
    sigma: Annotated[float, key("the leakage (0: none)", ge=0)] = 0.0
    radius: Annotated[float, key("the projection radius (inf: none)", gt=0)] = math.inf
    design: _DESIGN = {}


class L1Table(Table):
    """L1 adaptive control (Hovakimyan & Cao): state predictor, projection, low-pass filtered control."""

    gamma: _GAMMA = 1000.0
    theta0: Annotated[Literal["zeros"] | list[float], key("Theta-hat(0): [theta, sigma, omega], n + 2 numbers within the bounds "
                                                          "(default zeros, omega0 last)")] = []
    omega0: Annotated[float, key("without theta0: the initial estimate of the input gain omega")] = 1.0
    theta_bound: Annotated[float, key("the bound on each |theta_i|", gt=0)] = 100.0
    sigma_bound: Annotated[float, key("the bound on |sigma|", gt=0)] = 100.0
    omega_bounds: Annotated[list[float], key("[lower, upper] of omega, 0 < lower <= upper", gt=0, min_length=2,
                                             max_length=2)] = msgspec_field(
        default_factory=lambda: [0.1, 10.0])
    bandwidth: Annotated[float, key("the low-pass filter's gain K", unit="1/s", gt=0)] = 20.0
    design: _DESIGN = {}


class RbfNetworkTable(_GridTable):
    """Gaussian RBF network adaptive control (Sanner & Slotine): u = h-hat v + w-hat . phi(x) - k_d E1."""

    span: _span("all 2") = []
    gamma: _GAMMA = 50.0
    theta0: Annotated[Literal["zeros"] | list[float], key("Theta-hat(0): \"zeros\" or [h, one weight per node]")] = "zeros"
    b_sign: _B_SIGN = 1.0
    k_d: Annotated[float, key("the damping gain on E1", ge=0)] = 0.0
    design: _DESIGN = {}
    modification: MODIFICATION = {}


class WangIndirectTable(_GridTable):
    """Wang's indirect adaptive fuzzy controller u = (v - f-hat(x)) / g-hat(x), both estimates projected."""

    span: _span("all 1") = []
    gamma_f: Annotated[float, key("the adaptation rate of theta_f", gt=0)] = 500.0
    gamma_g: Annotated[float, key("the adaptation rate of theta_g", gt=0)] = 10.0
    f_bound: Annotated[float, key("the projection's bound on each |theta_f|", gt=0)] = 100.0
    g_bounds: Annotated[list[float], key("[lower, upper] of each theta_g, of one sign", min_length=2, max_length=2)] = msgspec_field(
        default_factory=lambda: [0.1, 10.0])
    g0: Annotated[float | None, key("without theta0: theta_g(0) on every rule (default 1 clipped into g_bounds)")] = None
    theta0: Annotated[list[float], key("Theta-hat(0): theta_f, then theta_g, two numbers per rule (default zeros and g0)")] = []
    design: _DESIGN = {}


class ObserverFuzzyTable(_GridTable):
    """Output-feedback adaptive fuzzy control through an observer of the error (e_1 measured only)."""

    span: _span("0.5, 2, 8, .. : 0.5 4^i") = []
    gamma: _GAMMA = 3000.0
    theta0: Annotated[Literal["zeros", "random"] | list[float], key("Theta-hat(0): \"zeros\", \"random\" or one number per rule",
                                                                    unit="N")] = "zeros"
    theta0_scale: THETA0_SCALE = 0.01
    seed: SEED = 0
    b_hat: Annotated[float, key("the estimate of the input gain b, nonzero, of its sign")] = 1.0
    b0: Annotated[float, key("the observer's nominal input gain")] = 0.0
    observer_poles: Annotated[list[float], key("the observer's poles, one per tracked state, all < 0 (default all -50)",
                                               unit="1/s", lt=0)] = []
    substeps: Annotated[int, key("the observer's Euler steps per control period", ge=1)] = 10
    design: _DESIGN = {}


def _grid(tbl: dict, path: str, ctx: Context, n: int, span: list[float]) -> tuple[list[list[float]], list[float]]:
    """Centres and widths of a Gaussian grid on n inputs (see the module's docstring)."""
    if "centres" in tbl:
        extra = [k for k in ("sets", "span") if k in tbl]
        if extra:
            raise ctx.error(f"{path}.centres", f"conflicts with {' and '.join(extra)}: centres give the sets themselves; keep one")
        if not isinstance(tbl["centres"], list) or len(tbl["centres"]) != n:
            raise ctx.error(f"{path}.centres", f"must be a list of {n} lists (one per input), got {tbl['centres']!r}")
        centres = [numbers(f"{path}.centres[{i}]", c, ctx) for i, c in enumerate(tbl["centres"])]
        if "widths" not in tbl:
            raise ctx.error(f"{path}.widths", "missing (one width per input)")
        widths = numbers(f"{path}.widths", tbl["widths"], ctx, n)
    else:
        sets = values.integer(f"{path}.sets", tbl.get("sets", 5), ctx, minimum=2)
        span = numbers(f"{path}.span", tbl.get("span", span), ctx, n)
        centres = [list(np.linspace(-s, s, sets)) for s in span]
        widths = [2 * s / (sets - 1) for s in span]
    budgets.check_rules([len(c) for c in centres], f"{path}.centres" if "centres" in tbl else f"{path}.sets", ctx)
    return centres, widths


def _design(tbl: dict, path: str, ctx: Context, n: int):
    return design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n)


def _sign(tbl: dict, key: str, path: str, ctx: Context) -> float:
    s = number(f"{path}.{key}", tbl.get(key, 1.0), ctx)
    if s not in (1.0, -1.0):
        raise ctx.error(f"{path}.{key}", f"must be 1 or -1 (the sign of the input gain), got {s:g}")
    return s


def _meta(dyn) -> dict:
    return {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q, "A": dyn.a}


@register("controller", "mrac", MracTable)
def mrac(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    kw = {"gains": dyn.gains, "p": dyn.p, "gamma": values.number_or_list(f"{path}.gamma", tbl.get("gamma", 10.0), ctx),
          "theta0": values.theta0(tbl, path, ctx, n + 1, default="zeros", kinds=("zeros",), hint=" ([K_x, K_r])"),
          "b_sign": _sign(tbl, "b_sign", path, ctx), "sigma": number(f"{path}.sigma", tbl.get("sigma", 0.0), ctx),
          "radius": number(f"{path}.radius", tbl.get("radius", math.inf), ctx)}
    return ControllerBuild(call_core(_core.Mrac, kw, path, ctx), _meta(dyn))


@register("controller", "l1", L1Table)
def l1(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    if "theta0" in tbl:
        theta0 = values.theta0(tbl, path, ctx, n + 2, default="zeros", kinds=("zeros",), hint=" ([theta, sigma, omega])")
    else:
        theta0 = np.concatenate([np.zeros(n + 1), [number(f"{path}.omega0", tbl.get("omega0", 1.0), ctx)]])
    kw = {"gains": dyn.gains, "p": dyn.p, "gamma": values.number_or_list(f"{path}.gamma", tbl.get("gamma", 1000.0), ctx), "theta0": theta0,
          "theta_bound": number(f"{path}.theta_bound", tbl.get("theta_bound", 100.0), ctx),
          "sigma_bound": number(f"{path}.sigma_bound", tbl.get("sigma_bound", 100.0), ctx),
          "omega_bounds": tuple(numbers(f"{path}.omega_bounds", tbl.get("omega_bounds", [0.1, 10.0]), ctx, 2)),
          "bandwidth": number(f"{path}.bandwidth", tbl.get("bandwidth", 20.0), ctx)}
    return ControllerBuild(call_core(_core.L1Controller, kw, path, ctx), _meta(dyn))


@register("controller", "rbf-nn", RbfNetworkTable)
def rbf_nn(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    centres, widths = _grid(tbl, path, ctx, n, [2.0] * n)
    nodes = int(np.prod([len(c) for c in centres]))
    mod = modification(table(tbl, f"{path}.modification", ctx), f"{path}.modification", ctx)
    kw = {"centres": centres, "widths": widths, "gains": dyn.gains, "p": dyn.p,
          "gamma": values.number_or_list(f"{path}.gamma", tbl.get("gamma", 50.0), ctx),
          "theta0": values.theta0(tbl, path, ctx, nodes + 1, default="zeros", kinds=("zeros",), hint=" ([h, one weight per node])"),
          "b_sign": _sign(tbl, "b_sign", path, ctx), "k_d": number(f"{path}.k_d", tbl.get("k_d", 0.0), ctx), "modification": mod}
    return ControllerBuild(call_core(_core.RbfNetworkController, kw, path, ctx), _meta(dyn))


@register("controller", "wang-indirect", WangIndirectTable)
def wang_indirect(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    centres, widths = _grid(tbl, path, ctx, n, [1.0] * n)
    rules = int(np.prod([len(c) for c in centres]))
    g_bounds = tuple(numbers(f"{path}.g_bounds", tbl.get("g_bounds", [0.1, 10.0]), ctx, 2))
    if "theta0" in tbl:
        theta0 = values.theta0(tbl, path, ctx, 2 * rules, default="zeros", kinds=(), hint=" (theta_f, then theta_g)")
    else:
        g0 = number(f"{path}.g0", tbl.get("g0", min(max(1.0, g_bounds[0]), g_bounds[1])), ctx)
        theta0 = np.concatenate([np.zeros(rules), np.full(rules, g0)])
    kw = {"centres": centres, "widths": widths, "gains": dyn.gains, "p": dyn.p,
          "gamma_f": number(f"{path}.gamma_f", tbl.get("gamma_f", 500.0), ctx), "gamma_g": number(f"{path}.gamma_g", tbl.get("gamma_g", 10.0), ctx),
          "f_bound": number(f"{path}.f_bound", tbl.get("f_bound", 100.0), ctx), "g_bounds": g_bounds, "theta0": theta0}
    return ControllerBuild(call_core(_core.WangIndirectController, kw, path, ctx), _meta(dyn))


@register("controller", "observer-fuzzy", ObserverFuzzyTable)
def observer_fuzzy(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    centres, widths = _grid(tbl, path, ctx, n, [0.5 * 4.0**i for i in range(n)])
    rules = int(np.prod([len(c) for c in centres]))
    poles = numbers(f"{path}.observer_poles", tbl.get("observer_poles", [-50.0] * n), ctx, n)
    if any(p >= 0 for p in poles):
        raise ctx.error(f"{path}.observer_poles", f"must all be < 0 (a stable observer), got {poles}")
    # s^n + L_1 s^(n-1) + .. + L_n with the given (real) roots
    gains = np.real(np.poly(poles))[1:]
    kw = {"centres": centres, "widths": widths, "p": dyn.p, "gamma": values.number_or_list(f"{path}.gamma", tbl.get("gamma", 3000.0), ctx),
          "theta0": values.theta0(tbl, path, ctx, rules, default="zeros"), "observer_gains": gains,
          "b_hat": number(f"{path}.b_hat", tbl.get("b_hat", 1.0), ctx), "b0": number(f"{path}.b0", tbl.get("b0", 0.0), ctx),
          "substeps": values.integer(f"{path}.substeps", tbl.get("substeps", 10), ctx, minimum=1)}
    return ControllerBuild(call_core(_core.ObserverFuzzyController, kw, path, ctx), {**_meta(dyn), "observer_gains": gains})
