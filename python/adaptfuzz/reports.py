"""The figures of the studies: the outputs layer above `adaptfuzz.studies` and `adaptfuzz.plotting`.

The studies compute and store; they draw nothing themselves. A study's writer takes the functions
that draw its figures, and this module hands it those of `adaptfuzz.plotting` (the CLI and
`adaptfuzz.tune` use it), so studies import no figure code and figures import no study code.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from .studies import tune as _tune
from .studies.montecarlo import QUANTILES, SEED_KEYS

__all__ = ["montecarlo_figures", "compare_figures", "TUNE_FIGURES", "tune", "theta_norms", "gamma_figure"]


def montecarlo_figures(rows: list[dict], out: str | Path, *, title: str = "Monte Carlo", metric: str = "rms_e1_steady",
                       log_keys=(), units=None, key_units=None) -> list[Path]:
    """A Monte Carlo study's figures: distributions and scatter plots (`adaptfuzz.plotting.montecarlo.write_figures`).

    The seed keys get no scatter plot.

    Parameters
    ----------
    rows : list of dict
        The rows of `adaptfuzz.studies.montecarlo.read_rows`.
    out : str or Path
        The folder (created if absent).
    title : str, default "Monte Carlo"
        The figures' title.
    metric : str, default "rms_e1_steady"
        The metric of the scatter plots.
    log_keys : iterable of str, optional
        Keys drawn on a log axis (`MonteCarlo.log_keys`).
    units, key_units : dict of str to str, optional
        The units of the metrics and of the varied keys, for the axes.

    Returns
    -------
    list of Path
        The files written.
    """
    from .plotting.montecarlo import write_figures as draw

    return draw(rows, out, title=title, metric=metric, log_keys=log_keys, skip_keys=tuple(SEED_KEYS.values()),
                quantiles=QUANTILES, units=units, key_units=key_units)


def compare_figures(results, out: Path) -> list[Path]:
    """One overlay figure per scenario and, for a cart-pole, a strip of frames of each nominal run.

    Parameters
    ----------
    results : dict of (str, str) to Result
        The runs of `adaptfuzz.studies.compare.compare`.
    out : Path
        The folder (it must exist).

    Returns
    -------
    list of Path
        The files written.
    """
    from .plotting.compare import overlay
    from .plotting.swingup import swingup_strip

    files = []
    scenarios = list(dict.fromkeys(k[0] for k in results))
    for sc in scenarios:
        runs = {name: r for (s, name), r in results.items() if s == sc}
        files.append(overlay(runs, out / f"overlay_{sc.replace('%', 'pct').replace('+', 'plus')}.png", title=sc))
        for name, r in runs.items():
            if sc == "nominal" and r.experiment.built.plant.has_cart:
                files.append(swingup_strip(r, out / f"frames_{name}.png"))
    return files


def _units(res) -> dict:
    """The units of the metrics of a tuning study's plant."""
    from .metrics import units

    plant = res.tune.start.built.plant
    return units([plant.state_units[i] for i in plant.tracked], plant.input_unit)


def _convergence(res, path: Path) -> Path:
    from .plotting.tune import convergence_figure

    tn = res.tune
    return convergence_figure(res.candidates, path, parameters=tn.parameters, title=tn.name,
                              objective=_tune.summary(res)["objective"], unit=_units(res).get(tn.objective[0].metric, ""),
                              reference=res.reference["objective"] if res.reference and res.reference["feasible"] else None)


def _heldout(res, path: Path) -> Path:
    from .plotting.tune import heldout_figure

    tn = res.tune
    return heldout_figure({k: v["rows"] for k, v in res.held_out.items()}, path, metric=tn.objective[0].metric,
                          success=lambda r: _tune.succeeded(tn, r), title=tn.name, units=_units(res),
                          labels={"reference": f"reference ({tn.reference.name})" if tn.reference else "reference"})


#: The figures of a tuning study, as `adaptfuzz.studies.tune.write_outputs` takes them.
TUNE_FIGURES: dict[str, Callable] = {"convergence": _convergence, "heldout": _heldout}


def theta_norms(runs, path: Path) -> Path:
    """The figure of `adaptfuzz.studies.variants.write_variants`: ||Theta-hat|| of each variant.

    Parameters
    ----------
    runs : dict of str to Result
        The variants' runs.
    path : Path
        The file.

    Returns
    -------
    Path
        The file written.
    """
    from .plotting.stability import theta_norms as draw

    return draw(runs, path)


def gamma_figure(study: dict, path: Path) -> Path:
    """The figure of `adaptfuzz.studies.gamma.write_gamma_study`: steady error against gamma.

    Parameters
    ----------
    study : dict
        The result of `adaptfuzz.studies.gamma.gamma_sweep`.
    path : Path
        The file.

    Returns
    -------
    Path
        The file written.
    """
    from .plotting.gamma import gamma_sweep as draw

    return draw(study, path)


def tune(experiment, study=None, *, budget: int | None = None, out: str | Path | None = None, executor=None,
         progress: Callable[[dict], None] | None = None, seed: int | None = None):
    """Tune an experiment: load the study, search, evaluate on the held-out scenarios, write the outputs and figures.

    `adaptfuzz.studies.tune.tune` with the figures of `TUNE_FIGURES`; the parameters are its.

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged study ("paper-literal-tune"), a packaged experiment, a TOML path or an Experiment.
    study : str, Path or dict, optional
        The ``[tune]`` table from this file, packaged study or dict instead.
    budget : int, optional
        Simulations to spend (candidates x training scenarios); default the study's.
    out : str or Path, optional
        The folder for tune.db (resumable), tuned.toml, summary.json, the table and the figures;
        without it the database is temporary and nothing is written.
    executor : concurrent.futures.Executor, optional
        Runs the batches instead of the local core.
    progress : callable, optional
        Called after each generation (see `adaptfuzz.studies.tune.run`).
    seed : int, optional
        The CMA-ES seed; default the study's.

    Returns
    -------
    TuneResult
    """
    return _tune.tune(experiment, study, budget=budget, out=out, executor=executor, progress=progress, seed=seed,
                      figures=TUNE_FIGURES)
