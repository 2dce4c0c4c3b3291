"""Cost of the tasks (a script, not a test): step time through gym.make against CartPole-v1, and the native
vector env against a bare kernel integrating the same force model.

    .venv/bin/python benchmarks/bench_tasks.py [--quick]

1. One env step through `gym.make` (wrappers included) of CartPole-v1, OrbitKeep-v0, OrbitKeepRealistic-v0
   and SlotKeep-v0 at their defaults, median of interleaved rounds (the machine's load hits all alike).
   Bars: the realistic tasks <= 2x CartPole-v1, OrbitKeep-v0 <= 1.2x.
2. N = 4096 satellites of OrbitKeepRealistic-v0: env steps against `integrate_batch` over the same
   substeps (DOP853, 2 x 300 s) with the same force model (J2..J6, Sun, Moon, radiation pressure, NRLMSIS
   rows from the time table). Bar: >= 0.8.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time
from collections.abc import Callable

import gymnasium as gym
import numba
import numpy as np

import orbit_gym  # noqa: F401
from orbit_gym.envs import OrbitKeepRealisticVectorEnv
from orbit_gym.envs.pack import force_model
from orbit_gym.physics.forces import P_BC
from orbit_gym.physics.integrators import DOP853, integrate_batch


def rounds(fns: dict[str, Callable[[], None]], calls: int, repeats: int) -> dict[str, float]:
    """Median seconds per call of each fn over alternating rounds."""
    for fn in fns.values():
        fn()
    samples: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            for _ in range(calls):
                fn()
            samples[name].append((time.perf_counter() - t0) / calls)
    return {k: statistics.median(v) for k, v in samples.items()}


def stepper(env_id: str) -> Callable[[], None]:
    env = gym.make(env_id)
    env.reset(seed=0)
    if env_id == "CartPole-v1":
        action: object = 1
    else:
        action = np.array([0.0, 0.2, 0.0], dtype=np.float32)  # around the drag: long episodes, thrust on

    def step() -> None:
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()

    return step


def vector_vs_bare(n: int, calls: int, repeats: int) -> tuple[float, float]:
    env = OrbitKeepRealisticVectorEnv(n)
    env.reset(seed=0)
    actions = np.zeros((n, 3), dtype=np.float32)
    actions[:, 1] = 0.4
    fm = dataclasses.replace(force_model(env.config), epoch="2012-03-01")  # one epoch for all: the same cost
    dry = env.config.wet_mass_kg - env.config.propellant_kg
    states = env._sim[:, :6].copy()
    eph, e0, edt = fm.ephemeris(0.0, 600.0 * (calls + 2) * (repeats + 1))
    scale = np.ones(n)
    thrust = np.full((n, 3), 4e-5)
    done = np.zeros(n, dtype=np.int64)
    clock = [0.0]
    h = env.config.decision_interval_s / env.config.substeps
    params = fm.params.copy()
    params[P_BC] = env.config.drag_coefficient * env.config.drag_area_m2 / dry

    def bare() -> None:
        integrate_batch(
            states,
            env.config.substeps,
            h,
            DOP853,
            params,
            fm.table,
            scale,
            thrust,
            True,
            0.0,
            done,
            env._parallel,
            clock[0],
            eph,
            e0,
            edt,
        )
        clock[0] += env.config.decision_interval_s

    t = rounds({"env": lambda: env.step(actions), "bare": bare}, calls, repeats)
    return n / t["env"], n / t["bare"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    repeats = 5 if args.quick else 9
    ids = ["CartPole-v1", "OrbitKeep-v0", "OrbitKeepRealistic-v0", "SlotKeep-v0"]
    t = rounds({i: stepper(i) for i in ids}, 500 if args.quick else 3000, repeats)
    print(f"# Task benchmark ({numba.get_num_threads()} numba threads)\n")
    print("| env (gym.make, defaults) | step [us] | / CartPole-v1 |")
    print("|---|---|---|")
    for i in ids:
        print(f"| {i} | {t[i] * 1e6:.1f} | {t[i] / t['CartPole-v1']:.2f} |")
    print("\nbar: the realistic tasks <= 2x CartPole-v1, OrbitKeep-v0 <= 1.2x\n")
    env_sps, bare_sps = vector_vs_bare(4096, 2 if args.quick else 5, 3 if args.quick else 5)
    print("| N = 4096, OrbitKeepRealistic-v0 | satellite-steps / s |")
    print("|---|---|")
    print(f"| OrbitKeepRealisticVectorEnv.step | {env_sps:,.0f} |")
    print(f"| bare integrate_batch, same force model and substeps | {bare_sps:,.0f} |")
    print(f"\nratio {env_sps / bare_sps:.2f} (bar: >= 0.8)")


if __name__ == "__main__":
    main()
