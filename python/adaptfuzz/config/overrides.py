"""Dotted keys into an experiment's configuration: ``controller.gamma``, ``plant.friction.fc``,
list items by index (``controller.design.q[0]``, ``disturbance.parts[1].amplitude``).

One reader and one writer serve ``Experiment.with_overrides``, the CLI's ``--set``, the
``[[compare]]`` variants and the Monte Carlo draws.
"""

from __future__ import annotations

import copy
import functools
import re
import tomllib
from typing import Any, Iterable

from ..errors import ConfigError

__all__ = ["MISSING", "parse_key", "format_key", "get", "apply", "copy_tree", "parse_assignment"]

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_\-]*)((?:\[\d+\])*)$")


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


#: What `get` returns for a key the configuration does not have.
MISSING: Any = _Missing()


def parse_key(key: str, source: str | None = None) -> list[str | int]:
    """Split a dotted key into its tokens.

    Parameters
    ----------
    key : str
        A dotted key, list items by index: ``"disturbance.parts[0].amplitude"``.
    source : str, optional
        The file it applies to, named in the error.

    Returns
    -------
    list of str or int
        The table keys and list indices: ``["disturbance", "parts", 0, "amplitude"]``.

    Raises
    ------
    ConfigError
        When ``key`` is not a dotted key.

    Examples
    --------
    >>> from adaptfuzz.config.overrides import format_key, parse_key
    >>> parse_key("controller.design.q[0]")
    ['controller', 'design', 'q', 0]
    >>> format_key(["controller", "design", "q", 0])
    'controller.design.q[0]'
    """
    tokens = _tokens(str(key))
    if tokens is None:
        raise ConfigError(str(key), "not a dotted key (table.key, list items as key[0])", source)
    return list(tokens)


@functools.lru_cache(maxsize=4096)
def _tokens(key: str) -> tuple[str | int, ...] | None:
    """The tokens of a dotted key, None when it is not one: read once per key (a study reads the
    same few keys for every run)."""
    tokens: list[str | int] = []
    for seg in key.split("."):
        m = _SEGMENT.match(seg)
        if not m:
            return None
        tokens.append(m.group(1))
        tokens += [int(x) for x in re.findall(r"\d+", m.group(2))]
    return tuple(tokens)


def format_key(tokens: Iterable[str | int]) -> str:
    """Join tokens into a dotted key: the inverse of `parse_key`.

    Parameters
    ----------
    tokens : iterable of str or int
        Table keys and list indices.

    Returns
    -------
    str
        The dotted key.
    """
    out = ""
    for t in tokens:
        out += f"[{t}]" if isinstance(t, int) else (f".{t}" if out else t)
    return out


def get(cfg: Any, key: str | list) -> Any:
    """The value at a dotted key of a configuration.

    Parameters
    ----------
    cfg : dict
        The configuration.
    key : str or list
        A dotted key or its tokens (`parse_key`).

    Returns
    -------
    object
        The value, or `MISSING` when the configuration has no such key or list item.
    """
    node = cfg
    for t in (parse_key(key) if isinstance(key, str) else key):
        if isinstance(t, int):
            if not isinstance(node, list) or not 0 <= t < len(node):
                return MISSING
        elif not isinstance(node, dict) or t not in node:
            return MISSING
        node = node[t]
    return node


_IMMUTABLE = (str, int, float, bool, type(None))


def copy_tree(value: Any) -> Any:
    """A deep copy of a configuration: its tables and lists copied, its scalars shared.

    As `copy.deepcopy`, but several times faster on the tables, lists and scalars that a TOML
    file gives (a study copies its base once per run); any other value is deep-copied.

    Parameters
    ----------
    value : object
        A table (dict), list or value.

    Returns
    -------
    object
        An independent copy.
    """
    if isinstance(value, dict):
        return {k: copy_tree(v) for k, v in value.items()}
    if isinstance(value, list):
        return [copy_tree(v) for v in value]
    if type(value) in _IMMUTABLE:
        return value
    return copy.deepcopy(value)


def apply(cfg: dict, overrides: dict[str, Any], source: str | None = None) -> dict:
    """A deep copy of ``cfg`` with each dotted key of ``overrides`` set to its value.

    Missing tables on the way are created; a list item must exist (``q[5]`` of a 2-item list is an
    error), and a key cannot go inside a value that is not a table.

    Parameters
    ----------
    cfg : dict
        The configuration (not modified).
    overrides : dict of str to object
        Dotted keys and their values, set in order.
    source : str, optional
        The file the configuration came from, named in errors.

    Returns
    -------
    dict
        The new configuration.

    Raises
    ------
    ConfigError
        When a key is malformed, goes through a value that is not a table, or indexes past a list.

    Examples
    --------
    >>> from adaptfuzz.config.overrides import apply
    >>> apply({"controller": {"design": {"q": [100.0, 1.0]}}}, {"controller.design.q[0]": 50.0})
    {'controller': {'design': {'q': [50.0, 1.0]}}}
    """
    out = copy_tree(cfg)
    for key, value in overrides.items():
        tokens = parse_key(key, source)
        node: Any = out
        for i, t in enumerate(tokens[:-1]):
            nxt = tokens[i + 1]
            if isinstance(t, int):
                child = node[t]
            elif isinstance(nxt, int):
                child = node.get(t, MISSING)
            else:
                child = node.setdefault(t, {})
            if isinstance(nxt, int):
                if not isinstance(child, list):
                    raise ConfigError(format_key(tokens[: i + 1]), f"is not a list, cannot set item {nxt} of it", source)
                if nxt >= len(child):
                    raise ConfigError(format_key(tokens[: i + 2]), f"no such item: the list has {len(child)}", source)
            elif not isinstance(child, dict):
                raise ConfigError(format_key(tokens[: i + 1]), "is not a table, cannot set a key inside it", source)
            node = child
        node[tokens[-1]] = copy_tree(value)
    return out


def parse_assignment(text: str, source: str | None = None) -> tuple[str, Any]:
    """Split a command-line override ``"key=value"``.

    Parameters
    ----------
    text : str
        The override, as given to ``--set``.
    source : str, optional
        The file it applies to, named in the error.

    Returns
    -------
    tuple of (str, object)
        The key and the value, read as a TOML value (a bare word stays a string).

    Raises
    ------
    ConfigError
        When ``text`` has no "=" or no key.

    Examples
    --------
    >>> from adaptfuzz.config.overrides import parse_assignment
    >>> parse_assignment("controller.gamma=500"), parse_assignment("reference.type=step")
    (('controller.gamma', 500), ('reference.type', 'step'))
    """
    if "=" not in text:
        raise ConfigError("", f"an override takes key=value, got {text!r}", source)
    key, raw = (s.strip() for s in text.split("=", 1))
    if not key:
        raise ConfigError("", f"an override takes key=value, got {text!r}", source)
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value
