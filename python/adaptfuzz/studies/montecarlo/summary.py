"""A Monte Carlo study's rows and summaries: the rows read back, the counts, quantiles, worst run,
first failure and verdicts (from the rows, or in SQL from the database), and the summary as JSON."""

from __future__ import annotations

import json
import math
import sqlite3
from pathlib import Path

import numpy as np

from ...config import ConfigError
from ...metrics import KEYS
from ..store import quote, read_only
from .driver import count_runs

__all__ = ["read_rows", "QUANTILES", "summarize", "study_criteria", "summarize_db", "summary_json"]


def read_rows(db: str | Path, *, runs: int | None = None, max_rows: int | None = None) -> tuple[dict, list[dict]]:
    """Read a study's database.

    Parameters
    ----------
    db : str or Path
        The database written by `run`.
    runs : int, optional
        Only the runs below this index.
    max_rows : int, optional
        At most this many rows: every k-th run, k the smallest step that keeps at most
        ``max_rows``, so that a figure of a huge study stays within memory.

    Returns
    -------
    study : dict
        The study table (fingerprint, base TOML, distributions, seed, ...).
    rows : list of dict
        One per run, ordered by run: ``run``, ``params`` (the drawn values), ``status``,
        ``diverged_at``, ``reason`` and the metrics (NULL read as nan).

    Raises
    ------
    ConfigError
        When the file does not exist or is not a Monte Carlo database.
    """
    db = Path(db)
    if not db.is_file():
        raise ConfigError("", "no such database", str(db))
    conn = sqlite3.connect(db)
    try:
        study = {k: (v if k in ("fingerprint", "base_toml") else json.loads(v)) for k, v in conn.execute("SELECT key, value FROM study")}
        limit = 2 ** 63 - 1 if runs is None else int(runs)
        step = 1
        if max_rows is not None:
            n = count_runs(conn, limit)
            step = max(1, -(-n // max(1, max_rows)))
        cur = conn.execute(f"SELECT run, params, status, diverged_at, reason, {', '.join(quote(k) for k in KEYS)} FROM runs "
                           "WHERE run < ? AND run % ? = 0 ORDER BY run", (limit, step))
        rows = []
        for r in cur:
            rows.append({"run": r[0], "params": json.loads(r[1]), "status": r[2], "diverged_at": r[3], "reason": r[4],
                         **{k: (math.nan if v is None else float(v)) for k, v in zip(KEYS, r[5:])}})
    except sqlite3.DatabaseError as exc:
        raise ConfigError("", f"not an adaptfuzz Monte Carlo database ({exc})", str(db)) from None
    finally:
        conn.close()
    return study, rows



# ---------------------------------------------------------------- summary and figures

QUANTILES = (0.05, 0.5, 0.95)


def summarize(rows: list[dict], *, metric: str = "rms_e1_steady", criteria: dict[str, float] | None = None) -> dict:
    """Summarise a study's rows.

    Parameters
    ----------
    rows : list of dict
        The rows of `read_rows`.
    metric : str, default "rms_e1_steady"
        The metric that picks the worst run.
    criteria : dict of str to float, optional
        The success criteria, metric -> largest passing value (the base experiment's
        ``[metrics]`` bounds: `study_criteria`).

    Returns
    -------
    dict
        ``runs``, ``counts`` (per status), ``ok``, ``success_rate``, ``quantiles`` (5/50/95 % of each
        metric over the runs that held), ``worst`` (the held run with the largest ``metric``),
        ``worst_metric``, ``first_failure`` (the earliest divergence) and ``verdicts`` ("pass" /
        "fail" counts against ``criteria``). `summarize_db` gives the same from the database
        without loading its rows.
    """
    from ...metrics import verdict

    criteria = dict(criteria or {})
    n = len(rows)
    ok = [r for r in rows if r["status"] == "ok"]
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    quant = {}
    for k in KEYS:
        v = np.array([r[k] for r in ok], dtype=float)
        v = v[np.isfinite(v)]
        quant[k] = {f"{int(round(q * 100))}%": (float(np.quantile(v, q)) if v.size else math.nan) for q in QUANTILES}
    worst = max(ok, key=lambda r: r[metric] if math.isfinite(r[metric]) else -math.inf) if ok else None
    failed = [r for r in rows if r["status"] == "diverged"]
    first = min(failed, key=lambda r: (r["diverged_at"], r["run"])) if failed else None
    passed = sum(verdict(r["status"], r, criteria)[0] == "pass" for r in ok)
    return {"runs": n, "counts": counts, "ok": len(ok), "success_rate": (len(ok) / n if n else math.nan),
            "quantiles": quant, "worst": worst, "worst_metric": metric, "first_failure": first,
            "criteria": criteria, "verdicts": {"pass": passed, "fail": n - passed}}


def study_criteria(study: dict) -> dict[str, float]:
    """The success criteria of a database's base experiment, as stored with the study.

    Parameters
    ----------
    study : dict
        The database's ``study`` table, key -> value.

    Returns
    -------
    dict of str to float
        The ``[metrics]`` bounds, metric -> largest passing value; none for a database written
        before them.
    """
    c = study.get("criteria") or {}
    return {k: float(v) for k, v in c.items()} if isinstance(c, dict) else {}


def _quantile(conn: sqlite3.Connection, where: str, args: tuple, col: str, n: int, q: float) -> float:
    """np.quantile (linear) of the ``n`` sorted values of ``col`` selected by ``where``, reading the
    two values it interpolates between only."""
    # numpy's virtual index of the linear method is (n - 1) q; on the pair [v_lo, v_hi] it is the
    # fraction itself, so np.quantile of the pair interpolates exactly as it does on all n values
    vi = (n - 1) * q
    lo = int(np.floor(vi))
    lo = min(max(lo, 0), n - 1)
    hi = min(lo + 1, n - 1)
    vals = [r[0] for r in conn.execute(f"SELECT {col} FROM runs WHERE {where} ORDER BY {col} LIMIT ? OFFSET ?",
                                       (*args, hi - lo + 1, lo))]
    if hi == lo:
        return float(vals[0])
    return float(np.quantile(np.array(vals[:2], dtype=float), vi - np.floor(vi)))


def summarize_db(db: str | Path, *, runs: int | None = None, metric: str = "rms_e1_steady",
                 criteria: dict[str, float] | None = None) -> dict:
    """Summarise the runs of a study database, as `summarize` does its rows, computed in SQL.

    Memory does not grow with the number of runs: nothing but the summary is loaded.

    Parameters
    ----------
    db : str or Path
        The study database, opened read-only.
    runs : int, optional
        Summarise only the runs whose index is below this; all when None.
    metric : str, default "rms_e1_steady"
        The metric that picks the worst run.
    criteria : dict of str to float, optional
        The success criteria, metric -> largest passing value; None means the study's own
        (`study_criteria` of the database's study table).

    Returns
    -------
    dict
        ``runs``, ``counts`` (per status), ``ok``, ``success_rate``, ``quantiles`` (5/50/95 % of each
        metric over the finite values of the runs that held), ``worst`` (the held run with the
        largest finite ``metric``), ``worst_metric``, ``first_failure`` (the earliest divergence),
        ``criteria`` and ``verdicts`` ("pass" / "fail" counts against ``criteria``).

    Raises
    ------
    ConfigError
        When ``db`` is not a file, or not an adaptfuzz Monte Carlo database.
    """
    db = Path(db)
    if not db.is_file():
        raise ConfigError("", "no such database", str(db))
    conn = read_only(db)
    try:
        study = {k: (v if k in ("fingerprint", "base_toml") else json.loads(v)) for k, v in conn.execute("SELECT key, value FROM study")}
        criteria = study_criteria(study) if criteria is None else dict(criteria)
        limit = 2 ** 63 - 1 if runs is None else int(runs)
        counts = dict(conn.execute("SELECT status, COUNT(*) FROM runs WHERE run < ? GROUP BY status ORDER BY status", (limit,)))
        n = sum(counts.values())
        ok = counts.get("ok", 0)
        finite = "{c} IS NOT NULL AND abs({c}) <= 1.7976931348623157e308"
        quant = {}
        for k in KEYS:
            c = quote(k)
            where = f"run < ? AND status = 'ok' AND {finite.format(c=c)}"
            m = conn.execute(f"SELECT COUNT(*) FROM runs WHERE {where}", (limit,)).fetchone()[0]
            quant[k] = {f"{int(round(q * 100))}%": (_quantile(conn, where, (limit,), c, m, q) if m else math.nan) for q in QUANTILES}
        cols = f"run, params, status, diverged_at, reason, {', '.join(quote(k) for k in KEYS)}"

        def as_row(r):
            return None if r is None else {"run": r[0], "params": json.loads(r[1]), "status": r[2], "diverged_at": r[3], "reason": r[4],
                                           **{k: (math.nan if v is None else float(v)) for k, v in zip(KEYS, r[5:])}}

        c = quote(metric)
        worst = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'ok' AND {finite.format(c=c)} "
                             f"ORDER BY {c} DESC, run LIMIT 1", (limit,)).fetchone()
        if worst is None:
            worst = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'ok' ORDER BY run LIMIT 1", (limit,)).fetchone()
        first = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'diverged' ORDER BY diverged_at, run LIMIT 1",
                             (limit,)).fetchone()
        bounds = " AND ".join(f"{finite.format(c=quote(m))} AND {quote(m)} <= ?" for m in criteria) or "1"
        passed = conn.execute(f"SELECT COUNT(*) FROM runs WHERE run < ? AND status = 'ok' AND {bounds}",
                              (limit, *criteria.values())).fetchone()[0]
    except sqlite3.DatabaseError as exc:
        raise ConfigError("", f"not an adaptfuzz Monte Carlo database ({exc})", str(db)) from None
    finally:
        conn.close()
    return {"runs": n, "counts": counts, "ok": ok, "success_rate": (ok / n if n else math.nan), "quantiles": quant,
            "worst": as_row(worst), "worst_metric": metric, "first_failure": as_row(first), "criteria": criteria,
            "verdicts": {"pass": passed, "fail": n - passed}}


def summary_json(summary: dict) -> str:
    """The summary as JSON, non-finite numbers as null.

    Parameters
    ----------
    summary : dict
        The result of `summarize`.

    Returns
    -------
    str
        Indented JSON text.
    """
    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list):
            return [clean(x) for x in v]
        return v
    return json.dumps(clean(summary), indent=2) + "\n"

