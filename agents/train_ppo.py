"""Train PPO: `agents/train.py --algo ppo` (kept so the commands of earlier runs still work).

    python agents/train_ppo.py --out runs/ppo --seed 0 [--env OrbitKeepRealistic-v0]

Takes every flag of agents/train.py except --algo.
"""

from __future__ import annotations

import sys

import train

if __name__ == "__main__":
    sys.exit(train.main(["--algo", "ppo", *sys.argv[1:]]))
