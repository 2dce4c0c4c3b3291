"""Run folders: the layout train.py writes and evaluate.py reads, and the scripts' input errors.

A run folder holds config.yml (env id, seed, env kwargs, hyperparameters and
the run settings), model.zip + vecnormalize.pkl (the final model and its
normalisation statistics), best_model.zip + best_vecnormalize.pkl (the best
evaluation so far, with the statistics of that moment), evaluations.npz,
checkpoints/<algo>_<n>_steps.zip + checkpoints/<algo>_vecnormalize_<n>_steps.pkl,
command.txt and tb/. Every model file has exactly one statistics file
(`stats_for`), so no model is ever paired with another moment's statistics.

An RLlib run (train_rllib.py) holds config.yml (with `framework: rllib`),
checkpoint/ (the newest Algorithm checkpoint), checkpoints/iter_<n>/,
progress.jsonl, command.txt and tb/; its observations are not normalised, so
it has no statistics file.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from types import FrameType
from typing import Any, NoReturn

import yaml

CONFIG = "config.yml"
MODEL = "model.zip"
STATS = "vecnormalize.pkl"
BEST = "best_model.zip"
BEST_STATS = "best_vecnormalize.pkl"
CHECKPOINTS = "checkpoints"
RLLIB_CHECKPOINT = "checkpoint"
"""an RLlib run's newest checkpoint (Algorithm.save_to_path's folder); its earlier ones are checkpoints/iter_<n>"""
PROGRESS = "progress.jsonl"
"""an RLlib run's results, one JSON line per training iteration"""
ALGOS = ("ppo", "recurrent_ppo", "sac")
"""the algorithms train.py trains (the checkpoint prefix is the name)"""
ENTRANTS: dict[str, tuple[str, str]] = {
    "ppo": ("ppo", "ppo.yml"),
    "recurrent_ppo": ("recurrent_ppo", "recurrent_ppo.yml"),
    "sac": ("sac", "sac.yml"),
    "history_ppo": ("ppo", "history_ppo.yml"),
    "kalman_ppo": ("ppo", "kalman_ppo.yml"),
    "residual_ppo": ("ppo", "residual_ppo.yml"),
    "bc_ppo": ("ppo", "bc_ppo.yml"),
    "shared_ppo": ("ppo", "shared_ppo.yml"),
}
"""the benchmark's learning entrants: name -> (algorithm, its hyperparameter file in agents/hyperparams/); an
entrant's wrappers (orbit_gym.wrappers) are in its file, its shipped runs in pretrained/<env id>/<name>/"""
NOT_SHIPPED = frozenset(
    (env_id, entrant) for env_id in ("OrbitKeepRealistic-v1", "SlotKeep-v1") for entrant in ("recurrent_ppo", "sac")
)
"""(task, entrant) pairs whose hyperparameter entries exist (agents/train.py trains them) but whose runs are
not trained and shipped (RecurrentPPO and SAC on the -v1 tasks: their -v0 runs are 12 and 7 min a seed and
trail the other entrants there); train_pretrained.py takes them only when both are named"""
RUN_FILES = (CONFIG, MODEL, STATS, BEST, BEST_STATS, "evaluations.npz", "command.txt", RLLIB_CHECKPOINT, PROGRESS)
_CHECKPOINT = re.compile(r"(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip")


class UserError(Exception):
    """Bad input from the user: one line naming the input and what is valid, exit status 2, nothing written."""


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """--help keeps the module docstring's layout and shows every default."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr, exit status 2."""

    def __init__(self, description: str | None) -> None:
        super().__init__(description=description, formatter_class=HelpFormatter)

    def error(self, message: str) -> NoReturn:
        print(f"error: {message} (see --help)", file=sys.stderr)
        raise SystemExit(2)


def _count(text: str, low: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= {low} (got {text!r})") from None
    if value < low:
        raise argparse.ArgumentTypeError(f"must be an integer >= {low} (got {value})")
    return value


def positive(text: str) -> int:
    """argparse type of a count that must be >= 1."""
    return _count(text, 1)


def non_negative(text: str) -> int:
    """argparse type of a count that may be 0."""
    return _count(text, 0)


def env_kwargs_arg(text: str) -> dict[str, Any]:
    """argparse type of --env-kwargs: a JSON object."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        raise argparse.ArgumentTypeError(f"not JSON ({exc.msg} at character {exc.pos}): {text!r}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError(f"must be a JSON object such as '{{\"band_m\": 300}}' (got {text!r})")
    return value


def check_env_kwargs(kwargs: dict[str, Any], flag: str = "--env-kwargs", env_id: str = "OrbitKeep-v0") -> None:
    """UserError naming the bad kwarg (the env config's own message) unless task `env_id` accepts `kwargs`."""
    from orbit_gym.envs import ENVS

    try:
        ENVS[env_id].task.config_class.from_kwargs(**kwargs)
    except ValueError as exc:
        raise UserError(f"{flag}: {exc}") from None


def checkpoint_stats(model_file: Path) -> Path | None:
    """checkpoints/<algo>_<n>_steps.zip -> checkpoints/<algo>_vecnormalize_<n>_steps.pkl (None: not one)."""
    m = _CHECKPOINT.fullmatch(model_file.name)
    if m is None:
        return None
    return model_file.with_name(f"{m['prefix']}_vecnormalize_{m['steps']}_steps.pkl")


def checkpoints(folder: Path) -> list[tuple[int, Path, Path]]:
    """(steps, model, statistics) of the run's checkpoints that have both files, oldest first."""
    found = []
    for f in (folder / CHECKPOINTS).glob("*_steps.zip"):
        m = _CHECKPOINT.fullmatch(f.name)
        stats = checkpoint_stats(f)
        if m is not None and stats is not None and stats.is_file():
            found.append((int(m["steps"]), f, stats))
    return sorted(found)


def newest_checkpoint(folder: Path) -> tuple[Path, Path] | None:
    """(model, statistics) of the run's newest checkpoint that has both files, or None."""
    found = checkpoints(folder)
    if not found:
        return None
    _, model, stats = found[-1]
    return model, stats


def stats_for(model_file: Path) -> Path:
    """The statistics file that belongs to `model_file` (which may not exist yet).

    model.zip -> vecnormalize.pkl; best_model.zip -> best_vecnormalize.pkl; a
    checkpoint -> its own statistics; an rl_zoo3 run (`<env id>.zip`,
    `best_model.zip`) -> `<env id>/vecnormalize.pkl` (rl_zoo3 keeps only the
    final statistics: its best model is paired with them, and `evaluate.py`
    says so).
    """
    folder = model_file.parent
    checkpoint = checkpoint_stats(model_file)
    if checkpoint is not None:
        return checkpoint
    if model_file.name == BEST and not (folder / BEST_STATS).is_file():
        zoo = list(folder.glob(f"*/{STATS}"))
        if len(zoo) == 1:
            return zoo[0]
    if model_file.name == BEST:
        return folder / BEST_STATS
    zoo_stats = folder / model_file.stem / STATS
    if model_file.name != MODEL and zoo_stats.is_file():
        return zoo_stats
    return folder / STATS


def run_config(model_file: Path) -> dict[str, Any] | None:
    """config.yml of the run a model file belongs to (its folder, or the run folder above checkpoints/)."""
    for folder in (model_file.parent, model_file.parent.parent):
        path = folder / CONFIG
        if path.is_file():
            try:
                config = yaml.safe_load(path.read_text())
            except yaml.YAMLError as exc:
                raise UserError(f"{path}: not a readable config ({exc})") from None
            if isinstance(config, dict) and "env_kwargs" in config:
                return config
    return None


def algo_class(algo: str) -> Any:
    """The Stable-Baselines3 (or sb3-contrib) class of a name in ALGOS (imports it)."""
    if algo == "recurrent_ppo":
        from sb3_contrib import RecurrentPPO

        return RecurrentPPO
    if algo == "sac":
        from stable_baselines3 import SAC

        return SAC
    if algo == "ppo":
        from stable_baselines3 import PPO

        return PPO
    raise UserError(f"algo: {algo!r} is not one of {', '.join(ALGOS)}")


def stored_run(out: Path, resume: bool) -> dict[str, Any] | None:
    """The checks of --out every training script makes: a folder or nothing; with `resume` its config.yml
    (returned), else no run in it yet (None). UserError otherwise."""
    if out.exists() and not out.is_dir():
        raise UserError(f"--out: {out} is a file, not a run folder")
    if not resume:
        existing = holds_a_run(out)
        if existing:
            raise UserError(f"--out: {out} already holds a run ({', '.join(existing)}); pass --resume or another --out")
        return None
    if not (out / CONFIG).is_file():
        raise UserError(f"--resume: {out / CONFIG} not found (not a run folder)")
    try:
        config = yaml.safe_load((out / CONFIG).read_text())
    except yaml.YAMLError as exc:
        raise UserError(f"--resume: {out / CONFIG} is not a readable config ({exc})") from None
    if not isinstance(config, dict):
        raise UserError(f"--resume: {out / CONFIG} is not a run's config")
    return config


def check_kept(kept: list[tuple[str, Any, Any]]) -> None:
    """UserError for the first (flag, given, stored) whose flag was given another value than the resumed run's."""
    for flag, given, stored in kept:
        if given is not None and given != stored:
            raise UserError(f"{flag}: a resumed run keeps its {stored!r} (got {given!r}); start a new run instead")


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (a training script saves and exits 143)."""


_SIGTERMS: list[int] = []
"""signals `on_sigterm` received: a library that catches the exception may re-raise a plain KeyboardInterrupt
(Ray's blocking calls do), so `stopped` asks this too"""


def on_sigterm(signum: int, frame: FrameType | None) -> None:
    """The training scripts' SIGTERM handler: raise `Terminated` where the script is."""
    _SIGTERMS.append(signum)
    raise Terminated


def stopped(stop: KeyboardInterrupt, at: str, out: Path) -> int:
    """Say why a training run stops early (Ctrl-C or SIGTERM) and where; its exit status (130 or 143)."""
    terminated = isinstance(stop, Terminated) or bool(_SIGTERMS)
    why = "terminated (SIGTERM)" if terminated else "interrupted"
    print(f"\n{why} at {at}; saving to {out} (continue with --resume)")
    return 143 if terminated else 130


def holds_a_run(folder: Path) -> list[str]:
    """The run files already in `folder` (a fresh run must not mix with them)."""
    names = [n for n in RUN_FILES if (folder / n).exists()]
    if any((folder / CHECKPOINTS).glob("*")):
        names.append(CHECKPOINTS + "/")
    return names


__all__ = [
    "ALGOS",
    "BEST",
    "BEST_STATS",
    "CHECKPOINTS",
    "CONFIG",
    "ENTRANTS",
    "MODEL",
    "PROGRESS",
    "RLLIB_CHECKPOINT",
    "STATS",
    "HelpFormatter",
    "Parser",
    "Terminated",
    "UserError",
    "algo_class",
    "check_env_kwargs",
    "check_kept",
    "checkpoint_stats",
    "env_kwargs_arg",
    "holds_a_run",
    "newest_checkpoint",
    "non_negative",
    "on_sigterm",
    "positive",
    "run_config",
    "stats_for",
    "stopped",
    "stored_run",
]
