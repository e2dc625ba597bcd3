"""The cart-pole drawn at a sequence of instants (a swing-up and its balance)."""

from __future__ import annotations

import numpy as np

from matplotlib.patches import Rectangle

from ._figure import save, subplots, tight_layout

__all__ = ["swingup_strip"]


def swingup_strip(result, path, frames: int = 12):
    """The cart-pole drawn at a number of instants, left to right.

    The instants are evenly spaced from the start to one second after the pole first comes within
    0.05 rad of upright, then the final instant.

    Parameters
    ----------
    result : Result
        A run of an experiment on a cart-pole.
    path : str or Path
        The PNG file to write.
    frames : int, default 12
        The number of instants drawn.

    Returns
    -------
    Path
        ``path``.
    """
    plant = result.experiment.built.plant.plant
    l2 = 2.0 * plant.l
    n = len(result.t)
    angle = np.arctan2(np.sin(result.x[:, 2]), np.cos(result.x[:, 2]))
    up = np.nonzero(np.abs(angle) < 0.05)[0]
    last = n - 1 if up.size == 0 else min(n - 1, int(np.searchsorted(result.t, result.t[up[0]] + 1.0)))
    idx = np.linspace(0, last, frames - 1).astype(int).tolist() + [n - 1]
    fig, axs = subplots(1, frames, figsize=(1.6 * frames, 2.6))
    for a, k in zip(axs, idx):
        x, th = result.x[k, 0], result.x[k, 2]
        # angle counter-clockwise from upright: tip at (x - 2L sin th, 2L cos th)
        a.plot([x - 0.6, x + 0.6], [-0.12, -0.12], color="0.6", lw=1)
        a.add_patch(Rectangle((x - 0.2, -0.1), 0.4, 0.2, color="C0"))
        a.plot([x, x - l2 * np.sin(th)], [0.0, l2 * np.cos(th)], color="C3", lw=2.5)
        a.set_xlim(x - 1.2, x + 1.2)
        a.set_ylim(-1.2, 1.2)
        a.set_aspect("equal")
        a.set_xticks([])
        a.set_yticks([])
        a.set_title(f"t={result.t[k]:.1f}s\nx={x:+.2f}", fontsize=7)
    fig.suptitle(f"{result.experiment.name}: swing-up and balance", fontsize=9)
    tight_layout(fig)
    return save(fig, path)
