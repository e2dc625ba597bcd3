"""Running a Monte Carlo study into its SQLite database: the tables ``study`` and ``runs``, the chunks
committed as they finish, resuming, and the progress bar."""

from __future__ import annotations

import json
import math
import sqlite3
from pathlib import Path
from typing import Callable

import numpy as np

from ...config import ConfigError
from ...metrics import KEYS
from ..store import connect, quote, read_only
from .study import MonteCarlo

__all__ = ["StudyInterrupted", "saved_runs", "run", "Progress", "MAX_CHUNK"]


# ---------------------------------------------------------------- the database

def _version() -> str:
    from ...version import __version__
    return __version__


def _open(db: str | Path, mc: MonteCarlo) -> sqlite3.Connection:
    conn, tables = connect(db)
    spec = mc.spec()
    if tables:
        if not {"study", "runs"} <= tables:
            conn.close()
            raise ConfigError("", "not an adaptfuzz Monte Carlo database (no study and runs tables); use another --db", str(db))
        stored = dict(conn.execute("SELECT key, value FROM study"))
        if stored.get("fingerprint") != mc.fingerprint():
            old = {k: json.loads(stored[k]) for k in ("base", "vary", "seed") if k in stored}
            what = [k for k in ("base", "vary", "seed") if old.get(k) != spec[k]]
            detail = {"base": "the base experiment", "vary": "the varied keys", "seed": "the seed"}
            diff = ", ".join(detail[k] for k in what) or "the study"
            if "seed" in what:
                diff = diff.replace("the seed", f"the seed ({old.get('seed')} there, {mc.seed} here)")
            conn.close()
            raise ConfigError("", f"holds another study ({diff} differ); refusing to mix rows: use another --db or delete it", str(db))
        if stored.get("version") != json.dumps(_version()):
            conn.close()
            raise ConfigError("", f"made with adaptfuzz {json.loads(stored.get('version', 'null'))}, this is {_version()}; "
                                  "refusing to mix rows of two versions: use another --db", str(db))
        runs = max(mc.runs, json.loads(stored.get("runs", "0")))
        try:
            with conn:
                conn.execute("UPDATE study SET value = ? WHERE key = 'runs'", (json.dumps(runs),))
                conn.execute("INSERT OR REPLACE INTO study VALUES ('criteria', ?)", (json.dumps(mc.base.built.criteria),))
        except sqlite3.Error as exc:
            saved = count_runs(conn, mc.runs)
            conn.close()
            raise StudyInterrupted(db, saved, mc.runs, f"cannot write to the database ({exc})") from None
        return conn
    cols = ", ".join([f"{quote(k)}" for k in mc.keys] + ["status TEXT NOT NULL", "diverged_at REAL", "reason TEXT"]
                     + [f"{quote(k)} REAL" for k in KEYS])
    try:
        _create(conn, mc, spec, cols)
    except sqlite3.Error as exc:
        conn.close()
        raise ConfigError("--db", f"cannot write to {db}: {exc}") from None
    return conn


def _create(conn: sqlite3.Connection, mc: MonteCarlo, spec: dict, cols: str) -> None:
    with conn:
        conn.execute("CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        conn.execute(f"CREATE TABLE runs (run INTEGER PRIMARY KEY, params TEXT NOT NULL, {cols})")
        rows = {"name": mc.name, "base": spec["base"], "base_source": mc.base.source, "vary": spec["vary"], "seed": mc.seed,
                "runs": mc.runs, "version": _version(), "fingerprint": mc.fingerprint(), "metrics": list(KEYS),
                "seeding": "SeedSequence(seed, spawn_key=(run, crc32(key)))", "criteria": mc.base.built.criteria}
        conn.executemany("INSERT INTO study VALUES (?, ?)", [(k, json.dumps(v) if k != "fingerprint" else v) for k, v in rows.items()])
        if mc.base.text is not None:
            conn.execute("INSERT INTO study VALUES (?, ?)", ("base_toml", mc.base.text))


def _cell(v):
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    if isinstance(v, float) and math.isnan(v):
        return None
    return v


def _row(index: int, values: dict, status: str, diverged_at, reason: str, metrics: dict | None) -> tuple:
    m = [(_cell(float(metrics[k])) if metrics and k in metrics else None) for k in KEYS]
    return (index, json.dumps(values), *[_cell(values[k]) for k in values], status, diverged_at, reason, *m)


class StudyInterrupted(ConfigError):
    """A study stopped before its end (the database could not be written, or the user interrupted
    it): ``saved`` runs are in the database ``db``, and running the same study again resumes.

    Parameters
    ----------
    db : str
        The study database that holds the finished runs.
    saved : int
        Number of runs saved in ``db``.
    total : int
        Number of runs of the study.
    cause : str
        Why the study stopped; it opens the message.
    """

    def __init__(self, db: str, saved: int, total: int, cause: str):
        self.db, self.saved, self.total, self.cause = str(db), saved, total, cause
        super().__init__("", f"{cause}; {saved} of {total} runs are saved in {db}: run the same command again to resume "
                             "(finished runs are kept and skipped)", str(db))

    def __reduce__(self):
        return (type(self), (self.db, self.saved, self.total, self.cause))


#: Run indices looked up in the database at a time while walking a study (memory stays bounded
#: whatever the number of runs).
_WINDOW = 65536


def _pending(conn: sqlite3.Connection, runs: int, wanted: list[int] | None):
    """The run indices in [0, runs) not yet in the database, in order, found window by window (or
    among ``wanted``, sorted), so that neither a list of every index nor a set of the finished
    ones is ever held."""
    if wanted is not None:
        for lo in range(0, len(wanted), _WINDOW):
            part = wanted[lo:lo + _WINDOW]
            have = {r[0] for r in conn.execute(f"SELECT run FROM runs WHERE run IN ({','.join('?' * len(part))})", part)}
            yield from (i for i in part if i not in have)
        return
    for lo in range(0, runs, _WINDOW):
        hi = min(lo + _WINDOW, runs)
        have = {r[0] for r in conn.execute("SELECT run FROM runs WHERE run >= ? AND run < ?", (lo, hi))}
        if len(have) < hi - lo:
            yield from (i for i in range(lo, hi) if i not in have)


def count_runs(conn: sqlite3.Connection, runs: int) -> int:
    return conn.execute("SELECT COUNT(*) FROM runs WHERE run < ?", (runs,)).fetchone()[0]


def saved_runs(db: str | Path, runs: int | None = None) -> int:
    """Count the runs a study database holds.

    Parameters
    ----------
    db : str or Path
        The study database, opened read-only.
    runs : int, optional
        Count only the runs whose index is below this; all when None.

    Returns
    -------
    int
        The number of runs saved; 0 when the database is absent or cannot be read.
    """
    try:
        conn = read_only(db)
    except sqlite3.Error:
        return 0
    try:
        return count_runs(conn, 2 ** 63 - 1 if runs is None else runs)
    except sqlite3.Error:
        return 0
    finally:
        conn.close()


#: The largest chunk of runs: a chunk's experiments are held in memory together.
MAX_CHUNK = 100_000


def run(mc: MonteCarlo, db: str | Path, *, max_runs: int | None = None, chunk: int | None = None,
        on_result: Callable | None = None, progress: bool | Callable = False, indices=None, executor=None) -> dict:
    """Run the study's unfinished runs into a SQLite database.

    Runs go ``chunk`` at a time to the core (`adaptfuzz.simulation.map_chunks`), here or as tasks of
    ``executor``; only this process writes the database. Each chunk's rows are committed together
    when it finishes, so an interruption loses nothing committed and a re-run skips the finished
    runs. The run indices are streamed (found in the database window by window), so memory does
    not grow with the number of runs. A draw the loader rejects is stored with status "invalid"
    and its message. The rows are the same whatever the executor, the chunking and the number of
    workers.

    Parameters
    ----------
    mc : MonteCarlo
        The study.
    db : str or Path
        The database (created if absent; it must hold this study if it exists).
    max_runs : int, optional
        Run at most this many.
    chunk : int, optional
        Runs per batch, one executor task each (default `adaptfuzz.simulation.default_chunk`).
    on_result : callable, optional
        ``on_result(index, result)``, called for each simulated run; the workers then send the
        runs' logs back, not only their metrics.
    progress : bool, callable or Progress, default False
        True shows a progress bar (tqdm) with the rate, the time left and the failures so far; a
        callable is called as ``progress(info)`` after each committed chunk with the dict of
        `Progress.info`; a `Progress` is updated (and keeps the counts of statuses and verdicts).
    indices : iterable of int, optional
        Only these run indices (a share of the study, e.g. ``range(0, 100)``).
    executor : concurrent.futures.Executor, optional
        Run the chunks as tasks of this executor (a process pool, a Dask client's
        ``get_executor()``, mpi4py's ``MPIPoolExecutor``).

    Returns
    -------
    dict
        ``{"done": runs already in the database, "ran": runs added, "todo": runs still missing}``.

    Raises
    ------
    ConfigError
        When ``max_runs``, ``chunk`` or ``indices`` is invalid.
    ConfigError
        When the database holds another study.
    StudyInterrupted
        When the database cannot be written (a full disk, a read-only folder): it says how many
        runs are saved; a KeyboardInterrupt carries the same count in its ``saved`` attribute.
    Exception
        An exception raised by a Python plant, as it was.
    """
    from itertools import islice

    from ...simulation import default_chunk, map_chunks, run_inputs, summary, to_result

    if max_runs is not None and (not isinstance(max_runs, int) or isinstance(max_runs, bool) or max_runs < 0):
        raise ConfigError("max_runs", f"must be a non-negative integer, got {max_runs!r}")
    chunk = default_chunk(executor) if chunk is None else chunk
    if not isinstance(chunk, int) or isinstance(chunk, bool) or not 1 <= chunk <= MAX_CHUNK:
        raise ConfigError("chunk", f"must be an integer in [1, {MAX_CHUNK}], got {chunk!r}")
    wanted = None
    if indices is not None:
        wanted = sorted(set(indices))
        bad = [i for i in wanted if not (isinstance(i, (int, np.integer)) and not isinstance(i, bool) and 0 <= i < mc.runs)]
        if bad:
            raise ConfigError("indices", f"must be run indices in [0, {mc.runs}), got {bad[:5]}")
        wanted = [int(i) for i in wanted]
    conn = _open(db, mc)
    placeholders = ", ".join("?" * (2 + len(mc.keys) + 3 + len(KEYS)))
    insert = f"INSERT INTO runs VALUES ({placeholders})"
    tracker = None
    done = ran = 0
    try:
        done = count_runs(conn, mc.runs)
        missing = mc.runs - done if wanted is None else sum(1 for _ in _pending(conn, mc.runs, wanted))
        todo = _pending(conn, mc.runs, wanted)
        planned = missing if max_runs is None else min(missing, max_runs)
        if max_runs is not None:
            todo = islice(todo, max_runs)
        tracker = progress if isinstance(progress, Progress) else \
            Progress(bar=progress is True, callback=progress if callable(progress) else None, name=mc.name)
        tracker.start(mc.runs, done, planned)
        full = on_result is not None

        def chunks():
            # built here, one chunk ahead of the workers: the drawn values are validated with the
            # loader's messages and only the core objects travel
            while True:
                part = list(islice(todo, chunk))
                if not part:
                    return
                invalid, meta, runs, windows = [], [], [], []
                for i in part:
                    values = mc.draw(i)
                    try:
                        exp = mc.experiment(values)
                    except ConfigError as exc:
                        invalid.append(_row(i, values, "invalid", None, str(exc), None))
                        continue
                    meta.append((i, values, exp))
                    args, window = run_inputs(exp, thin=not full)
                    runs.append(args)
                    windows.append(window)
                yield (invalid, meta), runs, windows

        for (rows, meta), outs in map_chunks(chunks(), executor=executor, full=full):
            found = []
            for (i, values, exp), out in zip(meta, outs):
                if full:
                    r = to_result(out, exp)
                    on_result(i, r)
                    out = summary(r)
                rows.append(_row(i, values, out["status"], out["diverged_at"], out["reason"], out["metrics"]))
                found.append(out)
            try:
                with conn:
                    conn.executemany(insert, sorted(rows))
            except sqlite3.Error as exc:
                raise StudyInterrupted(db, done + ran, mc.runs, f"cannot write to the database ({exc})") from None
            ran += len(rows)
            tracker.update(len(rows) - len(found), found)
        return {"done": done, "ran": ran, "todo": missing - ran}
    except KeyboardInterrupt as exc:
        exc.saved = done + ran
        raise
    finally:
        if tracker is not None:
            tracker.close()
        conn.close()


class Progress:
    """Progress of a study: runs done, rate, time left, failures so far, on a tqdm bar and/or a callback.

    Parameters
    ----------
    bar : bool, default False
        Show a tqdm bar.
    callback : callable, optional
        ``callback(info)`` after each chunk, with the dict of `info`.
    name : str, optional
        The bar's label (default the study's name).

    Attributes
    ----------
    counts : dict of str to int
        Runs per status ("ok", "diverged", "invalid") so far.
    verdicts : dict of str to int
        Runs per verdict so far, when the results carry one.
    """

    def __init__(self, *, bar: bool = False, callback: Callable | None = None, name: str | None = None):
        import time

        self._clock = time.perf_counter
        self.bar_wanted, self.callback, self.name = bar, callback, name
        self.total = self.initial = self.planned = self.ran = 0
        self.counts: dict[str, int] = {}
        self.verdicts: dict[str, int] = {}
        self.t0 = self._clock()
        self.bar = None

    def start(self, total: int, initial: int, planned: int) -> None:
        """Start counting.

        Parameters
        ----------
        total : int
            The study's runs.
        initial : int
            Runs already in the database.
        planned : int
            Runs to run now (the rate and the time left count these).
        """
        self.total, self.initial, self.planned, self.ran = total, initial, planned, 0
        self.t0 = self._clock()
        if self.bar_wanted and self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, desc=self.name or "montecarlo", unit="run")

    def update(self, invalid: int, summaries: list[dict]) -> None:
        """Count a committed chunk.

        Parameters
        ----------
        invalid : int
            Its draws that the loader refused.
        summaries : list of dict
            Its simulated runs (`adaptfuzz.simulation.summary`).
        """
        if invalid:
            self.counts["invalid"] = self.counts.get("invalid", 0) + invalid
        for s in summaries:
            self.counts[s["status"]] = self.counts.get(s["status"], 0) + 1
            v = s.get("verdict")
            if v is not None:
                v = str(getattr(v, "name", v))
                self.verdicts[v] = self.verdicts.get(v, 0) + 1
        n = invalid + len(summaries)
        self.ran += n
        info = self.info()
        if self.bar is not None:
            self.bar.set_postfix(failures=info["failures"], refresh=False)
            self.bar.update(n)
        if self.callback is not None:
            self.callback(info)

    def info(self) -> dict:
        """The progress so far.

        Returns
        -------
        dict
            ``done`` (runs in the database), ``total``, ``ran`` (this invocation), ``rate`` (runs/s of
            this invocation), ``eta`` (seconds left at that rate, None before the first chunk),
            ``failures`` (runs this invocation that did not hold), ``counts`` (per status) and
            ``verdicts`` (per verdict, when the results carry one).
        """
        dt = self._clock() - self.t0
        rate = self.ran / dt if dt > 0 and self.ran else 0.0
        left = self.planned - self.ran
        return {"done": self.initial + self.ran, "total": self.total, "ran": self.ran, "rate": rate,
                "eta": (left / rate if rate > 0 else None), "failures": self.ran - self.counts.get("ok", 0),
                "counts": dict(self.counts), "verdicts": dict(self.verdicts)}

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()

