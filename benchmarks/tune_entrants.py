"""The documented searches behind the learning entrants' hyperparameters (a script, not a test): Optuna's TPE
over a small space per entrant, each trial a short training on the training seeds and an evaluation on
tuning episodes, ranked by mean return.

    .venv/bin/python benchmarks/tune_entrants.py --entrant residual_ppo --env SlotKeep-v0 --trials 8 \\
        --steps 300000 --jobs 2 --out runs/tune

A trial is `agents/train.py --algo A --hyperparams <the entrant's entry with the trial's values> --seed 0
--total-timesteps STEPS` (training seeds 0..n_envs-1, its evaluations on 10,000 on), then its final model on
`--episodes` tuning episodes of seeds 100.. (disjoint from the training seeds, from the classical laws'
tuning seeds 0-19 and from the benchmark's held-out 1000 on). Writes OUT/<env id>/<entrant>/study.json
(every trial: values, mean return, wall time) and prints the best entry, ready for the entrant's file in
agents/hyperparams/. The budget (trials x steps, wall time) goes into the tuning table of docs/agents.md.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "agents"))
from evaluate import load_policy, run_episodes  # noqa: E402
from runs import ENTRANTS  # noqa: E402
from train import load_hyperparams  # noqa: E402

TUNING_SEED = 100
"""tuning episode k starts from the scenario of seed 100 + k"""


def sample(trial: Any, entry: dict[str, Any]) -> dict[str, Any]:
    """The entrant's hyperparameter entry with the trial's values."""
    hp = json.loads(json.dumps(entry))  # a deep copy
    hp["learning_rate"] = trial.suggest_float("learning_rate", 1e-4, 1e-3, log=True)
    hp["gamma"] = trial.suggest_categorical("gamma", [0.98, 0.99, 0.995])
    hp["n_epochs"] = trial.suggest_categorical("n_epochs", [5, 10])
    hp["policy_kwargs"]["log_std_init"] = trial.suggest_float("log_std_init", -2.5, -0.5)
    width = trial.suggest_categorical("width", [64, 128])
    hp["policy_kwargs"]["net_arch"] = {"pi": [width, width], "vf": [width, width]}
    for wrapper in hp.get("wrappers", []):
        if wrapper["name"] == "history":
            wrapper["k"] = trial.suggest_categorical("k", [2, 4, 8, 16])
        if wrapper["name"] == "residual":
            wrapper["scale"] = trial.suggest_categorical("scale", [0.1, 0.2, 0.3, 0.5])
    return hp


def run_trial(trial: Any, args: Any, folder: Path) -> float:
    algo, file = ENTRANTS[args.entrant]
    hp = sample(trial, load_hyperparams(ROOT / "agents" / "hyperparams" / file, args.env))
    out = folder / f"trial{trial.number}"
    out.mkdir(parents=True, exist_ok=True)
    (out / "hyperparams.yml").write_text(yaml.safe_dump({args.env: hp}, sort_keys=False))
    started = time.time()
    cmd = [sys.executable, str(ROOT / "agents" / "train.py"), "--algo", algo, "--env", args.env, "--seed", "0"]
    cmd += ["--hyperparams", str(out / "hyperparams.yml"), "--total-timesteps", str(args.steps)]
    cmd += ["--out", str(out / "run"), "--no-progress-bar", "--eval-freq", str(args.steps), "--eval-episodes", "1"]
    with open(out / "train.log", "w") as log:
        done = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=False,
                              env={**os.environ, "NUMBA_NUM_THREADS": "1"})  # fmt: skip
    if done.returncode != 0:
        raise RuntimeError(f"trial {trial.number}: train.py exited {done.returncode}, see {out / 'train.log'}")
    policy = load_policy(str(out / "run"), args.episodes, None, [])
    result = run_episodes(policy, args.episodes, TUNING_SEED, {}, args.env)
    score = float(result["summary"]["return_mean"])
    trial.set_user_attr("wall_s", time.time() - started)
    trial.set_user_attr("ended_early", result["summary"]["episodes_ended_early"])
    print(f"trial {trial.number}: {trial.params} -> {score:.1f} ({time.time() - started:.0f} s)", flush=True)
    return score


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--entrant", choices=[e for e in ENTRANTS if e not in ("recurrent_ppo", "sac")], required=True)
    p.add_argument("--env", default="OrbitKeepRealistic-v0")
    p.add_argument("--trials", type=int, default=8)
    p.add_argument("--steps", type=int, default=300_000)
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("runs/tune"))
    args = p.parse_args(argv)
    import optuna
    import torch

    torch.set_num_threads(1)
    folder = args.out / args.env / args.entrant
    folder.mkdir(parents=True, exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=0, n_startup_trials=4))
    started = time.time()
    study.optimize(lambda t: run_trial(t, args, folder), n_trials=args.trials, n_jobs=args.jobs)
    trials = [
        {"number": t.number, "params": t.params, "mean_return": t.value, **t.user_attrs}
        for t in study.trials
        if t.value is not None
    ]
    report = {
        "entrant": args.entrant,
        "env_id": args.env,
        "trials": args.trials,
        "steps_per_trial": args.steps,
        "episodes": args.episodes,
        "tuning_seed": TUNING_SEED,
        "wall_s": time.time() - started,
        "best": {"params": study.best_params, "mean_return": study.best_value},
        "all": sorted(trials, key=lambda t: -t["mean_return"]),
    }
    (folder / "study.json").write_text(json.dumps(report, indent=1))
    print(json.dumps(report["best"]), f"wall {report['wall_s'] / 60:.1f} min", sep="\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
