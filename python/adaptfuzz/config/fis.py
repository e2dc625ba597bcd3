"""``[controller] type = "adaptive-general"``: any constant-consequent fuzzy system read from a
MATLAB .fis, fuzzylite .fll or FCL file, made adaptive (its rule constants become Theta-hat, eq. 16 on
its normalised firing strengths)::

    [controller]
    type = "adaptive-general"
    system = "my_controller.fis"   # relative to the experiment file; inputs = e1 .. en
    resolution = 101               # integral defuzzifiers' samples (unused by weighted systems)
    semantics = "matlab"           # a .fis as MATLAB's evalfis (default) or as "fuzzylite" reads it
    gamma = 1000.0
    b_hat = 1.0
    theta0 = "system"              # the file's rule constants (default), "zeros" or a list
    [controller.design]            # as for adaptive-fuzzy
    poles = [-5.0, -5.0]
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from .. import _core, io
from ..errors import FormatError
from .controllers import ControllerBuild, DesignTable, design_table, with_b_hat
from .estimators import estimator
from .modifications import modification
from .plants import PlantBuild
from .registry import register
from .schema import Table, key, nested
from .tables import Context, call_core, table
from . import values
from .values import number

__all__: list[str] = []


def _resolve(name: str, ctx: Context) -> Path:
    p = Path(name).expanduser()
    if not p.is_absolute() and ctx.source:
        src = Path(ctx.source)
        if src.parent.is_dir() and (src.parent / p).exists():
            return src.parent / p
    return p


class AdaptiveGeneralTable(Table):
    """A fuzzy system of a .fis, .fll or .fcl file made adaptive (its consequents are Theta-hat)."""

    system: Annotated[str, key("the path of the .fis, .fll or .fcl file (relative to the experiment file)", min_length=1)]
    resolution: Annotated[int | None, key("samples of an integral defuzzifier (unused by weighted systems)", ge=2)] = None
    semantics: Annotated[Literal["matlab", "fuzzylite"] | None, key("whose reading of the file's operators")] = None
    gamma: Annotated[float | list[float], key("the adaptation gain: a number, or one per rule", gt=0)] = 1000.0
    b_hat: Annotated[float, key("the estimate of the input gain b")] = 1.0
    theta0: Annotated[Literal["system", "zeros"] | list[float], key("Theta-hat(0): the file's consequents, zeros, or one "
                                                                    "number per rule", unit="N")] = "system"
    design: Annotated[DesignTable, key("the error dynamics and P")] = {}
    modification: Annotated[dict, nested("modification", "the robust modification of the adaptation law")] = {}
    estimator: Annotated[dict, nested("estimator", "estimates e_2 .. e_n from the measured e_1")] = {}


@register("controller", "adaptive-general", AdaptiveGeneralTable)
def adaptive_general(tbl: dict, path: str, ctx: Context, pb: PlantBuild) -> ControllerBuild:
    n = len(pb.tracked)
    name = tbl.get("system")
    if not isinstance(name, str) or not name:
        raise ctx.error(f"{path}.system", "missing: the path of a .fis, .fll or .fcl file")
    resolution = tbl.get("resolution")
    if resolution is not None:
        values.integer(f"{path}.resolution", resolution, ctx, minimum=2)
    semantics = tbl.get("semantics")
    if semantics is not None and semantics not in io.SEMANTICS:
        raise ctx.error(f"{path}.semantics", f"must be 'matlab' or 'fuzzylite', got {semantics!r}")
    file = _resolve(name, ctx)
    try:
        system = io.read_system(file, resolution=resolution, semantics=semantics)
    except FormatError as exc:
        raise ctx.error(f"{path}.system", str(exc)) from None
    except OSError as exc:
        raise ctx.error(f"{path}.system", f"cannot read {file}: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise ctx.error(f"{path}.system", str(exc)) from None
    if len(system.inputs) != n:
        raise ctx.error(f"{path}.system", f"{file} has {len(system.inputs)} inputs; the controller needs {n} (the tracking errors e1..e{n})")
    b_hat = number(f"{path}.b_hat", tbl.get("b_hat", 1.0), ctx)
    dyn = design_table(table(tbl, f"{path}.design", ctx), f"{path}.design", ctx, n)
    theta0 = values.theta0(tbl, path, ctx, system.n_rules, default="system", kinds=("system", "zeros"), named={"system": lambda: None})
    gamma = values.number_or_list(f"{path}.gamma", tbl.get("gamma", 1000.0), ctx)
    mod = modification(table(tbl, f"{path}.modification", ctx), f"{path}.modification", ctx)
    est = estimator(table(tbl, f"{path}.estimator", ctx), f"{path}.estimator", ctx)
    c = call_core(_core.AdaptiveGeneralController, {"system": system, "p": dyn.p, "b_hat": b_hat, "gamma": gamma,
                                                     "theta0": theta0, "modification": mod,
                                                     **({"estimator": est} if est is not None else {})}, path, ctx)
    dyn = with_b_hat(dyn, b_hat)
    return ControllerBuild(c, {"gains": dyn.gains, "P": dyn.p, "Q": dyn.q, "A": dyn.a, "e1_weights": dyn.e1_weights, "system": system})
