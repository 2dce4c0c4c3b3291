"""TaskEnv: one Gymnasium Env class over any task (`spec.TaskSpec`); each registered env is a subclass."""

from __future__ import annotations

from typing import Any, ClassVar, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from orbit_gym._cache import announce_compile

from .actions import as_actions
from .kernel import reset_one, step_one
from .layout import (
    I_DRAG_DV,
    I_DV,
    I_REWARD,
    I_SLOT,
    I_SMA,
    I_TERMINATED,
    I_TIME,
    N_INFO,
    N_SIM,
    OK,
    S_LAST,
    TASK_SLOT,
)
from .scenario import check_options, draw_scenario
from .spec import BOOL_KEYS, ORBIT_KEEP, TaskSpec


def history_record(sim: NDArray[np.float64], info: NDArray[np.float64], error: int = I_SMA) -> NDArray[np.float64]:
    """One row of what the renderer draws: time, the task's error (info[error]: the sma error, or the slot
    error), delta-v, drag delta-v, position, applied thrust."""
    return np.concatenate(
        ([info[I_TIME], info[error], info[I_DV], info[I_DRAG_DV]], sim[0:3], sim[S_LAST : S_LAST + 3])
    )


def make_renderer(task: TaskSpec, config: Any, human: bool = False) -> Any:
    """The renderer of a task: the sma error against its band, or SlotKeep-v0's slot error against its window."""
    from orbit_gym.render import Renderer  # matplotlib is imported only here

    if task.task == TASK_SLOT:
        return Renderer(
            config.window_m,
            config.window_box_multiple,
            config.episode_days,
            human=human,
            error_title="slot error, positive ahead [m]",
            band_label="window",
        )
    return Renderer(config.band_m, config.box_multiple, config.episode_days, human=human)


def error_entry(task: TaskSpec) -> int:
    """The info entry the renderer draws as the task's error."""
    return I_SLOT if task.task == TASK_SLOT else I_SMA


class TaskEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """The env machinery every task shares; the subclass names its `task` and documents it."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 30}  # noqa: RUF012 (gymnasium's convention)
    task: ClassVar[TaskSpec] = ORBIT_KEEP

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode: must be None or one of {self.metadata['render_modes']} (got {render_mode!r})"
            )
        self.render_mode = render_mode
        self.config = self.task.config_class.from_kwargs(**kwargs)
        self._packed = self.task.pack(self.config)
        announce_compile("step_one", self._packed.full)
        p = self._packed
        self._cfg, self._table = p.cfg, p.table
        self.action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = spaces.Box(p.obs_low, p.obs_high, dtype=np.float32)
        self.max_episode_steps = p.horizon
        self._sim = np.zeros(N_SIM)
        self._eph = np.zeros(p.window)
        self._obs = np.zeros(p.n_obs, dtype=np.float32)
        self._info = np.zeros(N_INFO)
        self._keys = self.task.info_keys
        self._index = self.task.info_index
        self._bools = [k for k in self._keys if k in BOOL_KEYS]
        self._steps = 0
        self._has_reset = False
        self._history: list[NDArray[np.float64]] = []
        self._renderer: Any = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        pinned = check_options(self.config, options)  # before seeding: a rejected reset changes nothing
        super().reset(seed=seed)
        draws = draw_scenario(self.np_random, self.config, pinned)
        p = self._packed
        reset_one(
            self._sim,
            self._cfg,
            draws,
            self._table,
            self._eph,
            p.w_by_time,
            p.ao_shape,
            p.daily,
            self._obs,
            self._info,
            p.full,
        )
        self._steps = 0
        self._has_reset = True
        if self.render_mode is not None:
            self._history = [self._record()]
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), self._info_dict()

    def step(self, action: Any) -> tuple[NDArray[np.float32], SupportsFloat, bool, bool, dict[str, Any]]:
        if not self._has_reset:
            raise gym.error.ResetNeeded("Call reset() before step().")
        act = as_actions(action, (3,), check_finite=False)
        p = self._packed
        code = step_one(
            self._sim,
            act,
            self._cfg,
            self._table,
            self._eph,
            p.w_by_time,
            p.ao_shape,
            p.daily,
            self._obs,
            self._info,
            p.full,
        )
        if code != OK:
            raise ValueError(f"action: must be finite, got {action!r}; the state is unchanged")
        self._steps += 1
        if self.render_mode is not None:
            self._history.append(self._record())
            if self.render_mode == "human":
                self.render()
        truncated = self._steps >= self.max_episode_steps
        return (
            self._obs.copy(),
            float(self._info[I_REWARD]),
            bool(self._info[I_TERMINATED]),
            truncated,
            self._info_dict(),
        )

    def _info_dict(self) -> dict[str, Any]:
        info = dict(zip(self._keys, self._info[self._index].tolist(), strict=True))
        for k in self._bools:
            info[k] = info[k] > 0.5
        return info

    def _record(self) -> NDArray[np.float64]:
        return history_record(self._sim, self._info, error_entry(self.task))

    def render(self) -> NDArray[np.uint8] | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'.")
            return None
        if not self._history:
            raise gym.error.ResetNeeded("Call reset() before render().")
        if self._renderer is None:
            self._renderer = make_renderer(self.task, self.config, human=self.render_mode == "human")
        frame = self._renderer.draw(np.asarray(self._history))
        return frame if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None  # matplotlib figures do not pickle; a new one is made on demand
        return state
