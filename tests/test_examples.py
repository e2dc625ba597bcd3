"""Every script of examples/ runs as a user runs it (its own process, from the checkout) and writes
the figure its docs section shows; docs/examples.md shows each one. An example whose extra is not
installed is skipped with the extra's name."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
DOC = ROOT / "docs" / "examples.md"

#: script -> (the module its extra brings, or None; the figure it writes below OUT; slow)
SCRIPTS = {
    "own_plant.py": (None, "own_plant.png", False),
    "own_experiment.py": (None, "own_experiment.png", False),
    "matlab_fis.py": (None, "matlab_fis/surface_tip.png", False),
    "montecarlo_study.py": (None, "montecarlo/montecarlo-scatter.png", True),
    "gymnasium_policy.py": ("gymnasium", "gymnasium_policy.png", True),
    "python_control.py": ("control", "python_control.png", True),
    "tuning.py": ("cmaes", "tuning/tune-convergence.png", True),
    "export_c_fmu.py": ("fmpy", "export_c_fmu.png", True),
}


def test_every_example_is_listed_here_and_in_the_docs():
    scripts = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert scripts == sorted(SCRIPTS)
    text = DOC.read_text()
    for name in scripts:
        assert f"examples/{name}" in text, f"docs/examples.md does not show {name}"
        stem = name[:-3]
        assert f"figures/examples/{stem}.png" in text, f"docs/examples.md shows no figure of {name}"
        assert (ROOT / "docs" / "figures" / "examples" / f"{stem}.png").is_file()
    for extra in re.findall(r'Needs the (\w+) extra', "".join(p.read_text() for p in EXAMPLES.glob("*.py"))):
        assert extra in (ROOT / "pyproject.toml").read_text()


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if s else n for n, (_, _, s) in SCRIPTS.items()])
def test_example_runs_and_writes_its_figure(name, tmp_path):
    module, figure, _ = SCRIPTS[name]
    if module is not None and importlib.util.find_spec(module) is None:
        pytest.skip(f"{name} needs the extra that brings {module}")
    if name == "export_c_fmu.py" and not any(shutil.which(c) for c in ("cc", "gcc", "clang")):
        pytest.skip("export_c_fmu.py needs a C compiler")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    # OUT relative to the working folder, as a user types it
    r = subprocess.run([sys.executable, str(EXAMPLES / name), "out"], cwd=tmp_path, capture_output=True,
                       text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (tmp_path / "out" / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "Traceback" not in r.stderr and "Warning" not in r.stderr, r.stderr[-3000:]
