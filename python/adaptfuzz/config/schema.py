"""The declaration of every table of an experiment or study file, and what is derived from it.

A table is declared once, as a `msgspec.Struct` subclass of `Table` whose fields are its keys::

    class PendulumTable(Table):
        mc: Annotated[float, key("cart mass", unit="kg", gt=0)] = 1.0

Each key's type, unit, default, range and one-line description are written there. From that
declaration this module derives

- `check`: a table of a file checked against its declaration, every error a `ConfigError` naming
  the file and the exact dotted key ("paper.toml: plant.mp: must be > 0, got -1"); the loader runs
  it on every table of TOML files, ``--set`` overrides and dicts;
- in `adaptfuzz.config.publish`: the JSON Schema (draft 2020-12) of a file (``adaptfuzz config schema
  [--study]``) and its Markdown reference (docs/reference/*.md), for `adaptfuzz.config.documents`;
- `rows`: the keys of a table with their facts, for the app's controls.

A float key also takes a number expression in a string ("pi/6"); a key whose value is a table
built by a registered kind (a plant, a friction model, a signal, ...) is declared with `nested`,
and the kind's types are looked up in the registry (`adaptfuzz.config.registry`).
"""

from __future__ import annotations

import difflib
import functools
import json
import re
import typing
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import msgspec
import msgspec.inspect as mi

from .values import as_number

if TYPE_CHECKING:
    from .tables import Context

__all__ = ["Table", "key", "nested", "check", "check_keys", "fields", "keys", "choices", "Field", "use_registry", "registry", "summary", "defaults",
           "unwrap", "literal_values", "type_name", "BOUNDS",
           "EXPRESSION_PATTERN"]

#: The registry whose kinds `nested` keys name (set by `adaptfuzz.config.registry` with `use_registry`).
_REGISTRY: Any = None


def registry():
    """The registry the kinds of `nested` keys are looked up in.

    Returns
    -------
    adaptfuzz.config.registry.Registry or None
        The registry `use_registry` was given.
    """
    return _REGISTRY


def use_registry(registry) -> None:
    """Look the kinds of `nested` keys up in ``registry`` (the registry module calls it once).

    Parameters
    ----------
    registry : adaptfuzz.config.registry.Registry
        The registry of builders and their declarations.
    """
    global _REGISTRY
    _REGISTRY = registry


#: A number expression as the files write it ("pi/6", "-2*pi", "1e-3", "inf").
EXPRESSION_PATTERN = r"^[-+*/()., 0-9eEpinf]+$"


class _TableMeta(type(msgspec.Struct)):
    """Every declared table is keyword-only (a required key may follow an optional one) and
    refuses unknown keys; its docstring's Parameters section is written from its keys."""

    def __new__(mcls, name, bases, ns, **kw):
        kw.setdefault("kw_only", True)
        kw.setdefault("forbid_unknown_fields", True)
        return super().__new__(mcls, name, bases, ns, **kw)

    @property
    def __doc__(cls):
        text = summary(cls)
        fs = fields(cls) if cls.__struct_fields__ else ()
        if not fs:
            return text
        lines = [text, "", "Parameters", "----------"]
        for attr, f in zip(cls.__struct_fields__, fs):
            kind = re.sub(r"\b(number|integer|string|boolean)\b", lambda m: _PY[m.group(1)], type_name(f.raw).replace("`", "").replace("\\", ""))
            shown = not f.required and f.default not in (None, [], {})
            lines += [f"{attr} : {kind}" + (", optional" if not f.required else ""),
                      f"    {f.doc[0].upper()}{f.doc[1:]}" + (f", {f.unit}" if f.unit else "") + (f"; default {f.default!r}." if shown else ".")]
        return "\n".join(lines) + "\n"


#: The Python names of the reference's scalar types, for the generated docstrings.
_PY = {"number": "float", "integer": "int", "string": "str", "boolean": "bool"}


def summary(schema: type) -> str:
    """The first lines of a table's own docstring (what the table is), without the generated keys.

    Parameters
    ----------
    schema : type
        A `Table` subclass.

    Returns
    -------
    str
        The text ("" when the class has none).
    """
    return (schema.__dict__.get("__doc__") or "").strip()


class Table(msgspec.Struct, metaclass=_TableMeta):
    """Base of the declared tables: the fields are the keys, in the order the reference lists them."""


def key(doc: str, *, unit: str = "", noun: str = "", **constraints) -> msgspec.Meta:
    """The facts of one key, for ``Annotated[type, key(...)]``.

    Parameters
    ----------
    doc : str
        Its one-line description.
    unit : str, default ""
        Its SI unit ("kg", "rad/s"), "" for a pure number.
    noun : str, default ""
        What a value of a choice is ("t-norm"), for the message of an unknown one.
    **constraints
        ``gt``, ``ge``, ``lt``, ``le``, ``min_length``, ``max_length`` (msgspec's `Meta`).

    Returns
    -------
    msgspec.Meta
        The metadata.
    """
    unknown = set(constraints) - set(BOUNDS) - {"min_length", "max_length"}
    if unknown:
        raise TypeError(f"unknown constraints {sorted(unknown)}")
    extra = {k: v for k, v in (("unit", unit), ("noun", noun)) if v}
    if constraints:
        extra["range"] = dict(constraints)
    return msgspec.Meta(description=doc, extra=extra or None)


#: The bounds a key may declare on its numbers: name -> (operator, JSON Schema keyword).
BOUNDS = {"gt": (">", "exclusiveMinimum"), "ge": (">=", "minimum"), "lt": ("<", "exclusiveMaximum"), "le": ("<=", "maximum")}


def nested(kind: str, doc: str) -> msgspec.Meta:
    """The facts of a key whose value is a table of a registered kind (``Annotated[dict, nested(...)]``).

    Parameters
    ----------
    kind : str
        The registry's kind ("friction", "signal", "plant", ...): the table's ``type`` selects
        the declaration.
    doc : str
        Its one-line description.

    Returns
    -------
    msgspec.Meta
        The metadata.
    """
    return msgspec.Meta(description=doc, extra={"kind": kind})


@dataclass(frozen=True)
class Field:
    """One declared key: what the checks, the reference and the app read of it.

    Parameters
    ----------
    name : str
        The key as the file writes it.
    type : msgspec.inspect.Type
        Its type, without its metadata.
    doc : str
        Its one-line description.
    unit : str
        Its SI unit, "" for none.
    default : object
        Its default (None: absent, or computed from other keys).
    required : bool
        Whether the table must have it.
    noun : str, optional
        What a value of a choice is ("t-norm").
    kind : str, optional
        The registry's kind of a table-valued key ("friction").
    range : dict, optional
        Its bounds (``gt``, ``ge``, ``lt``, ``le``, ``min_length``, ``max_length``).
    raw : msgspec.inspect.Type, optional
        Its type with the metadata, as declared.
    """

    name: str
    type: Any
    doc: str
    unit: str
    default: Any
    required: bool
    noun: str = ""
    kind: str = ""
    range: dict | None = None
    raw: Any = None


_UNWRAPPED: dict[int, tuple] = {}


def unwrap(t):
    """A declared type without its metadata, once per declared type.

    Parameters
    ----------
    t : msgspec.inspect.Type
        The declared type.

    Returns
    -------
    tuple
        (the type without its metadata, its description, the merged ``extra`` of its metadata).
    """
    got = _UNWRAPPED.get(id(t))
    if got is not None and got[0] is t:
        return got[1]
    out = _unwrap_now(t)
    _UNWRAPPED[id(t)] = (t, out)
    return out


def _unwrap_now(t):
    doc, extra = "", {}
    while isinstance(t, mi.Metadata):
        doc = (t.extra_json_schema or {}).get("description", doc)
        extra = {**extra, **(t.extra or {})}
        t = t.type
    return t, doc, extra


#: The values of each choice in the order its declaration writes them (msgspec sorts them).
_ORDER: dict[frozenset, tuple] = {}


def _note_literals(tp) -> None:
    if typing.get_origin(tp) is typing.Literal:
        _ORDER[frozenset(typing.get_args(tp))] = typing.get_args(tp)
    for a in typing.get_args(tp):
        if not isinstance(a, (str, int, float, msgspec.Meta)) and a is not None:
            _note_literals(a)


def literal_values(t) -> tuple:
    """The values of a declared choice in the order its declaration writes them (msgspec sorts them).

    Parameters
    ----------
    t : msgspec.inspect.LiteralType
        The choice.

    Returns
    -------
    tuple
        Its values.
    """
    return _ORDER.get(frozenset(t.values), t.values)


@functools.lru_cache(maxsize=None)
def fields(schema: type) -> tuple[Field, ...]:
    """The declared keys of a table.

    Parameters
    ----------
    schema : type
        A `Table` subclass.

    Returns
    -------
    tuple of Field
        Its keys in declaration order.
    """
    out = []
    for hint in typing.get_type_hints(schema, include_extras=True).values():
        _note_literals(hint)
    for f in mi.type_info(schema).fields:
        t, doc, extra = unwrap(f.type)
        if f.default is not msgspec.NODEFAULT:
            default = f.default
        elif f.default_factory is not msgspec.NODEFAULT:
            default = f.default_factory()
        else:
            default = None
        out.append(Field(f.encode_name, t, doc, extra.get("unit", ""), default, f.required, extra.get("noun", ""),
                         extra.get("kind", ""), extra.get("range"), f.type))
    return tuple(out)


def keys(schema: type) -> list[str]:
    """The keys a table may have, in declaration order.

    Parameters
    ----------
    schema : type
        A `Table` subclass.

    Returns
    -------
    list of str
        Its keys.
    """
    return [f.name for f in fields(schema)]


def choices(f: Field) -> tuple:
    """The values a choice key may take, in the order its declaration writes them (() for a key that is no choice).

    Parameters
    ----------
    f : Field
        A declared key (of `fields`).

    Returns
    -------
    tuple
        The choices (a key that also takes a list, as ``theta0``, gives its named values).
    """
    for t in (f.type.types if isinstance(f.type, mi.UnionType) else (f.type,)):
        if isinstance(t, mi.LiteralType):
            return literal_values(t)
    return ()


def defaults(schema: type) -> dict[str, Any]:
    """The declared defaults of a table's keys (keys without one, or whose default is "absent", left out).

    Parameters
    ----------
    schema : type
        A `Table` subclass.

    Returns
    -------
    dict
        Key -> default.
    """
    return {f.name: f.default for f in fields(schema) if not f.required and f.default is not None
            and f.default != {} and not f.kind}


# ---------------------------------------------------------------- checking a file's table

def _q(v: Any) -> str:
    return json.dumps(v) if isinstance(v, str) else repr(v)


def _g(x: float) -> str:
    return f"{x:g}"


def check_keys(tbl: dict, allowed, path: str, ctx: "Context") -> None:
    """Refuse a key of ``tbl`` that is not in ``allowed``, suggesting the closest one.

    Parameters
    ----------
    tbl : dict
        The table.
    allowed : iterable of str
        The keys it may have.
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.

    Raises
    ------
    ConfigError
        At the first unknown key ("did you mean ...?" when one is close).
    """
    allowed = list(allowed)
    for k in tbl:
        if k not in allowed:
            hint = difflib.get_close_matches(k, allowed, n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(sorted(allowed))}"
            raise ctx.error(f"{path}.{k}" if path else k, "unknown key" + extra)


def check(tbl: Any, schema: type, path: str, ctx: "Context", *, typed: bool = False, skip=(), values: bool | str = True) -> None:
    """Check a table of a file against its declaration.

    Parameters
    ----------
    tbl : object
        The value read at ``path`` (a table when it is valid).
    schema : type
        The `Table` subclass that declares it.
    path : str
        Its dotted path ("plant", "controller.fuzzy"; "" for the document).
    ctx : Context
        The file being read.
    typed : bool, default False
        Whether the table has a ``type`` key (the registry's tables): it is allowed besides the
        declared keys.
    skip : iterable of str, default ()
        Keys checked elsewhere (allowed, not checked here).
    values : bool or "types", default True
        Check every value; False checks the keys, the required keys and the choices that have a
        noun ("t-norm") only: the loader runs that before a builder (whose messages give the
        context a value is wrong in, "must have 2 values (one per tracked state)") and the
        whole check after it; "types" checks the kinds of value and the ranges of integers (a
        negative integer is a conversion error to the core, which names no argument) but not
        the ranges of numbers.

    Raises
    ------
    ConfigError
        At the first unknown key, missing required key, or value of the wrong type or out of its
        range, naming the dotted key.
    """
    if not isinstance(tbl, dict):
        raise ctx.error(path, f"must be a table, got {tbl!r}")
    done = getattr(ctx, "checked", None)
    if values is True and done is not None and (id(tbl), schema) in done:
        return
    fs, names = _plan(schema)
    extra = tbl.keys() - names - set(skip) - ({"type"} if typed else set())
    if extra:
        allowed = dict.fromkeys([*(f.name for f in fs), *skip])
        check_keys({k: v for k, v in tbl.items() if not (typed and k == "type")}, allowed, path, ctx)
    full = values is True
    for f in fs:
        name = f.name
        if name not in tbl:
            if f.required and name not in skip:
                raise ctx.error(f"{path}.{name}" if path else name, "missing")
            continue
        if name in skip:
            continue
        if values or f.noun:
            fn = _checker(f.raw, f.noun, full or bool(f.noun))
            if fn is not None:
                fn(tbl[name], f"{path}.{name}" if path else name, ctx)
        elif isinstance(f.type, mi.StructType) and isinstance(tbl[name], dict):
            check(tbl[name], f.type.cls, f"{path}.{name}" if path else name, ctx, values=values)
    if full and done is not None and not skip:
        done[(id(tbl), schema)] = tbl


@functools.lru_cache(maxsize=None)
def _plan(schema: type) -> tuple[tuple[Field, ...], frozenset]:
    fs = fields(schema)
    return fs, frozenset(f.name for f in fs)


def _kind(v: Any, kind: str, key: str, ctx: "Context") -> None:
    REGISTRY = _REGISTRY
    if not isinstance(v, dict):
        raise ctx.error(key, f"must be a table, got {v!r}")
    if not v:
        return
    t = REGISTRY.type_of(kind, v, key, ctx, REGISTRY.default_type(kind))
    s = REGISTRY.schema(kind, t)
    if s is not None:
        check(v, s, key, ctx, typed=True)


_OK = {"gt": lambda x, b: x > b, "ge": lambda x, b: x >= b, "lt": lambda x, b: x < b, "le": lambda x, b: x <= b}


def _range(x: float, rng: dict, key: str, ctx: "Context", integer: bool = False) -> None:
    if integer and rng.get("ge") == 0 and rng.get("lt") == 2 ** 64 and not 0 <= x < 2 ** 64:
        # a seed or a count the core holds in 64 bits
        raise ctx.error(key, f"must be a non-negative integer below 2^64, got {int(x)}")
    for name, (op, _) in BOUNDS.items():
        if name in rng and not _OK[name](x, rng[name]):
            raise ctx.error(key, f"must be {op} {_g(rng[name])}, got {int(x) if integer else _g(x)}")


#: How messages and the reference name a scalar type: (in a message, in the reference).
_SCALARS = {mi.FloatType: ("a number", "number"), mi.IntType: ("an integer", "integer"),
            mi.BoolType: ("true or false", "boolean"), mi.StrType: ("a string", "string")}


def _describe(t) -> str:
    t, _, extra = unwrap(t)
    if type(t) in _SCALARS:
        return _SCALARS[type(t)][0]
    if isinstance(t, mi.LiteralType):
        return " or ".join(_q(x) for x in literal_values(t))
    if isinstance(t, mi.ListType):
        return f"a list of {_plural(t.item_type)}"
    if isinstance(t, (mi.DictType, mi.StructType)):
        return "a table"
    return "a value"


def _plural(t) -> str:
    d = _describe(t)
    return {"a number": "numbers", "an integer": "integers", "a string": "strings", "a table": "tables"}.get(d, "values")


def _shape(v: Any, t) -> bool:
    """Whether ``v`` is of the kind of value ``t`` declares (the branch of a union to report)."""
    t, _, extra = unwrap(t)
    if extra.get("kind") or isinstance(t, (mi.DictType, mi.StructType)):
        return isinstance(v, dict)
    if isinstance(t, mi.ListType):
        return isinstance(v, list)
    if isinstance(t, mi.BoolType):
        return isinstance(v, bool)
    if isinstance(t, (mi.StrType, mi.LiteralType)):
        return isinstance(v, str) and (not isinstance(t, mi.LiteralType) or as_number(v) is None)
    if isinstance(t, mi.FloatType):
        return not isinstance(v, bool) and (isinstance(v, (int, float)) or (isinstance(v, str) and as_number(v) is not None))
    if isinstance(t, mi.IntType):
        return isinstance(v, (int, float)) and not isinstance(v, bool)
    return True


def _value(v: Any, t, key: str, ctx: "Context", f: Field | None = None, rng: dict | None = None, ranges: bool = True) -> None:
    """Check value ``v`` read at ``key`` against declared type ``t`` (with the bounds ``rng``)."""
    fn = _checker(t, (f.noun if f else ""), ranges, tuple(sorted((rng or {}).items())))
    if fn is not None:
        fn(v, key, ctx)


#: The compiled checkers: (id of the declared type, noun, ranges, bounds) -> (the type, its checker).
_CHECKERS: dict[tuple, tuple] = {}


def _checker(t, noun: str = "", ranges: bool = True, bounds: tuple = ()):
    """The function ``fn(value, key, ctx)`` that checks a value against declared type ``t``, made once
    per type (a study reads the same tables for every run); None for a type that takes anything."""
    k = (id(t), noun, ranges, bounds)
    got = _CHECKERS.get(k)
    if got is not None and got[0] is t:
        return got[1]
    fn = _compile(t, noun, ranges, dict(bounds))
    _CHECKERS[k] = (t, fn)
    return fn


def _compile(t, noun: str, ranges: bool, rng: dict):
    t, _, extra = unwrap(t)
    rng = {**rng, **extra.get("range", {})}
    if not ranges and not isinstance(t, mi.IntType):
        rng = {}
    noun = noun or extra.get("noun", "")
    bounds = tuple(sorted((n, v) for n, v in rng.items() if n in BOUNDS))
    if extra.get("kind"):
        kind = extra["kind"]
        return lambda v, key, ctx: _kind(v, kind, key, ctx)
    if isinstance(t, mi.AnyType):
        return None
    if isinstance(t, mi.UnionType):
        branches = [(b, _checker(b, noun, ranges, bounds)) for b in t.types if not isinstance(b, mi.NoneType)]
        what = " or ".join(_describe(b) for b, _ in branches)

        def union(v, key, ctx):
            for b, fn in branches:
                if _shape(v, b):
                    if fn is not None:
                        fn(v, key, ctx)
                    return
            raise ctx.error(key, f"must be {what}, got {v!r}")
        return union
    if isinstance(t, mi.FloatType):
        def number(v, key, ctx):
            if type(v) is float or type(v) is int:
                x = float(v)
            elif isinstance(v, bool):
                raise ctx.error(key, f"expected a number, got {v!r} (true and false are not numbers)")
            else:
                x = as_number(v)
                if x is None:
                    raise ctx.error(key, f"expected a number, got {v!r}")
            if bounds and x == x:
                _range(x, rng, key, ctx)
        return number
    if isinstance(t, mi.IntType):
        def integer(v, key, ctx):
            if type(v) is not int:
                raise ctx.error(key, f"must be an integer, got {v!r}")
            if bounds:
                _range(v, rng, key, ctx, integer=True)
        return integer
    if isinstance(t, mi.BoolType):
        def boolean(v, key, ctx):
            if not isinstance(v, bool):
                raise ctx.error(key, f"must be true or false, got {v!r}")
        return boolean
    if isinstance(t, mi.StrType):
        least = rng.get("min_length")

        def string(v, key, ctx):
            if not isinstance(v, str):
                raise ctx.error(key, f"must be a string, got {v!r}")
            if least and len(v) < least:
                raise ctx.error(key, f"must be a non-empty string, got {v!r}")
        return string
    if isinstance(t, mi.LiteralType):
        allowed = frozenset(t.values)
        if noun:
            refusal = lambda v: f"unknown {noun} {_q(v)}; expected one of {', '.join(map(str, literal_values(t)))}"  # noqa: E731
        else:
            refusal = lambda v: f"must be {' or '.join(_q(x) for x in literal_values(t))}, got {_q(v)}"  # noqa: E731

        def choice(v, key, ctx):
            if not isinstance(v, str) or v not in allowed:
                raise ctx.error(key, refusal(v))
        return choice
    if isinstance(t, mi.ListType):
        lo, hi = rng.pop("min_length", None), rng.pop("max_length", None)
        item = _checker(t.item_type, "", ranges, tuple(sorted(rng.items())))
        what = _describe(t)

        def listed(v, key, ctx):
            if not isinstance(v, list):
                raise ctx.error(key, f"expected {what}, got {v!r}")
            if lo is not None and lo == hi and len(v) != lo:
                raise ctx.error(key, f"expected {lo} values, got {len(v)}")
            if lo is not None and len(v) < lo:
                raise ctx.error(key, f"must have at least {lo} values, got {len(v)}")
            if hi is not None and len(v) > hi:
                raise ctx.error(key, f"must have at most {hi} values, got {len(v)}")
            if item is not None:
                for i, x in enumerate(v):
                    item(x, f"{key}[{i}]", ctx)
        return listed
    if isinstance(t, mi.StructType):
        cls = t.cls
        return lambda v, key, ctx: check(v, cls, key, ctx)
    if isinstance(t, mi.DictType):
        value = _checker(t.value_type)

        def table(v, key, ctx):
            if not isinstance(v, dict):
                raise ctx.error(key, f"must be a table, got {v!r}")
            if value is not None:
                for k, x in v.items():
                    value(x, f"{key}.{json.dumps(k) if '.' in k else k}", ctx)
        return table
    return None


# ---------------------------------------------------------------- names of types

def type_name(t) -> str:
    """How the reference and the generated docstrings name a declared type ("list of number", "plant table").

    Parameters
    ----------
    t : msgspec.inspect.Type
        The declared type, with or without its metadata.

    Returns
    -------
    str
        The name (Markdown: choices in backticks).
    """
    t, _, extra = unwrap(t)
    if extra.get("kind"):
        return f"{extra['kind']} table"
    if isinstance(t, mi.UnionType):
        return " or ".join(type_name(b) for b in t.types if not isinstance(b, mi.NoneType))
    if type(t) in _SCALARS:
        return _SCALARS[type(t)][1]
    if isinstance(t, mi.LiteralType):
        return " \\| ".join(f'`"{x}"`' for x in literal_values(t))
    if isinstance(t, mi.ListType):
        item = type_name(t.item_type)
        return f"list of ({item})" if " or " in item else f"list of {item}"
    if isinstance(t, mi.StructType):
        return "table"
    if isinstance(t, mi.DictType):
        return "table"
    return "any"
