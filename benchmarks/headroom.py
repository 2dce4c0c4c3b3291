"""Headroom of each task: the classical laws' return against the physical optimum (a script, not a test).

    .venv/bin/python benchmarks/headroom.py [--episodes 50] [--seed 1000] [--env ID ...]

The physical optimum of an episode is the return of a keeper that stays centred (in band / window every
step, no tracking penalty) and gives back exactly drag's delta-v (the propellant term of that delta-v):
steps * reward_in_band - reward_propellant * drag delta-v / delta-v of a full-thrust step, with the drag
delta-v of the episode the law flew (an upper bound: no law can spend less and stay). A task is too easy if
a simple law gets within 1 % of it. Held-out seeds (1000 onward: training scripts use 0..999).

On the tasks with a calendar a second table splits the days of those episodes by their daily Ap (storm:
Ap >= 30, SWPC's minor storm and above; quiet: Ap < 30) and gives each law's mean return per day on each kind,
and the spread between the best and the worst of the laws that keep the task (at most half of the episodes
ended early): where the policies separate.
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
from orbit_gym.physics.forecast import WATCH_AP
from orbit_gym.physics.space_weather import history

STORM_AP = WATCH_AP
"""daily Ap of a storm day [-] (SWPC: minor storm from Ap 30)"""


def day_kinds(episodes: dict) -> np.ndarray:
    """(episodes, days) bool: whether each day of the episodes had a daily Ap >= STORM_AP."""
    h = history()
    start = np.floor((np.array(episodes["start_s"]) - h.first_day_s) / 86400.0).astype(int)
    days = np.array(episodes["daily_return"]).shape[1]
    index = np.clip(start[:, None] + np.arange(days), 0, h.ap.size - 1)
    return h.ap[index] >= STORM_AP


def storm_table(task: str, runs: dict) -> list[str]:
    """Markdown rows: each law's mean return per day on storm days and on quiet days (the days its episodes
    flew whole), and the spread between the laws that keep the task (at most half of the episodes ended early)."""
    means = {}
    storm = None
    keepers = []
    for name, r in runs.items():
        ep = r["episodes"]
        if np.mean(ep["ended_early"]) <= 0.5:
            keepers.append(name)
        daily = np.array(ep["daily_return"])
        full = np.array(ep["steps"])[:, None] >= (np.arange(daily.shape[1]) + 1) * (
            max(ep["steps"]) / daily.shape[1]
        )  # days the episode flew whole
        storm = day_kinds(ep)
        means[name] = (
            daily[storm & full].mean() if (storm & full).any() else float("nan"),
            daily[~storm & full].mean() if (~storm & full).any() else float("nan"),
        )
    if storm is None or not keepers:
        return []
    rows = [f"| {task} | {n} | {s:.1f} | {q:.1f} |" for n, (s, q) in means.items() if n in keepers]
    s_vals = np.array([means[n][0] for n in keepers])
    q_vals = np.array([means[n][1] for n in keepers])
    rows.append(
        f"| {task} | spread (best - worst of these) | {np.nanmax(s_vals) - np.nanmin(s_vals):.1f} "
        f"| {np.nanmax(q_vals) - np.nanmin(q_vals):.1f} |"
    )
    rows.append(f"| {task} | days (storm / quiet) | {int(storm.sum())} | {int((~storm).sum())} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--env", action="append", choices=ENV_IDS, help="task ids (default: all)")
    args = parser.parse_args()
    storms: list[str] = []
    print(f"# Headroom: {args.episodes} episodes per task, seeds {args.seed}..{args.seed + args.episodes - 1}\n")
    print(
        "| task | law | return (mean ± std) | optimum (mean) | gap to optimum | time in band | time in window "
        "| Δv / drag Δv | ended early |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for task in args.env or ENV_IDS:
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
        if task != "OrbitKeep-v0":
            storms += storm_table(task, runs)
    if storms:
        print(f"\n## Storm days and quiet days (daily Ap >= {STORM_AP:g} or below; mean return per day)\n")
        print("| task | law | storm days | quiet days |")
        print("|---|---|---|---|")
        print("\n".join(storms))


if __name__ == "__main__":
    main()
