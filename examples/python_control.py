"""python-control: the paper's closed loop as a control.interconnect, against adaptfuzz.simulate.

Needs the control extra (`python3 -m pip install ".[control]"`: python-control).

    python examples/python_control.py [OUT]   # writes OUT/python_control.png (default runs/examples)
"""

import sys
from pathlib import Path

import control as ct
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import adaptfuzz  # noqa: E402
from adaptfuzz.interop.control import experiment_loop  # noqa: E402

exp = adaptfuzz.Experiment.load("paper").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})
loop, T, X0 = experiment_loop(exp)            # sampled plant, tracking error and controller, interconnected
resp = ct.input_output_response(loop, T, 0, X0)
r = adaptfuzz.simulate(exp)
gap = np.abs(resp.outputs[0] - r.x[:, 0])
print(f"largest |angle difference| between python-control and adaptfuzz: {gap.max():.1e} rad")

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
out.mkdir(parents=True, exist_ok=True)
fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
ax[0].plot(T, resp.outputs[0], lw=2.0, label="control.input_output_response")
ax[0].plot(r.t, r.x[:, 0], "--", lw=1.2, label="adaptfuzz.simulate")
ax[0].set_ylabel("angle [rad]")
ax[0].legend(fontsize=8, loc="lower right")
ax[1].semilogy(r.t, np.maximum(gap, 1e-18), lw=1.0, color="C3")
ax[1].set_ylabel("|difference| [rad]")
ax[1].set_xlabel("time [s]")
for a in ax:
    a.grid(alpha=0.3)
ax[0].set_title("the paper loop in python-control and in adaptfuzz")
fig.tight_layout()
fig.savefig(out / "python_control.png", dpi=110)
print(out / "python_control.png")
