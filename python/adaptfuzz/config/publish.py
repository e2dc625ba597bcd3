"""What is published of the declaration of the files (`adaptfuzz.config.schema`): the JSON Schema
(draft 2020-12) an editor reads, and the Markdown reference of every key."""

from __future__ import annotations

import json
import math

import msgspec.inspect as mi

from .schema import BOUNDS, EXPRESSION_PATTERN, Field, fields, literal_values, registry, summary, type_name, unwrap

__all__ = ["json_schema_of", "reference_of"]


def _g(x: float) -> str:
    return f"{x:g}"


# ---------------------------------------------------------------- JSON Schema

def _js_type(t, defs: dict, rng: dict | None = None) -> dict:
    t, doc, extra = unwrap(t)
    rng = {**(rng or {}), **extra.get("range", {})}
    out: dict
    if extra.get("kind"):
        _kind_def(extra["kind"], defs)
        out = {"$ref": f"#/$defs/{extra['kind']}"}
    elif isinstance(t, mi.UnionType):
        branches = [_js_type(b, defs, rng) for b in t.types if not isinstance(b, mi.NoneType)]
        out = branches[0] if len(branches) == 1 else {"anyOf": branches}
    elif isinstance(t, (mi.FloatType, mi.IntType)):
        num = {"type": "number" if isinstance(t, mi.FloatType) else "integer"}
        for name, (_, js) in BOUNDS.items():
            if name in rng:
                num[js] = rng[name]
        out = {"anyOf": [num, {"type": "string", "pattern": EXPRESSION_PATTERN}]} if isinstance(t, mi.FloatType) else num
    elif isinstance(t, mi.BoolType):
        out = {"type": "boolean"}
    elif isinstance(t, mi.StrType):
        out = {"type": "string", **({"minLength": rng["min_length"]} if rng.get("min_length") else {})}
    elif isinstance(t, mi.LiteralType):
        out = {"enum": list(literal_values(t))}
    elif isinstance(t, mi.ListType):
        lo, hi = rng.pop("min_length", None), rng.pop("max_length", None)
        out = {"type": "array", "items": _js_type(t.item_type, defs, rng)}
        if lo is not None:
            out["minItems"] = lo
        if hi is not None:
            out["maxItems"] = hi
    elif isinstance(t, mi.StructType):
        out = {"$ref": f"#/$defs/{_struct_def(t.cls, defs)}"}
    elif isinstance(t, mi.DictType):
        out = {"type": "object"}
        if not isinstance(unwrap(t.value_type)[0], mi.AnyType):
            out["additionalProperties"] = _js_type(t.value_type, defs)
    else:
        out = {}
    return out


def _object(schema: type, defs: dict, type_name: str | None = None) -> dict:
    props: dict = {}
    if type_name is not None:
        props["type"] = {"const": type_name, "description": "selects this table's declaration"}
    required = []
    for f in fields(schema):
        p = dict(_js_type(f.raw, defs))
        desc = f.doc + (f" ({f.unit})" if f.unit else "")
        if "$ref" in p:
            p = {"allOf": [p]}
        p["description"] = desc
        if f.default is not None and not f.required and f.default != {} and f.default != []:
            p["default"] = f.default
        props[f.name] = p
        if f.required:
            required.append(f.name)
    out = {"type": "object", "properties": props, "additionalProperties": False}
    if required:
        out["required"] = required
    if summary(schema):
        out["description"] = " ".join(summary(schema).split())
    return out


def _struct_def(schema: type, defs: dict) -> str:
    name = schema.__name__
    if name not in defs:
        defs[name] = {}
        defs[name] = _object(schema, defs)
    return name


def _kind_def(kind: str, defs: dict) -> None:
    REGISTRY = registry()
    if kind in defs:
        return
    defs[kind] = {}
    default = REGISTRY.default_type(kind)
    names = sorted(REGISTRY[kind])
    branches = []
    for name in names:
        s = REGISTRY.schema(kind, name)
        ref = f"{kind}.{name}"
        defs[ref] = _object(s, defs, name) if s is not None else {"type": "object"}
        cond: dict = {"properties": {"type": {"const": name}}}
        if name != default:
            cond["required"] = ["type"]
        branches.append({"if": cond, "then": {"$ref": f"#/$defs/{ref}"}})
    defs[kind] = {"type": "object", "description": f"a {kind} table: its type selects the keys",
                  "properties": {"type": {"enum": names}}, "allOf": branches,
                  **({} if default else {"required": ["type"]})}


def json_schema_of(doc: type, name: str, title: str) -> dict:
    """The JSON Schema (draft 2020-12) of a document declared by ``doc``.

    Parameters
    ----------
    doc : type
        The `Table` subclass of the whole file.
    name : str
        A short name for the schema's ``$id`` ("experiment").
    title : str
        Its title.

    Returns
    -------
    dict
        The schema, ready for ``json.dumps``.
    """
    defs: dict = {}
    root = _object(doc, defs)
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": f"https://adaptfuzz/{name}.schema.json",
            "title": title, **root, "$defs": dict(sorted(defs.items()))}


def _md_range(f: Field) -> str:
    rng = f.range or {}
    parts = [f"{op} {_g(rng[n])}" for n, (op, _) in BOUNDS.items() if n in rng]
    if "min_length" in rng and rng.get("min_length") == rng.get("max_length"):
        parts.append(f"{rng['min_length']} values")
    else:
        parts += [f"{w} {rng[n]} values" for n, w in (("min_length", "at least"), ("max_length", "at most")) if n in rng]
    if isinstance(f.type, mi.UnionType) or isinstance(f.type, mi.StrType):
        parts = [("non-empty" if p == "at least 1 values" and not isinstance(f.type, mi.ListType) else p) for p in parts]
    return ", ".join(parts)


def _md_default(f: Field) -> str:
    if f.required:
        return "required"
    if f.default is None or f.default == {} or f.default == [] or f.kind:
        return "—"
    d = f.default
    if isinstance(d, bool):
        return f"`{str(d).lower()}`"
    if isinstance(d, float) and math.isinf(d):
        return '`"inf"`'
    return f"`{json.dumps(d)}`"


def _md_table(schema: type, path: str, typed: str | None = None, kind: str = "") -> list[str]:
    lines = []
    doc = " ".join(summary(schema).split())
    lines.append(f"### {kind.capitalize()} `type = \"{typed}\"`" if typed else f"### `[{path}]`")
    lines.append("")
    if doc:
        lines += [doc, ""]
    lines += ["| key | type | unit | default | range | description |", "|---|---|---|---|---|---|"]
    if typed:
        lines.append(f"| `type` | string | | required | `\"{typed}\"` | selects this table |")
    for f in fields(schema):
        lines.append(f"| `{f.name}` | {type_name(f.raw)} | {f.unit} | {_md_default(f)} | {_md_range(f)} | {f.doc} |")
    lines.append("")
    return lines


def _walk(schema: type, path: str, out: list[str], seen: set, typed: str | None = None, kind: str = "",
          pending: list | None = None) -> None:
    """Sections for ``schema`` at ``path`` and, after it, for its sub-tables and kinds (each once);
    the kinds met inside a kind's tables go to ``pending``, after that kind's section."""
    seen.add(schema)
    out += _md_table(schema, path, typed, kind)
    for f in fields(schema):
        t, _, extra = unwrap(f.raw)
        while isinstance(t, (mi.UnionType, mi.ListType)):
            inner = [b for b in t.types if not isinstance(b, mi.NoneType)] if isinstance(t, mi.UnionType) else [t.item_type]
            t, _, e2 = unwrap(next((b for b in inner if isinstance(unwrap(b)[0], (mi.StructType, mi.DictType, mi.ListType))), inner[0]))
            extra = {**extra, **e2}
        sub = f"{path}.{f.name}" if path else f.name
        if extra.get("kind"):
            if extra["kind"] in seen:
                continue
            seen.add(extra["kind"])
            if pending is None:
                _kind_section(extra["kind"], sub, out, seen)
            else:
                pending.append((extra["kind"], sub))
        elif isinstance(t, mi.StructType) and t.cls not in seen:
            _walk(t.cls, sub, out, seen, pending=pending)


def _kind_section(kind: str, path: str, out: list[str], seen: set) -> None:
    REGISTRY = registry()
    default = REGISTRY.default_type(kind)
    out += [f"## {kind.capitalize()} tables", "",
            f"A {kind} table (`[{path}]` and every other key that takes one): `type` selects one of "
            f"{', '.join(f'`{n}`' for n in sorted(REGISTRY[kind]))}" + (f" (default `{default}`)." if default else "."), ""]
    pending: list = []
    for name in sorted(REGISTRY[kind]):
        s = REGISTRY.schema(kind, name)
        if s is not None:
            _walk(s, path, out, seen, typed=name, kind=kind, pending=pending)
    for k, sub in pending:
        _kind_section(k, sub, out, seen)


def reference_of(doc: type, title: str, command: str) -> str:
    """The Markdown reference of a document declared by ``doc``, every key with its type, unit,
    default, range and description.

    Parameters
    ----------
    doc : type
        The `Table` subclass of the whole file.
    title : str
        The page's title.
    command : str
        The command that prints the page and, without its last word, the JSON Schema
        ("adaptfuzz config reference --study").

    Returns
    -------
    str
        The page.
    """
    schema_cmd = command.replace("config reference", "config schema")
    out = [f"# {title}", "",
           f"<!-- generated from the declaration of the tables (adaptfuzz.config.schema): `{command}` -->", "",
           "Numbers may be written as expressions in a string (`\"pi/6\"`, `\"2*pi\"`). Ranges are checked on "
           f"loading; the error names the file and the dotted key. `{schema_cmd}` prints the same declaration as a "
           "JSON Schema (see [editor support](editor.md)).", ""]
    _walk(doc, "", out, set())
    text = "\n".join(out).replace("### `[]`", "## The file (top level)")
    return text.rstrip("\n") + "\n"
