"""Output folders and files named on the command line or in a study: created where the user put
them, with a one-line error naming the option when that cannot be."""

from __future__ import annotations

from pathlib import Path

from ..errors import ConfigError

__all__ = ["folder"]


def folder(path: str | Path, key: str) -> Path:
    """Create the folder ``path`` (and its parents) and return it.

    Parameters
    ----------
    path : str or Path
        The folder; it may exist already.
    key : str
        The key or option that gave the path, named in the error.

    Returns
    -------
    Path
        ``path``, which is now a folder.

    Raises
    ------
    ConfigError
        When a part of the path is a file, or the folder cannot be made.
    """
    path = Path(path)
    for p in [path, *path.parents]:
        if p.exists():
            if not p.is_dir():
                raise ConfigError(key, f"{p} is a file, not a folder")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(key, f"cannot create the folder {path}: {exc.strerror or exc}") from None
    return path
