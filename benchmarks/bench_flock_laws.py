"""The flock's classical laws on held-out PhaseDrag-v0 episodes, with the benchmark's statistics (a script).

    .venv/bin/python benchmarks/bench_flock_laws.py [--episodes 20] [--seed 1000]

Every law flies the same episodes (seeds seed .. seed + episodes - 1, the defaults: hidden authority errors,
pre-emption, daily orbit determination, real space weather). Reports the return's IQM with rliable's 95 %
stratified-bootstrap interval, the share of episodes phased, the days to phase of those, the mean altitude
the flock gave up, and each law's paired return difference against `phase_lp_mpc` (mean, 95 % bootstrap).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "agents"))  # the benchmark's statistics

from intervals import iqm_interval, mean_interval

import orbit_gym  # noqa: F401
from orbit_gym.controllers import CONTROLLERS


class LowDrag:
    """Every satellite in the low-drag attitude: the flock drifts apart with its deployment only."""

    def predict(self, obs: Any, state: Any = None, episode_start: Any = None, deterministic: bool = True) -> Any:
        n = (np.asarray(obs).shape[-1] - 1) // 4
        return -np.ones(n, np.float32), state


def episode(law: Any, seed: int) -> dict[str, float]:
    env = gym.make("PhaseDrag-v0")
    obs, info = env.reset(seed=seed)
    state, start, total = None, True, 0.0
    while True:
        action, state = law.predict(obs, state, np.array([start]))
        start = False
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        if terminated or truncated:
            break
    return {
        "return": total,
        "phased": float(info["phased"]),
        "days": info["days_elapsed"],
        "altitude_loss_km": info["altitude_loss_m"] / 1e3,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1000)
    args = parser.parse_args()
    laws = {"low_drag": LowDrag(), "phase_pd": CONTROLLERS["phase_pd"](), "phase_lp_mpc": CONTROLLERS["phase_lp_mpc"]()}
    seeds = range(args.seed, args.seed + args.episodes)
    runs: dict[str, list[dict[str, float]]] = {}
    for name, law in laws.items():
        t0 = time.perf_counter()
        runs[name] = [episode(law, s) for s in seeds]
        print(f"  {name}: {time.perf_counter() - t0:.0f} s", flush=True)
    ref = np.array([r["return"] for r in runs["phase_lp_mpc"]])
    print(f"\n# PhaseDrag-v0, {args.episodes} held-out episodes (seeds {args.seed}-{args.seed + args.episodes - 1})\n")
    print(
        "| law | return IQM [95 % CI] | phased | days to phase (phased) | altitude loss [km] | return - phase_lp_mpc |"
    )
    print("|---|---|---|---|---|---|")
    for name, of in runs.items():
        r = np.array([x["return"] for x in of])
        iqm, lo, hi = iqm_interval(r.reshape(-1, 1), 2000)
        phased = [x for x in of if x["phased"]]
        days = f"{np.mean([x['days'] for x in phased]):.0f}" if phased else "-"
        loss = np.mean([x["altitude_loss_km"] for x in of])
        if name == "phase_lp_mpc":
            paired = "-"
        else:
            m, plo, phi = mean_interval(r - ref, 2000)
            paired = f"{m:+.1f} [{plo:+.1f}, {phi:+.1f}]"
        print(
            f"| `{name}` | {iqm:.1f} [{lo:.1f}, {hi:.1f}] | {len(phased)}/{len(of)} | {days} | {loss:.1f} | {paired} |"
        )


if __name__ == "__main__":
    main()
