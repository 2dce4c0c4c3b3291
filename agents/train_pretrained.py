"""Retrain the shipped policies: every (task, entrant, seed) with its hyperparameter file.

    python agents/train_pretrained.py [--jobs 2] [--env ID ...] [--entrant NAME ...] [--seeds 0 1 2]

An entrant (agents/runs.py's ENTRANTS) is an algorithm and its file in agents/hyperparams/ (which may put the
env behind orbit_gym.wrappers). Each run is `agents/train.py --algo A --hyperparams agents/hyperparams/F
--env ID --seed S --out runs/pretrained/ID/E/seedS` (the full run folder, with checkpoints and TensorBoard
logs); when it finishes, what a policy needs and what reproduces it (config.yml, model.zip,
vecnormalize.pkl, evaluations.npz, learning_curve.png, command.txt, train.log, and a snapshot ensemble's
members/) is copied to
agents/pretrained/ID/E/seedS/, replacing an earlier copy. An entry with `ensemble_seeds: K` trains K runs
for shipped seed S (seeds S, S + 100, ...: agents/ensemble.py), one after another, and ships the first with
the others joined as members. A task an entrant's file has no entry for is
skipped, and so is a pair in runs.NOT_SHIPPED (RecurrentPPO and SAC on the -v1 tasks) unless --env and
--entrant both name it. `--jobs` runs that many trainings at once (each uses one core: the default 2 fills
this machine). Runs already complete in --runs are not
repeated. agents/benchmark.py then evaluates what is shipped. `--report` prints, from the shipped
train.log files, the wall time and throughput of every run (a table for docs/agents.md) and trains nothing.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import ensemble
import yaml
from ensemble import MEMBERS
from runs import CONFIG, ENTRANTS, MODEL, NOT_SHIPPED, STATS, Parser, UserError, positive

from orbit_gym import ENV_IDS, FLOCK_IDS

HERE = Path(__file__).resolve().parent
SHIPPED = HERE / "pretrained"
KEEP = (CONFIG, MODEL, STATS, "evaluations.npz", "learning_curve.png", "command.txt", "train.log")
"""the files of a run folder that are shipped"""


def parse_args(argv: list[str] | None) -> Any:
    p = Parser(__doc__)
    p.add_argument("--env", action="append", choices=ENV_IDS + FLOCK_IDS, help="task ids (default: all)")
    p.add_argument("--entrant", "--algo", dest="entrant", action="append", choices=list(ENTRANTS),
                   help="entrants (default: all)")  # fmt: skip
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--jobs", type=positive, default=2)
    p.add_argument("--runs", type=Path, default=Path("runs/pretrained"), help="where the full run folders go")
    p.add_argument("--shipped", type=Path, default=SHIPPED, help="where the slim copies go")
    p.add_argument("--report", action="store_true", help="print the shipped runs' wall time and fps; train nothing")
    return p.parse_args(argv)


_SUMMARY = re.compile(r"summary: (?P<steps>[\d,]+) steps in (?P<wall>\d+) s \((?P<fps>[\d,]+) fps\)")
_CLONED = re.compile(r"demonstrations: cloned in (?P<wall>\d+) s in all")


def report(shipped: Path) -> str:
    """Markdown: per (task, algorithm) the budget, wall time (with any demonstrations) and training fps of each
    shipped seed (from train.log; a seed ensemble's run counts every member's, members/train_seed<s>.log)."""
    lines = ["| task | entrant | steps | wall time per seed [min] | fps per seed |", "|---|---|---|---|---|"]
    for env_id in ENV_IDS + FLOCK_IDS:
        for algo in ENTRANTS:
            found = []
            for log in sorted((shipped / env_id / algo).glob("seed*/train.log")):
                texts = [f.read_text() for f in (log, *sorted((log.parent / MEMBERS).glob("train_seed*.log")))]
                runs = [m for m in map(_SUMMARY.search, texts) if m]
                if runs and len(runs) == len(texts):
                    cloned = sum(int(c["wall"]) for c in map(_CLONED.search, texts) if c)  # before the clock
                    steps = sum(int(m["steps"].replace(",", "")) for m in runs)
                    trained = sum(int(m["wall"]) for m in runs)
                    fps = sum(int(m["wall"]) * int(m["fps"].replace(",", "")) for m in runs) // max(trained, 1)
                    found.append((steps, trained + cloned, fps))
            if found:
                walls = ", ".join(f"{w / 60:.1f}" for _, w, _ in found)
                fps = ", ".join(f"{f:,}" for _, _, f in found)
                lines.append(f"| {env_id} | {algo} | {found[0][0]:,} | {walls} | {fps} |")
    return "\n".join(lines)


def entry(entrant: str, env_id: str) -> dict[str, Any]:
    """The entrant's hyperparameter entry for the task ({} when it has none)."""
    return (yaml.safe_load((HERE / "hyperparams" / ENTRANTS[entrant][1]).read_text()) or {}).get(env_id) or {}


def has_entry(entrant: str, env_id: str) -> bool:
    """Whether the entrant's hyperparameter file has an entry for the task."""
    return bool(entry(entrant, env_id))


def train_run(env_id: str, algo: str, seed: int, runs: Path) -> Path | str:
    """Train one run of entrant `algo` with `seed` (unless complete): its folder, or a line saying it failed."""
    out = runs / env_id / algo / f"seed{seed}"
    what, file = ENTRANTS[algo]
    if not (out / MODEL).is_file():
        if out.exists():
            shutil.rmtree(out)  # an interrupted run: start it afresh, so the run is the default command's
        out.mkdir(parents=True)
        cmd = [sys.executable, str(HERE / "train.py"), "--algo", what, "--env", env_id, "--seed", str(seed)]
        cmd += ["--hyperparams", str(HERE / "hyperparams" / file)]
        cmd += ["--out", str(out), "--no-progress-bar"]
        env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
        with open(out.parent / f"seed{seed}.log", "w") as log:
            done = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, check=False)
        shutil.move(out.parent / f"seed{seed}.log", out / "train.log")
        if done.returncode != 0:
            return f"{env_id} {algo} seed {seed}: FAILED (exit {done.returncode}), see {out / 'train.log'}"
    return out


def train_one(env_id: str, algo: str, seed: int, runs: Path, shipped: Path) -> str:
    """Train one shipped run of entrant `algo` (each member of its seed ensemble, one after another, unless
    complete) and ship its slim copy; a line saying what happened."""
    started = time.time()
    members = []
    for member in ensemble.member_seeds(seed, entry(algo, env_id).get("ensemble_seeds") or 1):
        done = train_run(env_id, algo, member, runs)
        if isinstance(done, str):
            return done
        members.append(done)
    out = members[0]
    target = shipped / env_id / algo / f"seed{seed}"
    staging = target.with_name(target.name + ".new")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    for name in KEEP:
        if (out / name).is_file():
            shutil.copy2(out / name, staging / name)
    if (out / MEMBERS).is_dir():  # a snapshot ensemble's other members (agents/ensemble.py)
        shutil.copytree(out / MEMBERS, staging / MEMBERS)
    if len(members) > 1:  # the other trainings of its seed ensemble join as members
        try:
            ensemble.add_seeds(staging, members[1:], ENTRANTS[algo][0])
        except UserError as exc:
            shutil.rmtree(staging)
            return f"{env_id} {algo} seed {seed}: FAILED ({exc})"
    shutil.rmtree(target, ignore_errors=True)
    staging.rename(target)
    return f"{env_id} {algo} seed {seed}: shipped to {target} ({time.time() - started:.0f} s)"


def planned(envs: list[str] | None, entrants: list[str] | None, seeds: list[int]) -> list[tuple[str, str, int]]:
    """The (task, entrant, seed) runs to train: every entry of the named (default: all) entrants and tasks,
    but a pair in runs.NOT_SHIPPED only when both lists are given."""
    named = envs is not None and entrants is not None
    return [
        (env_id, entrant, seed)
        for entrant in (entrants or ENTRANTS)
        for env_id in (envs or ENV_IDS + FLOCK_IDS)
        if has_entry(entrant, env_id) and (named or (env_id, entrant) not in NOT_SHIPPED)
        for seed in seeds
    ]


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    if args.report:
        print(report(args.shipped))
        return 0
    jobs = planned(args.env, args.entrant, args.seeds)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(train_one, *job, args.runs, args.shipped) for job in jobs]
        failed = 0
        for f in futures:
            line = f.result()
            failed += "FAILED" in line
            print(line, flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
