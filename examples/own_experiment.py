"""Your own TOML experiment: load examples/own_experiment.toml, run it, change a key, run again.

    python examples/own_experiment.py [OUT]   # writes OUT/own_experiment.png (default runs/examples)

The command line does the same: `adaptfuzz run examples/own_experiment.toml --set controller.gamma=6000`.
"""

import sys
from pathlib import Path

import adaptfuzz
from adaptfuzz.plotting.experiment import fig6

exp = adaptfuzz.Experiment.load(Path(__file__).with_name("own_experiment.toml"))
res = adaptfuzz.simulate(exp)
stiffer = adaptfuzz.simulate(exp.with_overrides({"controller.gamma": 6000.0}))
for label, r in (("gamma 1500", res), ("gamma 6000", stiffer)):
    print(f"{label}: {r.status}, verdict {r.verdict}, steady RMS |e1| = {r.metrics['rms_e1_steady']:.2e} rad, "
          f"max |u| = {r.metrics['max_abs_u']:.1f} N")

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
out.mkdir(parents=True, exist_ok=True)
print(fig6(res, out / "own_experiment.png"))
