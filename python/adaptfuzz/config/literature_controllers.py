"""``[controller]`` tables of the adaptive-control literature's controllers -> core controllers.

``type`` = ``mrac`` (model reference adaptive control, Lyapunov rule, sigma-modification and
projection), ``l1`` (L1 adaptive control), ``rbf-nn`` (Sanner & Slotine's Gaussian network),
``wang-indirect`` (Wang's indirect adaptive fuzzy controller) or ``observer-fuzzy`` (output
feedback through an observer of the error). Each designs its error dynamics (or reference model)
from ``[controller.design]`` as the paper's controller does (`design_table`: poles, Q).

Grid keys of the Gaussian controllers: ``centres`` and ``widths`` (one list and one width per
input), or ``sets`` (default 5) uniform on +-``span`` (one per input) with widths equal to the
spacing, so that neighbouring sets cross at exp(-1/4).
"""

from __future__ import annotations

import math

import numpy as np

from .. import _core
from . import budgets, values
from .controllers import ControllerBuild, design_table
from .modifications import modification
from .plants import PlantBuild
from .registry import register
from .tables import Context, call_core, check_keys, table
from .values import number, numbers

__all__: list[str] = []

GRID_KEYS = ["centres", "widths", "sets", "span"]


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


@register("controller", "mrac")
def mrac(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    check_keys(tbl, ["type", "gamma", "theta0", "b_sign", "sigma", "radius", "design"], path, ctx)
    n = len(pb.tracked)
    dyn = _design(tbl, path, ctx, n)
    kw = {"gains": dyn.gains, "p": dyn.p, "gamma": values.number_or_list(f"{path}.gamma", tbl.get("gamma", 10.0), ctx),
          "theta0": values.theta0(tbl, path, ctx, n + 1, default="zeros", kinds=("zeros",), hint=" ([K_x, K_r])"),
          "b_sign": _sign(tbl, "b_sign", path, ctx), "sigma": number(f"{path}.sigma", tbl.get("sigma", 0.0), ctx),
          "radius": number(f"{path}.radius", tbl.get("radius", math.inf), ctx)}
    return ControllerBuild(call_core(_core.Mrac, kw, path, ctx), _meta(dyn))


@register("controller", "l1")
def l1(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    check_keys(tbl, ["type", "gamma", "theta0", "omega0", "theta_bound", "sigma_bound", "omega_bounds", "bandwidth", "design"], path, ctx)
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


@register("controller", "rbf-nn")
def rbf_nn(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    check_keys(tbl, ["type", *GRID_KEYS, "gamma", "theta0", "b_sign", "k_d", "design", "modification"], path, ctx)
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


@register("controller", "wang-indirect")
def wang_indirect(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    check_keys(tbl, ["type", *GRID_KEYS, "gamma_f", "gamma_g", "f_bound", "g_bounds", "g0", "theta0", "design"], path, ctx)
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


@register("controller", "observer-fuzzy")
def observer_fuzzy(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    check_keys(tbl, ["type", *GRID_KEYS, "gamma", "theta0", "theta0_scale", "seed", "b_hat", "b0", "observer_poles", "substeps", "design"],
               path, ctx)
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
