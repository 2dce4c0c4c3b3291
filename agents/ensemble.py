"""Snapshot ensembles: a run's policy as the mean action of its final model and the checkpoints before it.

A hyperparameter entry's `ensemble: K` (PPO, K in 2..ENSEMBLE_MAX) makes train.py keep, when the run
ends, the K - 1 newest checkpoints at least one rollout before the final model as members/: each member's
actor weights (`<algo>_<n>_steps.pt`, tensors only, loaded with torch's weights_only) and its own
normalisation statistics (`<algo>_vecnormalize_<n>_steps.pkl`). evaluate.py then flies the mean of the
members' deterministic actions, each member reading the observation through its own statistics (snapshot
ensembles: Huang et al., "Snapshot Ensembles: Train 1, get M for free", ICLR 2017; here the snapshots are
those of one ordinary run, so the entrant's training budget is unchanged).

An entry's `ensemble_seeds: S` (PPO, S in 2..ENSEMBLE_MAX) makes a shipped run the mean action of S
independent trainings (a deep ensemble: Lakshminarayanan et al., "Simple and Scalable Predictive Uncertainty
Estimation using Deep Ensembles", NeurIPS 2017): train_pretrained.py trains run seed k's members with seeds
member_seeds(k, S) (each an ordinary train.py run), then `add_seeds` puts the other members' final models and
snapshots into the first one's members/ under their seeds (`<algo>_seed<s>_<n>_steps.pt` and its
statistics), every member weighing the same; config.yml lists the seeds (`member_seeds`). The run's training
budget is the sum of its members'.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from runs import CONFIG, MODEL, STATS, UserError, checkpoints

MEMBERS = "members"
"""the run folder's members/ (train.py writes it, train_pretrained.py ships it)"""
ENSEMBLE_MAX = 10
"""the largest ensemble an entry may ask for"""
SEED_STRIDE = 100
"""member j of run seed k trains with seed k + 100 j: sub-env i of a run is seeded seed + i (SB3's
convention), so members 100 apart share no sub-env's stream while n_envs <= 100"""
_MEMBER = re.compile(r"(?P<stats>vecnormalize_)?(?:seed(?P<seed>\d+)_)?(?P<steps>\d+)_steps\.(?P<ext>pt|pkl)")
"""a member file's name after `<algo>_`: its statistics or its actor, its training seed (another member's)"""
_CRITIC = ("value_net.", "mlp_extractor.value_net.", "vf_features_extractor.", "critic", "qf")
"""state-dict keys a member does not keep: it only acts"""


def check(value: Any, algo: str, key: str = "ensemble") -> int | None:
    """The entry's `ensemble` or `ensemble_seeds` (`key`; None: a single model, one training a run); UserError
    naming the valid range."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not 2 <= value <= ENSEMBLE_MAX:
        raise UserError(f"--hyperparams: {key} must be an integer in [2, {ENSEMBLE_MAX}] (got {value!r})")
    if algo != "ppo":
        raise UserError(f"--hyperparams: {key}: ensembles are of PPO runs (got --algo {algo})")
    return value


def member_seeds(seed: int, size: int) -> list[int]:
    """The training seeds of run `seed`'s `size` members, its own first."""
    return [seed + SEED_STRIDE * j for j in range(size)]


def _actor(model_file: Path) -> tuple[dict[str, Any], int]:
    """The actor's tensors of a saved SB3 model (the critic is left out: a member only acts) and the timesteps
    it was saved at (its `num_timesteps`)."""
    from stable_baselines3.common.save_util import load_from_zip_file

    data, params, _ = load_from_zip_file(model_file, device="cpu", print_system_info=False)
    actor = {k: v for k, v in params["policy"].items() if not k.startswith(_CRITIC)}
    return actor, int(data["num_timesteps"])


def write_members(run: Path, prefix: str, size: int, final_steps: int, rollout: int) -> list[int]:
    """Write run/members/ from run/checkpoints/: the `size` - 1 newest checkpoints at least `rollout` steps
    before `final_steps` (the final model, run/model.zip, is the ensemble's last member); their step counts,
    oldest first. UserError (nothing written) when the run holds too few."""
    import torch

    chosen = [c for c in checkpoints(run) if c[0] <= final_steps - rollout][-(size - 1) :]
    if len(chosen) < size - 1:
        raise UserError(f"ensemble: {size} members need {size - 1} checkpoints before the final model ({run})")
    staging = run / (MEMBERS + ".new")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir()
    for steps, f, stats in chosen:
        torch.save(_actor(f)[0], staging / f"{prefix}_{steps}_steps.pt")
        shutil.copy2(stats, staging / stats.name)
    shutil.rmtree(run / MEMBERS, ignore_errors=True)
    staging.rename(run / MEMBERS)
    return [steps for steps, _, _ in chosen]


def add_seeds(folder: Path, runs: list[Path], prefix: str) -> list[int]:
    """Make `folder` (a finished run, or its shipped copy: config.yml, model.zip, vecnormalize.pkl, members/)
    fly the finished runs `runs` too, as members of one seed ensemble: each run's final model and snapshot
    members go into folder/members/ under its seed, its train.log and command.txt beside them
    (`train_seed<s>.log`, `command_seed<s>.txt`), and config.yml gains `member_seeds` (every member's training
    seed, folder's first). The seeds added, in order. UserError, with nothing changed, when a run is unfinished
    or trained another recipe (its config.yml, seed aside, differs from folder's)."""
    import torch

    own = yaml.safe_load((folder / CONFIG).read_text())
    recipe = {k: v for k, v in own.items() if k not in ("seed", "member_seeds")}
    added = []
    for run in runs:
        config = yaml.safe_load((run / CONFIG).read_text()) if (run / CONFIG).is_file() else None
        if config is None or not (run / MODEL).is_file() or not (run / STATS).is_file():
            raise UserError(f"ensemble_seeds: {run} is not a finished run (config.yml, model.zip, vecnormalize.pkl)")
        if {k: v for k, v in config.items() if k != "seed"} != recipe:
            raise UserError(f"ensemble_seeds: {run} trained another recipe than {folder} (config.yml differs)")
        if own.get("ensemble") and not (run / MEMBERS).is_dir():
            raise UserError(f"ensemble_seeds: {run} has no {MEMBERS}/ (the run did not finish)")
        added.append(int(config["seed"]))
    if len(set(added)) != len(added) or int(own["seed"]) in added:
        raise UserError(f"ensemble_seeds: every member needs its own seed (got {own['seed']} and {added})")
    staging = folder / (MEMBERS + ".new")
    shutil.rmtree(staging, ignore_errors=True)
    if (folder / MEMBERS).is_dir():
        shutil.copytree(folder / MEMBERS, staging)
    else:
        staging.mkdir()
    for run, seed in zip(runs, added, strict=True):
        actor, steps = _actor(run / MODEL)
        torch.save(actor, staging / f"{prefix}_seed{seed}_{steps}_steps.pt")
        shutil.copy2(run / STATS, staging / f"{prefix}_vecnormalize_seed{seed}_{steps}_steps.pkl")
        for f in sorted((run / MEMBERS).glob(f"{prefix}_*_steps.*")) if (run / MEMBERS).is_dir() else []:
            m = _MEMBER.fullmatch(f.name[len(prefix) + 1 :])
            if m is None or m["seed"] is not None:
                continue  # a member of its own seed ensemble is not one of ours
            shutil.copy2(f, staging / f"{prefix}_{m['stats'] or ''}seed{seed}_{m['steps']}_steps.{m['ext']}")
        for name, renamed in (("train.log", f"train_seed{seed}.log"), ("command.txt", f"command_seed{seed}.txt")):
            if (run / name).is_file():
                shutil.copy2(run / name, staging / renamed)
    shutil.rmtree(folder / MEMBERS, ignore_errors=True)
    staging.rename(folder / MEMBERS)
    own["member_seeds"] = [int(own["seed"]), *added]
    (folder / CONFIG).write_text(yaml.safe_dump(own, sort_keys=False))
    return added


class Ensemble:
    """The mean deterministic action of `members`, (model, VecNormalize) pairs; `predict` takes the raw
    observation (each member normalises it with its own statistics), as SB3's does."""

    def __init__(self, members: list[tuple[Any, Any]]) -> None:
        self.members = members

    def predict(
        self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, None]:
        actions = [model.predict(stats.normalize_obs(obs), deterministic=True)[0] for model, stats in self.members]
        return np.mean(np.asarray(actions, dtype=np.float64), axis=0).astype(np.float32), None


def load(
    run: Path, prefix: str, load_model: Any, final: Any, final_stats: Any, load_stats: Any, seeds: Any = None
) -> Ensemble:
    """The ensemble of the run folder `run` (checkpoint prefix `prefix`): each member of members/ (`load_model()`
    builds a model to take its actor weights, `load_stats(path)` reads its own statistics), then the final
    model `final` with its statistics `final_stats`; `seeds` (config.yml's `member_seeds`, the run's own
    first): the other seeds members/ must hold."""
    import torch

    members = []
    found = []  # (training seed, -1 for the run's own; steps; actor file; its statistics)
    for f in (run / MEMBERS).glob(f"{prefix}_*_steps.pt"):
        m = _MEMBER.fullmatch(f.name[len(prefix) + 1 :])
        if m is not None and m["stats"] is None:
            stats = f.with_name(f"{prefix}_vecnormalize_{f.name[len(prefix) + 1 : -len('.pt')]}.pkl")
            found.append((-1 if m["seed"] is None else int(m["seed"]), int(m["steps"]), f, stats))
    absent = sorted(set((seeds or [])[1:]) - {f[0] for f in found})
    if absent:
        raise UserError(f"--policy {run}: its config.yml lists member seeds {absent} that {run / MEMBERS} lacks")
    for _, _, weights, stats in sorted(found):  # the run's own snapshots, then each other seed's
        model = load_model()
        try:
            missing, unexpected = model.policy.load_state_dict(torch.load(weights, weights_only=True), strict=False)
        except Exception as exc:  # a damaged or foreign file: all mean the same to the user
            raise UserError(f"--policy {run}: cannot load ensemble member {weights}: {exc}") from None
        if unexpected or any(not k.startswith(_CRITIC) for k in missing):
            raise UserError(f"--policy {run}: {weights} is not an actor of this model ({unexpected or missing})")
        if not stats.is_file():
            raise UserError(f"--policy {run}: ensemble member {weights} has no statistics ({stats} not found)")
        try:
            members.append((model, load_stats(stats)))
        except Exception as exc:
            raise UserError(f"--policy {run}: cannot load {stats}: {exc}") from None
    if not members:
        raise UserError(f"--policy {run}: its config.yml asks for an ensemble, and {run / MEMBERS} holds no member")
    return Ensemble([*members, (final, final_stats)])
