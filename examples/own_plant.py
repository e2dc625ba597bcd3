"""Your own plant in Python: a pendulum pushed at its tip, under the paper's adaptive fuzzy controller.

The plant is a function f(t, x, u, d) -> x' that the core's loop calls at every RK4 stage; the
experiment is the packaged paper experiment with its [plant] table replaced.

    python examples/own_plant.py [OUT]        # writes OUT/own_plant.png (default runs/examples)
"""

import math
import sys
from pathlib import Path

import adaptfuzz
from adaptfuzz.plotting.experiment import fig6


def tip_pendulum(t, x, u, d):
    """x = [angle (rad), rate (rad/s)], u = force at the tip, normal to the rod (N), d = disturbance (rad/s^2)."""
    g, mass, length, damping = 9.81, 0.1, 0.5, 0.2
    return [x[1], -g / length * math.sin(x[0]) - damping * x[1] + u / (mass * length) + d]


config = adaptfuzz.Experiment.load("paper").config
config["name"] = "own-plant"
config["plant"] = {"type": "python", "callable": "__main__:tip_pendulum", "dim": 2,
                   "state_names": ["angle", "angular velocity"], "state_units": ["rad", "rad/s"]}
config["controller"]["b_hat"] = 20.0          # 1 / (mass length): the input gain, roughly known
exp = adaptfuzz.Experiment.from_dict(config, "own_plant.py")
res = adaptfuzz.simulate(exp)
print(res.status, res.verdict, f"steady RMS |e1| = {res.metrics['rms_e1_steady']:.2e} rad")

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
out.mkdir(parents=True, exist_ok=True)
print(fig6(res, out / "own_plant.png"))
