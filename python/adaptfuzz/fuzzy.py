"""Fuzzy systems (core classes): the grid singleton system ``GridFls`` on ``TriangularPartition``
inputs (the paper's eq. 11-13), the general engine ``FuzzySystem`` and ``AdaptiveGeneralController``,
and the spec-building sugar that turns a grid system into a general one.

``FuzzySystem`` is the Rust class itself (``adaptfuzz._core.FuzzySystem``); read one from a file
with `adaptfuzz.io`, or build it from a specification dict (see ``FuzzySystem.spec()``). Its norms
may be ``"NormFunction <expression of a and b>"``, its ``"hedges"`` a dict of named expressions of
``x`` (fuzzylite's HedgeFunction), and an integral defuzzifier ``"Centroid exact"`` (exact
defuzzification of piecewise-linear outputs); see docs/fuzzy.md.

scikit-fuzzy's operations on sampled sets are here too: `defuzz`, `dcentroid`, `lambda_cut` and
`lambda_cut_boundaries` (computed in the core).
"""

from __future__ import annotations

import numpy as np

from ._core import AdaptiveGeneralController, FuzzySystem, GridFls, TriangularPartition, dcentroid, defuzz, lambda_cut
from ._core import lambda_cut_boundaries
from .errors import ParameterError

__all__ = ["GridFls", "TriangularPartition", "FuzzySystem", "AdaptiveGeneralController", "system_from_grid", "table_rules",
           "defuzz", "dcentroid", "lambda_cut", "lambda_cut_boundaries"]


def system_from_grid(fls, theta, names=None, output: str = "u", name: str = "grid") -> FuzzySystem:
    """The general fuzzy system equal to a grid system with given consequents.

    The same triangular partitions (shoulders kept by lock-range inputs), one rule per grid cell
    in the grid's rule order, each with its own Constant term (``c<l>``), Takagi-Sugeno weighted
    average. `FuzzySystem.to_grid` is its inverse.

    Parameters
    ----------
    fls : GridFls
        The grid system.
    theta : array_like
        One consequent per rule (Theta-hat).
    names : sequence of str, optional
        The input names (default e1, e2, ...).
    output : str, default "u"
        The output's name.
    name : str, default "grid"
        The system's name.

    Returns
    -------
    FuzzySystem
        The general system; it evaluates as ``fls`` with ``theta``.

    Raises
    ------
    ParameterError
        When ``theta`` does not have one value per rule or ``names`` one per input.
    """
    parts = fls.partitions
    names = list(names) if names is not None else [f"e{i + 1}" for i in range(len(parts))]
    theta = np.asarray(theta, dtype=float)
    if theta.shape != (fls.n_rules,):
        raise ParameterError(f"theta: must have {fls.n_rules} elements (one per rule), got {theta.size}")
    if len(names) != len(parts):
        raise ParameterError(f"names: must have {len(parts)} entries (one per input), got {len(names)}")
    inputs = []
    for v, p in zip(names, parts):
        b = [float(x) for x in p.breakpoints]
        terms = [{"name": f"s{j}", "kind": "Triangle", "params": [b[max(j - 1, 0)], b[j], b[min(j + 1, len(b) - 1)]]}
                 for j in range(len(b))]
        inputs.append({"name": v, "range": (b[0], b[-1]), "lock_range": True, "terms": terms})
    sizes = [len(p) for p in parts]
    rules = []
    for l, cell in enumerate(np.ndindex(*sizes)):
        ante = " and ".join(f"{v} is s{j}" for v, j in zip(names, cell))
        rules.append(f"if {ante} then {output} is c{l}")
    lo, hi = float(theta.min()), float(theta.max())
    spec = {
        "name": name,
        "inputs": inputs,
        "outputs": [{"name": output, "range": (lo, hi if hi > lo else lo + 1.0), "defuzzifier": "WeightedAverage TakagiSugeno",
                     "terms": [{"name": f"c{l}", "kind": "Constant", "params": [float(t)]} for l, t in enumerate(theta)]}],
        "rule_blocks": [{"conjunction": {"product": "AlgebraicProduct", "minimum": "Minimum"}.get(fls.tnorm, fls.tnorm),
                         "rules": rules}],
    }
    return FuzzySystem(spec)


def table_rules(table: str, output: str) -> list[str]:
    """Rule texts of a 2-input grid from a table like the paper's Table 1.

    Parameters
    ----------
    table : str
        The table: a header ``row_var\\col_var T1 T2 ...``, then one line per term of the row
        variable, giving the output term of each column.
    output : str
        The output variable's name.

    Returns
    -------
    list of str
        One rule text per cell ("if e2 is PL and e1 is NL then u is Z").

    Raises
    ------
    ParameterError
        When the table is malformed.
    """
    from ._core import table_rules as _t
    return _t(table, output)
