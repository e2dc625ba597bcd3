"""The search: CMA-ES with IPOP restarts over the normalised box, every generation committed and
replayed on resume, and the held-out evaluation of the start, the tuned and the reference configurations."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from ...config import ConfigError, Experiment
from ...metrics import KEYS

from .study import Tune
from .evaluate import evaluate_batch, assess, bounds
from .study import tuned_experiment
from .summary import summary
from .database import stored_candidates, cell, open_study, rows_of, store_candidates

__all__ = ["TuneResult", "run", "evaluate_held_out"]

# ---------------------------------------------------------------- the search

class _Search:
    """CMA-ES with IPOP restarts in [0, 1]^d, driven by told values only (so that it replays)."""

    def __init__(self, tn: Tune):
        self.tn = tn
        self.restart = -1
        self.opt = None
        self._new()

    def _new(self) -> None:
        try:
            from cmaes import CMA
        except ImportError:
            raise ImportError("tuning needs the cmaes package: pip install 'adaptfuzz[tune]' (or pip install cmaes)") from None

        self.restart += 1
        tn, d = self.tn, len(self.tn.parameters)
        ss = np.random.SeedSequence(tn.seed, spawn_key=(self.restart,))
        cma_seed = int(ss.generate_state(1)[0])
        mean = tn.start_unit() if self.restart == 0 else np.random.default_rng(ss).uniform(0.0, 1.0, d)
        self.opt = CMA(mean=mean, sigma=tn.sigma, bounds=np.array([[0.0, 1.0]] * d), seed=cma_seed,
                       population_size=tn.population * 2 ** self.restart)
        self.best = math.inf
        self.stall = 0

    @property
    def size(self) -> int:
        return self.opt.population_size

    @property
    def exhausted(self) -> bool:
        return self.restart > self.tn.restarts

    def ask(self) -> list[np.ndarray]:
        return [self.opt.ask() for _ in range(self.size)]

    def tell(self, xs, values) -> None:
        self.opt.tell(list(zip(xs, values)))
        top = min(values)
        if top < self.best - 1e-12 * abs(self.best):
            self.best, self.stall = top, 0
        else:
            self.stall += 1
        if self.opt.should_stop() or self.stall >= self.tn.patience:
            self._new()


@dataclass
class TuneResult:
    """The outcome of a search.

    Parameters
    ----------
    tune : Tune
        The study.
    best, start : dict
        The best candidate and the start (values, objective, violation, feasibility, training rows).
    reference : dict or None
        The reference's training assessment.
    candidates : list of dict
        Every evaluated candidate, in order.
    evaluations : int
        Simulations spent on the training scenarios.
    generations : int
        CMA-ES generations run.
    held_out : dict
        After :func:`evaluate_held_out`: "start", "tuned" and "reference" -> rows and assessment.
    files : list of Path
        What :func:`write_outputs` wrote.
    db : str, Path or None
        The database (None when it was temporary).
    """

    tune: Tune
    best: dict
    start: dict
    reference: dict | None
    candidates: list[dict]
    evaluations: int
    generations: int
    held_out: dict = field(default_factory=dict)
    files: list[Path] = field(default_factory=list)
    db: str | Path | None = None

    @property
    def values(self) -> dict:
        return self.best["params"]

    @property
    def experiment(self) -> Experiment:
        """The tuned experiment."""
        return tuned_experiment(self.tune, self.best["params"])

    def summary(self) -> dict:
        """What summary.json holds.

        Returns
        -------
        dict
            The parameters, the start's, tuned candidate's and reference's assessments, the held-out metrics.
        """
        return summary(self)


def _candidate(tn, kind, generation, restart, x, params, rows, limits, evaluations):
    return {"kind": kind, "generation": generation, "restart": restart, "x": list(map(float, x)), "params": params,
            "rows": rows, "assessment": assess(tn, rows, limits), "evaluations": evaluations}


def _flat(c: dict) -> dict:
    a = c.get("assessment")
    if a is None:
        return c
    out = {k: v for k, v in c.items() if k not in ("assessment", "rows")}
    out.update({k: a[k] for k in ("objective", "violation", "feasible", "value", "success_rate")})
    return out


def run(tn: Tune, db: str | Path, *, executor=None, progress: Callable[[dict], None] | None = None) -> TuneResult:
    """Search until the budget or the restarts are spent, resuming what the database holds.

    Parameters
    ----------
    tn : Tune
        The study.
    db : str or Path
        The SQLite database (created if absent; stored generations are replayed).
    executor : concurrent.futures.Executor, optional
        Runs the batches instead of the local core.
    progress : callable, optional
        Called after each generation with a dict: generation, restart, evaluations, budget, best (the
        best feasible objective so far, nan if none), feasible, elapsed and time_left (s).

    Returns
    -------
    TuneResult
        The budget counts simulations on the training scenarios, the start's and the reference's included.
    """
    conn = open_study(db, tn)
    try:
        t0 = time.perf_counter()
        stored = stored_candidates(conn)
        n = tn.n_training
        by_kind = {c["kind"]: c for c in stored if c["kind"] in ("start", "reference")}
        evaluations = 0
        if "start" not in by_kind:
            x0 = tn.start_unit()
            start_vals = {p.key: p.start for p in tn.parameters}
            items = [(c, tn.start.source) for c in tn.configs(tn.start, start_vals, "train")]
            if tn.reference is not None:
                items += [(c, tn.reference.source) for c in tn.configs(tn.reference, {}, "train")]
            rows = evaluate_batch(items, executor)
            ref_rows = rows[n:] if tn.reference is not None else None
            limits = bounds(tn, ref_rows)
            first = [_candidate(tn, "start", 0, 0, x0, start_vals, rows[:n], limits, n)]
            if tn.reference is not None:
                first.append(_candidate(tn, "reference", 0, 0, [math.nan] * len(tn.parameters), {}, ref_rows, limits, 2 * n))
            store_candidates(conn, tn, first)
            stored = stored_candidates(conn)
            by_kind = {c["kind"]: c for c in stored if c["kind"] in ("start", "reference")}
        ref_rows = rows_of(conn, by_kind["reference"]["id"], "train") if "reference" in by_kind else None
        limits = bounds(tn, ref_rows)
        evaluations = n * (2 if tn.reference is not None else 1)
        searched = [c for c in stored if c["kind"] == "search"]
        gens: dict[int, list[dict]] = {}
        for c in searched:
            gens.setdefault(c["generation"], []).append(c)

        search = _Search(tn)
        generation = 0
        best = by_kind["start"]
        kept = list(stored[:len(by_kind)])
        # replay: the same asks, told the stored values
        for g in sorted(gens):
            if search.exhausted or evaluations + search.size * n > tn.budget:
                break
            cs = gens[g]
            xs = search.ask()
            if len(cs) != len(xs) or cs[0]["restart"] != search.restart or any(
                    not np.array_equal(np.asarray(c["x"]), x) for c, x in zip(cs, xs)):
                raise ConfigError("", f"generation {g} does not replay (another cmaes version?); use another --out", str(db))
            search.tell(xs, [c["value"] for c in cs])
            evaluations += len(cs) * n
            generation = g
            kept += cs
            best = min([best, *cs], key=_rank)
        session = 0
        session_time = 0.0
        while not search.exhausted and evaluations + search.size * n <= tn.budget:
            xs = search.ask()
            generation += 1
            vals = [tn.values(x) for x in xs]
            items = [(cfg, tn.start.source) for v in vals for cfg in tn.configs(tn.start, v, "train")]
            t1 = time.perf_counter()
            rows = evaluate_batch(items, executor)
            session_time += time.perf_counter() - t1
            session += len(items)
            cands = []
            for k, (x, v) in enumerate(zip(xs, vals)):
                evaluations += n
                cands.append(_candidate(tn, "search", generation, search.restart, x, v, rows[k * n:(k + 1) * n], limits, evaluations))
            store_candidates(conn, tn, cands)
            flat = [_flat(c) for c in cands]
            restart = search.restart
            search.tell(xs, [c["value"] for c in flat])
            kept += flat
            best = min([best, *flat], key=_rank)
            if progress is not None:
                rate = session_time / session if session else 0.0
                progress({"generation": generation, "restart": restart, "evaluations": evaluations, "budget": tn.budget,
                          "best": best["objective"] if best["feasible"] else math.nan, "feasible": best["feasible"],
                          "elapsed": time.perf_counter() - t0, "time_left": max(0, tn.budget - evaluations) * rate})
        start, reference = by_kind["start"], by_kind.get("reference")
        start, best, reference = [None if c is None else
                                  {**_flat(c), "rows": (rows := rows_of(conn, c["id"], "train")), "assessment": assess(tn, rows, limits)}
                                  for c in (start, best, reference)]
        return TuneResult(tn, best, start, reference, kept, evaluations, generation, db=db)
    finally:
        conn.close()


def _rank(c: dict):
    """Feasible candidates first, by objective; then the others by violation; ties: the earlier."""
    return (0, c["objective"], c.get("id", 0)) if c["feasible"] else (1, c["violation"], c.get("id", 0))


def evaluate_held_out(res: TuneResult, *, executor=None) -> dict:
    """The start, the tuned candidate and the reference on the held-out scenarios, stored in the
    database so that a resumed run does not repeat them.

    Parameters
    ----------
    res : TuneResult
        A search's result (its ``held_out`` is set).
    executor : concurrent.futures.Executor, optional
        Runs the batch instead of the local core.

    Returns
    -------
    dict
        "start", "tuned" and "reference" (when given) -> {"rows", "assessment"}; {} without held-out scenarios.
    """
    tn = res.tune
    if tn.held_out == 0:
        res.held_out = {}
        return {}
    conn = open_study(res.db, tn)
    try:
        limits_ref = None
        who = [("start", res.start, tn.start), ("tuned", res.best, tn.start)]
        if res.reference is not None:
            who.append(("reference", res.reference, tn.reference))
        todo = [(name, c, base) for name, c, base in who if not rows_of(conn, c["id"], "held")]
        seen = set()
        items, owners = [], []
        for name, c, base in todo:
            if c["id"] in seen:
                continue
            seen.add(c["id"])
            params = c["params"]
            items += [(cfg, base.source) for cfg in tn.configs(base, params, "held")]
            owners.append(c)
        if items:
            rows = evaluate_batch(items, executor)
            m = tn.held_out
            with conn:
                for k, c in enumerate(owners):
                    conn.executemany(f"INSERT INTO scenarios VALUES ({', '.join('?' * (6 + len(KEYS)))})",
                                     [(c["id"], "held", s, r["status"], r["diverged_at"], r["reason"], *[cell(r[x]) for x in KEYS])
                                      for s, r in enumerate(rows[k * m:(k + 1) * m])])
        out = {}
        if res.reference is not None:
            limits_ref = rows_of(conn, res.reference["id"], "held")
        limits = bounds(tn, limits_ref)
        for name, c, _ in who:
            rows = rows_of(conn, c["id"], "held")
            out[name] = {"rows": rows, "assessment": assess(tn, rows, limits)}
    finally:
        conn.close()
    res.held_out = out
    return out
