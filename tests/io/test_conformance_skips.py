"""With ADAPTFUZZ_CONFORMANCE pointing at a missing or empty folder, the conformance tests are
skipped with the reason, not dropped as an empty parameter set."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.mark.parametrize("where, reason", [("missing", "is not a folder"), ("empty", "holds no .fld vectors")])
def test_conformance_tests_skip_with_the_reason(tmp_path, where, reason):
    folder = tmp_path / where
    if where == "empty":
        folder.mkdir()
    env = {**os.environ, "ADAPTFUZZ_CONFORMANCE": str(folder)}
    p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", str(HERE / "test_fis_conformance.py")],
                       capture_output=True, text=True, env=env, cwd=HERE.parents[1], timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "empty parameter set" not in p.stdout
    assert f"ADAPTFUZZ_CONFORMANCE={folder} {reason}" in p.stdout and " skipped" in p.stdout and " passed" not in p.stdout
