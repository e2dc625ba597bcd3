"""The paper experiment as a user would write it in JAX: jit, lax.scan over the control periods,
vmap over the runs, float64. The same maths as benchmarks/c/paper_loop.c (pendulum eq. 24 with hinge
Stribeck friction, disturbance 0.5 sin 2t plus a step at 10 s, reference (pi/6) sin t, the 5x5
triangular grid's four firing rules, eq. 14 and 16, RK4 with u held); each run keeps its final state,
Theta-hat and the integral of e1^2 (what a Monte Carlo study keeps), not its logs.

    python3 benchmarks/peers/jax_paper.py 256     # runs/s of `runs(theta0)` for 256 runs
"""

from __future__ import annotations

import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

MC, MP, L, G = 1.0, 0.1, 0.5, 9.8
FC, FV, FS, VS = 0.01, 0.005, 0.005, 0.1
TS, N, GAMMA = 1e-3, 20000, 3000.0
P01, P11 = 2.0, 0.25
SPANS = (0.5, 2.0)


def accel(x1, x2, u, d):
    m = MC + MP
    s, c = jnp.sin(x1), jnp.cos(x1)
    sg = jnp.sign(x2)
    tau = FC * sg + FV * x2 + FS * sg * jnp.exp(-(x2 / VS) ** 2)
    num = G * s - MP * L / m * x2 * x2 * c * s - tau / (MP * L) + c / m * u
    return num / (4.0 / 3.0 * L - MP * L / m * c * c) + d


def dist(t):
    return 0.5 * jnp.sin(2.0 * t) + jnp.where(t >= 10.0, 0.5, 0.0)


def cell(x, span):
    q = jnp.clip((x + span) * (2.0 / span), 0.0, 4.0)
    i = jnp.minimum(jnp.floor(q), 3.0)
    return i.astype(jnp.int32), q - i


def run(theta0):
    def period(carry, k):
        x1, x2, theta, ise = carry
        t = k * TS
        r0, r1 = jnp.pi / 6 * jnp.sin(t), jnp.pi / 6 * jnp.cos(t)
        e1, e2 = x1 - r0, x2 - r1
        i, a = cell(e1, SPANS[0])
        j, b = cell(e2, SPANS[1])
        l = i * 5 + j
        idx = jnp.stack([l, l + 5, l + 1, l + 6])
        w = jnp.stack([(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b])
        u = jnp.dot(w, theta[idx])
        E1 = P01 * e1 + P11 * e2
        theta = theta.at[idx].add(-GAMMA * TS * E1 * w)
        h = TS
        a1 = accel(x1, x2, u, dist(t))
        a2 = accel(x1 + h / 2 * x2, x2 + h / 2 * a1, u, dist(t + h / 2))
        a3 = accel(x1 + h / 2 * (x2 + h / 2 * a1), x2 + h / 2 * a2, u, dist(t + h / 2))
        a4 = accel(x1 + h * (x2 + h / 2 * a2), x2 + h * a3, u, dist(t + h))
        z1, z2, z3 = x2 + h / 2 * a1, x2 + h / 2 * a2, x2 + h * a3
        x1 = x1 + h / 6 * (x2 + 2 * (z1 + z2) + z3)
        x2 = x2 + h / 6 * (a1 + 2 * (a2 + a3) + a4)
        return (x1, x2, theta, ise + e1 * e1 * TS), None

    init = (jnp.pi / 12, 0.0, theta0, 0.0)
    (x1, x2, theta, ise), _ = jax.lax.scan(period, init, jnp.arange(N, dtype=jnp.float64))
    return x1, x2, theta, ise


runs = jax.jit(jax.vmap(run))


def theta0s(n: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-0.01, 0.01, size=(n, 25))


def rate(n: int, reps: int = 3) -> float:
    """Median runs/s of `runs` over `reps` calls for `n` runs (compiled beforehand)."""
    th = jnp.asarray(theta0s(n))
    jax.block_until_ready(runs(th))
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        jax.block_until_ready(runs(th))
        ts.append(time.perf_counter() - t0)
    return n / sorted(ts)[len(ts) // 2]


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    print(f"{rate(n):.1f} runs/s")
