"""The Gymnasium policy's overhead over the raw controller step, and the balancing success counts.

Timing: per call, over 200 pairs of blocks of 2000 calls, a block of (a)
``AdaptiveFuzzyController.step(e, ts=...)`` from Python with e a list of two floats (as the policy
passes it) followed by a block of (b) ``adaptfuzz.interop.gym.policy(env)(obs)`` on a fixed observation
(error from the observation, the step, the clip into the action space), the controller reset
before each block; for the preset of MuJoCo's InvertedPendulum-v5 (cart loop on) and of
Pendulum-v1 (angle from atan2). The environment's own step is not timed. A block is timed by the
thread's CPU time (``time.thread_time``), not the wall clock: on a shared machine the other
processes take the core away for whole time slices, which the wall clock would charge to the
longer block (the policy's) as if they were its cost. Reported: the fastest block of each and
the overhead as the difference of the fastest blocks, then the medians and the median of the
pairs' differences (the pairs are interleaved so that both sides see the same load).

Success counts (``--seeds N``, default 100; seeds 0..N-1, one preset per task, not tuned per seed):
- Pendulum-v1, balance: reset with options x_init = y_init = 0.3 (|theta|, |theta'| <= 0.3 from
  upright); success: |theta| < 0.05 rad at the end of the 200-step episode;
- Pendulum-v1, default reset (anywhere on the circle): the same success rule (a balancing
  controller with |u| <= 2 < m g l cannot swing up: a floor, not a target);
- InvertedPendulum-v5 (MuJoCo): success = 1000 steps without termination (|angle| <= 0.2).

    python benchmarks/bench_policy.py [--seeds 100] [--out FILE]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from datetime import date
from pathlib import Path

import numpy as np


def per_call(fn, arg, calls: int, clock=time.perf_counter) -> float:
    """Seconds per call of ``fn(arg)`` over one block of ``calls`` calls, by ``clock``."""
    t0 = clock()
    for _ in range(calls):
        fn(arg)
    return (clock() - t0) / calls


def timing(gym, ag, calls: int = 2000, pairs: int = 200, clock=time.thread_time):
    """(env id, raw block times, policy block times) per preset, the blocks interleaved in pairs."""
    rows = []
    for env_id in ("InvertedPendulum-v5", "Pendulum-v1"):
        env = gym.make(env_id)
        pol = ag.policy(env)
        obs, _ = env.reset(seed=0)
        obs = np.asarray(obs)
        c, ts = pol.controller, pol.ts
        e = [0.01, -0.02]

        def raw(x):
            return c.step(x, ts=ts)

        raw_t, pol_t = np.empty(pairs), np.empty(pairs)
        for k in range(pairs):
            c.reset()
            raw_t[k] = per_call(raw, e, calls, clock)
            c.reset()
            pol_t[k] = per_call(pol, obs, calls, clock)
        rows.append((env_id, raw_t, pol_t))
    return rows


def successes(gym, ag, env_id, seeds, options=None):
    env = gym.make(env_id)
    pol = ag.policy(env)
    wins = 0
    for seed in range(seeds):
        obs, _ = env.reset(seed=seed, options=options)
        pol.reset()
        while True:
            obs, _, term, trunc, _ = env.step(pol(obs))
            if term or trunc:
                break
        wins += (not term) and (env_id != "Pendulum-v1" or abs(np.arctan2(obs[1], obs[0])) < 0.05)
    return wins


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--out", default=None, help="markdown file (default: its section of benchmarks/RESULTS.md)")
    args = ap.parse_args(argv)
    import gymnasium as gym
    import mujoco
    import adaptfuzz.interop.gym as ag

    load = os.getloadavg()[0]
    rows = timing(gym, ag)
    load_after = os.getloadavg()[0]
    tasks = [("Pendulum-v1, balance (theta, theta' within 0.3 at reset), upright within 0.05 rad at the end", "Pendulum-v1", {"x_init": 0.3, "y_init": 0.3}),
             ("Pendulum-v1, default reset (swing-up needed), upright within 0.05 rad at the end", "Pendulum-v1", None),
             ("InvertedPendulum-v5 (MuJoCo), 1000 steps without termination", "InvertedPendulum-v5", None)]
    wins = [(name, successes(gym, ag, env_id, args.seeds, opts)) for name, env_id, opts in tasks]
    import adaptfuzz
    cpu = platform.processor() or platform.machine()
    lines = [f"## Gymnasium policy: overhead and balancing success", "",
             f"Machine: {cpu}, Python {sys.version.split()[0]}, numpy {np.__version__}, gymnasium {gym.__version__}, "
             f"mujoco {mujoco.__version__}, adaptfuzz {adaptfuzz.__version__}. Date: {date.today()}. Shared machine, load average "
             f"{load:.1f} on {os.cpu_count()} cores at the start of the timing, {load_after:.1f} at its end: read the fastest "
             "blocks where the load is high.", "",
             "Per call, thread CPU time, fastest block (median block) of 200 interleaved pairs of blocks of 2000 calls; "
             "the overhead is the difference of the fastest blocks (the median of the pairs' differences); target: under "
             "2 us:", "",
             "| preset | controller.step from Python | policy(obs) | overhead |", "|---|---|---|---|"]
    for env_id, raw, full in rows:
        lines.append(f"| {env_id} | {raw.min() * 1e6:.2f} ({np.median(raw) * 1e6:.2f}) us "
                     f"| {full.min() * 1e6:.2f} ({np.median(full) * 1e6:.2f}) us "
                     f"| {(full.min() - raw.min()) * 1e6:.2f} ({np.median(full - raw) * 1e6:.2f}) us |")
    lines += ["", f"Success over seeds 0..{args.seeds - 1} (one preset per task, `adaptfuzz.interop.gym.PRESETS`):", "",
              "| task | successes |", "|---|---|"]
    lines += [f"| {name} | {w} / {args.seeds} |" for name, w in wins]
    lines += ["", "Reproduce:", "", "```", "python3 -m pip install '.[gym]'", f"python3 benchmarks/bench_policy.py --seeds {args.seeds}", "```"]
    text = "\n".join(lines)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    else:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from results import write_section
        write_section("bench_policy", text)


if __name__ == "__main__":
    main()
