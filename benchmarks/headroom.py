"""Headroom of each task: the classical laws' return against the physical optimum (a script, not a test).

    .venv/bin/python benchmarks/headroom.py [--episodes 50] [--seed 1000]

The physical optimum of an episode is the return of a keeper that stays centred (in band / window every
step, no tracking penalty) and gives back exactly drag's delta-v (the propellant term of that delta-v):
steps * reward_in_band - reward_propellant * drag delta-v / delta-v of a full-thrust step, with the drag
delta-v of the episode the law flew (an upper bound: no law can spend less and stay). A task is too easy if
a simple law gets within 1 % of it. Held-out seeds (1000 onward: training scripts use 0..999).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "agents"))
from evaluate import Policy, run_episodes

from orbit_gym import ENV_IDS
from orbit_gym.controllers import CONTROLLERS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1000)
    args = parser.parse_args()
    print(f"# Headroom: {args.episodes} episodes per task, seeds {args.seed}..{args.seed + args.episodes - 1}\n")
    print(
        "| task | law | return (mean ± std) | optimum (mean) | gap to optimum | time in band | time in window "
        "| Δv / drag Δv | ended early |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for task in ENV_IDS:
        runs = {
            name: run_episodes(Policy(name, cls()), args.episodes, args.seed, {}, env_id=task)
            for name, cls in CONTROLLERS.items()
            if task in cls.tasks
        }
        # the optimum of a seed: from the drag of the laws that flew its whole episode (drag depends on the
        # trajectory only through the band's few hundred metres); seeds no law completed are left out
        bounds = np.array([r["episodes"]["return_bound"] for r in runs.values()])
        completed = ~np.array([r["episodes"]["ended_early"] for r in runs.values()])
        with np.errstate(invalid="ignore"):
            bound = np.where(completed.any(axis=0), (bounds * completed).sum(axis=0) / completed.sum(axis=0), np.nan)
        ok = np.isfinite(bound)
        for name, r in runs.items():
            ep, s = r["episodes"], r["summary"]
            ret = np.array(ep["return"])
            gap = (bound[ok].mean() - ret[ok].mean()) / abs(bound[ok].mean())
            window = f"{100 * s['time_in_window']:.1f} %" if "time_in_window" in s else "—"
            ratio = s["delta_v_mps"] / s["drag_delta_v_mps"] if s["drag_delta_v_mps"] > 0 else float("nan")
            print(
                f"| {task} | {name} | {ret.mean():.1f} ± {ret.std():.1f} | {bound[ok].mean():.1f} | {100 * gap:.1f} % "
                f"| {100 * s['time_in_band']:.1f} % | {window} | {ratio:.2f} | {s['episodes_ended_early']} |"
            )
        print(
            f"\n{task}: optimum from the {int(ok.sum())} seeds some law completed\n" if ok.sum() < ok.size else "",
            end="",
        )


if __name__ == "__main__":
    main()
