"""Cost of OrbitKeep-v0 against CartPole-v1 (a script, not a test).

    .venv/bin/python benchmarks/bench_env.py [--quick]

1. step() through gym.make, OrbitKeep-v0 (default settings: ten minutes of
   orbit with J2 and drag a step) and CartPole-v1 measured interleaved in
   this process, in alternating blocks; the ratio is taken block by block so
   the machine's load hits both alike.
2. reset(), with and without a seed.
3. `import orbit_gym` + gym.make + reset + step in a fresh interpreter with
   the numba cache warm.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from typing import Any

import gymnasium as gym
import numpy as np

import orbit_gym  # noqa: F401


def step_block(env: gym.Env, actions: list[Any]) -> float:
    """Mean seconds per step over `actions` (resets on episode end are excluded from the clock)."""
    elapsed = 0.0
    for a in actions:
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(a)
        elapsed += time.perf_counter() - t0
        if terminated or truncated:
            env.reset()
    return elapsed / len(actions)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    rounds, block = (5, 500) if args.quick else (15, 2000)

    orbit = gym.make("OrbitKeep-v0")
    cart = gym.make("CartPole-v1")
    rng = np.random.default_rng(0)
    orbit_actions = [a for a in rng.uniform(-1, 1, (block, 3)).astype(np.float32)]
    cart_actions = [int(a) for a in rng.integers(0, 2, block)]
    orbit.reset(seed=0)
    cart.reset(seed=0)
    step_block(orbit, orbit_actions[:100])
    step_block(cart, cart_actions[:100])
    o_times, c_times, ratios = [], [], []
    for _ in range(rounds):
        o = step_block(orbit, orbit_actions)
        c = step_block(cart, cart_actions)
        o_times.append(o)
        c_times.append(c)
        ratios.append(o / c)

    env = orbit.unwrapped
    env.reset(seed=0)
    seeded, unseeded = [], []
    for k in range(2000):
        t0 = time.perf_counter()
        env.reset(seed=k)
        seeded.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        env.reset()
        unseeded.append(time.perf_counter() - t0)

    code = (
        "import time; t0 = time.perf_counter()\n"
        "import numpy as np, gymnasium as gym, orbit_gym\n"
        "env = gym.make('OrbitKeep-v0'); env.reset(seed=0); env.step(np.zeros(3, dtype=np.float32))\n"
        "print(time.perf_counter() - t0)"
    )
    starts = [
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
        for _ in range(4)
    ][1:]  # the first run may (re)build the numba cache

    us = 1e6
    print("# OrbitKeep-v0 benchmark (default settings)\n")
    print(f"step() through gym.make, {rounds} interleaved blocks of {block} random-action steps:\n")
    print("| env | median step [us] | min step [us] |")
    print("|---|---|---|")
    print(f"| OrbitKeep-v0 | {statistics.median(o_times) * us:.2f} | {min(o_times) * us:.2f} |")
    print(f"| CartPole-v1 | {statistics.median(c_times) * us:.2f} | {min(c_times) * us:.2f} |")
    print(
        f"\nratio OrbitKeep / CartPole, per block: median {statistics.median(ratios):.2f}, "
        f"range {min(ratios):.2f}-{max(ratios):.2f} (bar: <= 1.5)\n"
    )
    print("| call | median [us] | 90th percentile [us] |")
    print("|---|---|---|")
    for name, t in (("reset(seed=k)", seeded), ("reset()", unseeded)):
        print(f"| {name} | {statistics.median(t) * us:.1f} | {np.percentile(t, 90) * us:.1f} |")
    print(
        f"\nimport orbit_gym + gym.make + reset + step, fresh interpreter, warm numba cache: "
        f"{min(starts):.2f} s best, {max(starts):.2f} s worst of {len(starts)} (bar: <= 2 s)"
    )


if __name__ == "__main__":
    main()
