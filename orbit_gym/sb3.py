"""Stable-Baselines3 bridge: an SB3 `VecEnv` over the native OrbitKeep vector env.

    from orbit_gym.sb3 import make_sb3_vec_env
    venv = make_sb3_vec_env("OrbitKeep-v0", 16, seed=0)   # VecMonitor(OrbitKeepSB3VecEnv); any task id
    venv = VecNormalize(venv)                             # optional
    PPO("MlpPolicy", venv).learn(100_000)

Sub-env i is `gym.make(env_id)` seeded `seed + i`, as with SB3's
`DummyVecEnv`, and gives what `DummyVecEnv` gives: float32 rewards, `dones`,
`infos[i]["terminal_observation"]` and `infos[i]["TimeLimit.truncated"]`,
automatic resets. `wrappers=[{"name": "history", "k": 4}, ...]` puts the sub-envs behind
`orbit_gym.wrappers` (the same augmenters as `orbit_gym.wrappers.wrap` over a single env, tested in
lock-step). stable-baselines3 is imported when this module is.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv, VecMonitor
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvStepReturn

from orbit_gym.envs import vector_env_class


class OrbitKeepSB3VecEnv(VecEnv):
    """SB3 VecEnv of `num_envs` satellites of task `env_id` (one kernel call a step); kwargs go to its vector env."""

    def __init__(
        self,
        num_envs: int = 16,
        *,
        env_id: str = "OrbitKeep-v0",
        wrappers: Sequence[Mapping[str, Any]] | None = None,
        **kwargs: Any,
    ) -> None:
        kwargs.pop("autoreset_mode", None)
        self.env_id = env_id
        self.venv = vector_env_class(env_id)(num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs)
        self.wrappers = [dict(w) for w in wrappers or []]
        self._stepper: Any = self.venv
        if self.wrappers:
            from orbit_gym.wrappers import AugmentVector

            try:
                self._stepper = AugmentVector(self.venv, self.wrappers)
            except ValueError:
                self.venv.close()
                raise
        super().__init__(num_envs, self._stepper.single_observation_space, self._stepper.single_action_space)
        self.render_mode = self.venv.render_mode
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Reset every sub-env with the seeds of `seed()` and the options of `set_options()` (used once)."""
        seeds = list(self._seeds)
        options = [dict(o) if o else {} for o in self._options]
        if all(o == options[0] for o in options):
            obs, infos = self._stepper.reset(seed=seeds, options=options[0])
        else:  # per-env options: reset the sub-envs one by one
            for i, opts in enumerate(options):
                mask = np.zeros(self.num_envs, dtype=np.bool_)
                mask[i] = True
                obs, infos = self._stepper.reset(seed=seeds, options={**opts, "reset_mask": mask})
            infos = self.venv._infos(self.venv._all)
        self.reset_infos = _split(infos, self.num_envs, self.venv.task.info_keys)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, terminated, truncated, infos = self._stepper.step(self._actions)
        dones = terminated | truncated
        final_info = infos.get("final_info", {})
        keys = self.venv.task.info_keys
        step_infos = _split(final_info, self.num_envs, keys) if dones.any() else []
        current = _split(infos, self.num_envs, keys)
        out: list[dict[str, Any]] = []
        for i in range(self.num_envs):
            if dones[i]:
                info = step_infos[i]
                info["terminal_observation"] = infos["final_obs"][i]
                self.reset_infos[i] = current[i]
            else:
                info = current[i]
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            out.append(info)
        return obs, rewards.astype(np.float32), dones, out

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of the (shared) vector env or its config, once per selected sub-env."""
        source = self.venv.config if hasattr(self.venv.config, attr_name) else self.venv
        return [getattr(source, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        raise AttributeError(f"set_attr: the sub-envs share one scenario; build a new env to change {attr_name!r}")

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Calls a method of the vector env once and gives its result to each selected sub-env."""
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def get_images(self) -> Sequence[np.ndarray | None]:
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices) if isinstance(indices, Iterable) else [int(indices)]


def _split(infos: dict[str, Any], n: int, keys: Sequence[str]) -> list[dict[str, Any]]:
    """A Gymnasium vector info dict (arrays + `_key` masks) as SB3's list of per-env dicts."""
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    for key in keys:
        if key in infos:
            values, mask = infos[key].tolist(), infos[f"_{key}"]
            for i in np.flatnonzero(mask):
                out[i][key] = values[i]
    return out


def make_sb3_vec_env(
    env_id: str | int = "OrbitKeep-v0",
    num_envs: int | None = None,
    seed: int | None = None,
    *,
    monitor: bool = True,
    **kwargs: Any,
) -> VecEnv:
    """The bridge over task `env_id` with `num_envs` (16) sub-envs, seeded (sub-env i with seed + i), wrapped in
    `VecMonitor` (episode returns and lengths). `make_sb3_vec_env(16, seed=0)` (a count first) means OrbitKeep-v0.

    Ready for `VecNormalize` and PPO; kwargs are the task's scenario parameters (and `max_episode_steps`).
    """
    task, count = env_id, num_envs
    if not isinstance(env_id, str):  # make_sb3_vec_env(16, seed=0): a count first means OrbitKeep-v0
        if num_envs is not None:
            raise ValueError("make_sb3_vec_env: pass the env id first: make_sb3_vec_env(env_id, num_envs, seed)")
        task, count = "OrbitKeep-v0", env_id
    venv: VecEnv = OrbitKeepSB3VecEnv(16 if count is None else count, env_id=str(task), **kwargs)
    if seed is not None:
        venv.seed(seed)
    return VecMonitor(venv) if monitor else venv


__all__ = ["OrbitKeepSB3VecEnv", "make_sb3_vec_env"]
