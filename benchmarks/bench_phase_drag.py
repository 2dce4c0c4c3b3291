"""Cost of the flock (a script, not a test): a simulated day of a 105-satellite flock in one kernel call, and
PhaseDrag-v0's step (one daily decision of 12 satellites) through `gym.make` against CartPole-v1's.

    .venv/bin/python benchmarks/bench_phase_drag.py

Bars (issue "A flock in one kernel"): a 105-satellite day <= 50 ms; the N = 12 step <= 3x CartPole-v1 per
simulated decision. Medians of interleaved rounds.
"""

from __future__ import annotations

import statistics
import time

import gymnasium as gym
import numba
import numpy as np

import orbit_gym  # noqa: F401


def main() -> None:
    flock = gym.make("PhaseDrag-v0", n_satellites=105, episode_days=30).unwrapped
    twelve = gym.make("PhaseDrag-v0", episode_days=30)
    cart = gym.make("CartPole-v1")
    for env in (flock, twelve, cart):
        env.reset(seed=0)
    zeros105, zeros12 = np.zeros(105, np.float32), np.zeros(12, np.float32)

    def day105() -> None:
        if flock.step(zeros105)[3]:
            flock.reset()

    def day12() -> None:
        if twelve.step(zeros12)[3]:
            twelve.reset()

    def cartpole() -> None:
        for _ in range(1000):
            if any(cart.step(1)[2:4]):
                cart.reset()

    samples: dict[str, list[float]] = {"105": [], "12": [], "cart": []}
    for _ in range(7):
        for name, fn in (("105", day105), ("12", day12), ("cart", cartpole)):
            t0 = time.perf_counter()
            fn()
            samples[name].append(time.perf_counter() - t0)
    t = {k: statistics.median(v) for k, v in samples.items()}
    cart_step = t["cart"] / 1000
    print(f"# PhaseDrag-v0 cost ({numba.get_num_threads()} numba threads, parallel flock: {flock._parallel})\n")
    print("| what | time | bar |")
    print("|---|---|---|")
    print(f"| a simulated day of 105 satellites (env step) | {t['105'] * 1e3:.1f} ms | <= 50 ms |")
    print(f"| PhaseDrag-v0 step, N = 12 (one day) | {t['12'] * 1e3:.2f} ms | |")
    print(f"| CartPole-v1 step | {cart_step * 1e6:.1f} us | |")
    print(f"| N = 12 step / CartPole-v1 step | {t['12'] / cart_step:.0f}x | <= 3x |")


if __name__ == "__main__":
    main()
