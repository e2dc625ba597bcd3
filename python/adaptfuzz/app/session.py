"""What one browser tab of the app works on, without any web library: the experiment, the edits
made to it, one run with its baselines, and what is drawn and downloaded from it.

The edits are ``KEY=TEXT`` assignments read exactly as ``adaptfuzz run --set`` reads them
(`adaptfuzz.Experiment.with_overrides` with a list), so a value behaves, and fails with the
same `adaptfuzz.ConfigError` message, in the app and on the command line.
"""

from __future__ import annotations

import copy
import io
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import Experiment
from ..errors import AdaptfuzzError
from ..simulation import Result, simulate
from ..studies.compare import MODEL_BASED, PRESETS
from .controls import lookup, value_text

__all__ = ["Edits", "Run", "Traces", "run_experiment", "traces", "minmax_indices", "decimate", "experiment_toml",
           "trajectory_csv", "verdict", "BASELINES", "DRAWN_POINTS", "baseline_experiment"]

#: Points drawn per trace: the first and last sample and, per bucket, its smallest and largest;
#: two per pixel column of a plot 420 pixels wide, so the drawn line covers the pixels the whole
#: series would.
DRAWN_POINTS = 840

#: Baseline controllers as ``adaptfuzz compare`` runs them (tuned on the paper's pendulum); a
#: model-based baseline designs on the experiment's plant table.
BASELINES: dict[str, dict] = {name: PRESETS[name] for name in ("pid", "lqr", "sliding-mode", "feedback-linearization", "wang")}


def baseline_experiment(exp: Experiment, name: str) -> Experiment:
    """The experiment with its controller replaced by a baseline controller.

    The baseline's table is that of `BASELINES` (as ``adaptfuzz compare`` runs it), or the
    experiment's own controller table when the experiment already uses a controller of that
    type. A model-based baseline without a ``model`` table designs on a copy of the
    experiment's ``[plant]`` table. Plant, signals, loop and metrics settings are kept.

    Parameters
    ----------
    exp : Experiment
        The experiment to run the baseline on.
    name : str
        A key of `BASELINES`: "pid", "lqr", "sliding-mode", "feedback-linearization" or "wang".

    Returns
    -------
    Experiment
        A new, built experiment; ``exp`` is not changed.

    Raises
    ------
    KeyError
        When ``name`` is not a baseline and not the experiment's own controller type.
    AdaptfuzzError
        When the baseline cannot be built for this experiment (a `ConfigError` or a
        `DesignError`, e.g. a model-based design on a plant it does not support).
    """
    own = exp.config.get("controller", {})
    table = copy.deepcopy(own if own.get("type") == name else BASELINES[name])
    if name in MODEL_BASED and "model" not in table:
        table["model"] = copy.deepcopy(exp.config["plant"])
    return exp.with_overrides({"controller": table})


@dataclass
class Edits:
    """The edits of an experiment: control assignments and free ``key = value`` lines.

    Both are ``--set`` assignments of dotted keys; the control assignments come first (in the
    order they were last made) and the free lines after them, so a free line wins over a
    control on the same key.

    Parameters
    ----------
    base : Experiment
        The experiment being edited (as loaded; it is never changed).
    assigned : dict of str to str, optional
        Dotted key to the text of its control (a TOML value), in the order of the edits
        (default none).
    free : list of str, optional
        Free ``key = value`` lines, applied after ``assigned`` (default none).
    """

    base: Experiment
    assigned: dict[str, str] = field(default_factory=dict)
    free: list[str] = field(default_factory=list)

    def set(self, key: str, text: str) -> None:
        """Set the text of a control's key.

        The assignment moves to the end of the order, and any free line on the same key is
        dropped, so that the control's value holds.

        Parameters
        ----------
        key : str
            The dotted key of the control (``controller.gamma``).
        text : str
            Its value as a TOML value (``500``, ``[-5, -5]``, ``pi/8``); surrounding blanks are
            ignored, and an empty text removes the assignment, so the experiment's own value
            (or the default) holds again.
        """
        self.assigned.pop(key, None)
        text = text.strip()
        if text:
            self.assigned[key] = text
        self.free = [line for line in self.free if line.split("=", 1)[0].strip() != key]

    def set_free(self, text: str) -> None:
        """Replace the free lines by those of a text.

        Parameters
        ----------
        text : str
            One ``dotted.key = value`` per line; blank lines and lines starting with ``#`` are
            left out. The lines are not checked here: `build` reads them.
        """
        self.free = [line.strip() for line in text.splitlines() if line.strip() and not line.strip().startswith("#")]

    def lines(self) -> list[str]:
        """The edits as ``--set`` assignments, in the order they apply.

        Returns
        -------
        list of str
            ``KEY=TEXT`` for each control assignment, then the free lines as they were given.
        """
        return [f"{k}={v}" for k, v in self.assigned.items()] + list(self.free)

    def build(self) -> Experiment:
        """The edited experiment, built (validated) as ``adaptfuzz run --set`` builds it.

        Returns
        -------
        Experiment
            The base experiment with the edits applied, or the base itself when there are none.

        Raises
        ------
        ConfigError
            When an edit is malformed, names no key of the experiment or gives an invalid value:
            the command line's message, naming the key.
        AdaptfuzzError
            When the edited experiment cannot be built otherwise (a `DesignError` of the
            controller's design, say).
        """
        lines = self.lines()
        exp = self.base.with_overrides(lines) if lines else self.base
        exp.built  # noqa: B018 - with_overrides builds; a packaged experiment is built on load
        return exp

    def settle(self, exp: Experiment) -> None:
        """Rewrite the assignments from the experiment they built.

        Each assignment becomes the text of its key's value in ``exp``, so that overlapping edits
        (a table and a key inside it) agree, and an assignment whose value equals the base
        experiment's own is dropped. The free lines are kept as they are.

        Parameters
        ----------
        exp : Experiment
            The experiment that `build` returned for these edits.
        """
        out = {}
        for k in self.assigned:
            v = lookup(exp.config, k)
            if v != lookup(self.base.config, k):
                out[k] = value_text(v)
        self.assigned = out


def minmax_indices(y: np.ndarray, points: int = DRAWN_POINTS) -> np.ndarray:
    """Indices of the samples that draw a series with about ``points`` points and keep its extremes.

    The series is cut into ``points // 2`` buckets of (nearly) equal length; the first and last
    sample are kept and, in each bucket, its smallest and its largest finite value. NaNs and
    infinities are ignored within a bucket (a bucket with none finite gives its first sample).

    Parameters
    ----------
    y : numpy.ndarray
        The series, one dimension.
    points : int, default DRAWN_POINTS
        About how many indices to return (at most ``points + 2``); a series no longer than this
        is kept whole.

    Returns
    -------
    numpy.ndarray
        Increasing, distinct indices into ``y``.

    Examples
    --------
    >>> import numpy as np
    >>> from adaptfuzz.app.session import minmax_indices
    >>> y = np.zeros(100); y[37] = 5.0; y[60] = -2.0
    >>> i = minmax_indices(y, points=10)
    >>> bool(37 in i and 60 in i and i[0] == 0 and i[-1] == 99)
    True
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    if n <= points:
        return np.arange(n)
    buckets = max(1, points // 2)
    edges = np.linspace(0, n, buckets + 1).astype(int)
    width = int(np.max(np.diff(edges)))
    idx = np.minimum(edges[:-1, None] + np.arange(width)[None, :], n - 1)
    valid = idx < edges[1:, None]
    vals = y[idx]
    lo = np.where(valid & np.isfinite(vals), vals, np.inf)
    hi = np.where(valid & np.isfinite(vals), vals, -np.inf)
    imin = idx[np.arange(buckets), np.argmin(lo, axis=1)]
    imax = idx[np.arange(buckets), np.argmax(hi, axis=1)]
    return np.unique(np.concatenate([[0, n - 1], imin, imax]))


def decimate(t: np.ndarray, y: np.ndarray, points: int = DRAWN_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """A curve reduced to about ``points`` points, with the extremes of y kept.

    Parameters
    ----------
    t : numpy.ndarray
        The sample times, s (or any abscissa), as long as ``y``.
    y : numpy.ndarray
        The values.
    points : int, default DRAWN_POINTS
        About how many points to keep (see `minmax_indices`).

    Returns
    -------
    t : numpy.ndarray
        The kept times, increasing as in the input.
    y : numpy.ndarray
        The kept values, as floats.
    """
    i = minmax_indices(y, points)
    return np.asarray(t)[i], np.asarray(y, dtype=float)[i]


def verdict(result: Result) -> tuple[bool, str]:
    """Whether a run passed, and a sentence that says why: the verdict the command line prints.

    A run passes when the loop holds (it did not diverge) and its metrics meet the experiment's
    ``[metrics]`` bounds (`Result.verdict`, the same "verdict pass" as ``adaptfuzz run``).

    Parameters
    ----------
    result : Result
        A run of an experiment (its ``experiment`` is set).

    Returns
    -------
    ok : bool
        True when the verdict is pass.
    sentence : str
        The verdict, with the divergence time in s and its reason, or the bounds met or missed.
    """
    if not result.ok:
        return False, f"verdict fail: diverged at t = {result.diverged_at:.4g} s ({result.reason})"
    bounds = result.experiment.built.criteria
    if result.verdict == "pass":
        met = ", ".join(f"{k} <= {v:g}" for k, v in bounds.items())
        return True, "verdict pass: the loop holds" + (f" and meets the [metrics] bounds ({met})" if met else
                                                       " (no [metrics] bounds)")
    return False, f"verdict fail: the loop holds, but {'; '.join(result.verdict_reasons)}"


def experiment_toml(exp: Experiment, edits: list[str] | None = None) -> str:
    """The experiment's configuration as a TOML document that ``adaptfuzz run`` reproduces exactly.

    A fuzzy-system file (``controller.system``) named relative to the experiment file is
    written as an absolute path, so that the document runs from anywhere. Comment lines at the
    top name the experiment, its source, the edits and the command that runs it.

    Parameters
    ----------
    exp : Experiment
        The (edited) experiment.
    edits : list of str, optional
        The ``KEY=TEXT`` assignments that made it, named in a comment line (default none).

    Returns
    -------
    str
        The TOML document (needs tomli-w, of the ``app`` extra).
    """
    import tomli_w

    cfg = copy.deepcopy(exp.config)
    ctl = cfg.get("controller")
    if isinstance(ctl, dict) and isinstance(ctl.get("system"), str) and exp.source:
        p = Path(ctl["system"]).expanduser()
        near = Path(exp.source).parent / p
        if not p.is_absolute() and near.exists():
            ctl["system"] = str(near.resolve())
    head = [f"# {exp.name}: written by `adaptfuzz app` from {exp.source or 'an experiment'}"]
    if edits:
        head.append("# edits: " + "; ".join(edits))
    head.append("# run it with: adaptfuzz run THIS_FILE.toml")
    return "\n".join(head) + "\n" + tomli_w.dumps(cfg)


def trajectory_csv(result: Result) -> str:
    """The run's trajectory as CSV text, one row per control period.

    The columns are t (s), the plant state x1..xn, the references x1_ref.. and errors e1.. of the
    tracked states, u (applied) and u_cmd (commanded), E1 and V, in the plant's units, with a
    header line and nine significant digits.

    Parameters
    ----------
    result : Result
        The run.

    Returns
    -------
    str
        The CSV document.
    """
    n = result.e.shape[1]
    cols = [result.t[:, None], result.x, result.x_ref, result.e, result.u[:, None], result.u_cmd[:, None],
            result.E1[:, None], result.V[:, None]]
    header = (["t"] + [f"x{i + 1}" for i in range(result.x.shape[1])] + [f"x{i + 1}_ref" for i in range(n)]
              + [f"e{i + 1}" for i in range(n)] + ["u", "u_cmd", "E1", "V"])
    buf = io.StringIO()
    np.savetxt(buf, np.hstack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.9g")
    return buf.getvalue()


@dataclass
class Traces:
    """The decimated curves of one run, by panel, with its status and metrics (see `traces`).

    Parameters
    ----------
    curves : dict of str to (numpy.ndarray, numpy.ndarray)
        Panel name to the kept times (s) and values.
    status : str
        The run's status ("ok", or why it stopped).
    metrics : dict of str to float
        The run's metrics, as `adaptfuzz.Result.metrics`.
    """

    curves: dict[str, tuple[np.ndarray, np.ndarray]]
    status: str
    metrics: dict[str, float]


def traces(result: Result, points: int = DRAWN_POINTS) -> Traces:
    """The decimated curves of a run by panel (see `decimate`), its status and metrics.

    Parameters
    ----------
    result : Result
        A run of an experiment (its ``experiment`` is set).
    points : int, default DRAWN_POINTS
        About how many points each curve keeps.

    Returns
    -------
    Traces
        The curves "x1" (the tracked state), "ref", "e1", "e1_steady" (over the steady window),
        "u" and "V" (its values > 0; NaN elsewhere), as (t, y) pairs.
    """
    b = result.experiment.built
    t = result.t
    tracked = b.plant.tracked[0]
    steady = t >= b.steady_from
    V = np.where(result.V > 0, result.V, np.nan)
    curves = {
        "x1": decimate(t, result.x[:, tracked], points),
        "ref": decimate(t, result.x_ref[:, 0], points),
        "e1": decimate(t, result.e[:, 0], points),
        "e1_steady": decimate(t[steady], result.e[steady, 0], points),
        "u": decimate(t, result.u, points),
        "V": decimate(t, V, points),
    }
    return Traces(curves, result.status, dict(result.metrics))


@dataclass
class Run:
    """One run of the edited experiment and of the chosen baselines, ready to draw.

    Parameters
    ----------
    experiment : Experiment
        The edited experiment that was run.
    result : Result
        Its run.
    traces : Traces
        Its decimated curves, status and metrics.
    baselines : dict of str to Traces or str
        Per chosen baseline, its curves, or the message of why it could not be built.
    build_ms : float
        Time to build the edited experiment, ms.
    sim_ms : float
        Time to simulate it, ms (the baselines not included).
    edits : list of str
        The ``KEY=TEXT`` assignments that made the experiment (`Edits.lines`).
    """

    experiment: Experiment
    result: Result
    traces: Traces
    baselines: dict[str, Traces | str]
    build_ms: float
    sim_ms: float
    edits: list[str]


def run_experiment(edits: Edits, baselines: list[str], points: int = DRAWN_POINTS) -> Run:
    """Build and simulate the edited experiment and the chosen baselines.

    Parameters
    ----------
    edits : Edits
        The edits to apply to their experiment.
    baselines : list of str
        Keys of `BASELINES` to run on the same plant, signals and loop settings; a baseline that
        cannot be built for this experiment is reported by its message instead of a run.
    points : int, default DRAWN_POINTS
        About how many points each drawn curve keeps (see `decimate`).

    Returns
    -------
    Run
        The run, its baselines and the time the build and the simulation took.

    Raises
    ------
    AdaptfuzzError
        When the edits do not build (see `Edits.build`).
    """
    t0 = time.perf_counter()
    exp = edits.build()
    t1 = time.perf_counter()
    result = simulate(exp)
    t2 = time.perf_counter()
    out: dict[str, Traces | str] = {}
    for name in baselines:
        try:
            out[name] = traces(simulate(baseline_experiment(exp, name)), points)
        except AdaptfuzzError as exc:
            out[name] = str(exc)
    return Run(exp, result, traces(result, points), out, (t1 - t0) * 1e3, (t2 - t1) * 1e3, edits.lines())

