"""simulate(experiment) -> Result: the core loop, with named arrays and metrics.

An experiment is an `adaptfuzz.Experiment` (or a packaged name or TOML path), or the core
objects themselves: ``simulate(plant=..., controller=..., reference=..., settings=..., x0=...)``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, metrics
from .config import Experiment
from .config.budgets import check_logs
from .config.tables import Context
from .errors import ConfigError, ParameterError


@dataclass
class Result:
    """One run of the closed loop: named arrays, status and metrics.

    Every array shares the time base ``t`` (one row per control period) except ``theta``, which is
    logged at ``theta_t``.

    Parameters
    ----------
    t : numpy.ndarray
        (N,) sample times, s.
    x : numpy.ndarray
        (N, nx) true plant state.
    x_ref : numpy.ndarray
        (N, n) reference of the tracked states.
    e : numpy.ndarray
        (N, n) tracking error e = x - x*.
    u : numpy.ndarray
        (N,) input applied to the plant (after the actuator).
    u_cmd : numpy.ndarray
        (N,) controller output before the actuator.
    theta : numpy.ndarray
        (M, rules) Theta-hat, one row per logged sample.
    theta_t : numpy.ndarray
        (M,) times of the rows of ``theta``, s.
    E1 : numpy.ndarray
        (N,) filtered error E1 = B^T P E.
    V : numpy.ndarray
        (N,) the controller's Lyapunov monitor: 1/2 E^T P E for the adaptive fuzzy controller
        (eq. 17); E^T P E + (|b|/|b_hat|) Theta-tilde^T Gamma^-1 Theta-tilde for the Theorem 1
        controller when the true parameters are known (eq. 9), its E part otherwise.
    theta_final : numpy.ndarray
        Theta-hat at the end of the run.
    status : str
        "ok", or "diverged" (a non-finite value or a state out of its bounds).
    diverged_at : float or None
        Time of the divergence, s; None when the run held.
    reason : str
        Why the run diverged ("" when it held).
    metrics : dict of str to float
        The metrics of `adaptfuzz.metrics.compute`; after a divergence the tracking metrics are inf.
    theta_true : numpy.ndarray or None, optional
        The true parameters beside ``theta`` where known (matched plants), else None.
    regressor : numpy.ndarray or None, optional
        (N, p) the controller's regressor Psi where it exposes one (Theorem 1), else (0, 0).
    experiment : Experiment or None, optional
        The experiment that was run; None for a run from core objects.
    meta : dict, optional
        What the controller's builder records besides (design matrices, the true parameters).
    verdict : str, default "pass"
        "pass" or "fail": the experiment's success criteria (the ``[metrics]`` table's ``max_*``
        bounds, `adaptfuzz.metrics.verdict`). A run that diverged fails, and a run that held but
        misses a bound (a swung-up pole that hangs) fails; without criteria a run that held passes.
    verdict_reasons : list of str, optional
        Why the verdict is "fail" (empty when it passes).

    Examples
    --------
    >>> import adaptfuzz
    >>> result = adaptfuzz.simulate("paper")
    >>> result.ok, result.e.shape
    (True, (20001, 2))
    """

    t: np.ndarray
    x: np.ndarray
    x_ref: np.ndarray
    e: np.ndarray
    u: np.ndarray
    u_cmd: np.ndarray
    theta: np.ndarray
    theta_t: np.ndarray
    E1: np.ndarray
    V: np.ndarray
    theta_final: np.ndarray
    status: str
    diverged_at: float | None
    reason: str
    metrics: dict[str, float]
    theta_true: np.ndarray | None = None
    regressor: np.ndarray | None = None
    experiment: Experiment | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    verdict: str = "pass"
    verdict_reasons: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when the run held (``status == "ok"``)."""
        return self.status == "ok"

    @property
    def passed(self) -> bool:
        return self.verdict == "pass"

    def __repr__(self) -> str:
        name = self.experiment.name if self.experiment is not None else "run"
        span = f"t = 0 .. {self.t[-1]:g} s, {len(self.t)} rows" if len(self.t) else "no rows"
        status = self.status if self.ok else f"diverged at {self.diverged_at:g} s: {self.reason}"
        m = self.metrics
        return (f"Result({name!r}, {status}, {span}, rms_e1_steady={m.get('rms_e1_steady', float('nan')):.3g}, "
                f"max_abs_u={m.get('max_abs_u', float('nan')):.3g}, verdict={self.verdict})")


def _experiment(experiment: Experiment | str, overrides: dict) -> Experiment:
    if not isinstance(experiment, Experiment):
        if not isinstance(experiment, (str, Path)):
            got = "None" if experiment is None else type(experiment).__name__
            raise ConfigError("", f"an experiment is an Experiment, a packaged name or a TOML path, got {got}")
        experiment = Experiment.load(experiment)
    if overrides:
        experiment = experiment.with_overrides({k.replace("__", "."): v for k, v in overrides.items()})
    return experiment


def _run_args(experiment: Experiment) -> dict:
    """The core loop's keyword arguments for a built experiment."""
    b = experiment.built
    return dict(plant=b.plant.plant, controller=b.controller.controller, reference=b.reference, x0=b.x0,
                settings=b.settings, disturbance=b.disturbance, sensor=b.sensor, actuator=b.actuator)


def _judge(out: dict, m: dict, criteria: dict) -> tuple[dict, str, list[str]]:
    """A run's reported metrics (inf after a divergence), verdict and its reasons."""
    m = metrics.of_status(out["status"], m)
    verdict, reasons = metrics.verdict(out["status"], m, criteria, diverged_at=out["diverged_at"], reason=out["reason"])
    return m, verdict, reasons


def _result(out: dict, experiment: Experiment | None, *, steady_from: float = 5.0, settling_band: float = 0.01,
            meta: dict | None = None) -> Result:
    if experiment is not None:
        b = experiment.built
        steady_from, settling_band, meta = b.steady_from, b.settling_band, b.controller.meta
    criteria = experiment.built.criteria if experiment is not None else {}
    meta = dict(meta or {})
    if "metrics" in out:   # computed in the core's thread that ran it, over the same window
        m = dict(zip(metrics.KEYS, out["metrics"]))
    else:
        m = metrics.compute(out["t"], out["e"], out["u"], steady_from=steady_from, settling_band=settling_band)
    m, verdict, reasons = _judge(out, m, criteria)
    return Result(
        t=out["t"], x=out["x"], x_ref=out["x_ref"], e=out["e"], u=out["u"], u_cmd=out["u_cmd"], theta=out["theta"],
        theta_t=out["theta_t"], E1=out["E1"], V=out["V"], theta_final=out["theta_final"], status=out["status"],
        diverged_at=out["diverged_at"], reason=out["reason"], metrics=m, experiment=experiment,
        meta=meta, theta_true=meta.get("theta_true"), regressor=out.get("regressor"), verdict=verdict,
        verdict_reasons=reasons,
    )


def simulate(experiment: Experiment | str | Path | None = None, *, plant=None, controller=None, reference=None,
             settings=None, x0=None, disturbance=None, sensor=None, actuator=None, steady_from: float | None = None,
             settling_band: float | None = None, **overrides) -> Result:
    """Run one closed loop.

    Parameters
    ----------
    experiment : Experiment, str or Path, optional
        An experiment, or a packaged name ("paper") or TOML path to load. Without it, give the
        loop's core objects (the next eight parameters, at least the first four); the Result
        equals an experiment file's with the same objects.
    plant : adaptfuzz.plants.Plant, optional
        The plant.
    controller : adaptfuzz.controllers.Controller, optional
        The controller; the run works on a copy, so it keeps its Theta-hat(0).
    reference : adaptfuzz.signals.Signal, optional
        The reference x*(t) of the first tracked state (the others are its derivatives).
    settings : adaptfuzz.signals.Settings, optional
        Timing, tracked states and divergence bounds.
    x0 : array_like, optional
        The initial plant state (default zero).
    disturbance : adaptfuzz.signals.Signal, optional
        The disturbance d(t) (default none).
    sensor : adaptfuzz.signals.Sensor, optional
        Measurement noise and quantisation (default ideal).
    actuator : adaptfuzz.signals.Actuator, optional
        Delay, rate limit and saturation (default ideal).
    steady_from : float, optional
        With core objects: the start of the metrics' steady window, s (default 5); an
        experiment has its own ``[metrics]``.
    settling_band : float, optional
        With core objects: the band of the settling time (default 0.01).
    **overrides
        With an experiment, every keyword sets a dotted key of it, "__" standing for ".":
        ``simulate("paper", controller__gamma=500)``; ``reference={...}`` replaces its table.

    Returns
    -------
    Result
        The run's arrays, status and metrics.

    Raises
    ------
    ConfigError
        When neither an experiment nor the four required core objects are given, an override
        names no key of the experiment, or the experiment file is invalid.
    ParameterError
        When the core refuses an argument (a state of the wrong length).
    Exception
        An exception raised by a Python plant, as it was, with its traceback.

    Examples
    --------
    >>> import adaptfuzz
    >>> adaptfuzz.simulate("paper", controller__gamma=500).status
    'ok'

    From core objects, as a user's own script builds them:

    >>> import math
    >>> from adaptfuzz import design
    >>> from adaptfuzz.controllers import AdaptiveFuzzyController, GridFls, TriangularPartition
    >>> from adaptfuzz.plants import Pendulum
    >>> from adaptfuzz.signals import Settings, Signal
    >>> fls = GridFls([TriangularPartition.uniform(5, 0.5), TriangularPartition.uniform(5, 2.0)])
    >>> dyn = design.error_dynamics(2, poles=[-5.0, -5.0], q=[100.0, 1.0])
    >>> result = adaptfuzz.simulate(
    ...     plant=Pendulum(), controller=AdaptiveFuzzyController(fls=fls, p=dyn.p, b_hat=1.0, gamma=3000.0,
    ...                                        theta0=[0.0] * fls.n_rules),
    ...     reference=Signal.sine(amplitude=math.pi / 6, omega=1.0),
    ...     settings=Settings(ts=1e-3, t_end=10.0, tracked=[0, 1]), x0=[math.pi / 12, 0.0])
    >>> result.status
    'ok'
    """
    given = {k: v for k, v in (("plant", plant), ("controller", controller), ("reference", reference), ("settings", settings),
                               ("x0", x0), ("disturbance", disturbance), ("sensor", sensor), ("actuator", actuator),
                               ("steady_from", steady_from), ("settling_band", settling_band)) if v is not None}
    if experiment is not None or (overrides and not given):
        if experiment is None:
            raise ConfigError("", f"dotted-key overrides ({', '.join(overrides)}) apply to an experiment: give one")
        # with an experiment, every keyword is a dotted-key override ("reference" sets the table)
        experiment = _experiment(experiment, {**given, **overrides})
        return _result(_core.simulate(**_run_args(experiment)), experiment)
    if not given:
        raise ConfigError("", "give an experiment (an Experiment, a packaged name or a TOML path) or core objects "
                              "(plant=, controller=, reference=, settings=)")
    missing = [k for k in ("plant", "controller", "reference", "settings") if k not in given]
    if missing:
        raise ConfigError("", f"simulate with core objects needs {', '.join(missing)}")
    if overrides:
        raise ConfigError("", f"dotted-key overrides ({', '.join(overrides)}) apply to an experiment, not to core objects")
    for key, cls in _CORE_ARGUMENTS.items():
        if key in given and not isinstance(given[key], cls):
            reason = f"must be an adaptfuzz {cls.__name__}, got {type(given[key]).__name__} {given[key]!r}"[:200]
            raise ParameterError(f"{key}: {reason}", key, reason)
    window = {"steady_from": given.pop("steady_from", 5.0), "settling_band": given.pop("settling_band", 0.01)}
    given.setdefault("x0", np.zeros(plant.dim))
    check_logs(settings, plant.dim, np.asarray(controller.theta).size, 0, None, Context(None))
    return _result(_core.simulate(**given), None, **window)


#: The core class each core-object argument of `simulate` must be an instance of.
_CORE_ARGUMENTS = {"plant": _core.Plant, "controller": _core.Controller, "reference": _core.Signal, "settings": _core.Settings,
                   "disturbance": _core.Signal, "sensor": _core.Sensor, "actuator": _core.Actuator}


def run_inputs(experiment: Experiment, *, thin: bool = False) -> tuple[dict, tuple]:
    """What a task needs to run an experiment: the core loop's arguments and the metrics' window.

    Parameters
    ----------
    experiment : Experiment
        A built experiment.
    thin : bool, default False
        Log Theta-hat once instead of every period: a run whose metrics only are kept then copies
        no (rows x rules) log (the metrics do not read it; the dynamics are the same).

    Returns
    -------
    runs : dict
        The core loop's keyword arguments (core objects, which pickle by value).
    window : tuple
        ``(steady_from, settling_band, criteria)`` for the run's metrics and verdict (`run_chunk`).
    """
    b = experiment.built
    args = _run_args(experiment)
    if thin:
        st = b.settings
        args["settings"] = _core.Settings(ts=st.ts, t_end=st.t_end, tracked=st.tracked, substeps=st.substeps, bounds=st.bounds,
                                          mode=st.mode, theta_every=max(st.n_steps, 1), wrap=st.wrap)
    return args, (b.steady_from, b.settling_band, b.criteria)


def to_result(out: dict, experiment: Experiment) -> Result:
    """The Result of an experiment's run from the core's logs (`run_chunk` with ``full``).

    Parameters
    ----------
    out : dict
        The logs of the core.
    experiment : Experiment
        The experiment that was run.

    Returns
    -------
    Result
        As `simulate` returns it.
    """
    return _result(out, experiment)


def summary(result: Result) -> dict:
    """What a study keeps of a run: status, divergence, metrics and, where the Result has one, the verdict.

    Parameters
    ----------
    result : Result
        A run.

    Returns
    -------
    dict
        ``status``, ``diverged_at``, ``reason``, ``metrics`` and ``verdict`` (None when the Result
        carries none).
    """
    return {"status": result.status, "diverged_at": result.diverged_at, "reason": result.reason,
            "metrics": result.metrics, "verdict": getattr(result, "verdict", None)}


#: The environment variable that sends the batches of the core to its ensemble (SIMD lanes) when
#: it is "1": every run the same bits either way; off by default while the lanes are slower than
#: the scalar loop on the paper study (docs/ensemble.md, benchmarks/RESULTS.md).
ENSEMBLE_VARIABLE = "ADAPTFUZZ_ENSEMBLE"


def use_ensemble() -> bool:
    """Whether the core's batches step runs of one shape in SIMD lanes (``ADAPTFUZZ_ENSEMBLE=1``).

    Returns
    -------
    bool
        True when the environment variable `ENSEMBLE_VARIABLE` is "1". Read in the process that
        runs the chunk (an executor's worker reads its own environment).
    """
    return os.environ.get(ENSEMBLE_VARIABLE, "0").strip() == "1"


def run_chunk(runs: list[dict], windows: list[tuple], full: bool = False, thin: int = 1) -> tuple[str, list]:
    """Run one chunk of closed loops in the core: the task that an executor's worker executes.

    The inputs are core objects (they pickle by value) and plain numbers, so the task travels to
    any ``concurrent.futures`` executor; the core runs the chunk in parallel over its threads.

    Parameters
    ----------
    runs : list of dict
        The core loop's keyword arguments of each run.
    windows : list of tuple
        ``(steady_from, settling_band, criteria)`` of each run, for its metrics (computed in the
        core, which then keeps no log) and its verdict.
    full : bool, default False
        Return the logs (dicts of arrays, with the metrics the core computed over each window)
        instead of the summaries of `summary`.
    thin : int, default 1
        With ``full``, keep every ``thin``-th row of each run's logs (and the last); the metrics are
        computed from the full logs first.

    Returns
    -------
    version : str
        The adaptfuzz version of the process that ran the chunk (the driver refuses another).
    outputs : list
        One per run, in order: its logs with ``full``, else its summary.
    """
    from .version import __version__

    if full:
        return __version__, _core.simulate_batch(runs, windows=[(w[0], w[1]) for w in windows], logs=True, thin=thin,
                                                 lanes=use_ensemble())
    outs = _core.simulate_batch(runs, windows=[(w[0], w[1]) for w in windows], lanes=use_ensemble())
    found = []
    for out, (_, _, criteria) in zip(outs, windows):
        m, verdict, _ = _judge(out, dict(zip(metrics.KEYS, out["metrics"])), criteria)
        found.append({"status": out["status"], "diverged_at": out["diverged_at"], "reason": out["reason"], "metrics": m,
                      "verdict": verdict})
    return __version__, found


#: Runs per core in a chunk of `simulate_many` run in this process: every run's logs are kept
#: (5.8 MB for a paper run) and two chunks are in flight, which at half the studies' chunk stay
#: better within the caches' reach (measured, full paper runs on 2 threads: 0.79 of the core's
#: rate at 8 per core, 0.70 at 16).
FULL_CHUNK_PER_CORE = 8


def default_chunk(executor=None) -> int:
    """Runs per chunk: enough per core thread for the core's threads to stay busy (16 per core).

    Parameters
    ----------
    executor : concurrent.futures.Executor, optional
        With an executor a chunk is one task; the same size serves.

    Returns
    -------
    int
        The default chunk size.
    """
    return 16 * (os.cpu_count() or 1)


def map_chunks(chunks, *, executor=None, full: bool = False, in_flight: int | None = None, thin: int = 1):
    """Run chunks of runs, locally in the core or as tasks of an executor, yielding them as they finish.

    Parameters
    ----------
    chunks : iterable of (key, runs, windows)
        Each chunk's key (handed back with it), the core arguments of its runs and their windows
        (`run_chunk`).
    executor : concurrent.futures.Executor, optional
        Any executor (a process pool, ``dask.distributed.Client.get_executor()``, mpi4py's
        ``MPIPoolExecutor``); without one the chunks run here, one after the other, on a thread
        of this process that overlaps the preparation of the next chunk.
    full : bool, default False
        Return logs rather than summaries (`run_chunk`).
    thin : int, default 1
        With ``full``, keep every ``thin``-th row of the logs (`run_chunk`).
    in_flight : int, optional
        With an executor, how many chunks are submitted ahead (default 4 plus twice the workers the
        executor reports, else 8): the driver holds that many chunks at most.

    Yields
    ------
    key, outputs
        Each chunk's key and its outputs, in the order the chunks finish (in order without an executor).

    Raises
    ------
    ConfigError
        When a worker runs another version of adaptfuzz.
    Exception
        What a task raised, as it was.
    """
    from .version import __version__

    def checked(version, outs):
        if version != __version__:
            raise ConfigError("executor", f"a worker runs adaptfuzz {version}, this process {__version__}: install the same version on every worker")
        return outs

    from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

    if executor is None:
        # one thread runs the chunks (the core releases the GIL and uses every core) while this one
        # builds the next chunk and stores the last: the serial Python work overlaps the core's
        with ThreadPoolExecutor(max_workers=1, thread_name_prefix="adaptfuzz-batch") as local:
            yield from map_chunks(chunks, executor=local, full=full, in_flight=2, thin=thin)
        return

    if in_flight is None:
        workers = getattr(executor, "_max_workers", None)
        in_flight = 4 + 2 * workers if isinstance(workers, int) else 8
    pending: dict = {}
    it = iter(chunks)
    try:
        while True:
            while len(pending) < in_flight:
                try:
                    key, runs, windows = next(it)
                except StopIteration:
                    break
                pending[executor.submit(run_chunk, runs, windows, full, thin)] = key
            if not pending:
                return
            done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
            # the finished ones in the order they were submitted (a set has none): a single worker's
            # chunks, this process's own, are so handed back in order
            finished = [(f, pending.pop(f)) for f in list(pending) if f in done]
            done = None
            while finished:
                f, key = finished.pop(0)
                outs = checked(*f.result())
                # a finished future holds its chunk's outputs: no reference to it or them is left
                # here once the caller has taken them, so that the caller frees a chunk as soon as
                # it is done with it, while the next chunk runs (not after)
                f = None
                yield key, outs
                outs = None
    finally:
        for f in pending:
            f.cancel()


#: From this many runs on, `simulate_many` keeps thinned logs by default (``full_logs=None``):
#: 1,024 full paper runs hold 6 GB of logs, thinned ones 0.2 GB.
THIN_FROM = 1024
#: The rows a thinned Result keeps: every this many control periods, and the last.
THIN_EVERY = 10


def simulate_many(experiments, *, chunk: int | None = None, on_result=None, keep: bool = True, executor=None,
                  full_logs: bool | None = None) -> list[Result]:
    """Run several experiments in parallel in the core (one thread per core, GIL released), or on an executor.

    Results come in the order of ``experiments`` and equal what `simulate` gives for each, whatever
    the executor and the chunking.

    Parameters
    ----------
    experiments : iterable of Experiment, str or Path
        The experiments, or packaged names or TOML paths to load.
    chunk : int, optional
        How many runs go to the core (or make one executor task) at a time (default
        `FULL_CHUNK_PER_CORE` per core here, `default_chunk` with an executor). ``on_result`` is
        called as each chunk finishes, so that long studies can show progress and save what is
        done before an interruption.
    on_result : callable, optional
        ``on_result(index, result)``, called for every run in order as its chunk finishes.
    keep : bool, default True
        With False the results are only handed to ``on_result`` (a large sweep then holds one
        chunk in memory) and an empty list is returned.
    executor : concurrent.futures.Executor, optional
        Run the chunks as tasks of this executor (a process pool, a Dask client's
        ``get_executor()``, mpi4py's ``MPIPoolExecutor``); the experiments are built here and their
        core objects sent.
    full_logs : bool, optional
        True: every Result holds every row of its run. False: each holds every `THIN_EVERY`-th row
        and the last (Theta-hat likewise), its metrics and verdict still computed from the full
        logs in the core. None (default): full logs below `THIN_FROM` runs, thinned from there on.

    Returns
    -------
    list of Result
        One per experiment, in their order (empty with ``keep=False``).

    Raises
    ------
    ValueError
        When ``chunk`` < 1.
    ConfigError
        When an experiment cannot be loaded, or a worker runs another version of adaptfuzz.

    Examples
    --------
    >>> import adaptfuzz
    >>> base = adaptfuzz.Experiment.load("paper")
    >>> runs = adaptfuzz.simulate_many([base.with_overrides({"controller.gamma": g}) for g in (500, 3000)])
    >>> [r.status for r in runs]
    ['ok', 'ok']
    """
    exps = [_experiment(e, {}) for e in experiments]
    if chunk is None:
        chunk = default_chunk(executor) if executor is not None else FULL_CHUNK_PER_CORE * (os.cpu_count() or 1)
    if not isinstance(chunk, int) or isinstance(chunk, bool) or chunk < 1:
        raise ConfigError("chunk", f"must be >= 1, got {chunk!r}")
    if full_logs is not None and not isinstance(full_logs, bool):
        raise ConfigError("full_logs", f"must be True, False or None, got {full_logs!r}")
    thin = 1 if (full_logs if full_logs is not None else len(exps) < THIN_FROM) else THIN_EVERY
    chunks = ((start, [_run_args(e) for e in exps[start:start + chunk]],
               [(e.built.steady_from, e.built.settling_band, None) for e in exps[start:start + chunk]])
              for start in range(0, len(exps), chunk))
    results: list[Result] = []
    ready: dict[int, list] = {}
    nxt = 0
    for start, outs in map_chunks(chunks, executor=executor, full=True, thin=thin):
        ready[start] = outs
        del outs  # the chunk's logs are freed as soon as its runs are handed over, not at the next chunk
        while nxt in ready:  # hand the runs over in order, whatever order the chunks finish in
            for k, out in enumerate(ready.pop(nxt)):
                r = to_result(out, exps[nxt + k])
                if keep:
                    results.append(r)
                if on_result is not None:
                    on_result(nxt + k, r)
            nxt += chunk
    return results
