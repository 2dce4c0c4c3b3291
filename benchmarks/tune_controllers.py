"""The documented searches behind the classical laws' defaults (a script, not a test): small grids on 20
training seeds (0..19) of each law's task at its defaults, ranked by mean return.

    .venv/bin/python benchmarks/tune_controllers.py [--law slot_deadband|kalman_feedback|mpc|slot_mpc]

Budgets, 20 episodes of 10 days each per setting: SlotDeadband on SlotKeep-v0, gain x hysteresis, 3 x 3 = 9
settings; KalmanFeedback on OrbitKeepRealistic-v0, rate noise x gain, 3 x 3 = 9; MPC on
OrbitKeepRealistic-v0, horizon x propellant weight, 3 x 3 = 9; SlotMPC on SlotKeep-v0, horizon x sma
weight, 3 x 3 = 9. (The learning side's searches: benchmarks/tune_entrants.py.) The held-out seeds of
benchmarks/headroom.py and agents/benchmark.py (1000 on) are never used here.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "agents"))
from evaluate import Policy, run_episodes

from orbit_gym.controllers import MPC, Controller, KalmanFeedback, SlotDeadband, SlotMPC


def slot_grid() -> list[tuple[dict[str, Any], Controller]]:
    return [
        ({"slot_gain": g, "hysteresis": w}, SlotDeadband(slot_gain=g, low=-w, high=w))
        for g, w in itertools.product((0.066, 0.2, 0.5), (0.05, 0.15, 0.3))
    ]


def kalman_grid() -> list[tuple[dict[str, Any], Controller]]:
    return [
        ({"rate_noise": q, "gain": g}, KalmanFeedback(rate_noise=q, gain=g))
        for q, g in itertools.product((0.0005, 0.002, 0.008), (0.05, 0.1, 0.2))
    ]


def mpc_grid() -> list[tuple[dict[str, Any], Controller]]:
    return [
        ({"horizon": h, "propellant_weight": w}, MPC(horizon=h, propellant_weight=w))
        for h, w in itertools.product((18, 36, 72), (0.01, 0.05, 0.2))
    ]


def slot_mpc_grid() -> list[tuple[dict[str, Any], Controller]]:
    return [
        ({"horizon": h, "sma_weight": w}, SlotMPC(horizon=h, sma_weight=w))
        for h, w in itertools.product((18, 36, 72), (0.03, 0.1, 0.3))
    ]


SEARCHES = {
    "slot_deadband": ("SlotKeep-v0", slot_grid),
    "kalman_feedback": ("OrbitKeepRealistic-v0", kalman_grid),
    "mpc": ("OrbitKeepRealistic-v0", mpc_grid),
    "slot_mpc": ("SlotKeep-v0", slot_mpc_grid),
}


def search(law: str) -> None:
    env_id, grid = SEARCHES[law]
    settings = grid()
    names = list(settings[0][0])
    print(f"\n{law} on {env_id}, seeds 0..19\n")
    print("| " + " | ".join(names) + " | return | time in band | time in window | ended early |")
    print("|" + "---|" * (len(names) + 4))
    best: tuple[float, dict[str, Any]] | None = None
    for values, controller in settings:
        s = run_episodes(Policy(law, controller), 20, 0, {}, env_id=env_id)["summary"]
        window = f"{100 * s['time_in_window']:.1f} %" if "time_in_window" in s else "—"
        cells = " | ".join(str(v) for v in values.values())
        print(f"| {cells} | {s['return_mean']:.1f} | {100 * s['time_in_band']:.1f} % | {window} "
              f"| {s['episodes_ended_early']} |")  # fmt: skip
        if best is None or s["return_mean"] > best[0]:
            best = (s["return_mean"], values)
    assert best is not None
    print(f"\nbest: {best[1]} (return {best[0]:.1f})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--law", choices=list(SEARCHES), action="append")
    for law in parser.parse_args().law or list(SEARCHES):
        search(law)


if __name__ == "__main__":
    main()
