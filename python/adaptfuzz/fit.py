"""Takagi-Sugeno fuzzy systems fitted to data (the genfis / anfis / tunefis ground).

- initial systems: :func:`grid_system` (a grid partition of each input's data range) and
  :func:`cluster_system` (fuzzy c-means, :func:`fcm`: one rule per cluster, a Gaussian set per input);
- :func:`least_squares`: the consequents (constant, order 0, or linear, order 1) of a system by linear
  least squares on the normalised firing strengths: exact when the structure is right;
- :func:`fit_memberships`: the input sets' parameters by CMA-ES, the consequents re-solved by least
  squares at every candidate (a hybrid like ANFIS's, with CMA-ES in place of the gradient); each term's
  parameters stay ordered (Triangle, Trapezoid vertices) and inside its variable's range.

Systems are built as :class:`adaptfuzz.FuzzySystem` specifications (see ``FuzzySystem.spec()``) and
evaluated by the core in batch.
"""

from __future__ import annotations

import copy
import itertools
import math

import numpy as np

from ._core import FuzzySystem
from .errors import ParameterError

__all__ = ["fcm", "grid_system", "cluster_system", "least_squares", "fit_memberships", "regressor", "rms",
           "TUNABLE_KINDS", "as_takagi_sugeno"]

#: Input terms whose parameters fit_memberships moves; other kinds are kept as they are.
TUNABLE_KINDS = ("Triangle", "Trapezoid", "Gaussian", "Bell")


def _data(X, y):
    X = np.asarray(X, dtype=float)
    X = X.reshape(len(X), -1)
    y = np.asarray(y, dtype=float).reshape(-1)
    if len(X) != len(y):
        raise ParameterError(f"X has {len(X)} rows, y has {len(y)} values")
    if len(y) == 0 or not (np.isfinite(X).all() and np.isfinite(y).all()):
        raise ParameterError("the data must be non-empty and finite")
    return X, y


def rms(system: FuzzySystem, X, y) -> float:
    """Root-mean-square error of a system on data.

    Parameters
    ----------
    system : FuzzySystem
        A single-output system.
    X : array_like
        (N, n) inputs.
    y : array_like
        (N,) outputs.

    Returns
    -------
    float
    """
    X, y = _data(X, y)
    return float(np.sqrt(np.mean((np.asarray(system.evaluate(X), dtype=float).reshape(-1) - y) ** 2)))


# ---------------------------------------------------------------- fuzzy c-means

def fcm(data, clusters: int, *, m: float = 2.0, tol: float = 1e-9, max_iter: int = 500, seed: int = 0):
    """Fuzzy c-means (Bezdek): minimise sum_ik u_ik^m |x_k - v_i|^2 subject to sum_i u_ik = 1.

    Parameters
    ----------
    data : array_like
        (N, d) points.
    clusters : int
        The number of clusters c, in [2, N].
    m : float
        The fuzzifier (> 1).
    tol : float
        Stop when no membership changes by more than this.
    max_iter : int
        At most this many iterations.
    seed : int
        Seeds the random start of the memberships.

    Returns
    -------
    centres : numpy.ndarray
        (c, d) cluster centres.
    u : numpy.ndarray
        (c, N) memberships; each column sums to 1.
    """
    data = np.asarray(data, dtype=float)
    if not 2 <= clusters <= len(data):
        raise ParameterError(f"clusters: must lie in [2, {len(data)}] (the rows), got {clusters}")
    if not m > 1:
        raise ParameterError(f"m: the fuzzifier must be > 1, got {m}")
    u = np.random.default_rng(seed).random((clusters, len(data)))
    u /= u.sum(axis=0)
    for _ in range(max_iter):
        um = u ** m
        centres = um @ data / um.sum(axis=1, keepdims=True)
        d2 = ((data[None, :, :] - centres[:, None, :]) ** 2).sum(axis=2)
        d2 = np.fmax(d2, 1e-300)
        inv = d2 ** (-1.0 / (m - 1))
        new = inv / inv.sum(axis=0)
        done = np.max(np.abs(new - u)) < tol
        u = new
        if done:
            break
    um = u ** m
    return um @ data / um.sum(axis=1, keepdims=True), u


# ---------------------------------------------------------------- initial systems

def _ts_spec(inputs, rules, n_inputs, order, name, output, out_range, conjunction="AlgebraicProduct"):
    n_rules = len(rules)
    size = n_inputs + 1 if order == 1 else 1
    kind = "Linear" if order == 1 else "Constant"
    terms = [{"name": f"r{l}", "kind": kind, "params": [0.0] * size} for l in range(n_rules)]
    return {"name": name, "inputs": inputs,
            "outputs": [{"name": output, "range": out_range, "defuzzifier": "WeightedAverage TakagiSugeno", "terms": terms}],
            "rule_blocks": [{"conjunction": conjunction, "rules": [f"{r} then {output} is r{l}" for l, r in enumerate(rules)]}],
            "firing_threshold": 0.0}


def _range(v: np.ndarray) -> tuple[float, float]:
    lo, hi = float(v.min()), float(v.max())
    return (lo, hi) if hi > lo else (lo - 0.5, hi + 0.5)


def grid_system(X, y, *, sets: int | list[int] = 3, kind: str = "Gaussian", order: int = 1, names=None,
                output: str = "y") -> FuzzySystem:
    """A grid-partition system: terms spread evenly over each input's data range, one rule per cell,
    consequents by least squares.

    Parameters
    ----------
    X : array_like
        (N, n) inputs.
    y : array_like
        (N,) outputs.
    sets : int or list of int
        Terms per input (at least 2).
    kind : str
        "Gaussian" (neighbours cross at 1/2) or "Triangle" (shoulders at the ends).
    order : int
        0 constant or 1 linear consequents.
    names : list of str, optional
        Input names (default x1 .. xn).
    output : str
        The output's name.

    Returns
    -------
    FuzzySystem
    """
    X, y = _data(X, y)
    n = X.shape[1]
    sets = [sets] * n if isinstance(sets, int) else list(sets)
    if len(sets) != n or any(s < 2 for s in sets):
        raise ParameterError(f"sets: at least 2 per input, one number or {n} of them, got {sets}")
    if kind not in ("Gaussian", "Triangle"):
        raise ParameterError(f"kind: Gaussian or Triangle, got {kind!r}")
    names = list(names) if names is not None else [f"x{i + 1}" for i in range(n)]
    inputs = []
    for i in range(n):
        lo, hi = _range(X[:, i])
        c = np.linspace(lo, hi, sets[i])
        step = c[1] - c[0]
        if kind == "Gaussian":
            sigma = step / (2 * math.sqrt(2 * math.log(2)))       # neighbours cross at 1/2
            terms = [{"name": f"s{j}", "kind": "Gaussian", "params": [float(cj), float(sigma)]} for j, cj in enumerate(c)]
        else:
            terms = [{"name": f"s{j}", "kind": "Triangle", "params": [float(c[max(j - 1, 0)]), float(cj), float(c[min(j + 1, len(c) - 1)])]}
                     for j, cj in enumerate(c)]
        inputs.append({"name": names[i], "range": (lo, hi), "lock_range": kind == "Triangle", "terms": terms})
    rules = ["if " + " and ".join(f"{v} is s{j}" for v, j in zip(names, cell)) for cell in itertools.product(*map(range, sets))]
    return least_squares(FuzzySystem(_ts_spec(inputs, rules, n, order, "grid", output, _range(y))), X, y, order=order)


def cluster_system(X, y, *, clusters: int = 3, order: int = 1, m: float = 2.0, seed: int = 0, names=None,
                   output: str = "y") -> FuzzySystem:
    """A system from fuzzy c-means on the input-output data (scaled to the unit box): one rule per
    cluster, on each input a Gaussian at the cluster's centre with its fuzzy standard deviation;
    consequents by least squares.

    Parameters
    ----------
    X : array_like
        (N, n) inputs.
    y : array_like
        (N,) outputs.
    clusters : int
        The number of clusters (rules).
    order : int
        0 constant or 1 linear consequents.
    m : float
        The fuzzifier of :func:`fcm`.
    seed : int
        Seeds :func:`fcm`.
    names : list of str, optional
        Input names (default x1 .. xn).
    output : str
        The output's name.

    Returns
    -------
    FuzzySystem
    """
    X, y = _data(X, y)
    n = X.shape[1]
    names = list(names) if names is not None else [f"x{i + 1}" for i in range(n)]
    lo_hi = [_range(X[:, i]) for i in range(n)]
    scale = np.array([hi - lo for lo, hi in lo_hi] + [max(np.ptp(y), 1e-12)])
    shift = np.array([lo for lo, _ in lo_hi] + [float(y.min())])
    Z = (np.column_stack([X, y]) - shift) / scale               # clustering on the unit box
    centres, u = fcm(Z, clusters, m=m, seed=seed)
    um = u ** m
    inputs = []
    for i in range(n):
        lo, hi = lo_hi[i]
        terms = []
        for k in range(clusters):
            var = float(um[k] @ (Z[:, i] - centres[k, i]) ** 2 / um[k].sum())
            sigma = max(math.sqrt(var), 0.02) * scale[i]
            terms.append({"name": f"c{k}", "kind": "Gaussian", "params": [float(shift[i] + centres[k, i] * scale[i]), float(sigma)]})
        inputs.append({"name": names[i], "range": (lo, hi), "lock_range": False, "terms": terms})
    rules = ["if " + " and ".join(f"{v} is c{k}" for v in names) for k in range(clusters)]
    return least_squares(FuzzySystem(_ts_spec(inputs, rules, n, order, "fcm", output, _range(y))), X, y, order=order)


# ---------------------------------------------------------------- least squares

def as_takagi_sugeno(system: FuzzySystem, order: int = 1) -> dict:
    """A system's spec as a Takagi-Sugeno system with the same inputs and antecedents, each rule
    given its own consequent term ``r<l>`` (Constant or Linear, zeros; rule weights kept).

    Parameters
    ----------
    system : FuzzySystem
        One output and one rule block.
    order : int
        0 constant or 1 linear consequents.

    Returns
    -------
    dict
        The specification (see ``FuzzySystem.spec()``).
    """
    spec = copy.deepcopy(system.spec())
    if len(spec["outputs"]) != 1 or len(spec["rule_blocks"]) != 1:
        raise ParameterError(f"fitting needs one output and one rule block, the system has {len(spec['outputs'])} and {len(spec['rule_blocks'])}")
    out = spec["outputs"][0]
    n = len(spec["inputs"])
    size = n + 1 if order == 1 else 1
    block = spec["rule_blocks"][0]
    rules = []
    for l, r in enumerate(block["rules"]):
        head, sep, tail = r.partition(" then ")
        if not sep:
            raise ParameterError(f"rule {l + 1} has no consequent: {r!r}")
        weight = tail[tail.index(" with "):] if " with " in tail else ""
        rules.append(f"{head} then {out['name']} is r{l}{weight}")
    block["rules"] = rules
    block["implication"] = None
    block["activation"] = block.get("activation") or "General"
    out.update(defuzzifier="WeightedAverage TakagiSugeno", aggregation=None,
               terms=[{"name": f"r{l}", "kind": "Linear" if order == 1 else "Constant", "params": [0.0] * size, "text": ""}
                      for l in range(len(rules))])
    spec["firing_threshold"] = 0.0
    return spec


def regressor(system: FuzzySystem, X, order: int = 1) -> np.ndarray:
    """The least-squares regressor of a Takagi-Sugeno system: output = regressor @ consequents.

    Parameters
    ----------
    system : FuzzySystem
        The system (its firing strengths are used).
    X : array_like
        (N, n) inputs.
    order : int
        0: the normalised firing strengths w_l; 1: w_l [x_1 .. x_n, 1], rule by rule.

    Returns
    -------
    numpy.ndarray
        (N, rules) or (N, rules (n + 1)).
    """
    X = np.asarray(X, dtype=float).reshape(len(X), -1)
    W = np.array([system.firing(row) for row in X], dtype=float)
    total = W.sum(axis=1, keepdims=True)
    Wn = np.divide(W, total, out=np.zeros_like(W), where=total > 0)
    if order == 0:
        return Wn
    Xe = np.column_stack([X, np.ones(len(X))])
    return (Wn[:, :, None] * Xe[:, None, :]).reshape(len(X), -1)


def _solve(ts: FuzzySystem, X, y, order: int, ridge: float):
    """(consequents, fitted outputs) of the TS system ``ts`` by least squares."""
    A = regressor(ts, X, order)
    if ridge > 0:
        theta, *_ = np.linalg.lstsq(np.vstack([A, math.sqrt(ridge) * np.eye(A.shape[1])]),
                                    np.concatenate([y, np.zeros(A.shape[1])]), rcond=None)
    else:
        theta, *_ = np.linalg.lstsq(A, y, rcond=None)
    return theta, A @ theta


def least_squares(system: FuzzySystem, X, y, *, order: int = 1, ridge: float = 0.0) -> FuzzySystem:
    """A system with its consequents solved by linear least squares.

    Parameters
    ----------
    system : FuzzySystem
        The inputs and antecedents to keep (see :func:`as_takagi_sugeno`).
    X : array_like
        (N, n) inputs.
    y : array_like
        (N,) outputs.
    order : int
        0 constants or 1 linear functions of the inputs.
    ridge : float
        > 0 adds Tikhonov regularisation (for rules the data barely fire).

    Returns
    -------
    FuzzySystem
        Exact when the structure is right (the data come from such a system).
    """
    if order not in (0, 1):
        raise ParameterError(f"order: 0 (constant) or 1 (linear) consequents, got {order!r}")
    X, y = _data(X, y)
    spec = as_takagi_sugeno(system, order)
    theta, _ = _solve(FuzzySystem(spec), X, y, order, ridge)
    size = X.shape[1] + 1 if order == 1 else 1
    for l, term in enumerate(spec["outputs"][0]["terms"]):
        term["params"] = [float(v) for v in theta[l * size:(l + 1) * size]]
    lo, hi = spec["outputs"][0]["range"]
    fit_lo, fit_hi = float(min(lo, y.min())), float(max(hi, y.max()))
    spec["outputs"][0]["range"] = (fit_lo, fit_hi)
    return FuzzySystem(spec)


# ---------------------------------------------------------------- membership parameters

class _Codec:
    """The tunable input-term parameters of a spec <-> a point of [0, 1]^d.

    Triangle / Trapezoid: the vertices, each mapped onto the variable's range and sorted (so they
    stay ordered and inside the range); a vertex on a bound of the range (a shoulder) stays there,
    so that the sets keep covering the range's ends. Gaussian: the mean over the range, the width on a log scale
    over [range / 100, range]. Bell: centre, width as Gaussian's, slope on a log scale over [0.5, 20]."""

    def __init__(self, spec: dict):
        self.spec = spec
        self.slots = []          # (input index, term index, kind, lo, hi)
        for i, v in enumerate(spec["inputs"]):
            lo, hi = v["range"]
            for j, t in enumerate(v["terms"]):
                if t["kind"] in TUNABLE_KINDS:
                    self.slots.append((i, j, t["kind"], float(lo), float(hi)))

    @staticmethod
    def _log(v, a, b):
        return (math.log(min(max(v, a), b)) - math.log(a)) / (math.log(b) - math.log(a))

    @staticmethod
    def _exp(x, a, b):
        return math.exp(math.log(a) + x * (math.log(b) - math.log(a)))

    def encode(self) -> np.ndarray:
        out = []
        for i, j, kind, lo, hi in self.slots:
            p = self.spec["inputs"][i]["terms"][j]["params"]
            w = hi - lo
            lin = [min(max((v - lo) / w, 0.0), 1.0) for v in p]
            if kind in ("Triangle", "Trapezoid"):
                out += sorted(v for v in lin if 0.0 < v < 1.0)
            elif kind == "Gaussian":
                out += [lin[0], self._log(p[1], w / 100, w)]
            else:
                out += [lin[0], self._log(p[1], w / 100, w), self._log(p[2], 0.5, 20.0)]
        return np.array(out, dtype=float)

    def decode(self, x) -> dict:
        spec = copy.deepcopy(self.spec)
        k = 0
        for i, j, kind, lo, hi in self.slots:
            w = hi - lo
            t = spec["inputs"][i]["terms"][j]
            if kind in ("Triangle", "Trapezoid"):
                p = self.spec["inputs"][i]["terms"][j]["params"]
                pinned = [v for v in p if v <= lo or v >= hi]
                n = len(p) - len(pinned)
                t["params"] = sorted([float(v) for v in pinned] + [lo + w * float(v) for v in x[k:k + n]])
                k += n
            elif kind == "Gaussian":
                t["params"] = [lo + w * float(x[k]), self._exp(float(x[k + 1]), w / 100, w)]
                k += 2
            else:
                t["params"] = [lo + w * float(x[k]), self._exp(float(x[k + 1]), w / 100, w), self._exp(float(x[k + 2]), 0.5, 20.0)]
                k += 3
        return spec

    def __len__(self) -> int:
        return len(self.encode())


def fit_memberships(system: FuzzySystem, X, y, *, order: int = 1, budget: int = 2000, sigma: float = 0.1, seed: int = 0,
                    ridge: float = 1e-10, progress=None) -> FuzzySystem:
    """A system with its input sets fitted to data by CMA-ES, the consequents solved by least squares
    for every candidate. Triangle and Trapezoid vertices stay sorted and inside the variable's range
    (a vertex on a bound stays there); Gaussian and Bell widths move on a log scale.

    Parameters
    ----------
    system : FuzzySystem
        The start.
    X : array_like
        (N, n) inputs.
    y : array_like
        (N,) outputs.
    order : int
        0 constant or 1 linear consequents.
    budget : int
        Candidate evaluations.
    sigma : float
        CMA-ES's initial step in the normalised parameter box.
    seed : int
        The CMA-ES seed.
    ridge : float
        Regularisation of the least squares.
    progress : callable, optional
        Called after each generation with evaluations, budget and best (the training RMS).

    Returns
    -------
    FuzzySystem
        The best system found (the start's sets if nothing beats them).
    """
    try:
        from cmaes import CMA
    except ImportError:
        raise ImportError("fitting membership functions needs the cmaes package: pip install 'adaptfuzz[tune]'") from None
    X, y = _data(X, y)
    start = FuzzySystem(as_takagi_sugeno(system, order)) if system.kind != "TakagiSugeno" else system
    codec = _Codec(copy.deepcopy(start.spec()))
    if not codec.slots:
        raise ParameterError(f"no input term of a tunable kind ({', '.join(TUNABLE_KINDS)}) in the system")

    def cost(x):
        spec = codec.decode(x)
        try:
            _, fitted = _solve(FuzzySystem(spec), X, y, order, ridge)
        except ValueError:
            return math.inf, None
        e = float(np.sqrt(np.mean((fitted - y) ** 2)))
        return (e if math.isfinite(e) else math.inf), spec

    x0 = codec.encode()
    best_cost, best = cost(x0)     # the start's spec as the codec reads it back
    d = len(x0)
    opt = CMA(mean=np.clip(x0, 0, 1), sigma=sigma, bounds=np.array([[0.0, 1.0]] * d), seed=seed)
    used = 1
    while used + opt.population_size <= budget:
        sols = []
        for _ in range(opt.population_size):
            x = opt.ask()
            c, s = cost(x)
            sols.append((x, c if math.isfinite(c) else 1e300))
            if c < best_cost:
                best_cost, best = c, s
        used += len(sols)
        opt.tell(sols)
        if progress is not None:
            progress({"evaluations": used, "budget": budget, "best": best_cost})
        if opt.should_stop():
            break
    return least_squares(FuzzySystem(best), X, y, order=order, ridge=ridge)
