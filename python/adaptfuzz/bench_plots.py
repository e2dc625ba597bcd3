"""Figures of the bench: controller overlays and the cart-pole's strip of frames."""

from __future__ import annotations

import numpy as np

from .plots import _save, plt


def overlay(runs: dict, path, title: str = ""):
    """e1 and u of several runs (name -> Result) on shared axes."""
    fig, ax = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for i, (name, r) in enumerate(runs.items()):
        lab = name if r.ok else f"{name} (diverged at {r.diverged_at:.2f} s)"
        ax[0].plot(r.t, r.e[:, 0], lw=1.0, label=lab, color=f"C{i}")
        ax[1].plot(r.t, r.u, lw=0.8, label=name, color=f"C{i}")
    ax[0].set_ylabel("tracking error $e_1$")
    ax[1].set_ylabel("applied input $u$")
    ax[1].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8, loc="upper right")
    ax[0].set_title(title)
    fig.tight_layout()
    return _save(fig, path)


def swingup_strip(result, path, frames: int = 12):
    """The cart-pole drawn at `frames` evenly spaced instants, left to right."""
    plant = result.experiment.built.plant.plant
    l2 = 2.0 * plant.l
    idx = np.linspace(0, len(result.t) - 1, frames).astype(int)
    fig, axs = plt.subplots(1, frames, figsize=(1.6 * frames, 2.6))
    for a, k in zip(axs, idx):
        x, th = result.x[k, 0], result.x[k, 2]
        # angle counter-clockwise from upright: tip at (x - 2L sin th, 2L cos th)
        a.plot([x - 0.6, x + 0.6], [-0.12, -0.12], color="0.6", lw=1)
        a.add_patch(plt.Rectangle((x - 0.2, -0.1), 0.4, 0.2, color="C0"))
        a.plot([x, x - l2 * np.sin(th)], [0.0, l2 * np.cos(th)], color="C3", lw=2.5)
        a.set_xlim(x - 1.2, x + 1.2)
        a.set_ylim(-1.2, 1.2)
        a.set_aspect("equal")
        a.set_xticks([])
        a.set_yticks([])
        a.set_title(f"t={result.t[k]:.1f}s\nx={x:+.2f}", fontsize=7)
    fig.suptitle(f"{result.experiment.name}: swing-up and balance", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)
