"""The errors adaptfuzz raises.

Every error is an `AdaptfuzzError`, and each is also a `ValueError` so that code
catching the builtin keeps working. Each carries structured attributes (the key, field, file or
line it is about and the reason) besides its one-line message, and pickles, so that it crosses a
process pool or a cluster intact.

`AdaptfuzzError` and `ParameterError` (what the core raises when it refuses a value) are created
by the extension in its own module, ``adaptfuzz._core``, and named here; the others are defined
here, on that base.

>>> from adaptfuzz.errors import ConfigError
>>> str(ConfigError("plant.mp", "must be > 0, got -1", "mine.toml"))
'mine.toml: plant.mp: must be > 0, got -1'
"""

from __future__ import annotations

import re
from pathlib import Path

from ._core import AdaptfuzzError, ParameterError

#: The note the extension adds to an error raised while converting an argument.
_ARGUMENT_NOTE = re.compile(r"while processing '(\w+)'")

__all__ = ["AdaptfuzzError", "ConfigError", "ParameterError", "DesignError", "FormatError", "ExportError"]


class ConfigError(AdaptfuzzError):
    """A problem in an experiment.

    Parameters
    ----------
    key : str
        The dotted TOML key (``"plant.mp"``), or ``""`` for the file as a whole.
    reason : str
        What is wrong, in words.
    source : str, optional
        The file (or packaged experiment) the key was read from.
    """

    def __init__(self, key: str, reason: str, source: str | None = None):
        self.key = key
        self.reason = reason
        self.source = source
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{key}: {reason}" if key else f"{where}{reason}")

    def __reduce__(self):
        return (type(self), (self.key, self.reason, self.source))




def _add_note(self, note: str) -> None:
    """Add a note; the extension's note on which argument a refused value was given for
    ("while processing 'mp'") names the field of an error that had none.

    The core's conversions refuse a value (a bool, a string, a negative count) before they know
    the argument's name; the extension then adds that note, and the error becomes
    ``"mp: must be a number, got a bool (bool True)"`` with ``field = "mp"`` (an item of a list
    argument: ``field = "tracked[0]"``).

    Parameters
    ----------
    note : str
        The note; any other note is added as `BaseException.add_note` adds it.
    """
    m = _ARGUMENT_NOTE.fullmatch(note)
    field = self.field or ""
    if m and (not field or field.startswith("[")):
        self.field = m.group(1) + field
        self.args = (f"{self.field}: {self.reason}",)
        return
    BaseException.add_note(self, note)


# ParameterError is the extension's class (the core raises it); naming the argument from the note is Python.
ParameterError.add_note = _add_note


class DesignError(AdaptfuzzError):
    """A design input that cannot give a stable error dynamics.

    Parameters
    ----------
    field : str
        The design input at fault (``"poles"``, ``"q"``).
    reason : str
        What is wrong with it.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")

    def __reduce__(self):
        return (type(self), (self.field, self.reason))


class FormatError(AdaptfuzzError):
    """A malformed fuzzy-system file.

    Parameters
    ----------
    path : str or Path
        The file.
    line : int
        The 1-based line at fault (0 for the file as a whole).
    reason : str
        What is wrong on it.
    """

    def __init__(self, path: str | Path, line: int, reason: str):
        self.path = str(path)
        self.line = line
        self.reason = reason
        super().__init__(f"{self.path}:{line}: {reason}")

    def __reduce__(self):
        return (type(self), (self.path, self.line, self.reason))


class ExportError(AdaptfuzzError):
    """A controller or option that an export cannot take.

    Parameters
    ----------
    key : str
        The setting at fault (``"prefix"``, ``"controller"``).
    reason : str
        Why it cannot be exported.
    """

    def __init__(self, key: str, reason: str):
        self.key = key
        self.reason = reason
        super().__init__(f"{key}: {reason}")

    def __reduce__(self):
        return (type(self), (self.key, self.reason))
