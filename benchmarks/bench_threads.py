"""The package's threading choice, idle and under load (a script, not a test).

    .venv/bin/python benchmarks/bench_threads.py [--quick] [--rounds N]

numba's threading layer is fixed per process at its first parallel launch, so
every measurement runs in a fresh worker process, for three settings:

- "package": what `import orbit_gym` gives (numba's workqueue layer, all cores);
- "omp": NUMBA_THREADING_LAYER=omp (numba's own default where OpenMP is present);
- "1 thread": NUMBA_NUM_THREADS=1.

1. Native vector env, N = 256, random actions: satellite-steps/s on an idle
   machine and under a concurrent load of two busy-looping processes started
   by this script (one per core), in interleaved rounds.
2. SB3 PPO through the bridge (16 envs, n_steps 256, torch.set_num_threads(1)
   as agents/train.py sets it): fps, idle and loaded, and the torch thread
   count after training.

Bars (issue "Robustness first"): vector env loaded >= 0.5x idle with the
package's setting; PPO fps within 20 % of the "1 thread" figure.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

SETTINGS: dict[str, dict[str, str]] = {
    "package": {},
    "omp": {"NUMBA_THREADING_LAYER": "omp"},
    "1 thread": {"NUMBA_NUM_THREADS": "1"},
}
BUSY = "while True: pass"


def worker(kind: str, seconds: float, n: int) -> None:
    """Runs in a fresh process: measure one workload and print a JSON line."""
    import torch  # first, as training scripts do (with numpy first, OpenMP happened to leave torch alone)

    torch.set_num_threads(1)
    torch_before = torch.get_num_threads()
    import numba
    import numpy as np

    import orbit_gym  # noqa: F401

    result: dict[str, object] = {}
    if kind == "vector":
        from orbit_gym.envs import OrbitKeepVectorEnv

        env = OrbitKeepVectorEnv(n)
        env.reset(seed=0)
        actions = np.random.default_rng(0).uniform(-1, 1, (n, 3)).astype(np.float32)
        for _ in range(20):
            env.step(actions)  # warm up (threads started, caches hot)
        calls, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            env.step(actions)
            calls += 1
        result["rate"] = n * calls / (time.perf_counter() - t0)
        result["parallel"] = env._parallel
    else:
        from stable_baselines3 import PPO

        from orbit_gym.sb3 import make_sb3_vec_env

        model = PPO("MlpPolicy", make_sb3_vec_env(16, seed=0), n_steps=256, seed=0, device="cpu", verbose=0)
        model.learn(4096)
        steps = 16 * 256 * max(1, round(seconds))
        t0 = time.perf_counter()
        model.learn(steps, reset_num_timesteps=False)
        result["rate"] = steps / (time.perf_counter() - t0)
    result["torch_threads"] = f"{torch_before} -> {torch.get_num_threads()}"
    result["layer"] = numba.threading_layer()
    result["numba_threads"] = numba.get_num_threads()
    print(json.dumps(result))


def measure(kind: str, setting: str, seconds: float, loaded: bool, n: int = 256) -> dict[str, object]:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_THREADING_LAYER", "NUMBA_NUM_THREADS")}
    env.update(SETTINGS[setting])
    busy = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(2)] if loaded else []
    try:
        out = subprocess.run(
            [sys.executable, str(Path(__file__).resolve()), "--worker", kind, "--seconds", str(seconds), "--n", str(n)],
            capture_output=True,
            text=True,
            env=env,
        )
        if out.returncode != 0:
            raise SystemExit(f"worker {kind} ({setting}) failed:\n{out.stderr}")
    finally:
        for p in busy:
            p.kill()
            p.wait()
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--rounds", type=int)
    parser.add_argument("--worker", choices=["vector", "ppo"], help=argparse.SUPPRESS)
    parser.add_argument("--seconds", type=float, default=3.0, help=argparse.SUPPRESS)
    parser.add_argument("--n", type=int, default=256, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.worker, args.seconds, args.n)
        return
    rounds = args.rounds or (2 if args.quick else 3)
    print(f"# Threading benchmark ({os.cpu_count()} cores, {rounds} interleaved rounds)\n")
    cases = [("vector", 256, list(SETTINGS)), ("vector", 4096, list(SETTINGS)), ("ppo", 16, list(SETTINGS))]
    for kind, n, settings in cases:
        seconds = (3.0 if kind == "vector" else 6.0) / (2 if args.quick else 1)
        samples: dict[tuple[str, bool], list[float]] = {}
        info: dict[str, dict[str, object]] = {}
        for _ in range(rounds):
            for setting in settings:
                for loaded in (False, True):
                    res = measure(kind, setting, seconds, loaded, n)
                    samples.setdefault((setting, loaded), []).append(float(res["rate"]))  # type: ignore[arg-type]
                    info[setting] = res
        unit = f"satellite-steps/s, N = {n}" if kind == "vector" else "PPO fps, 16 envs"
        print(
            f"| {unit} | idle | loaded (2 busy processes) | loaded / idle | numba layer, threads "
            "| torch threads set -> after |"
        )
        print("|---|---|---|---|---|---|")
        for setting in settings:
            idle = statistics.median(samples[(setting, False)])
            load = statistics.median(samples[(setting, True)])
            res = info[setting]
            path = " (parallel kernel)" if res.get("parallel") else ""
            print(
                f"| {setting}{path} | {idle:,.0f} | {load:,.0f} | {load / idle:.2f} | "
                f"{res['layer']}, {res['numba_threads']} | {res['torch_threads']} |"
            )
        if kind == "ppo":
            for loaded in (False, True):
                ratio = statistics.median(samples[("package", loaded)]) / statistics.median(
                    samples[("1 thread", loaded)]
                )
                print(f"\nPPO, {'loaded' if loaded else 'idle'}: package / 1 thread = {ratio:.2f} (bar: >= 0.8)")
        else:
            idle = statistics.median(samples[("package", False)])
            load = statistics.median(samples[("package", True)])
            bar = " (bar: >= 0.5)" if n == 256 else ""
            print(f"\nvector env N = {n}, package setting: loaded / idle = {load / idle:.2f}{bar}")
        print()


if __name__ == "__main__":
    main()
