"""Every public function, class and method of the package has a numpydoc docstring: a Parameters
section naming each parameter when it takes any, and a Returns section when it returns a value.

The Python modules are checked with numpydoc's validator (the codes below); the classes of the
compiled extension are checked in their stub, python/adaptfuzz/_core.pyi, which is where the
API reference reads them from. The command-line modules need a module docstring only: their
interface is ``adaptfuzz --help``.
"""

from __future__ import annotations

import ast
import doctest
import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate", reason="numpydoc (the test extra) checks the docstrings")
from numpydoc.docscrape import NumpyDocString  # noqa: E402

import adaptfuzz  # noqa: E402

#: numpydoc's codes that fail the test: no docstring, a parameter not documented, a documented
#: parameter that does not exist, a value returned without a Returns section.
CODES = {"GL08": "no docstring", "PR01": "parameters not documented", "PR02": "unknown parameters documented",
         "RT01": "no Returns section"}


def _modules() -> list[str]:
    names = ["adaptfuzz"]
    for info in pkgutil.walk_packages(adaptfuzz.__path__, "adaptfuzz."):
        private = any(part.startswith("_") for part in info.name.split(".")[1:])
        if not private:
            names.append(info.name)
    return names


MODULES = _modules()
CLI = [m for m in MODULES if m == "adaptfuzz.cli" or m.startswith("adaptfuzz.cli.")]


def _public_names(module) -> list[str]:
    """The module's ``__all__``, or else the callables it defines whose names do not start with "_"."""
    if hasattr(module, "__all__"):
        return list(module.__all__)
    return [k for k, v in vars(module).items()
            if not k.startswith("_") and callable(v) and getattr(v, "__module__", None) == module.__name__]


def _targets() -> list[str]:
    """Dotted names of every public function, class and method defined in the Python package."""
    out: dict[str, None] = {}
    for name in MODULES:
        if name in CLI:
            continue
        module = importlib.import_module(name)
        for attr in _public_names(module):
            obj = getattr(module, attr)
            if inspect.ismodule(obj) or not callable(obj):
                continue
            home = getattr(obj, "__module__", "") or ""
            if not home.startswith("adaptfuzz") or home.startswith("adaptfuzz._core"):
                continue  # the compiled classes are checked in their stub
            qualname = f"{home}.{obj.__qualname__}"
            out[qualname] = None
            if inspect.isclass(obj):
                for member, value in vars(obj).items():
                    if isinstance(value, (classmethod, staticmethod)):
                        value = value.__func__
                    if not member.startswith("_") and inspect.isfunction(value):
                        out[f"{qualname}.{member}"] = None
    return list(out)


TARGETS = _targets()


def test_the_walk_finds_the_public_api():
    for name in ("adaptfuzz.simulation.simulate", "adaptfuzz.config.experiment.Experiment.load",
                 "adaptfuzz.studies.montecarlo.driver.run", "adaptfuzz.export.c.export_c", "adaptfuzz.io.fis.read_fis",
                 "adaptfuzz.plotting.fuzzy.plot_system", "adaptfuzz.analysis.excitation.excitation"):
        assert name in TARGETS
    assert len(TARGETS) > 100


def _exempt(code: str, message: str) -> bool:
    """numpydoc takes a first parameter named ``cls`` for a class method's and leaves it out of the
    signature, so a function whose first parameter is a class documents one it does not know;
    a dataclass's private fields (``_cache``) are parameters of its ``__init__`` but not of its API."""
    names = ast.literal_eval(message[message.index("{"):message.rindex("}") + 1]) if "{" in message else set()
    if code == "PR02":
        return names == {"cls"}
    if code == "PR01":
        return bool(names) and all(n.startswith("_") for n in names)
    return False


@pytest.mark.parametrize("name", TARGETS)
def test_public_callable_has_a_numpydoc_docstring(name):
    report = numpydoc_validate.validate(name)
    problems = [f"{code} {msg}" for code, msg in report["errors"] if code in CODES and not _exempt(code, msg)]
    assert not problems, f"{name}: " + "; ".join(problems)


@pytest.mark.parametrize("name", MODULES)
def test_module_has_a_docstring(name):
    assert (importlib.import_module(name).__doc__ or "").strip(), name


@pytest.mark.parametrize("name", [m for m in MODULES if m not in CLI])
def test_docstring_examples_run(name, tmp_path, monkeypatch):
    """The ``>>>`` examples of the module's docstrings give what they show (run in a scratch folder)."""
    monkeypatch.chdir(tmp_path)
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    for test in finder.find(module, name, module=module):
        if test.examples:
            runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed (output above)"


# ---------------------------------------------------------------------------------- the stub

STUB = Path(adaptfuzz.__file__).with_name("_core.pyi")
TREE = ast.parse(STUB.read_text())


def _parameters(fn: ast.FunctionDef) -> list[str]:
    a = fn.args
    names = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs]
    names += [p.arg for p in (a.vararg, a.kwarg) if p is not None]
    return [n for n in names if n not in ("self", "cls")]


def _returns(fn: ast.FunctionDef) -> bool:
    r = fn.returns
    return r is not None and not (isinstance(r, ast.Constant) and r.value is None)


def _documented(doc: NumpyDocString, section: str) -> set[str]:
    names = set()
    for p in doc[section]:
        names.update(n.strip().lstrip("*") for n in p.name.split(","))
    return names


def _stub_targets():
    """(name, docstring of the part, parameters it must document, whether it must have Returns)."""
    for node in TREE.body:
        if isinstance(node, ast.FunctionDef):
            yield node.name, ast.get_docstring(node), _parameters(node), _returns(node)
        elif isinstance(node, ast.ClassDef):
            methods = [n for n in node.body if isinstance(n, ast.FunctionDef)]
            init = next((m for m in methods if m.name == "__init__"), None)
            yield node.name, ast.get_docstring(node), _parameters(init) if init else [], False
            for m in methods:
                public = not m.name.startswith("_")
                prop = any(getattr(d, "id", None) == "property" for d in m.decorator_list)
                if public and not prop:
                    yield f"{node.name}.{m.name}", ast.get_docstring(m), _parameters(m), _returns(m)


STUB_TARGETS = list(_stub_targets())


@pytest.mark.parametrize("name, docstring, parameters, returns", STUB_TARGETS, ids=[t[0] for t in STUB_TARGETS])
def test_stub_entry_has_a_numpydoc_docstring(name, docstring, parameters, returns):
    assert docstring, f"_core.pyi: {name}: no docstring"
    doc = NumpyDocString(docstring)
    missing = [p for p in parameters if p not in _documented(doc, "Parameters")]
    assert not missing, f"_core.pyi: {name}: parameters not documented: {', '.join(missing)}"
    unknown = _documented(doc, "Parameters") - set(parameters)
    assert not unknown, f"_core.pyi: {name}: documented parameters that do not exist: {', '.join(sorted(unknown))}"
    if returns:
        assert doc["Returns"] or doc["Yields"], f"_core.pyi: {name}: no Returns section"
