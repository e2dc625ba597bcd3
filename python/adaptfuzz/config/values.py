"""Values of experiment files, parsed once for every table, study and override.

- numbers: TOML integers and floats, or strings holding an arithmetic expression of numbers,
  ``pi``, ``e`` and ``inf`` ("pi/6", "2*pi"); booleans are refused (TOML's ``true`` is no number);
- lists of numbers, integers, a scalar-or-per-rule adaptation gain (gamma);
- the initial consequents Theta-hat(0) (``theta0``) of every adaptive controller.

Each reader takes the key it reads (for the message) and a Context with the file's name.
"""

from __future__ import annotations

import ast
import functools
import math
import operator
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

if TYPE_CHECKING:
    from .tables import Context

__all__ = ["number_expression", "as_number", "coerce", "number", "numbers", "number_or_list", "integer", "boolean",
           "seed", "theta0"]

_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.USub: operator.neg, ast.UAdd: operator.pos}
_NAMES = {"pi": math.pi, "e": math.e, "inf": math.inf}


@functools.lru_cache(maxsize=4096)
def number_expression(text: str) -> float:
    """Evaluate an arithmetic expression of numbers, pi, e and inf ("pi/6", "2*pi"), once per text
    (a study reads the same expressions for every run).

    Parameters
    ----------
    text : str
        The expression: numbers, ``pi``, ``e``, ``inf``, + - * / ** and parentheses.

    Returns
    -------
    float
        Its value.

    Raises
    ------
    ValueError
        When ``text`` is not such an expression.

    Examples
    --------
    >>> from adaptfuzz.config.values import number_expression
    >>> number_expression("pi/6"), number_expression("2**-3")
    (0.5235987755982988, 0.125)
    """
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _NAMES:
            return _NAMES[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.operand))
        raise ValueError(f"not a number expression: {text!r}")
    try:
        return float(ev(ast.parse(text.strip(), mode="eval")))
    except (SyntaxError, ZeroDivisionError, OverflowError, TypeError, RecursionError, MemoryError) as exc:
        raise ValueError(f"not a number expression: {text!r}") from exc


def as_number(v: Any) -> float | None:
    """``v`` as a float, if it is a number.

    Parameters
    ----------
    v : object
        A value of a file: an int or float, or a string holding a number expression.

    Returns
    -------
    float or None
        Its value, or None when ``v`` is no number (a boolean is none).
    """
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        try:
            return number_expression(v)
        except ValueError:
            return None
    return None


def coerce(v: Any) -> Any:
    """Turn number-expression strings into floats, recursively through lists.

    Parameters
    ----------
    v : object
        A value of a file.

    Returns
    -------
    object
        ``v`` with number expressions evaluated; other values stay as they are (the core
        constructor then reports a wrong type with its key).
    """
    if isinstance(v, str):
        x = as_number(v)
        return v if x is None else x
    if isinstance(v, list):
        return [coerce(x) for x in v]
    return v


def number(key: str, v: Any, ctx: "Context") -> float:
    """A number (or number expression) at ``key``.

    Parameters
    ----------
    key : str
        The dotted key, for messages.
    v : object
        The value read.
    ctx : Context
        The file being read.

    Returns
    -------
    float
        The number.

    Raises
    ------
    ConfigError
        When ``v`` is no number.
    """
    x = as_number(v)
    if x is None:
        raise ctx.error(key, f"expected a number, got {v!r}")
    return x


def numbers(key: str, v: Any, ctx: "Context", n: int | None = None) -> list[float]:
    """A list of numbers at ``key``.

    Parameters
    ----------
    key : str
        The dotted key, for messages (items are named ``key[i]``).
    v : object
        The value read.
    ctx : Context
        The file being read.
    n : int, optional
        The length it must have.

    Returns
    -------
    list of float
        The numbers.

    Raises
    ------
    ConfigError
        When ``v`` is not a list, an item is no number, or the length is not ``n``.
    """
    if not isinstance(v, list):
        raise ctx.error(key, f"expected a list of numbers, got {v!r}")
    out = [number(f"{key}[{i}]", x, ctx) for i, x in enumerate(v)]
    if n is not None and len(out) != n:
        raise ctx.error(key, f"expected {n} values, got {len(out)}")
    return out


def number_or_list(key: str, v: Any, ctx: "Context") -> float | list[float]:
    """A number or a list of numbers (a scalar gain, or one per rule: ``gamma``).

    Parameters
    ----------
    key : str
        The dotted key, for messages.
    v : object
        The value read.
    ctx : Context
        The file being read.

    Returns
    -------
    float or list of float
        The number, or the numbers.

    Raises
    ------
    ConfigError
        When ``v`` (or an item of it) is no number.
    """
    return numbers(key, v, ctx) if isinstance(v, list) else number(key, v, ctx)


def integer(key: str, v: Any, ctx: "Context", minimum: int | None = None) -> int:
    """An integer (not a boolean, not a float) at ``key``.

    Parameters
    ----------
    key : str
        The dotted key, for messages.
    v : object
        The value read.
    ctx : Context
        The file being read.
    minimum : int, optional
        The smallest value allowed.

    Returns
    -------
    int
        The integer.

    Raises
    ------
    ConfigError
        When ``v`` is not an integer or is below ``minimum``.
    """
    if not isinstance(v, int) or isinstance(v, bool):
        raise ctx.error(key, f"must be an integer, got {v!r}")
    if minimum is not None and v < minimum:
        raise ctx.error(key, f"must be an integer >= {minimum}, got {v!r}")
    return v


def boolean(key: str, v: Any, ctx: "Context") -> bool:
    """``true`` or ``false`` at ``key``.

    Parameters
    ----------
    key : str
        The dotted key, for messages.
    v : object
        The value read.
    ctx : Context
        The file being read.

    Returns
    -------
    bool
        The value.

    Raises
    ------
    ConfigError
        When ``v`` is not a boolean.
    """
    if not isinstance(v, bool):
        raise ctx.error(key, f"must be true or false, got {v!r}")
    return v


def seed(key: str, v: Any, ctx: "Context") -> int:
    """A seed of a random generator: a non-negative integer.

    Parameters
    ----------
    key : str
        The dotted key, for messages.
    v : object
        The value read.
    ctx : Context
        The file being read.

    Returns
    -------
    int
        The seed.

    Raises
    ------
    ConfigError
        When ``v`` is not an integer >= 0.
    """
    if not isinstance(v, int) or isinstance(v, bool) or v < 0:
        raise ctx.error(key, f"must be a non-negative integer, got {v!r}")
    return v


def theta0(tbl: dict, path: str, ctx: "Context", size: int, *, default: str, kinds=("zeros", "random"),
           named: dict[str, Callable[[], Any]] | None = None, hint: str = "") -> Any:
    """Theta-hat(0) of a controller table, read from its ``theta0`` key.

    ``theta0`` is a list of ``size`` numbers or one of ``kinds``: "zeros"; "random" (uniform on
    [-theta0_scale, theta0_scale], default 0.01, drawn from numpy's default_rng(seed), seed default
    0); or a name of ``named`` whose function gives the value ("table", "system").

    Parameters
    ----------
    tbl : dict
        The controller table.
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.
    size : int
        The number of consequents.
    default : str
        The value when the table has no ``theta0``.
    kinds : tuple of str, default ("zeros", "random")
        The names accepted besides a list.
    named : dict of str to callable, optional
        Further names and the functions that give their value.
    hint : str, default ""
        Follows "a list of N numbers" in the message (what the numbers are).

    Returns
    -------
    numpy.ndarray or object
        The ``size`` initial consequents (what a function of ``named`` returns, for those names).

    Raises
    ------
    ConfigError
        When ``theta0`` is neither such a name nor a list of ``size`` numbers, or
        ``theta0_scale`` or ``seed`` is invalid.
    """
    init = tbl.get("theta0", default)
    key = f"{path}.theta0"
    if isinstance(init, list):
        return np.asarray(numbers(key, init, ctx, size))
    if isinstance(init, str) and init in kinds:
        if init == "zeros":
            return np.zeros(size)
        if init == "random":
            scale = number(f"{path}.theta0_scale", tbl.get("theta0_scale", 0.01), ctx)
            if not (math.isfinite(scale) and scale >= 0):
                raise ctx.error(f"{path}.theta0_scale", f"must be >= 0 and finite, got {scale:g}")
            if scale > 1e300:
                raise ctx.error(f"{path}.theta0_scale", f"must be at most 1e300 (the generator's range), got {scale:g}")
            rng = np.random.default_rng(seed(f"{path}.seed", tbl.get("seed", 0), ctx))
            return rng.uniform(-scale, scale, size)
        return (named or {})[init]()
    names = ", ".join(repr(k) for k in kinds)
    raise ctx.error(key, f"must be {names} or a list of {size} numbers{hint}, got {init!r}")
