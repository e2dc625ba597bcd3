"""Tuning: CMA-ES over gamma, Q and the spans of the paper experiment, robust over Monte Carlo draws.

A small budget of the packaged paper-literal-tune study (docs/tuning.md runs the full 12,000
simulations). Needs the tune extra (`python3 -m pip install ".[tune]"`: cmaes).

    python examples/tuning.py [OUT]   # writes OUT/tuning/ with tuned.toml and tune-convergence.png
"""

import sys
from pathlib import Path

import adaptfuzz

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples") / "tuning"
res = adaptfuzz.tune("paper-literal-tune", budget=400, out=out)     # an existing tune.db there is resumed
print(f"{res.evaluations} simulations; tuned values:")
for key, value in res.values.items():
    print(f"  {key} = {value:.4g}")
print(out / "tuned.toml")
print(out / "tune-convergence.png")
