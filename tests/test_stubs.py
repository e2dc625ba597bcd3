"""The type stub of the extension, python/adaptfuzz/_core.pyi, matches the extension: every public
name has a stub, every stubbed name, base class, method and property exists at run time, and every
stubbed signature has the run-time parameters (names, kinds and defaults)."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

import adaptfuzz
from adaptfuzz import _core

STUB = Path(adaptfuzz.__file__).with_name("_core.pyi")
TREE = ast.parse(STUB.read_text())
CLASSES = {n.name: n for n in TREE.body if isinstance(n, ast.ClassDef)}
FUNCTIONS = {n.name: n for n in TREE.body if isinstance(n, ast.FunctionDef)}
KINDS = {"posonlyargs": inspect.Parameter.POSITIONAL_ONLY, "args": inspect.Parameter.POSITIONAL_OR_KEYWORD,
         "kwonlyargs": inspect.Parameter.KEYWORD_ONLY}


def _public():
    return {n for n in dir(_core) if not n.startswith("_") and (inspect.isclass(getattr(_core, n)) or callable(getattr(_core, n)))}


def test_py_typed_ships_beside_the_stub():
    assert STUB.with_name("py.typed").is_file()


def test_every_public_name_has_a_stub_and_every_stub_a_name():
    assert _public() == set(CLASSES) | set(FUNCTIONS)


def _stub_params(fn: ast.FunctionDef, skip_self: bool):
    """[(name, kind, default or None for required, True if the default is `...`)]."""
    a = fn.args
    out = []
    positional = [(p, KINDS["posonlyargs"]) for p in a.posonlyargs] + [(p, KINDS["args"]) for p in a.args]
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for (p, kind), d in zip(positional, defaults):
        out.append((p.arg, kind, d))
    for p, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((p.arg, KINDS["kwonlyargs"], d))
    if skip_self and out and out[0][0] in ("self", "cls"):
        out = out[1:]
    return out


def _check_signature(where: str, fn: ast.FunctionDef, runtime, skip_self: bool):
    sig = inspect.signature(runtime)
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    stub = _stub_params(fn, skip_self)
    assert [s[0] for s in stub] == [p.name for p in params], where
    for (name, kind, default), p in zip(stub, params):
        # the stub spells positional parameters as ordinary ones; keyword-only must agree exactly
        assert (kind == inspect.Parameter.KEYWORD_ONLY) == (p.kind == inspect.Parameter.KEYWORD_ONLY), f"{where}({name})"
        assert (default is None) == (p.default is inspect.Parameter.empty), f"{where}({name}): default"
        if default is not None and not (isinstance(default, ast.Constant) and default.value is Ellipsis):
            assert ast.literal_eval(default) == p.default, f"{where}({name}): default"


@pytest.mark.parametrize("name", sorted(FUNCTIONS))
def test_function_signatures(name):
    _check_signature(name, FUNCTIONS[name], getattr(_core, name), skip_self=False)


def _members(cls: ast.ClassDef):
    return [n for n in cls.body if isinstance(n, ast.FunctionDef)]


def _decorators(fn: ast.FunctionDef):
    return {d.id for d in fn.decorator_list if isinstance(d, ast.Name)}


@pytest.mark.parametrize("name", sorted(CLASSES))
def test_class_stub_matches_the_class(name):
    cls, node = getattr(_core, name), CLASSES[name]
    bases = [b.id for b in node.bases if isinstance(b, ast.Name)]
    # an error's builtin bases (ValueError, Exception, BaseException) are named by its first one
    ours = [c.__name__ for c in cls.__mro__[1:-1] if c.__module__ != "builtins"]
    builtin = [c.__name__ for c in cls.__mro__[1:-1] if c.__module__ == "builtins"][:1]
    assert ours + (builtin if not ours else []) == bases
    stubbed = set()
    for fn in _members(node):
        stubbed.add(fn.name)
        where = f"{name}.{fn.name}"
        if fn.name == "__init__":
            _check_signature(where, fn, cls, skip_self=True)
            continue
        assert hasattr(cls, fn.name), f"{where} is stubbed but missing at run time"
        attr = inspect.getattr_static(cls, fn.name)
        if "property" in _decorators(fn):
            assert inspect.isdatadescriptor(attr), f"{where} is stubbed as a property"
        elif "staticmethod" in _decorators(fn):
            assert isinstance(attr, staticmethod), f"{where} is stubbed as a static method"
            _check_signature(where, fn, getattr(cls, fn.name), skip_self=False)
        elif not fn.name.startswith("__"):
            assert callable(attr) and not inspect.isdatadescriptor(attr), f"{where} is stubbed as a method"
            _check_signature(where, fn, attr, skip_self=True)
    # and the other way: what the class itself defines is stubbed on it or on a stubbed base
    inherited = set().union(*(set(n.name for n in _members(CLASSES[b])) for b in bases if b in CLASSES)) if bases else set()
    own = {k for k in vars(cls) if not k.startswith("_")}
    assert own <= stubbed | inherited, f"{name}: not in the stub: {sorted(own - stubbed - inherited)}"
    own_constructor = "__new__" in vars(cls) or "__init__" in vars(cls)
    assert own_constructor == ("__init__" in stubbed), f"{name}: constructor stubbed iff the class has one"
