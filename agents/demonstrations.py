"""A policy started from demonstrations: behaviour cloning of a classical law, then RL fine-tuning.

An entrant's hyperparameter entry may hold

    demonstrations: {law: mpc, steps: 300000, epochs: 20, batch_size: 2048, learning_rate: 0.001}

and `agents/train.py` then, before PPO's first update, (1) flies the law on its own episodes (seeds
DEMO_SEED + 100 x run seed + i, away from the training, evaluation, tuning and held-out seeds) through the
run's wrappers, (2) feeds what it saw to the run's VecNormalize exactly as training would (its own
`obs_rms.update` and `_update_reward`), and (3) fits the policy's mean action to the law's action and its
value head to the law's discounted return-to-go (normalised rewards, the run's gamma), by mean squared error
on minibatches. The law runs on the observation alone, as it does on its own. This is the "short supervised
loop on SB3's policy" of behaviour cloning (Pomerleau 1991; Ross et al. 2011 name its drift under the
learner's own states, which the RL phase then meets); the value fit keeps PPO's first advantages from
undoing the clone (Hester et al. 2018 pre-train both for the same reason).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from runs import UserError

DEMO_SEED = 20_000
"""the demonstration episodes' seeds start here (training: seed + i, evaluation: seed + 10000 + i)"""
DEFAULTS: dict[str, Any] = {"steps": 300_000, "epochs": 20, "batch_size": 2048, "learning_rate": 1e-3}
"""a `demonstrations` entry's settings besides `law`"""
_TAIL = 500
"""steps at the end of an unfinished episode whose return-to-go is cut short: left out of the value fit"""


@dataclass
class Demonstrations:
    """What the law did: normalised policy observations (T, n, d), its actions (T, n, a) and the value targets
    (T, n), with a mask of the steps whose return-to-go is whole (T, n)."""

    obs: np.ndarray
    actions: np.ndarray
    returns: np.ndarray
    whole: np.ndarray
    episode_return: float


def check(spec: Any, env_id: str, wrappers: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The hyperparameter entry's `demonstrations` mapping with its defaults, checked (UserError naming the bad
    field); None when the entry has none."""
    from orbit_gym.controllers import CONTROLLERS
    from orbit_gym.wrappers import WRAPPERS, Augmenter

    if spec is None:
        return None
    if not isinstance(spec, dict) or "law" not in spec:
        raise UserError(f"--hyperparams: demonstrations must be a mapping with a law (got {spec!r})")
    unknown = set(spec) - {"law", *DEFAULTS}
    if unknown:
        valid = ", ".join(["law", *DEFAULTS])
        raise UserError(f"--hyperparams: demonstrations: unknown fields {sorted(unknown)} (valid: {valid})")
    law = spec["law"]
    if law not in CONTROLLERS or env_id not in CONTROLLERS[law].tasks:
        valid = [name for name, cls in CONTROLLERS.items() if env_id in cls.tasks]
        names = ", ".join(valid)
        raise UserError(f"--hyperparams: demonstrations: law must be one of {names} for {env_id} (got {law!r})")
    acting = [str(w["name"]) for w in wrappers if WRAPPERS[str(w["name"])].action is not Augmenter.action]
    if acting:  # residual (a correction), along_track (one entry): the policy's action is not the law's command
        raise UserError(
            f"--hyperparams: demonstrations: the law's command is not the policy's action behind {acting[0]}"
        )
    out = {"law": str(law), **DEFAULTS, **{k: v for k, v in spec.items() if k != "law"}}
    for name in ("steps", "epochs", "batch_size"):
        if not isinstance(out[name], int) or out[name] < 1:
            raise UserError(f"--hyperparams: demonstrations: {name} must be an integer >= 1 (got {out[name]!r})")
    if not 0.0 < float(out["learning_rate"]) <= 1.0:
        rate = out["learning_rate"]
        raise UserError(f"--hyperparams: demonstrations: learning_rate must be in (0, 1] (got {rate!r})")
    return out


def collect(spec: dict[str, Any], config: dict[str, Any], normalizer: Any, n_envs: int) -> Demonstrations:
    """Fly `spec["law"]` for spec["steps"] steps on n_envs episodes side by side, through the run's wrappers;
    `normalizer` (the run's VecNormalize, or None) learns its statistics from them."""
    from gymnasium.vector import AutoresetMode

    from orbit_gym.controllers import CONTROLLERS
    from orbit_gym.envs import vector_env_class
    from orbit_gym.wrappers import augmenter

    env_id, wrappers, gamma = config["env_id"], config.get("wrappers") or [], float(config["hyperparams"]["gamma"])
    env = vector_env_class(env_id)(n_envs, autoreset_mode=AutoresetMode.SAME_STEP, **config["env_kwargs"])
    augment = augmenter(wrappers, env.single_observation_space, env_id) if wrappers else None
    law = CONTROLLERS[spec["law"]]()
    steps = -(-int(spec["steps"]) // n_envs)
    raw, _ = env.reset(seed=DEMO_SEED + 100 * int(config["seed"]))
    starts = np.ones(n_envs, dtype=bool)
    state = None
    obs_seen, actions_seen = [], []
    rewards = np.zeros((steps, n_envs))
    dones = np.zeros((steps, n_envs), dtype=bool)
    for t in range(steps):
        action, state = law.act(raw, state, starts)
        obs = raw if augment is None else augment.step(raw, starts)
        obs_seen.append(np.asarray(obs, dtype=np.float32))
        actions_seen.append(np.asarray(action, dtype=np.float32))
        raw, rewards[t], terminated, truncated, _ = env.step(action)
        dones[t] = starts = terminated | truncated
    env.close()
    obs_all = np.stack(obs_seen)
    if normalizer is not None:
        normalizer.obs_rms.update(obs_all.reshape(-1, obs_all.shape[-1]))
        for t in range(steps):  # the reward statistics as VecNormalize.step_wait builds them
            normalizer._update_reward(rewards[t])
            normalizer.returns[dones[t]] = 0.0
        obs_all = normalizer.normalize_obs(obs_all)
        scaled = normalizer.normalize_reward(rewards)
    else:
        scaled = rewards
    returns = np.zeros_like(scaled)
    following = np.zeros(n_envs)
    for t in range(steps - 1, -1, -1):
        following = scaled[t] + gamma * np.where(dones[t], 0.0, following)
        returns[t] = following
    # an unfinished episode's return-to-go is cut short at the collection's end: its last _TAIL steps stay out
    ended_at = np.where(dones.any(axis=0), steps - 1 - np.argmax(dones[::-1], axis=0), -1)
    whole = (np.arange(steps)[:, None] <= ended_at) | (np.arange(steps)[:, None] < steps - _TAIL)
    episode_returns, running = [], np.zeros(n_envs)
    for t in range(steps):
        running += rewards[t]
        episode_returns += running[dones[t]].tolist()
        running[dones[t]] = 0.0
    return Demonstrations(
        obs=obs_all.astype(np.float32),
        actions=np.stack(actions_seen),
        returns=returns.astype(np.float32),
        whole=whole,
        episode_return=float(np.mean(episode_returns)) if episode_returns else float("nan"),
    )


def clone(model: Any, demos: Demonstrations, spec: dict[str, Any], seed: int) -> list[str]:
    """Fit `model.policy` (an SB3 ActorCriticPolicy) to the demonstrations; one line per epoch."""
    import torch

    policy = model.policy
    obs = torch.as_tensor(demos.obs.reshape(-1, demos.obs.shape[-1]))
    act = torch.as_tensor(demos.actions.reshape(-1, demos.actions.shape[-1]))
    ret = torch.as_tensor(demos.returns.reshape(-1))
    whole = torch.as_tensor(demos.whole.reshape(-1).astype(np.float32))
    optimizer = torch.optim.Adam(policy.parameters(), lr=float(spec["learning_rate"]))
    generator = torch.Generator().manual_seed(seed)
    batch, lines = int(spec["batch_size"]), []
    policy.set_training_mode(True)
    for epoch in range(int(spec["epochs"])):
        order = torch.randperm(len(obs), generator=generator)
        sums = np.zeros(2)
        for start in range(0, len(obs), batch):
            idx = order[start : start + batch]
            mean = policy.get_distribution(obs[idx]).distribution.mean
            values = policy.predict_values(obs[idx]).flatten()
            action_loss = ((mean - act[idx]) ** 2).sum(dim=1).mean()
            value_loss = (whole[idx] * (values - ret[idx]) ** 2).sum() / whole[idx].sum().clamp(min=1.0)
            optimizer.zero_grad()
            (action_loss + value_loss).backward()
            torch.nn.utils.clip_grad_norm_(policy.parameters(), 1.0)
            optimizer.step()
            sums += [action_loss.item() * len(idx), value_loss.item() * len(idx)]
        mse = sums / len(obs)
        lines.append(f"cloning epoch {epoch + 1}: action mse {mse[0]:.4f}, value mse {mse[1]:.4f}")
    policy.set_training_mode(False)
    return lines


def start_from_demonstrations(model: Any, train_env: Any, config: dict[str, Any]) -> None:
    """Collect the run's demonstrations and clone them into `model` (train.py calls this for a new run)."""
    from stable_baselines3.common.vec_env import VecNormalize

    spec = config["demonstrations"]
    started = time.time()
    normalizer = train_env if isinstance(train_env, VecNormalize) else None
    demos = collect(spec, config, normalizer, int(config["hyperparams"]["n_envs"]))
    print(
        f"demonstrations: {spec['law']} flew {demos.actions.shape[0] * demos.actions.shape[1]:,} steps "
        f"(mean episode return {demos.episode_return:.1f}) in {time.time() - started:.0f} s",
        flush=True,
    )
    for line in clone(model, demos, spec, int(config["seed"])):
        print(line, flush=True)
    print(f"demonstrations: cloned in {time.time() - started:.0f} s in all", flush=True)
