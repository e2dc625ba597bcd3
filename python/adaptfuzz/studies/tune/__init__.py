"""Tuning: CMA-ES over an experiment's dotted keys, robust over a family of scenarios, under constraints.

A tuning study is the ``[tune]`` table of an experiment file or of a separate study file::

    [tune]
    experiment = "paper"            # the base (a study file without [plant]); a path is relative to the file
    reference = "paper"             # optional: a configuration to compare with (and to bound constraints by)
    seed = 1                        # CMA-ES seed: the same seed gives the same search
    budget = 6000                   # simulations (candidates x training scenarios), --budget overrides
    sigma = 0.25                    # initial step in the normalised [0, 1]^d box
    population = 8                  # candidates per generation (default 4 + 3 ln d)
    restarts = 2                    # IPOP restarts (population doubled each time) on stagnation
    patience = 15                   # generations without improvement that count as stagnation
    [tune.set]                      # overrides of the base: the start of the search
    "controller.design.q" = [1.0, 1.0]
    [tune.parameters]               # dotted keys (list items by index), bounds and scale
    "controller.gamma" = { bounds = [100.0, 1e5], scale = "log" }
    "controller.fuzzy.spans[0]" = { bounds = [0.05, 2.0] }            # scale = "linear" (default)
    "controller.fuzzy.sets" = { bounds = [3, 9], scale = "integer" }
    [tune.scenarios]
    study = "paper-montecarlo"      # the [montecarlo] distributions (or vary = {...} and seed here)
    nominal = true                  # the base itself is training scenario 0
    training = 31                   # draws 0 .. 30 of the study
    held_out = 64                   # draws 31 .. 94: never seen by the search
    [[tune.objective]]              # one or more terms, summed with their weights
    metric = "rms_e1_steady"
    aggregate = "quantile"          # mean, median, worst, best or quantile (with q)
    q = 0.95
    weight = 1.0
    [tune.constraints]
    stable = true                   # every scenario holds (always: a diverged or invalid scenario violates)
    success = false                 # every scenario meets [tune.success]
    max_abs_u = { aggregate = "worst", max = "reference" }   # a number, or the reference's value
    [tune.success]                  # a scenario succeeds when it holds and each metric <= its bound
    rms_e1_steady = 0.01

Scenarios are the Monte Carlo draws of :mod:`adaptfuzz.studies.montecarlo` (a draw depends on (seed,
run index, key) only), applied on top of each candidate's values. The search runs CMA-ES (the
``cmaes`` package) in the box [0, 1]^d, each coordinate mapped onto its key linearly, logarithmically
or to integers; each generation is one batch of simulations (candidates x training scenarios)
through the core's batch (`adaptfuzz.simulation.run_chunk`), here or on an executor. A candidate's value is its objective when it
satisfies every constraint; otherwise ``PENALTY x (1 + total violation)``, so that infeasible candidates
rank after every feasible one, and among themselves by how far they miss (feasible-seeking).

Every generation is committed to SQLite in one transaction (tables ``study``, ``candidates``,
``scenarios``). A resumed run replays the stored generations into a fresh optimiser (the same asks,
told the stored values), so that an interruption, even kill -9, then the same command gives the
same result as one uninterrupted run; a larger budget continues a finished search.
"""


from ...config.documents import AGGREGATES, SCALES
from .evaluate import assess, bounds, evaluate_configs, succeeded
from .outputs import dumps_toml, tune, write_outputs
from .search import TuneResult, evaluate_held_out, run
from .summary import held_metrics, heldout_table, summary
from .study import PENALTY, Constraint, Parameter, Term, Tune, aggregate, from_table, load, tuned_config, tuned_experiment

__all__ = ["Parameter", "Term", "Constraint", "Tune", "TuneResult", "load", "from_table", "run", "evaluate_held_out",
           "tune", "dumps_toml", "write_outputs", "aggregate", "evaluate_configs", "AGGREGATES", "SCALES", "PENALTY"]
