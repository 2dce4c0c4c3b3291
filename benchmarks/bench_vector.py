"""Throughput of the native vector env and the SB3 bridge (a script, not a test).

    .venv/bin/python benchmarks/bench_vector.py [--quick]

1. N = 4096: env steps per second of OrbitKeepVectorEnv against a bare numba
   kernel that only integrates the same substeps (DOP853, 3 x 200 s, J2 +
   drag + RTN thrust) for the same satellites, measured in this run.
2. N = 256: against gym.make_vec(..., vectorization_mode="sync").
3. SB3 PPO (MlpPolicy, torch.set_num_threads(1), n_steps=256, 16 envs):
   fps through the bridge against the same PPO on Pendulum-v1 with
   make_vec_env(n_envs=16), in alternating runs.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import gymnasium as gym
import numba
import numpy as np

import orbit_gym  # noqa: F401
from orbit_gym.envs import OrbitKeepVectorEnv
from orbit_gym.physics import ForceModel, PiecewiseExponential
from orbit_gym.physics.forces import NO_EPHEMERIS
from orbit_gym.physics.integrators import DOP853, integrate_batch


def rates(fns: list[Callable[[], None]], calls: list[int], repeats: int) -> list[float]:
    """Median calls per second of each fn, measured in alternating rounds (the load hits all alike)."""
    for fn in fns:
        fn()
    samples: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for fn, count, out in zip(fns, calls, samples, strict=True):
            t0 = time.perf_counter()
            for _ in range(count):
                fn()
            out.append(count / (time.perf_counter() - t0))
    return [statistics.median(s) for s in samples]


def bare_kernel(env: OrbitKeepVectorEnv) -> Callable[[], None]:
    """Integration only: the env's substeps (DOP853, 3 x 200 s, J2 + drag + RTN thrust) for its satellites."""
    states = env._sim[:, :6].copy()
    fm = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    scale = env._sim[:, 11].copy()
    thrust = np.full((env.num_envs, 3), 5e-5)
    done = np.zeros(env.num_envs, dtype=np.int64)
    parallel = env._parallel  # the env's own choice (orbit_gym._threading.run_parallel)
    args = (fm.params, fm.table, scale, thrust, True, 0.0, done, parallel, 0.0, NO_EPHEMERIS, 0.0, 1.0)
    return lambda: integrate_batch(states, 3, 200.0, DOP853, *args)


def vector_vs_kernel(n: int, calls: int, repeats: int) -> tuple[float, float]:
    env = OrbitKeepVectorEnv(n)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (n, 3)).astype(np.float32)
    env_rate, bare_rate = rates([lambda: env.step(actions), bare_kernel(env)], [calls, calls], repeats)
    return env_rate * n, bare_rate * n


def native_vs_sync(n: int, calls: int, repeats: int) -> tuple[float, float, float]:
    native = OrbitKeepVectorEnv(n)
    sync = gym.make_vec("OrbitKeep-v0", num_envs=n, vectorization_mode="sync")
    native.reset(seed=0)
    sync.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (n, 3)).astype(np.float32)
    native_rate, sync_rate, bare_rate = rates(
        [lambda: native.step(actions), lambda: sync.step(actions), bare_kernel(native)],
        [calls, max(1, calls // 20), calls],
        repeats,
    )
    return native_rate * n, sync_rate * n, bare_rate * n


def ppo_fps(make_env: Callable[[], object], timesteps: int) -> float:
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    model = PPO("MlpPolicy", make_env(), n_steps=256, seed=0, device="cpu", verbose=0)
    model.learn(4096)  # warm up
    t0 = time.perf_counter()
    model.learn(timesteps, reset_num_timesteps=False)
    return timesteps / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--skip-ppo", action="store_true")
    args = parser.parse_args()
    repeats = 3 if args.quick else 5

    print(f"# Vector env benchmark ({numba.get_num_threads()} numba threads)\n")
    env_sps, bare_sps = vector_vs_kernel(4096, 5 if args.quick else 20, repeats)
    print("| N = 4096 | satellite-steps / s |")
    print("|---|---|")
    print(f"| OrbitKeepVectorEnv.step | {env_sps:,.0f} |")
    print(f"| bare integration kernel, same substeps | {bare_sps:,.0f} |")
    print(f"\nratio {env_sps / bare_sps:.2f} (bar: >= 0.5)\n")

    native_sps, sync_sps, bare256 = native_vs_sync(256, 40 if args.quick else 200, repeats)
    print("| N = 256 | env steps / s |")
    print("|---|---|")
    print(f"| OrbitKeepVectorEnv | {native_sps:,.0f} |")
    print(f"| make_vec sync over OrbitKeep-v0 | {sync_sps:,.0f} |")
    print(f"| bare integration kernel, same substeps | {bare256:,.0f} |")
    print(
        f"\nratio {native_sps / sync_sps:.1f}x (bar: >= 30x, not reachable here: the integration alone is "
        f"{bare256 / sync_sps:.1f}x the sync loop)\n"
    )

    if args.skip_ppo:
        return
    from stable_baselines3.common.env_util import make_vec_env

    from orbit_gym.sb3 import make_sb3_vec_env

    steps = 16 * 256 * (3 if args.quick else 6)
    bridge_fps, pendulum_fps = [], []
    for _ in range(2 if args.quick else 3):
        bridge_fps.append(ppo_fps(lambda: make_sb3_vec_env(16, seed=0), steps))
        pendulum_fps.append(ppo_fps(lambda: make_vec_env("Pendulum-v1", n_envs=16, seed=0), steps))
    print("| SB3 PPO, 16 envs, n_steps 256, 1 torch thread | fps (median of runs) |")
    print("|---|---|")
    print(f"| OrbitKeep-v0 through the bridge | {statistics.median(bridge_fps):,.0f} |")
    print(f"| Pendulum-v1, make_vec_env | {statistics.median(pendulum_fps):,.0f} |")
    print(f"\nratio {statistics.median(bridge_fps) / statistics.median(pendulum_fps):.2f} (bar: >= 0.9)")


if __name__ == "__main__":
    main()
