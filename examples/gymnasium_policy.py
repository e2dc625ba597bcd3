"""Gymnasium: the adaptive fuzzy controller as the policy of MuJoCo's InvertedPendulum-v5.

Needs the gym extra (`python3 -m pip install ".[gym]"`: gymnasium, mujoco, imageio).

    python examples/gymnasium_policy.py [OUT]   # writes OUT/gymnasium_policy.png (default runs/examples)
"""

import sys
from pathlib import Path

import gymnasium as gym
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import adaptfuzz.interop.gym  # noqa: E402

env = gym.make("InvertedPendulum-v5")
policy = adaptfuzz.interop.gym.policy(env)            # the preset of this id; ts = the environment's step time
dt = env.unwrapped.dt
runs = []
for seed in range(3):
    obs, _ = env.reset(seed=seed)
    policy.reset()                            # Theta-hat back to its start
    angle = [obs[1]]
    for _ in range(500):
        obs, reward, terminated, truncated, _ = env.step(policy(obs))
        angle.append(obs[1])
        if terminated or truncated:
            break
    runs.append((seed, angle, terminated))
    print(f"seed {seed}: {len(angle) - 1} steps, {'fell' if terminated else 'balanced'}")
env.close()

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
out.mkdir(parents=True, exist_ok=True)
fig, ax = plt.subplots(figsize=(8, 3.5))
for seed, angle, fell in runs:
    ax.plot([k * dt for k in range(len(angle))], angle, lw=1.0, label=f"seed {seed}" + (" (fell)" if fell else ""))
ax.set_xlabel("time [s]")
ax.set_ylabel("pole angle [rad]")
ax.set_title(f"InvertedPendulum-v5 under adaptfuzz.interop.gym.policy, step {dt:g} s")
ax.grid(alpha=0.3)
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
fig.tight_layout()
fig.savefig(out / "gymnasium_policy.png", dpi=110)
print(out / "gymnasium_policy.png")
