"""The SQLite store of the studies: one database file per study, opened, quoted and read the same way
by the Monte Carlo studies (`adaptfuzz.studies.montecarlo`) and the tuning studies
(`adaptfuzz.studies.tune`).

Each study commits what it has finished in one transaction (a chunk of runs, a generation of
candidates), so an interruption, even ``kill -9``, loses nothing committed and a re-run resumes
from the rows stored; the tables a study keeps are its own module's.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

from ..config.paths import folder
from ..errors import ConfigError

__all__ = ["connect", "read_only", "quote"]


def quote(name: str) -> str:
    """A column name as SQL quotes it (a dotted key such as ``plant.mp`` or ``disturbance.parts[0].after``).

    Parameters
    ----------
    name : str
        The name.

    Returns
    -------
    str
        The name in double quotes, a double quote in it doubled.

    Examples
    --------
    >>> from adaptfuzz.studies.store import quote
    >>> quote("plant.mp")
    '"plant.mp"'
    """
    return '"' + name.replace('"', '""') + '"'


def connect(db: str | Path) -> tuple[sqlite3.Connection, set[str]]:
    """Open a study's SQLite database (its folder created).

    Parameters
    ----------
    db : str or Path
        The database file.

    Returns
    -------
    tuple
        (the connection, the names of its tables); a file that is no SQLite database is a
        ConfigError naming it.
    """
    db = Path(db)
    if db.is_dir():
        raise ConfigError("--db", f"{db} is a folder; give a database file, e.g. {db / 'montecarlo.db'}")
    folder(db.parent, "--db")
    try:
        conn = sqlite3.connect(db)
    except sqlite3.Error as exc:
        raise ConfigError("--db", f"cannot open {db}: {exc}") from None
    try:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as exc:
        conn.close()
        raise ConfigError("", f"not a SQLite database ({exc})", str(db)) from None
    return conn, tables


def read_only(db: str | Path) -> sqlite3.Connection:
    """A study's database opened for reading only (a summary while the study still writes to it).

    Parameters
    ----------
    db : str or Path
        The database file.

    Returns
    -------
    sqlite3.Connection
        The connection.

    Raises
    ------
    sqlite3.Error
        When the file cannot be opened.
    """
    return sqlite3.connect(f"file:{Path(db)}?mode=ro", uri=True)
