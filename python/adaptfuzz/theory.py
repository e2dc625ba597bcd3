"""Section 2 of the paper (Theorem 1) and the stability monitors.

- ``[plant] type = "companion"``: the companion-form plant of eq. (1), any order n.
- ``[controller] type = "regressor-adaptive"``: the Theorem 1 controller (docs/theory.md), with
  the plant's true parameters handed to its Lyapunov monitor when the plant is matched.
- :func:`excitation`: the persistent-excitation measure of Remark 1 from a logged regressor.

Importing :mod:`adaptfuzz` registers the two builders in :mod:`adaptfuzz.config`.
"""

from __future__ import annotations

import numpy as np

from . import _core, config
from .config import ControllerBuild, PlantBuild, _Ctx, _check_keys, _design, _num, _numbers, _table, call_core, construct

__all__ = ["excitation", "theta_norm"]


def _companion(table: dict, path: str, ctx: _Ctx) -> PlantBuild:
    _check_keys(table, ["type", "a", "functions", "b", "bound"], path, ctx)
    for k in ("a", "functions", "b"):
        if k not in table:
            raise ctx.error(f"{path}.{k}", "missing")
    fn = table["functions"]
    if not isinstance(fn, list) or not all(isinstance(f, str) for f in fn):
        raise ctx.error(f"{path}.functions", f"must be a list of names ({', '.join(_core.CompanionPlant.function_names())}), got {fn!r}")
    bound = _num(f"{path}.bound", table.get("bound", 1e6), ctx)
    if not bound > 0:
        raise ctx.error(f"{path}.bound", f"must be > 0, got {bound:g}")
    plant = construct(_core.CompanionPlant, table, path, ctx, skip=("type", "bound"))
    n = plant.order
    return PlantBuild(plant, list(range(n)), [(i, bound) for i in range(n)], [f"x{i + 1}" for i in range(n)], [""] * n, input_unit="")


def _regressor_adaptive(table: dict, path: str, ctx: _Ctx, pb: PlantBuild) -> ControllerBuild:
    _check_keys(table, ["type", "functions", "gamma", "b_hat", "theta0", "monitor", "design", "modification"], path, ctx)
    n = len(pb.tracked)
    plant = pb.plant
    matched = isinstance(plant, _core.CompanionPlant)
    if "functions" in table:
        functions = table["functions"]
        if not isinstance(functions, list) or not all(isinstance(f, str) for f in functions):
            raise ctx.error(f"{path}.functions", f"must be a list of names, got {functions!r}")
    elif matched:
        functions = list(plant.functions)
    else:
        raise ctx.error(f"{path}.functions", "missing (the plant is not a companion-form plant, so name the f_i the controller assumes)")
    if len(functions) != n:
        raise ctx.error(f"{path}.functions", f"must have {n} names (one per tracked state), got {len(functions)}")
    b_hat = _num(f"{path}.b_hat", table.get("b_hat", 1.0), ctx)
    if not (np.isfinite(b_hat) and b_hat != 0):
        raise ctx.error(f"{path}.b_hat", f"must be nonzero, with the sign of b, got {b_hat:g}")
    # The error dynamics and P do not depend on b-hat's sign; the core puts the sign into E1.
    dyn = _design(_table(table, f"{path}.design", ctx), f"{path}.design", ctx, n, abs(b_hat))
    init = table.get("theta0", "zeros")
    if isinstance(init, list):
        theta0 = np.asarray(_numbers(f"{path}.theta0", init, ctx, n + 1))
    elif init == "zeros":
        theta0 = np.zeros(n + 1)
    else:
        raise ctx.error(f"{path}.theta0", f"must be 'zeros' or a list of {n + 1} numbers ([1/b, a_1/b, .., a_n/b]), got {init!r}")
    gamma = table.get("gamma", 10.0)
    gamma = _numbers(f"{path}.gamma", gamma, ctx) if isinstance(gamma, list) else _num(f"{path}.gamma", gamma, ctx)
    monitor = table.get("monitor", True)
    if not isinstance(monitor, bool):
        raise ctx.error(f"{path}.monitor", f"must be true or false, got {monitor!r}")
    truth = None
    if monitor and matched and list(plant.functions) == list(functions):
        truth = np.asarray(plant.true_parameters)
    mod = config.modification(_table(table, f"{path}.modification", ctx), f"{path}.modification", ctx)
    c = call_core(_core.RegressorAdaptiveController, {
        "functions": functions, "gains": dyn.gains, "p": dyn.p, "b_hat": b_hat, "gamma": gamma,
        "theta0": theta0, "modification": mod, "true_parameters": truth}, path, ctx)
    meta = {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q, "A": dyn.a, "e1_weights": np.sign(b_hat) * dyn.e1_weights}
    if truth is not None:
        meta["theta_true"] = truth
    return ControllerBuild(c, meta)


config.PLANTS["companion"] = _companion
config.CONTROLLERS["regressor-adaptive"] = _regressor_adaptive


def excitation(t, regressor, window: float, every: int = 1):
    """Remark 1: the smallest and largest eigenvalues of int_{t0}^{t0 + window} Psi Psi^T dt.

    ``t`` (N,), ``regressor`` (N, p) as logged by the loop (``Result.regressor``). Windows start
    at every ``every``-th sample and must fit in the run. Returns (t0, lambda_min, lambda_max),
    arrays of the window starts. The integral is the trapezoidal rule on the samples.
    """
    t = np.asarray(t, dtype=float)
    psi = np.asarray(regressor, dtype=float)
    if psi.ndim != 2 or psi.shape[0] != t.size or psi.shape[1] == 0:
        raise ValueError(f"regressor: must be an (N, p) array with N = len(t) = {t.size}, got shape {psi.shape}")
    if not window > 0:
        raise ValueError(f"window: must be > 0, got {window}")
    dt = np.diff(t)
    outer = psi[:, :, None] * psi[:, None, :]
    # cumulative trapezoid C_k = int_{t_0}^{t_k} Psi Psi^T dt
    cum = np.concatenate([np.zeros((1,) + outer.shape[1:]), np.cumsum(0.5 * (outer[1:] + outer[:-1]) * dt[:, None, None], axis=0)])
    ends = np.searchsorted(t, t + window - 1e-12 * max(1.0, abs(window)))
    starts = np.arange(0, t.size, max(1, int(every)))
    starts = starts[ends[starts] < t.size]
    if starts.size == 0:
        raise ValueError(f"window: {window:g} s is longer than the run ({t[-1] - t[0]:g} s)")
    gram = cum[ends[starts]] - cum[starts]
    ev = np.linalg.eigvalsh(gram)
    return t[starts], ev[:, 0], ev[:, -1]


def theta_norm(theta) -> np.ndarray:
    """||Theta-hat|| per logged row."""
    return np.linalg.norm(np.asarray(theta, dtype=float), axis=1)


def variants(experiment) -> list[tuple[str, "config.Experiment"]]:
    """The ``[[compare]]`` variants of an experiment, each an Experiment: the base with the
    variant's ``set`` table of dotted keys applied (``{"controller.modification" = {...}}``).
    The base itself comes first, labelled "base".

    [[compare]]
    label = "projection M = 60"
    set = { "controller.modification" = { type = "projection", radius = 60.0 } }
    """
    cfg = experiment.config
    entries = cfg.get("compare", [])
    ctx = _Ctx(experiment.source)
    if not isinstance(entries, list) or not all(isinstance(c, dict) for c in entries):
        raise ctx.error("compare", "must be an array of tables ([[compare]])")
    base_cfg = {k: v for k, v in cfg.items() if k != "compare"}
    base = config.Experiment.from_dict(base_cfg, source=experiment.source)
    out = [("base", base)]
    for i, c in enumerate(entries):
        _check_keys(c, ["label", "set"], f"compare[{i}]", ctx)
        label = c.get("label", f"variant {i + 1}")
        sets = c.get("set", {})
        if not isinstance(sets, dict):
            raise ctx.error(f"compare[{i}].set", "must be a table of dotted keys and values")
        try:
            out.append((str(label), base.with_overrides(sets)))
        except config.ConfigError as exc:
            raise ctx.error(f"compare[{i}].set.{exc.key}" if exc.key else f"compare[{i}].set", exc.reason) from None
    return out
