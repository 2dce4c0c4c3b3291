"""Snapshot ensembles: a run's policy as the mean action of its final model and the checkpoints before it.

A hyperparameter entry's `ensemble: K` (PPO, K in 2..ENSEMBLE_MAX) makes train.py keep, when the run
ends, the K - 1 newest checkpoints at least one rollout before the final model as members/: each member's
actor weights (`<algo>_<n>_steps.pt`, tensors only, loaded with torch's weights_only) and its own
normalisation statistics (`<algo>_vecnormalize_<n>_steps.pkl`). evaluate.py then flies the mean of the
members' deterministic actions, each member reading the observation through its own statistics (snapshot
ensembles: Huang et al., "Snapshot Ensembles: Train 1, get M for free", ICLR 2017; here the snapshots are
those of one ordinary run, so the entrant's training budget is unchanged).
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
from runs import UserError, checkpoints

MEMBERS = "members"
"""the run folder's members/ (train.py writes it, train_pretrained.py ships it)"""
ENSEMBLE_MAX = 10
"""the largest ensemble an entry may ask for"""
_CRITIC = ("value_net.", "mlp_extractor.value_net.", "vf_features_extractor.", "critic", "qf")
"""state-dict keys a member does not keep: it only acts"""


def check(value: Any, algo: str) -> int | None:
    """The entry's `ensemble` (None: a single model); UserError naming the valid range."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not 2 <= value <= ENSEMBLE_MAX:
        raise UserError(f"--hyperparams: ensemble must be an integer in [2, {ENSEMBLE_MAX}] (got {value!r})")
    if algo != "ppo":
        raise UserError(f"--hyperparams: ensemble: snapshot ensembles are of PPO runs (got --algo {algo})")
    return value


def write_members(run: Path, prefix: str, size: int, final_steps: int, rollout: int) -> list[int]:
    """Write run/members/ from run/checkpoints/: the `size` - 1 newest checkpoints at least `rollout` steps
    before `final_steps` (the final model, run/model.zip, is the ensemble's last member); their step counts,
    oldest first. UserError (nothing written) when the run holds too few."""
    import torch
    from stable_baselines3.common.save_util import load_from_zip_file

    chosen = [c for c in checkpoints(run) if c[0] <= final_steps - rollout][-(size - 1) :]
    if len(chosen) < size - 1:
        raise UserError(f"ensemble: {size} members need {size - 1} checkpoints before the final model ({run})")
    staging = run / (MEMBERS + ".new")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir()
    for steps, f, stats in chosen:
        _, params, _ = load_from_zip_file(f, device="cpu", print_system_info=False)
        actor = {k: v for k, v in params["policy"].items() if not k.startswith(_CRITIC)}
        torch.save(actor, staging / f"{prefix}_{steps}_steps.pt")
        shutil.copy2(stats, staging / stats.name)
    shutil.rmtree(run / MEMBERS, ignore_errors=True)
    staging.rename(run / MEMBERS)
    return [steps for steps, _, _ in chosen]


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


def load(run: Path, prefix: str, load_model: Any, final: Any, final_stats: Any, load_stats: Any) -> Ensemble:
    """The ensemble of the run folder `run` (checkpoint prefix `prefix`): each member of members/ (`load_model()`
    builds a model to take its actor weights, `load_stats(path)` reads its own statistics), then the final
    model `final` with its statistics `final_stats`."""
    import torch

    members = []
    files = (run / MEMBERS).glob(f"{prefix}_*_steps.pt")
    for steps, weights in sorted((int(f.name[len(prefix) + 1 : -len("_steps.pt")]), f) for f in files):
        model = load_model()
        try:
            missing, unexpected = model.policy.load_state_dict(torch.load(weights, weights_only=True), strict=False)
        except Exception as exc:  # a damaged or foreign file: all mean the same to the user
            raise UserError(f"--policy {run}: cannot load ensemble member {weights}: {exc}") from None
        if unexpected or any(not k.startswith(_CRITIC) for k in missing):
            raise UserError(f"--policy {run}: {weights} is not an actor of this model ({unexpected or missing})")
        stats = run / MEMBERS / f"{prefix}_vecnormalize_{steps}_steps.pkl"
        if not stats.is_file():
            raise UserError(f"--policy {run}: ensemble member {weights} has no statistics ({stats} not found)")
        try:
            members.append((model, load_stats(stats)))
        except Exception as exc:
            raise UserError(f"--policy {run}: cannot load {stats}: {exc}") from None
    if not members:
        raise UserError(f"--policy {run}: its config.yml asks for an ensemble, and {run / MEMBERS} holds no member")
    return Ensemble([*members, (final, final_stats)])
