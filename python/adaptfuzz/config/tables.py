"""Reading one table of an experiment file: where it is (Context), its keys, and the call of the
core constructor it maps onto, with every error turned into a ConfigError naming the key."""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from numpy.linalg import LinAlgError

from ..design import DesignError
from ..errors import ConfigError, ParameterError
from .schema import check_keys
from .values import coerce

__all__ = ["Context", "table", "check_keys", "construct", "call_core"]


@dataclass
class Context:
    """Where the values being read come from: the file (or packaged experiment) name.

    Parameters
    ----------
    source : str or None
        The file or packaged experiment, or None for a configuration built in Python.
    checked : dict, optional
        The tables already checked whole against a declaration, (id of the table, declaration) ->
        the table (held, so that its id stays its own): a table met again while the file is read (a
        part of a sum, a controller's modification) is not checked twice.
    """

    source: str | None
    checked: dict = field(default_factory=dict, repr=False, compare=False)

    def error(self, key: str, reason: str) -> ConfigError:
        """The error to raise for ``key``.

        Parameters
        ----------
        key : str
            The dotted key at fault.
        reason : str
            What is wrong with it.

        Returns
        -------
        ConfigError
            The error naming the source, the key and the reason.
        """
        return ConfigError(key, reason, self.source)


def table(cfg: dict, key: str, ctx: Context, required: bool = False) -> dict:
    """The sub-table ``key`` of ``cfg``.

    Parameters
    ----------
    cfg : dict
        The table that holds it.
    key : str
        Its dotted path; the last part is looked up in ``cfg``, the whole path named in messages.
    ctx : Context
        The file being read.
    required : bool, default False
        Whether a missing table is an error.

    Returns
    -------
    dict
        The table, or {} when it is absent and not required.

    Raises
    ------
    ConfigError
        When the value is not a table, or it is missing and required.
    """
    v = cfg.get(key.rsplit(".", 1)[-1])
    if v is None:
        if required:
            raise ctx.error(key, "missing table")
        return {}
    if not isinstance(v, dict):
        raise ctx.error(key, f"must be a table, got {v!r}")
    return v


@lru_cache(maxsize=None)
def _kwargs_of(cls) -> tuple[str, ...]:
    return tuple(p.name for p in inspect.signature(cls).parameters.values() if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD))


def construct(cls, tbl: dict, path: str, ctx: Context, skip=("type",), extra: dict | None = None):
    """Call core constructor ``cls`` with the keys of a table as keyword arguments.

    Number expressions ("pi/6") become floats; the core's `ParameterError` and type errors become
    ConfigErrors naming the key.

    Parameters
    ----------
    cls : type
        The core class (its signature gives the keys the table may have).
    tbl : dict
        The table.
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.
    skip : tuple of str, default ("type",)
        Keys of the table that are not arguments.
    extra : dict, optional
        Arguments the loader supplies (not allowed as keys of the table).

    Returns
    -------
    object
        The constructed core object.

    Raises
    ------
    ConfigError
        For an unknown key or a value the constructor refuses.
    """
    params = _kwargs_of(cls)
    body = {k: v for k, v in tbl.items() if k not in skip}
    check_keys(body, [p for p in params if not extra or p not in extra], path, ctx)
    for k, v in body.items():
        # the core's numbers would take true as 1: a boolean is refused where a number is read
        if isinstance(v, bool) or (isinstance(v, list) and any(isinstance(x, bool) for x in v)):
            raise ctx.error(f"{path}.{k}", f"expected a number, got {v!r} (true and false are not numbers)")
    kwargs = {k: coerce(v) for k, v in body.items()}
    kwargs.update(extra or {})
    return call_core(cls, kwargs, path, ctx)


def call_core(fn, kwargs: dict, path: str, ctx: Context) -> Any:
    """Call ``fn(**kwargs)``, reporting its errors at ``path`` plus the field the core names.

    Parameters
    ----------
    fn : callable
        A core constructor or function.
    kwargs : dict
        Its keyword arguments.
    path : str
        The dotted path of the table they came from.
    ctx : Context
        The file being read.

    Returns
    -------
    object
        What ``fn`` returns.

    Raises
    ------
    ConfigError
        In place of a `ParameterError`, `DesignError`, TypeError or OverflowError of ``fn``.
    """
    try:
        return fn(**kwargs)
    except ParameterError as exc:
        raise ctx.error(f"{path}.{exc.field}" if exc.field else path, exc.reason) from None
    except DesignError as exc:
        raise ctx.error(f"{path}.{exc.field}", exc.reason) from None
    except LinAlgError as exc:
        raise ctx.error(path, f"no design from these values: {' '.join(str(exc).split())}") from None
    except (TypeError, OverflowError) as exc:
        msg = str(exc)
        name = None
        if "argument '" in msg:
            name = msg.split("argument '", 1)[1].split("'", 1)[0]
        if not name:
            name = _suspect(kwargs, msg)
        if name and name in kwargs:
            v = kwargs[name]
            if "unsigned" in msg or ("overflow" in msg.lower() and isinstance(v, int)):
                raise ctx.error(f"{path}.{name}", f"must be a non-negative integer below 2^64, got {v!r}") from None
            if "interpreted as an integer" in msg:
                raise ctx.error(f"{path}.{name}", f"must be an integer, got {v!r}") from None
            raise ctx.error(f"{path}.{name}", f"wrong type: {v!r} ({msg.split(': ', 1)[-1]})") from None
        raise ctx.error(path, msg) from None


def _suspect(kwargs: dict, msg: str) -> str | None:
    """The argument a type error of the core most likely is about, when its message names none:
    for an integer conversion ("can't convert negative int to unsigned", "cannot be interpreted as
    an integer", an overflow) a negative, fractional or huge number; else a value of no numeric type."""
    def bad_int(v):
        if isinstance(v, bool):
            return True
        if isinstance(v, float):
            return True
        return isinstance(v, int) and not 0 <= v < 2 ** 63

    if any(w in msg for w in ("unsigned", "integer", "overflow", "too large", "out of range")):
        odd = [k for k, v in kwargs.items() if bad_int(v) or (isinstance(v, list) and any(bad_int(x) for x in v))]
        if "float" not in msg:
            odd = [k for k in odd if not isinstance(kwargs[k], float)] or odd
        if odd:
            return odd[0]
    odd = [k for k, v in kwargs.items() if isinstance(v, (str, bool, dict))] or \
          [k for k, v in kwargs.items() if isinstance(v, list) and any(not isinstance(x, (int, float)) for x in v)]
    return odd[0] if odd else None
