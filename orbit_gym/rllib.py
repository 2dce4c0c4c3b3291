"""Ray RLlib bridge: every task as an RLlib env (the native vector env on each env runner), the station-keeping
metrics of a training run, the worker settings, and a trained module as a frozen policy.

    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from orbit_gym.rllib import OrbitMetrics, register_rllib_envs, runtime_env

    ray.init(runtime_env=runtime_env())          # NUMBA_NUM_THREADS=1 on every worker
    register_rllib_envs()                        # "OrbitKeep-v0", ... in RLlib's registry
    config = (
        PPOConfig()
        .environment("OrbitKeep-v0", env_config={"band_m": 300})     # env kwargs, as for gym.make
        .env_runners(num_envs_per_env_runner=64, gym_env_vectorize_mode="vector_entry_point")
        .callbacks(OrbitMetrics)
    )

With `gym_env_vectorize_mode="vector_entry_point"` an env runner steps all its
satellites in one kernel call (`TaskVectorEnv`); with "sync" it builds a
Gymnasium `SyncVectorEnv` of single envs (same physics, one call each).
RLlib resets env runner w with `seed + w`; here sub-env i of runner w starts
from seed `seed + w * num_envs + i`, so no two runners replay the same
scenarios (with RLlib's own convention, runner 2's sub-env i would repeat
runner 1's sub-env i + 1). ray[rllib] is imported when this module is.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium.vector import VectorEnv, VectorWrapper
from ray.rllib.callbacks.callbacks import RLlibCallback
from ray.rllib.core import DEFAULT_MODULE_ID
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.rl_module import RLModule
from ray.tune.registry import register_env

from orbit_gym import ENV_IDS
from orbit_gym._threading import THREADING_LAYER
from orbit_gym.envs import env_class, vector_env_class

WORKER_ENV_VARS = {"NUMBA_NUM_THREADS": "1", "NUMBA_THREADING_LAYER": THREADING_LAYER}
"""Set on every Ray worker unless the user set them: each env runner is one process on one CPU, and numba's
threads would fight torch's and the other runners' (the native env sampled below "sync" without this)."""

METRICS = ("time_in_band", "delta_v_mps", "drag_delta_v_mps", "env_return")
"""what `OrbitMetrics` logs of each finished episode, under `orbit/` in the env runners' results"""
WINDOW = 100
"""at most this many episodes in each mean (RLlib's own episode window)"""


def runtime_env(ship_package: bool = False, base: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """A Ray `runtime_env` with `WORKER_ENV_VARS` (the caller's own values win), and with `ship_package` the
    orbit_gym package itself in `py_modules` (for nodes where it is not installed; its dependencies must be)."""
    env = dict(base or {})
    env_vars = {k: os.environ.get(k, v) for k, v in WORKER_ENV_VARS.items()}
    env["env_vars"] = {**env_vars, **dict(env.get("env_vars") or {})}
    if ship_package:
        import orbit_gym

        env["py_modules"] = [*env.get("py_modules", []), str(Path(orbit_gym.__file__).parent)]
    return env


class _SpreadSeeds(VectorWrapper):
    """Reset seed `seed` of env runner `worker` -> `seed - worker + worker * num_envs` (sub-env i adds i)."""

    def __init__(self, env: VectorEnv, worker: int) -> None:
        super().__init__(env)
        self._worker = worker

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None) -> Any:
        if isinstance(seed, int):
            seed = seed - self._worker + self._worker * self.num_envs
        inner: Any = self.env  # gymnasium types VectorEnv.reset's seed as int only; ours takes a list as well
        return inner.reset(seed=seed, options=options)


def make_env(env_id: str, config: Mapping[str, Any]) -> gym.Env[Any, Any] | VectorEnv:
    """RLlib's env creator of task `env_id`: `config` is its EnvContext (the env kwargs; RLlib adds `num_envs`
    when it asks for a vector env). Bad kwargs raise the env config's ValueError."""
    kwargs = dict(config)
    num_envs = kwargs.pop("num_envs", None)
    if num_envs is None:  # "sync" / "async" vectorisation: one satellite per env
        return env_class(env_id)(**kwargs)
    worker = int(getattr(config, "worker_index", 0) or 0)
    return _SpreadSeeds(vector_env_class(env_id)(int(num_envs), **kwargs), worker)


def register_rllib_envs() -> None:
    """Register every task id with RLlib (`tune.register_env`): `config.environment("SlotKeep-v0")` then
    builds orbit_gym's env on every env runner, which needs no `import orbit_gym` of its own."""
    for env_id in ENV_IDS:
        register_env(env_id, functools.partial(make_env, env_id))


class OrbitMetrics(RLlibCallback):  # type: ignore[misc]
    """Per finished episode: time in band, delta-v spent, drag delta-v and the env's own summed reward (its
    reward terms, `reward_*` of the info). RLlib reports their means over the episodes that finished in a
    training iteration (at most the last `WINDOW`; NaN when none did) under `env_runners/orbit/<name>`, as it
    reports `episode_return_mean` (the SB3 path's `orbit/` metrics)."""

    def on_episode_step(self, *, episode: Any, **kwargs: Any) -> None:
        info = episode.get_infos(-1)
        data = episode.custom_data  # carried over when RLlib cuts an episode between samples
        data["steps"] = data.get("steps", 0) + 1
        data["in_band"] = data.get("in_band", 0.0) + float(info["in_band"] if "in_band" in info else 0.0)
        data["env_return"] = data.get("env_return", 0.0) + sum(
            float(v) for k, v in info.items() if k.startswith("reward_")
        )

    def on_episode_end(self, *, episode: Any, metrics_logger: Any = None, **kwargs: Any) -> None:
        if metrics_logger is None:
            return
        info, data = episode.get_infos(-1), episode.custom_data
        values = {
            "time_in_band": data.get("in_band", 0.0) / max(data.get("steps", 0), 1),
            "delta_v_mps": float(info.get("delta_v_mps", np.nan)),
            "drag_delta_v_mps": float(info.get("drag_delta_v_mps", np.nan)),
            "env_return": data.get("env_return", 0.0),
        }
        for name, value in values.items():
            metrics_logger.log_value(("orbit", name), value, reduce="mean", window=WINDOW)


class RLlibPolicy:
    """A trained RLlib module, frozen, behind Stable-Baselines3's `predict` (what agents/evaluate.py calls).

    The action is RLlib's own: the module's inference distribution (its mean with `deterministic`), clipped to
    the action space as RLlib's env runner clips it.
    """

    def __init__(self, module: RLModule) -> None:
        self.module = module
        self.action_space = module.action_space
        self.observation_space = module.observation_space
        self._dist = module.get_inference_action_dist_cls()

    @classmethod
    def load(cls, checkpoint: str | Path) -> RLlibPolicy:
        """The default module of an Algorithm checkpoint folder (`Algorithm.save_to_path`'s)."""
        path = Path(checkpoint) / "learner_group" / "learner" / "rl_module" / DEFAULT_MODULE_ID
        if not path.is_dir():
            raise ValueError(f"checkpoint: {checkpoint} holds no RLlib module ({path} not found)")
        module = RLModule.from_checkpoint(str(path.resolve()))  # pyarrow reads only absolute paths
        module.eval()
        return cls(module)

    def predict(
        self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, Any]:
        with torch.no_grad():
            out = self.module.forward_inference({Columns.OBS: torch.as_tensor(np.asarray(obs, dtype=np.float32))})
            dist = self._dist.from_logits(out[Columns.ACTION_DIST_INPUTS])
            if deterministic:
                dist = dist.to_deterministic()
            action = dist.sample().numpy()
        space = self.action_space
        return np.clip(action, space.low, space.high).astype(np.float32), state


__all__ = [
    "METRICS",
    "WORKER_ENV_VARS",
    "OrbitMetrics",
    "RLlibPolicy",
    "make_env",
    "register_rllib_envs",
    "runtime_env",
]
