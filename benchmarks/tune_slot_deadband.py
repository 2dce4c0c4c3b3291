"""The documented search behind SlotDeadband's defaults (a script, not a test): a grid over its gain and
hysteresis on 20 training seeds (0..19) of SlotKeep-v0 at its defaults, ranked by mean return.

    .venv/bin/python benchmarks/tune_slot_deadband.py

Budget: 3 x 3 = 9 settings x 20 episodes (10 days each). The held-out seeds of benchmarks/headroom.py
(1000 on) are never used here.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "agents"))
from evaluate import Policy, run_episodes

from orbit_gym.controllers import SlotDeadband


def main() -> None:
    print("| slot_gain | hysteresis [band] | return | time in window | ended early |")
    print("|---|---|---|---|---|")
    best = None
    for gain, width in itertools.product((0.066, 0.2, 0.5), (0.05, 0.15, 0.3)):
        law = SlotDeadband(slot_gain=gain, low=-width, high=width)
        s = run_episodes(Policy("slot_deadband", law), 20, 0, {}, env_id="SlotKeep-v0")["summary"]
        print(
            f"| {gain} | {width} | {s['return_mean']:.1f} | {100 * s['time_in_window']:.1f} % "
            f"| {s['episodes_ended_early']} |"
        )
        if best is None or s["return_mean"] > best[0]:
            best = (s["return_mean"], gain, width)
    assert best is not None
    print(f"\nbest: slot_gain {best[1]}, hysteresis +-{best[2]} (return {best[0]:.1f})")


if __name__ == "__main__":
    main()
