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

`SharedPolicyVecEnv` is parameter sharing for a PettingZoo ParallelEnv (`orbit_gym.multiagent`): every
agent of every copy is one sub-env, so one SB3 policy acts for all of them and learns from all their
steps (Gupta, Egorov & Kochenderfer 2017; Terry et al. 2020, arXiv 2005.13625), with no SuperSuit layer.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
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
        return _indices(indices, self.num_envs)


class SharedPolicyVecEnv(VecEnv):
    """SB3 VecEnv of every agent of `n_envs` PettingZoo ParallelEnvs made by `make_env` (parameter sharing).

    Sub-env e * A + k is agent k (of `possible_agents`, A of them) of copy e. The agents must share one
    observation and one action space and end their episodes together (as `orbit_gym.multiagent`'s do);
    a copy whose episode ended is reset at once, its last observation in `infos[i]["terminal_observation"]`
    as SB3 expects. Copy e is reset with the seed of its first sub-env (`seed(s)`: s + e * A), then unseeded.
    """

    def __init__(self, make_env: Callable[[], Any], n_envs: int = 1) -> None:
        if n_envs < 1:
            raise ValueError(f"n_envs: must be at least 1 (got {n_envs!r})")
        self.envs = [make_env() for _ in range(n_envs)]
        self.agents = list(self.envs[0].possible_agents)
        first = self.agents[0]
        obs_space, act_space = self.envs[0].observation_space(first), self.envs[0].action_space(first)
        for agent in self.agents:
            if self.envs[0].observation_space(agent) != obs_space or self.envs[0].action_space(agent) != act_space:
                raise ValueError(f"make_env: agent {agent!r}'s spaces differ from {first!r}'s; one policy needs one")
        self.n_agents = len(self.agents)
        super().__init__(n_envs * self.n_agents, obs_space, act_space)
        self.render_mode = None
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        out = []
        self.reset_infos = []
        for e, env in enumerate(self.envs):
            seed = self._seeds[e * self.n_agents]
            obs, infos = env.reset(seed=seed, options=self._options[e * self.n_agents] or None)
            out.append(self._stack(obs))
            self.reset_infos += [dict(infos[a]) for a in self.agents]
        self._reset_seeds()
        self._reset_options()
        return np.concatenate(out)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        assert self._actions is not None, "step_async first"
        acts = self._actions.reshape(len(self.envs), self.n_agents, *self.action_space.shape)  # type: ignore[misc]
        obs_out, rewards, dones, infos_out = [], [], [], []
        for e, env in enumerate(self.envs):
            obs, rew, term, trunc, infos = env.step({a: acts[e, k] for k, a in enumerate(self.agents)})
            ended = [term[a] or trunc[a] for a in self.agents]
            if any(ended) and not all(ended):
                raise RuntimeError("SharedPolicyVecEnv: the agents of one env must end their episodes together")
            stacked = self._stack(obs)
            step_infos = [dict(infos[a]) for a in self.agents]
            if all(ended):
                for k, a in enumerate(self.agents):
                    step_infos[k]["terminal_observation"] = stacked[k]
                    step_infos[k]["TimeLimit.truncated"] = bool(trunc[a] and not term[a])
                new_obs, new_infos = env.reset()
                stacked = self._stack(new_obs)
                self.reset_infos[e * self.n_agents : (e + 1) * self.n_agents] = [
                    dict(new_infos[a]) for a in self.agents
                ]
            obs_out.append(stacked)
            rewards += [rew[a] for a in self.agents]
            dones += [all(ended)] * self.n_agents
            infos_out += step_infos
        return np.concatenate(obs_out), np.asarray(rewards, np.float32), np.asarray(dones, np.bool_), infos_out

    def _stack(self, obs: Mapping[str, Any]) -> np.ndarray:
        return np.stack([np.asarray(obs[a], dtype=self.observation_space.dtype) for a in self.agents])

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of each selected sub-env's copy."""
        return [getattr(self.envs[i // self.n_agents], attr_name) for i in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for e in sorted({i // self.n_agents for i in self._indices(indices)}):
            setattr(self.envs[e], attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Calls the method of each selected sub-env's copy (once per sub-env)."""
        return [
            getattr(self.envs[i // self.n_agents], method_name)(*method_args, **method_kwargs)
            for i in self._indices(indices)
        ]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        return _indices(indices, self.num_envs)


def _indices(indices: VecEnvIndices, n: int) -> list[int]:
    """SB3's `indices` argument (None: all `n`, an int, or an iterable) as a list."""
    if indices is None:
        return list(range(n))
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


__all__ = ["OrbitKeepSB3VecEnv", "SharedPolicyVecEnv", "make_sb3_vec_env"]
