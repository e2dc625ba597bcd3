"""The declaration of the tables (adaptfuzz.config.schema) against the loader, the JSON Schema
and the generated reference pages."""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

import msgspec.inspect as mi
import pytest

jsonschema = pytest.importorskip("jsonschema")

from adaptfuzz.config import REGISTRY, ConfigError, Experiment, packaged_experiments  # noqa: E402
from adaptfuzz.config.documents import EXPERIMENT_FILE  # noqa: E402
from adaptfuzz.config.documents import json_schema, reference  # noqa: E402
from adaptfuzz.config.schema import fields  # noqa: E402
from adaptfuzz.studies.montecarlo import packaged_studies  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def _doc(name: str) -> dict:
    return tomllib.loads(resources.files("adaptfuzz").joinpath("experiments", f"{name}.toml").read_text())


def _study(name: str) -> dict:
    return tomllib.loads(resources.files("adaptfuzz").joinpath("experiments", "studies", f"{name}.toml").read_text())


@pytest.fixture(scope="module")
def experiment_validator():
    schema = json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.fixture(scope="module")
def study_validator():
    schema = json_schema(study=True)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("name", packaged_experiments())
def test_packaged_experiment_validates(experiment_validator, name):
    errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in experiment_validator.iter_errors(_doc(name))]
    assert errors == []


@pytest.mark.parametrize("name", packaged_studies())
def test_packaged_study_validates(study_validator, name):
    errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in study_validator.iter_errors(_study(name))]
    assert errors == []


# ---------------------------------------------------------------- a bad value per key

def _tables(value, raw, path):
    """(dotted path, declaration, table) of every declared table present in a document."""
    t, extra = raw, {}
    while isinstance(t, mi.Metadata):
        extra = {**extra, **(t.extra or {})}
        t = t.type
    if extra.get("kind") and isinstance(value, dict) and value:
        name = value.get("type", REGISTRY.default_type(extra["kind"]))
        schema = REGISTRY.schema(extra["kind"], name)
        if schema is not None:
            yield from _struct(value, schema, path)
    elif isinstance(t, mi.StructType) and isinstance(value, dict):
        yield from _struct(value, t.cls, path)
    elif isinstance(t, mi.UnionType):
        for b in t.types:
            yield from _tables(value, b, path)
    elif isinstance(t, mi.ListType) and isinstance(value, list):
        for i, v in enumerate(value):
            yield from _tables(v, t.item_type, f"{path}[{i}]")


def _struct(value, schema, path):
    yield path, schema, value
    for f in fields(schema):
        if f.name in value:
            yield from _tables(value[f.name], f.raw, f"{path}.{f.name}" if path else f.name)


def _leaf(t):
    while isinstance(t, mi.Metadata):
        t = t.type
    if isinstance(t, mi.UnionType):
        kinds = [b for b in t.types if not isinstance(b, mi.NoneType)]
        return kinds[0] if len(kinds) == 1 else t
    return t


def _bad_values(f):
    """Values the declaration refuses for key ``f``, each with what is wrong."""
    t = _leaf(f.type)
    rng = f.range or {}
    if isinstance(t, (mi.FloatType, mi.IntType)):
        yield "text", "not-a-number"
        if "gt" in rng:
            yield "below", rng["gt"] - (1 if isinstance(t, mi.IntType) else abs(rng["gt"]) * 0.5 + 0.5)
        if "ge" in rng:
            yield "below", rng["ge"] - 1
        if "le" in rng and math.isfinite(rng["le"]):
            yield "above", rng["le"] * 2 + 1
        if isinstance(t, mi.IntType):
            yield "fraction", 1.5
    elif isinstance(t, mi.BoolType):
        yield "text", "yes"
    elif isinstance(t, mi.LiteralType):
        yield "choice", "no-such-choice"
        yield "number", 3
    elif isinstance(t, mi.StrType):
        yield "number", 3
    elif isinstance(t, mi.ListType):
        yield "scalar-for-list", "not-a-list"


def _variants():
    """The packaged experiments, and the paper's with the tables no packaged experiment has."""
    for name in packaged_experiments():
        yield name, _doc(name)
    paper = _doc("paper")
    controllers = [{"type": "pid", "kp": 50.0, "kd": 5.0}, {"type": "sliding-mode", "k": 30.0, "phi": 0.1},
                   {"type": "feedback-linearization"}, {"type": "lqr", "r": 1.0},
                   {"type": "hybrid", "gamma": 1000.0, "kp": 10.0, "kd": 1.0}]
    for c in controllers:
        yield "paper", {**paper, "controller": c}
    mods = [{"type": "projection", "radius": 50.0}, {"type": "sigma", "sigma": 0.01},
            {"type": "switching-sigma", "sigma": 0.01, "threshold": 10.0}, {"type": "e-modification", "nu": 0.01},
            {"type": "dead-zone", "width": 0.001, "tau_f": 0.0}, {"type": "box", "lower": -10.0, "upper": 10.0}]
    for m in mods:
        yield "paper", {**paper, "controller": {**paper["controller"], "modification": m}}
    design = {"poles": [-5.0, -5.0], "q": [100.0, 1.0]}
    literature = [{"type": "mrac", "gamma": 50.0, "sigma": 0.01, "design": design},
                  {"type": "l1", "gamma": 3000.0, "bandwidth": 40.0, "omega_bounds": [0.2, 5.0], "design": design},
                  {"type": "rbf-nn", "sets": 5, "span": [1.0, 2.0], "gamma": 500.0, "k_d": 5.0, "design": design,
                   "modification": {"type": "sigma", "sigma": 0.01}},
                  {"type": "wang-indirect", "sets": 5, "span": [1.0, 2.0], "g_bounds": [0.5, 3.0], "design": design},
                  {"type": "observer-fuzzy", "sets": 5, "span": [0.5, 2.0], "b0": 1.0, "observer_poles": [-50.0, -50.0],
                   "design": design}]
    for c in literature:
        yield "paper", {**paper, "controller": c}
    # the literature's plants, each under MRAC designed on its tracked states
    plants = [({"type": "rohrs"}, 3, 1), ({"type": "duffing"}, 2, 2), ({"type": "van-der-pol"}, 2, 2),
              ({"type": "maglev"}, 2, 2), ({"type": "flexible-joint"}, 4, 4)]
    for plant, dim, n in plants:
        x0 = [0.011, 0.0] if plant["type"] == "maglev" else [0.0] * dim
        yield "paper", {**paper, "plant": plant, "initial": {**paper.get("initial", {}), "x0": x0},
                        "controller": {"type": "mrac", "design": {"poles": [-5.0] * n}}}
    yield "paper", {**paper, "plant": {"type": "pendulum", "friction": {"type": "tanh", "fc": 0.01, "fv": 0.005, "fs": 0.005,
                                                                            "vs": 0.1, "eps": 0.01}}}


@pytest.mark.parametrize("name, doc", list(_variants()), ids=lambda v: v if isinstance(v, str) else "")
def test_the_variants_build_and_validate(experiment_validator, name, doc):
    Experiment.from_dict(doc, source=f"{name}.toml")
    assert [e.message for e in experiment_validator.iter_errors(doc)] == []


def _cases():
    seen = set()
    for name, doc in _variants():
        for path, schema, tbl in _struct(doc, EXPERIMENT_FILE, ""):
            if path in ("", "montecarlo", "tune") or path.startswith(("montecarlo.", "tune.", "compare")):
                continue
            if (schema, "?") not in seen:
                seen.add((schema, "?"))
                yield pytest.param(name, doc, f"{path}.no_such_key", f"{path}.no_such_key", 1.0, id=f"{name}:{path}.no_such_key")
            for f in fields(schema):
                if f.kind or (schema, f.name) in seen:
                    continue
                seen.add((schema, f.name))
                for what, v in _bad_values(f):
                    key = f"{path}.{f.name}"
                    yield pytest.param(name, doc, key, key, v, id=f"{name}:{key}:{what}")


def _dotted(parts) -> str:
    return ".".join(f"[{p}]" if isinstance(p, int) else str(p) for p in parts).replace(".[", "[")


def _flagged(validator, doc) -> set[str]:
    out = set()

    def walk(errors):
        for e in errors:
            out.add(_dotted(e.absolute_path))
            if e.validator == "additionalProperties":
                for k in (e.instance or {}):
                    if k not in e.schema.get("properties", {}):
                        out.add(_dotted([*e.absolute_path, k]))
            walk(e.context or [])
    walk(validator.iter_errors(doc))
    return out


def _set(doc: dict, key: str, value) -> dict:
    doc = copy.deepcopy(doc)
    node = doc
    parts = key.replace("]", "").replace("[", ".").split(".")
    for p in parts[:-1]:
        node = node[int(p)] if p.isdigit() else node[p]
    node[parts[-1]] = value
    return doc


@pytest.mark.parametrize("name, doc, key, expected, value", list(_cases()))
def test_a_refused_value_is_flagged_at_its_key(experiment_validator, name, doc, key, expected, value):
    doc = _set(doc, key, value)
    with pytest.raises(ConfigError) as info:
        Experiment.from_dict(doc, source=f"{name}.toml")
    assert info.value.key == expected or info.value.key.startswith(expected + "["), str(info.value)
    assert expected in _flagged(experiment_validator, doc) or any(k.startswith(expected + "[") for k in _flagged(experiment_validator, doc))


def test_every_registered_type_is_declared():
    undeclared = [(kind, name) for kind in ("plant", "friction", "signal", "controller", "modification", "estimator")
                  for name in REGISTRY[kind] if REGISTRY.schema(kind, name) is None]
    assert undeclared == []


# ---------------------------------------------------------------- the reference pages

@pytest.mark.parametrize("study, page", [(False, "experiment-file.md"), (True, "study-file.md")])
def test_reference_pages_are_up_to_date(study, page):
    path = ROOT / "docs" / "reference" / page
    assert path.read_text() == reference(study=study), \
        f"{path} is out of date: regenerate it with `adaptfuzz config reference{' --study' if study else ''} > {path.relative_to(ROOT)}`"


def _keys(value: dict, prefix: str = ""):
    for k, v in value.items():
        key = f"{prefix}.{k}" if prefix else k
        yield k
        if isinstance(v, dict):
            yield from _keys(v, key)
        elif isinstance(v, list):
            for x in v:
                if isinstance(x, dict):
                    yield from _keys(x, key)


def test_experiment_reference_names_every_key_of_the_paper():
    page = (ROOT / "docs" / "reference" / "experiment-file.md").read_text()
    missing = sorted({k for k in _keys(_doc("paper")) if f"`{k}`" not in page})
    assert missing == []


def test_cli_prints_the_schemas():
    for extra in ([], ["--study"]):
        out = subprocess.run([sys.executable, "-m", "adaptfuzz", "config", "schema", *extra], capture_output=True, text=True,
                             check=True).stdout
        schema = json.loads(out)
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert schema == json_schema(study=bool(extra))


# ---------------------------------------------------------------- the study file

def _study_cases():
    from adaptfuzz.config.documents import MonteCarloTable, TuneTable

    for study, schema in (("paper-montecarlo", MonteCarloTable), ("paper-literal-tune", TuneTable)):
        table = schema.__name__ == "TuneTable" and "tune" or "montecarlo"
        doc = _study(study)
        yield pytest.param(study, table, doc, "no_such_key", 1, id=f"{study}:no_such_key")
        for f in fields(schema):
            if f.kind or isinstance(_leaf(f.type), (mi.StructType, mi.DictType)) or f.name == "experiment":
                continue
            for what, v in _bad_values(f):
                yield pytest.param(study, table, doc, f.name, v, id=f"{study}:{f.name}:{what}")


@pytest.mark.parametrize("study, table, doc, name, value", list(_study_cases()))
def test_a_refused_study_value_is_flagged_at_its_key(study_validator, study, table, doc, name, value):
    from adaptfuzz.studies import montecarlo, tune

    doc = copy.deepcopy(doc)
    doc[table][name] = value
    with pytest.raises(ConfigError) as info:
        (montecarlo.load if table == "montecarlo" else tune.load)("paper", study=doc[table])
    assert info.value.key == f"{table}.{name}", str(info.value)
    assert f"{table}.{name}" in _flagged(study_validator, doc)
