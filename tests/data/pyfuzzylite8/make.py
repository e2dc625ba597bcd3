"""Regenerate the golden outputs with pyfuzzylite (in its own venv, see bench/bench_fuzzy.py):
    /tmp/fuzzpeers/bin/python tests/data/pyfuzzylite8/make.py
"""
import sys
from pathlib import Path

import numpy as np
import fuzzylite as fl

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from systems import SYSTEMS  # noqa: E402

for name, text in SYSTEMS.items():
    e = fl.FllImporter().from_string(text)
    ni = len(e.input_variables)
    grids = [np.linspace(v.minimum, v.maximum, 61 if ni == 1 else 13) for v in e.input_variables]
    X = np.array(np.meshgrid(*grids, indexing="ij")).reshape(ni, -1).T
    rows = []
    for x in X:
        for v, xi in zip(e.input_variables, x):
            v.value = float(xi)
        e.process()
        rows.append(list(x) + [float(np.asarray(o.value).ravel()[0]) for o in e.output_variables])
    header = " ".join([v.name for v in e.input_variables] + [o.name for o in e.output_variables])
    np.savetxt(HERE / f"{name}.fld", np.array(rows), header=header, comments="", fmt="%.17g")
    (HERE / f"{name}.fll").write_text(text)
    print(name, len(rows))
