"""The package's import rules that import-linter cannot express (pyproject.toml holds the layer
contracts): no module takes another module's underscore names, a private module is imported only
by its own package, nothing imports the root package but for the extension ``_core``, and the
imports among the modules form no cycle."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "python" / "adaptfuzz"
PACKAGE = "adaptfuzz"


def module_name(path: Path) -> str:
    parts = [PACKAGE, *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}
PACKAGES = {module_name(p) for p in ROOT.rglob("__init__.py")}
EXTENSION = f"{PACKAGE}._core"


def is_module(name: str) -> bool:
    return name in MODULES or name == EXTENSION


def imports(name: str):
    """(line, imported module, names taken from it) for every import of module ``name``, at any
    depth (functions too), except those under ``if TYPE_CHECKING:``."""
    tree = ast.parse(MODULES[name].read_text())
    package = name if name in PACKAGES else name.rsplit(".", 1)[0]
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            skip.update(id(n) for n in ast.walk(node))
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name, []
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module
            yield node.lineno, target, [a.name for a in node.names]


def edges(name: str):
    """(line, module) pairs: the adaptfuzz modules that ``name`` imports, the most specific one
    (``from . import values`` imports the module ``values``, not its package)."""
    for line, target, names in imports(name):
        if not (target == PACKAGE or target.startswith(PACKAGE + ".")):
            continue
        subs = [f"{target}.{n}" for n in names if is_module(f"{target}.{n}")]
        if subs:
            yield from ((line, s) for s in subs)
        if len(subs) < len(names) or not names:
            yield line, target


def test_every_module_is_found():
    assert {"adaptfuzz.config.registry", "adaptfuzz.cli", "adaptfuzz.studies.montecarlo"} <= set(MODULES)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_takes_another_modules_private_names(name):
    bad = []
    for line, target, names in imports(name):
        if not target.startswith(PACKAGE) or target == EXTENSION:
            continue
        for n in names:
            if n.startswith("_") and not (n.startswith("__") and n.endswith("__")) and not is_module(f"{target}.{n}"):
                bad.append(f"line {line}: from {target} import {n}")
    assert not bad, f"{name} takes private names: {bad}"


@pytest.mark.parametrize("name", sorted(MODULES))
def test_private_modules_serve_their_own_package(name):
    bad = []
    for line, target in edges(name):
        if target == EXTENSION:
            continue
        parts = target.split(".")
        for i, part in enumerate(parts):
            if part.startswith("_") and not part.startswith("__"):
                owner = ".".join(parts[:i])
                if not (name == owner or name.startswith(owner + ".")):
                    bad.append(f"line {line}: {target}")
    assert not bad, f"{name} imports private modules of another package: {bad}"


@pytest.mark.parametrize("name", sorted(MODULES))
def test_nothing_imports_the_root_package_but_for_the_extension(name):
    bad = [f"line {line}" for line, target in edges(name) if target == PACKAGE]
    assert not bad, f"{name} imports the root package {PACKAGE} (use the module that defines the name): {bad}"


def test_the_imports_form_no_cycle():
    graph = {n: sorted({t for _, t in edges(n) if t in MODULES and t != n}) for n in MODULES}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in graph[n]:
            if state.get(m) == 1:
                cycle = stack[stack.index(m):] + [m]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n)


BINDINGS = Path(__file__).resolve().parents[1] / "crates" / "python" / "src"


@pytest.mark.parametrize("path", sorted(BINDINGS.glob("*.rs")), ids=lambda p: p.name)
def test_the_extension_imports_no_module_of_the_package(path):
    # an import from the bottom layer up: the extension is what every Python module stands on
    text = path.read_text()
    found = [line.strip() for line in text.splitlines() if "import(" in line and f'"{PACKAGE}' in line]
    found += [line.strip() for line in text.splitlines() if "import(" in line and "c\"" + PACKAGE in line]
    assert found == []
    assert BINDINGS.is_dir() and any(BINDINGS.glob("*.rs"))
