"""Shared helpers for the env tests."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

import orbit_gym  # noqa: F401  (registers OrbitKeep-v0)

CONTRACT_INFO_KEYS = (
    "sma_error_m",
    "altitude_m",
    "in_band",
    "delta_v_mps",
    "drag_delta_v_mps",
    "propellant_kg",
    "sim_time_s",
)
NOMINAL = {"density_scale": 1.0, "sma_offset_m": 0.0, "eccentricity": 0.0}
ZERO = np.zeros(3, dtype=np.float32)


def make(**kwargs: Any) -> gym.Env:
    return gym.make("OrbitKeep-v0", **kwargs)


def rollout(env: gym.Env, actions: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray, list[dict[str, Any]]]:
    """Observations (including the reset one), rewards and infos of `actions` from reset(seed)."""
    obs, info = env.reset(seed=seed)
    observations, rewards, infos = [obs], [], [info]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        observations.append(obs)
        rewards.append(reward)
        infos.append(info)
        if terminated or truncated:
            obs, info = env.reset()
            observations.append(obs)
    return np.array(observations), np.array(rewards), infos


def all_finite(obs: Any, reward: Any, info: dict[str, Any]) -> bool:
    """Whether the observation, the reward and every info value (not the `_key` masks) are finite."""
    values = [np.asarray(obs, dtype=np.float64), np.asarray(reward, dtype=np.float64)]
    values += [np.asarray(v, dtype=np.float64) for k, v in info.items() if not k.startswith("_")]
    return all(bool(np.all(np.isfinite(v))) for v in values)


def lock_step_actions(steps: int, n: int) -> np.ndarray:
    """Env 0 burns prograde (terminates), 1 coasts (truncates), 2 random, 3 burns retrograde (terminates)."""
    rng = np.random.default_rng(1)
    a = np.zeros((steps, n, 3), dtype=np.float32)
    a[:, 0, 1] = 1.0
    a[:, 2] = rng.uniform(-1, 1, (steps, 3))
    a[:, 3, 1] = -1.0
    return a
