"""A newcomer's first step: `gym.make(id)` + `reset` + one `step` in a fresh interpreter, with an empty numba
cache (everything compiles) and then again with the cache that run wrote (a second process).

    python benchmarks/bench_first_step.py            # every task, ~2 min
    python benchmarks/bench_first_step.py --env OrbitKeep-v0 --rounds 3

Each task gets its own empty NUMBA_CACHE_DIR, so every row is the cost a new user pays for that task alone.
The ideal task compiles its own kernels (`orbit_gym.envs.kernel.machinery`); the realistic tasks share theirs.
Wall times on a shared machine move with its load: the script prints the load average beside them.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CODE = """
import time
t0 = time.perf_counter()
import gymnasium as gym, numpy as np, orbit_gym
env = gym.make({env_id!r})
env.reset(seed=0)
env.step(np.zeros(3, dtype=np.float32))
print(time.perf_counter() - t0)
"""


def first_step(env_id: str, cache: str) -> float:
    """Seconds from the interpreter's first import to the end of the first step (the process's own clock)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache, "PYTHONPATH": ROOT, "PYTHONWARNINGS": "ignore"}
    done = subprocess.run(
        [sys.executable, "-c", CODE.format(env_id=env_id)], env=env, capture_output=True, text=True, check=True
    )
    return float(done.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    from orbit_gym import ENV_IDS

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", action="append", choices=ENV_IDS, help="a task (repeatable; default: every task)")
    p.add_argument("--rounds", type=int, default=1, help="empty-cache runs per task (default 1)")
    args = p.parse_args(argv)
    print("| task | empty cache [s] | second process [s] | load average |")
    print("|---|---|---|---|")
    for env_id in args.env or ENV_IDS:
        for _ in range(args.rounds):
            with tempfile.TemporaryDirectory(prefix="orbit_gym_numba_") as cache:
                cold = first_step(env_id, cache)
                warm = first_step(env_id, cache)
            load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
            print(f"| {env_id} | {cold:.1f} | {warm:.2f} | {load:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
