"""The declaration of the experiment file and the study file: their top-level keys and the tables
that belong to no registered kind (``[initial]``, ``[simulation]``, ``[sensor]``, ``[actuator]``,
``[metrics]``, and the studies' ``[montecarlo]``, ``[tune]`` and ``[[compare]]``).

The tables of the registered kinds (plants, frictions, signals, controllers, modifications,
estimators) are declared next to their builders and found through the registry
(`adaptfuzz.config.registry`); see `adaptfuzz.config.schema` for what is derived from it all.
"""

from __future__ import annotations

from typing import Annotated, Literal

from ..metrics import CRITERION_KEY, KEYS
from .publish import json_schema_of, reference_of
from .schema import Table, key, nested

__all__ = ["InitialTable", "SimulationTable", "SensorTable", "ActuatorTable", "MetricsTable", "MonteCarloTable",
           "TuneTable", "json_schema", "reference", "ParameterSpec", "ScenariosTable", "ObjectiveTable", "ConstraintSpec", "CompareEntry", "EXPERIMENT_FILE", "STUDY_FILE", "DISTRIBUTIONS", "SEED_KEYS", "AGGREGATES", "SCALES",
           "METRICS"]

#: The distributions of ``[montecarlo.vary]``: name -> what its parameters are.
DISTRIBUTIONS = {
    "uniform": "[low, high]: uniform on [low, high)",
    "loguniform": "[low, high]: log-uniform, 0 < low < high",
    "normal": "[mean, std]",
    "lognormal": "[mu, sigma]: exp of a normal (mu, sigma)",
    "integers": "[low, high]: integers low <= k < high",
    "choice": "[v1, v2, ...]: one of the values, equally likely",
    "scale_uniform": "[low, high]: the base value times a uniform factor",
    "scale_normal": "[mean, std]: the base value times a normal factor",
    "scale_lognormal": "[mu, sigma]: the base value times a log-normal factor",
}
#: The keys that ``vary_noise_seed`` and ``vary_theta0_seed`` draw per run (integers in [0, 2^32)).
SEED_KEYS = {"vary_noise_seed": "sensor.seed", "vary_theta0_seed": "controller.seed"}
#: How a tuning parameter is searched.
SCALES = ("linear", "log", "integer")
#: How a metric is aggregated over the scenarios of a tuning study.
AGGREGATES = ("mean", "median", "worst", "best", "quantile")
#: The metrics of a run that a study's objective, constraints and success may name.
METRICS = tuple(KEYS)


class InitialTable(Table):
    """The initial plant state."""

    x0: Annotated[list[float], key("x(0), one value per plant state (default zeros), in the plant's state units")] = []


class SimulationTable(Table):
    """Timing of the run and what it logs."""

    ts: Annotated[float, key("the control period Ts", unit="s", gt=0)] = 1e-3
    t_end: Annotated[float, key("the run's length", unit="s", gt=0)] = 20.0
    substeps: Annotated[int, key("RK4 steps per control period (h = Ts / substeps)", ge=1)] = 1
    mode: Annotated[Literal["sampled", "continuous"], key("zero-order hold of u at Ts, or the controller and its adaptation "
                                                         "at every RK4 stage")] = "sampled"
    bounds: Annotated[list[list[float]], key("divergence bounds, [state index, bound] pairs (default the plant's)")] = []
    theta_every: Annotated[int, key("log Theta-hat every this many control periods", ge=1)] = 1
    log_every: Annotated[int, key("log the run every this many control periods (the last instant always)", ge=1)] = 1
    max_log_bytes: Annotated[float | str | None, key("the largest log a run may keep: bytes, or a size such as \"4 GiB\" "
                                                     "(default the log budget)", unit="B", gt=0)] = None


class SensorTable(Table):
    """Measurement noise and quantisation of the plant state."""

    noise_std: Annotated[list[float], key("standard deviation of Gaussian noise, one per plant state (default none)",
                                          ge=0)] = []
    quantum: Annotated[list[float], key("quantisation step, one per plant state (default none)", ge=0)] = []
    seed: Annotated[int, key("the noise generator's seed", ge=0, lt=2 ** 64)] = 0
    measured: Annotated[list[int], key("the plant states the sensors give (default all); others need "
                                       "[controller.estimator]", min_length=1)] = []


class ActuatorTable(Table):
    """Delay, rate limit and saturation of the input."""

    saturation: Annotated[float, key("bound on |u|, in the input's unit", gt=0)] = float("inf")
    rate_limit: Annotated[float, key("bound on |u'|, input units per second", gt=0)] = float("inf")
    delay: Annotated[int, key("transport delay, in control periods", ge=0, lt=2 ** 64)] = 0


_CRITERION = {"max_rms_e1_steady": "rms of e1 in the steady window", "max_abs_e1_steady": "max |e1| in the steady window",
              "max_rms_e2_steady": "rms of e2 in the steady window", "max_abs_u": "max |u| over the run",
              "max_settling_time": "the settling time"}
assert set(_CRITERION) == set(CRITERION_KEY.values())


class MetricsTable(Table):
    """The metrics' windows and the success criteria (the verdict): each max_* key bounds a metric from above."""

    steady_from: Annotated[float, key("start of the steady window (in [0, t_end))", unit="s", ge=0)] = 5.0
    settling_band: Annotated[float, key("the band of the settling time, in the first tracked state's unit", gt=0)] = 0.01
    max_rms_e1_steady: Annotated[float | None, key("success: the largest rms of e1 in the steady window", gt=0)] = None
    max_abs_e1_steady: Annotated[float | None, key("success: the largest max |e1| in the steady window", gt=0)] = None
    max_rms_e2_steady: Annotated[float | None, key("success: the largest rms of e2 in the steady window", gt=0)] = None
    max_abs_u: Annotated[float | None, key("success: the largest max |u| over the run", gt=0)] = None
    max_settling_time: Annotated[float | None, key("success: the longest settling time", unit="s", gt=0)] = None


# ---------------------------------------------------------------- studies

class MonteCarloTable(Table):
    """A Monte Carlo study: runs of an experiment with keys drawn from distributions."""

    experiment: Annotated[str | None, key("the base experiment: a packaged name or a path (in an experiment file: "
                                          "the file itself)")] = None
    runs: Annotated[int, key("the number of runs", gt=0)] = 100
    seed: Annotated[int, key("the seed of the draws", ge=0)] = 0
    vary: Annotated[dict[str, dict[Literal[tuple(DISTRIBUTIONS)], list]],
                    key("dotted key -> { distribution = [parameters] }: " + "; ".join(f"{k} {v}" for k, v in DISTRIBUTIONS.items()))] = {}
    vary_noise_seed: Annotated[bool, key("a fresh sensor.seed per run")] = False
    vary_theta0_seed: Annotated[bool, key("a fresh controller.seed (Theta-hat(0)) per run")] = False


class ParameterSpec(Table):
    """One tuned key and its search box."""

    bounds: Annotated[list[float], key("[low, high] of the search", min_length=2, max_length=2)]
    scale: Annotated[Literal[SCALES], key("how the box is searched")] = "linear"
    start: Annotated[float | None, key("the first candidate's value (default the experiment's)")] = None


class ScenariosTable(Table):
    """The scenarios a candidate is scored on: the nominal experiment and draws of distributions."""

    study: Annotated[str | None, key("a study whose [montecarlo] distributions and seed are drawn")] = None
    vary: Annotated[dict[str, dict[Literal[tuple(DISTRIBUTIONS)], list]], key("distributions as [montecarlo.vary] (instead of study)")] = {}
    seed: Annotated[int, key("the seed of the draws", ge=0)] = 0
    vary_theta0_seed: Annotated[bool, key("a fresh controller.seed per draw")] = False
    vary_noise_seed: Annotated[bool, key("a fresh sensor.seed per draw")] = False
    nominal: Annotated[bool, key("the experiment itself is training scenario 0")] = True
    training: Annotated[int, key("the number of training draws", ge=0)] = 0
    held_out: Annotated[int, key("draws after the training ones, never seen by the search", ge=0)] = 0


class ObjectiveTable(Table):
    """A term of the objective: a metric aggregated over the training scenarios."""

    metric: Annotated[Literal[METRICS], key("the metric minimised")]
    aggregate: Annotated[Literal[AGGREGATES], key("how it is aggregated over the scenarios")] = "mean"
    q: Annotated[float | None, key("aggregate = \"quantile\": the quantile", ge=0, le=1)] = None
    weight: Annotated[float, key("the term's weight in the sum", gt=0)] = 1.0


class ConstraintSpec(Table):
    """A bound on a metric aggregated over the training scenarios."""

    aggregate: Annotated[Literal[AGGREGATES], key("how the metric is aggregated over the scenarios")] = "worst"
    q: Annotated[float | None, key("aggregate = \"quantile\": the quantile", ge=0, le=1)] = None
    max: Annotated[float | str | None, key("the upper bound, or \"reference\" (the reference configuration's value)")] = None
    min: Annotated[float | str | None, key("the lower bound, or \"reference\"")] = None


class TuneTable(Table):
    """A tuning study: CMA-ES over dotted keys of an experiment, robust over scenarios."""

    experiment: Annotated[str | None, key("the experiment tuned: a packaged name or a path")] = None
    reference: Annotated[str | None, key("a configuration to beat and to bound |u| by (a packaged name or a path)")] = None
    seed: Annotated[int, key("the search's seed", ge=0)] = 0
    budget: Annotated[int, key("simulations allowed (candidates x training scenarios)", ge=1)] = 2000
    sigma: Annotated[float, key("the initial step in the normalised box", gt=0, le=1)] = 0.25
    population: Annotated[int | None, key("candidates per generation (default 4 + 3 ln d)", ge=2)] = None
    restarts: Annotated[int, key("IPOP restarts allowed", ge=0)] = 2
    patience: Annotated[int, key("generations without improvement before a restart", ge=1)] = 15
    set: Annotated[dict, key("dotted keys set on the experiment before tuning")] = {}
    parameters: Annotated[dict[str, ParameterSpec], key("dotted key -> its search box")]
    scenarios: Annotated[ScenariosTable, key("the scenarios")] = {}
    objective: Annotated[ObjectiveTable | list[ObjectiveTable], key("the objective: a term, or a sum of terms")] = {}
    constraints: Annotated[dict[str, bool | ConstraintSpec], key("stable and success (true or false: every training scenario "
                                                                 "holds, succeeds) and metric = { aggregate, q, max, min }")] = {}
    success: Annotated[dict[str, float], key("metric = upper bound: a scenario succeeds when each holds")] = {}


class CompareEntry(Table):
    """One variant run beside the base experiment."""

    label: Annotated[str | None, key("the variant's label (default \"variant i\")")] = None
    set: Annotated[dict, key("dotted keys and the values the variant sets")] = {}


_NAME = Annotated[str | None, key("the name of the experiment or study; names the output folder", min_length=1)]
_DESCRIPTION = Annotated[str, key("a one-line description")]


class ExperimentFile(Table):
    """An experiment: a plant, a reference, a controller and how the run goes."""

    name: _NAME = None
    description: _DESCRIPTION = ""
    plant: Annotated[dict, nested("plant", "the plant")]
    reference: Annotated[dict, nested("signal", "the reference x1*(t) of the first tracked state")]
    disturbance: Annotated[dict, nested("signal", "the disturbance d(t) (default zero)")] = {}
    initial: Annotated[InitialTable, key("the initial state")] = {}
    controller: Annotated[dict, nested("controller", "the controller")]
    simulation: Annotated[SimulationTable, key("timing and logs")] = {}
    sensor: Annotated[SensorTable, key("measurement noise and quantisation")] = {}
    actuator: Annotated[ActuatorTable, key("delay, rate limit and saturation of u")] = {}
    metrics: Annotated[MetricsTable, key("metrics' windows and success criteria")] = {}
    montecarlo: Annotated[MonteCarloTable, key("a Monte Carlo study of this experiment")] = {}
    tune: Annotated[TuneTable | None, key("a tuning study of this experiment")] = None
    compare: Annotated[list[CompareEntry], key("variants run side by side ([[compare]])")] = []


class StudyFile(Table):
    """A study: a Monte Carlo study or a tuning study of an experiment it names."""

    name: _NAME = None
    description: _DESCRIPTION = ""
    montecarlo: Annotated[MonteCarloTable, key("a Monte Carlo study")] = {}
    tune: Annotated[TuneTable | None, key("a tuning study")] = None


EXPERIMENT_FILE = ExperimentFile
STUDY_FILE = StudyFile


def json_schema(study: bool = False) -> dict:
    """The JSON Schema (draft 2020-12) of the experiment file, or of the study file.

    Parameters
    ----------
    study : bool, default False
        The study file's (``[montecarlo]``, ``[tune]``) instead of the experiment file's.

    Returns
    -------
    dict
        The schema (``adaptfuzz config schema [--study]`` prints it).
    """
    if study:
        return json_schema_of(STUDY_FILE, "study", "adaptfuzz study file")
    return json_schema_of(EXPERIMENT_FILE, "experiment", "adaptfuzz experiment file")


def reference(study: bool = False) -> str:
    """The Markdown reference of the experiment file (or of the study file).

    Parameters
    ----------
    study : bool, default False
        The study file's instead of the experiment file's.

    Returns
    -------
    str
        The page (docs/reference/experiment-file.md, docs/reference/study-file.md).
    """
    if study:
        return reference_of(STUDY_FILE, "Study file reference", "adaptfuzz config reference --study")
    return reference_of(EXPERIMENT_FILE, "Experiment file reference", "adaptfuzz config reference")
