import os
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def conformance_dir():
    d = os.environ.get("ADAPTFUZZ_CONFORMANCE")
    if not d:
        pytest.skip("ADAPTFUZZ_CONFORMANCE is not set: point it at the folder of fuzzylite .fis/.fll/.fld vectors")
    p = Path(d)
    if not p.is_dir():
        pytest.skip(f"ADAPTFUZZ_CONFORMANCE={d} is not a folder")
    return p
