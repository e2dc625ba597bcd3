"""The tuning study's SQLite tables (``study``, ``candidates``, ``scenarios``) in the shared studies
store (`adaptfuzz.studies.store`): opened, written per generation, read back."""

from __future__ import annotations

import json
import math
import sqlite3


from ...config import ConfigError
from ...metrics import KEYS
from ...version import __version__
from ..store import connect, quote

from .study import Tune

__all__: list[str] = []

# ---------------------------------------------------------------- the database

def open_study(db, tn: Tune) -> sqlite3.Connection:
    conn, tables = connect(db)
    if tables:
        if not {"study", "candidates", "scenarios"} <= tables:
            conn.close()
            raise ConfigError("", "not an adaptfuzz tuning database (no study, candidates and scenarios tables); use another --out", str(db))
        stored = dict(conn.execute("SELECT key, value FROM study"))
        if stored.get("fingerprint") != tn.fingerprint():
            old = json.loads(stored.get("spec", "{}"))
            new = tn.spec()
            what = [k for k in new if old.get(k) != new[k]]
            conn.close()
            raise ConfigError("", f"holds another tuning study ({', '.join(what) or 'the study'} differ); refusing to mix: "
                                  "use another --out or delete it", str(db))
        if stored.get("version") != json.dumps(__version__):
            conn.close()
            raise ConfigError("", f"made with adaptfuzz {json.loads(stored.get('version', 'null'))}, this is {__version__}; "
                                  "use another --out", str(db))
        return conn
    metric_cols = ", ".join(f"{quote(k)} REAL" for k in KEYS)
    with conn:
        conn.execute("CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        conn.execute("CREATE TABLE candidates (id INTEGER PRIMARY KEY, generation INTEGER NOT NULL, restart INTEGER NOT NULL, "
                     "kind TEXT NOT NULL, x TEXT NOT NULL, params TEXT NOT NULL, objective REAL, violation REAL NOT NULL, "
                     "feasible INTEGER NOT NULL, value REAL NOT NULL, success_rate REAL, evaluations INTEGER NOT NULL)")
        conn.execute(f"CREATE TABLE scenarios (candidate INTEGER NOT NULL, \"set\" TEXT NOT NULL, scenario INTEGER NOT NULL, "
                     f"status TEXT NOT NULL, diverged_at REAL, reason TEXT, {metric_cols}, PRIMARY KEY (candidate, \"set\", scenario))")
        rows = {"name": tn.name, "spec": json.dumps(tn.spec()), "version": json.dumps(__version__),
                "fingerprint": tn.fingerprint(), "metrics": json.dumps(list(KEYS)),
                "seeding": json.dumps("CMA-ES seed per restart k: SeedSequence(seed, spawn_key=(k,)); scenarios: the Monte Carlo draws")}
        conn.executemany("INSERT INTO study VALUES (?, ?)", list(rows.items()))
    return conn


def cell(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def real(v):
    return math.inf if v is None else float(v)


def store_candidates(conn, tn: Tune, cands: list[dict], which: str = "train") -> None:
    """Candidates (with their scenario rows) in one transaction."""
    next_id = conn.execute("SELECT COALESCE(MAX(id) + 1, 0) FROM candidates").fetchone()[0]
    with conn:
        for c in cands:
            if "id" not in c:
                c["id"] = next_id
                next_id += 1
                a = c["assessment"]
                conn.execute("INSERT INTO candidates VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                             (c["id"], c["generation"], c["restart"], c["kind"], json.dumps([float(v) for v in c["x"]]),
                              json.dumps(c["params"]), cell(a["objective"]), a["violation"], int(a["feasible"]), a["value"],
                              a["success_rate"], c["evaluations"]))
            conn.executemany(f"INSERT INTO scenarios VALUES ({', '.join('?' * (6 + len(KEYS)))})",
                             [(c["id"], which, s, r["status"], r["diverged_at"], r["reason"], *[cell(r[k]) for k in KEYS])
                              for s, r in enumerate(c["rows"])])


def rows_of(conn, cid: int, which: str) -> list[dict]:
    cur = conn.execute(f"SELECT status, diverged_at, reason, {', '.join(quote(k) for k in KEYS)} FROM scenarios "
                       "WHERE candidate = ? AND \"set\" = ? ORDER BY scenario", (cid, which))
    return [{"status": r[0], "diverged_at": r[1], "reason": r[2], **{k: real(v) for k, v in zip(KEYS, r[3:])}} for r in cur]


def stored_candidates(conn) -> list[dict]:
    cur = conn.execute("SELECT id, generation, restart, kind, x, params, objective, violation, feasible, value, success_rate, "
                       "evaluations FROM candidates ORDER BY id")
    return [{"id": r[0], "generation": r[1], "restart": r[2], "kind": r[3], "x": json.loads(r[4]), "params": json.loads(r[5]),
             "objective": real(r[6]), "violation": r[7], "feasible": bool(r[8]), "value": r[9], "success_rate": r[10],
             "evaluations": r[11]} for r in cur]
