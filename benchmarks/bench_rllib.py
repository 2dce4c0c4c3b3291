"""RLlib sampling throughput (a script, not a test; needs the rllib extra).

    .venv-rllib/bin/python benchmarks/bench_rllib.py [--quick] [--out results.json]

Every number is env steps per second of RLlib's own SingleAgentEnvRunner
actors sampling OrbitKeep-v0 with a PPO module (inference, no exploration
shortcut), the learner idle, on a local Ray with orbit_gym's runtime_env
(NUMBA_NUM_THREADS=1). Rounds alternate between the variants, so the
machine's load hits all alike; the table gives medians over rounds and the
median of the per-round ratios.

1. One env runner, `--envs` per runner (64): the native vector env
   (`gym_env_vectorize_mode="vector_entry_point"`) against Gymnasium's
   "sync" SyncVectorEnv of single envs, and the bare native env stepped in
   this process without RLlib (the ceiling).
2. Two env runners against one (both native, `--envs` each), sampling at once.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # this process steps the bare env: one thread, as the workers

import numpy as np
import ray
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

from orbit_gym.envs import OrbitKeepVectorEnv
from orbit_gym.rllib import register_rllib_envs, runtime_env


def build(mode: str, runners: int, envs: int) -> Any:
    return (
        PPOConfig()
        .environment("OrbitKeep-v0")
        .env_runners(num_env_runners=runners, num_envs_per_env_runner=envs, gym_env_vectorize_mode=mode)
        .rl_module(model_config=DefaultModelConfig(fcnet_hiddens=[64, 64], fcnet_activation="tanh"))
        .debugging(seed=0, log_level="ERROR")
        .build_algo()
    )


def sampler(algo: Any, steps: int) -> Any:
    """One call: every remote env runner of `algo` samples `steps` env steps at once; returns the total."""

    def call() -> int:
        done = algo.env_runner_group.foreach_env_runner(
            lambda r: sum(len(e) for e in r.sample(num_timesteps=steps, random_actions=False)),
            local_env_runner=False,
        )
        return int(sum(done))

    return call


def bare(envs: int, steps: int) -> Any:
    env = OrbitKeepVectorEnv(envs)
    env.reset(seed=0)
    action = np.zeros((envs, 3), dtype=np.float32)
    action[:, 1] = 0.05

    def call() -> int:
        for _ in range(steps // envs):
            env.step(action)
        return steps

    return call


def measure(variants: dict[str, Any], rounds: int) -> dict[str, list[float]]:
    """Env steps per second of each variant in each round (a warm-up call first: numba compiles, actors start)."""
    for fn in variants.values():
        fn()
    rates: dict[str, list[float]] = {k: [] for k in variants}
    for _ in range(rounds):
        for name, fn in variants.items():
            t0 = time.perf_counter()
            n = fn()
            rates[name].append(n / (time.perf_counter() - t0))
    return rates


def summary(rates: dict[str, list[float]], over: str) -> dict[str, Any]:
    base = rates[over]
    return {
        name: {
            "median_steps_per_s": statistics.median(r),
            "min": min(r),
            "max": max(r),
            f"ratio_to_{over}": statistics.median(a / b for a, b in zip(r, base, strict=True)),
        }
        for name, r in rates.items()
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--envs", type=int, default=64, help="satellites per env runner")
    p.add_argument("--steps", type=int, default=200, help="steps per satellite per measurement")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--quick", action="store_true", help="2 rounds of 20 steps (a smoke test)")
    p.add_argument("--out", type=Path, default=None, help="also write the results as JSON")
    args = p.parse_args()
    if args.quick:
        args.rounds, args.steps = 2, 20
    steps = args.envs * args.steps
    # Three env runner actors live at once in part 2 (the idle one only waits): logical CPUs, not cores.
    ray.init(address="local", num_cpus=4, include_dashboard=False, runtime_env=runtime_env(), logging_level="ERROR")
    register_rllib_envs()
    results: dict[str, Any] = {"cores": os.cpu_count(), "envs_per_runner": args.envs, "rounds": args.rounds}
    try:
        native, sync = build("vector_entry_point", 1, args.envs), build("sync", 1, args.envs)
        rates = measure({"native": sampler(native, steps), "sync": sampler(sync, steps),
                         "bare native env, no RLlib": bare(args.envs, steps)}, args.rounds)  # fmt: skip
        results["vectorize"] = summary(rates, "sync")
        native.stop()
        sync.stop()
        one, two = build("vector_entry_point", 1, args.envs), build("vector_entry_point", 2, args.envs)
        rates = measure({"1 env runner": sampler(one, steps), "2 env runners": sampler(two, steps)}, args.rounds)
        results["runners"] = summary(rates, "1 env runner")
        one.stop()
        two.stop()
    finally:
        ray.shutdown()
    print(f"RLlib sampling, OrbitKeep-v0, {args.envs} envs per runner, {args.rounds} interleaved rounds "
          f"({os.cpu_count()} cores):\n")  # fmt: skip
    print("| variant | env steps/s (median) | range | ratio (median of rounds) |\n|---|---|---|---|")
    for part, over in (("vectorize", "sync"), ("runners", "1 env runner")):
        for name, r in results[part].items():
            print(f"| {name} | {r['median_steps_per_s']:,.0f} | {r['min']:,.0f} .. {r['max']:,.0f} "
                  f"| {r[f'ratio_to_{over}']:.2f}x {over} |")  # fmt: skip
    if args.out is not None:
        args.out.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
