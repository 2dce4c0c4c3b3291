"""TaskVectorEnv: N satellites of any task stepped by one batched kernel call; OrbitKeepVectorEnv is OrbitKeep-v0's."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from orbit_gym._cache import announce_compile
from orbit_gym._threading import PARALLEL_LOCK, run_parallel

from .actions import as_actions
from .env import error_entry, history_record, make_renderer
from .kernel import evaluations_per_step, reset_rows, step_batch
from .layout import I_REWARD, I_TERMINATED, N_DRAWS, N_INFO, N_SIM, S_EPOCH
from .scenario import Pinned, check_options, draw_scenario
from .spec import BOOL_KEYS, ORBIT_KEEP, TaskSpec


class TaskVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """`num_envs` independent satellites of the subclass's `task` in one batched numba kernel.

    Sub-env i behaves exactly as `gym.make(task id)` seeded with `seed + i` (the convention of Gymnasium's
    `SyncVectorEnv` and
    SB3's `DummyVecEnv`): same kernels, same draws from its own generator, same
    observations, rewards, terminations and truncations, bit for bit.

    Args:
        num_envs: number of satellites (>= 1).
        max_episode_steps: None (the env's own horizon, episode_days of
            decisions), or a step count that ends episodes earlier, as
            `gym.make(..., max_episode_steps=...)`'s TimeLimit does.
        autoreset_mode: `AutoresetMode.NEXT_STEP` (default: a finished sub-env
            is reset on the next `step`, whose action for it is ignored) or
            `AutoresetMode.SAME_STEP` (reset at once; `infos["final_obs"]` and
            `infos["final_info"]` hold the last observation and info).
        render_mode: None or "rgb_array" (`render()` returns one frame per sub-env).
        **kwargs: the task's scenario parameters, as for the single env.

    Infos are a dict of arrays with `_key` masks, as Gymnasium's vector envs give them.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}  # noqa: RUF012
    task: ClassVar[TaskSpec] = ORBIT_KEEP

    def __init__(
        self,
        num_envs: int = 1,
        *,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        if not _is_count(num_envs):
            raise ValueError(f"num_envs: must be an integer >= 1 (got {num_envs!r})")
        mode = _autoreset_mode(autoreset_mode)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: must be None or 'rgb_array' for the vector env (got {render_mode!r})")
        self.config = self.task.config_class.from_kwargs(**kwargs)
        self._packed = p = self.task.pack(self.config)
        announce_compile("step_batch", self._packed.full)
        self._cfg, self._table = p.cfg, p.table
        self._parallel = run_parallel(int(num_envs), evaluations_per_step(self._cfg))
        if max_episode_steps is not None and (
            isinstance(max_episode_steps, bool)
            or not isinstance(max_episode_steps, int | np.integer)
            or max_episode_steps < 1
        ):
            raise ValueError(f"max_episode_steps: must be None or an integer >= 1 (got {max_episode_steps!r})")
        self.max_episode_steps = p.horizon if max_episode_steps is None else min(int(max_episode_steps), p.horizon)

        n = int(num_envs)
        self.num_envs = n
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "autoreset_mode": mode}
        self.autoreset_mode = mode
        self.single_action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.single_observation_space = spaces.Box(p.obs_low, p.obs_high, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)

        self._sim = np.zeros((n, N_SIM))
        self._obs = np.zeros((n, p.n_obs), dtype=np.float32)
        self._eph = np.zeros((n, *p.window))
        self._keys = self.task.info_keys
        self._index = self.task.info_index
        self._info = np.zeros((n, N_INFO))
        self._steps = np.zeros(n, dtype=np.int64)
        self._autoreset = np.zeros(n, dtype=np.bool_)
        self._all = np.ones(n, dtype=np.bool_)
        self._rngs: list[np.random.Generator | None] = [None] * n
        self._has_reset = False
        self._histories: list[list[NDArray[np.float64]]] = [[] for _ in range(n)] if render_mode else []
        self._renderers: list[Any] = []

    @property
    def episode_epochs(self) -> NDArray[np.float64]:
        """Each sub-env's episode start [s since J2000 UTC] (UTC midnight of its start date; 0 without a calendar)."""
        return self._sim[:, S_EPOCH].copy()

    # --- reset and step -----------------------------------------------------------------

    def reset(
        self, *, seed: int | Sequence[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Reset every sub-env (or those in `options["reset_mask"]`); sub-env i takes seed + i."""
        n = self.num_envs
        # Everything is checked before a generator is touched: a rejected reset changes nothing.
        pinned = check_options(self.config, options, ignore=("reset_mask",))
        mask = options.get("reset_mask") if options is not None else None
        if mask is None:
            mask = self._all
        elif not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (n,) and mask.any()):
            raise ValueError(f"options['reset_mask']: must be a bool array of shape ({n},) with a True value")
        if seed is None:
            seeds: Sequence[int | None] = [None] * n
        elif isinstance(seed, int | np.integer) and not isinstance(seed, bool | np.bool_):
            seeds = [int(seed) + i for i in range(n)]
        else:
            if isinstance(seed, str | bytes | bool | np.bool_) or not hasattr(seed, "__len__"):
                raise ValueError(f"seed: must be None, an int or a list of num_envs = {n} seeds (got {seed!r})")
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed: a list of seeds must have num_envs = {n} entries (got {len(seeds)})")
        rows = np.flatnonzero(mask)
        rngs = {i: seeding.np_random(seeds[i])[0] for i in rows.tolist() if seeds[i] is not None}
        for i in rows.tolist():  # seeded after every seed was accepted by seeding.np_random
            if i in rngs:
                self._rngs[i] = rngs[i]
            elif self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(None)
        self._reset_rows(rows, pinned)
        self._autoreset[rows] = False
        self._has_reset = True
        return self._obs.copy(), self._infos(mask)

    def step(
        self, actions: Any
    ) -> tuple[NDArray[np.float32], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]]:
        if not self._has_reset:
            raise RuntimeError("Call reset() before step().")
        a = as_actions(actions, (self.num_envs, 3), "actions")
        next_step = self.autoreset_mode == AutoresetMode.NEXT_STEP
        restarting = self._autoreset  # only NEXT_STEP ever sets it: sub-envs that finished last step
        active = ~restarting
        p = self._packed
        with PARALLEL_LOCK:
            step_batch(
                self._sim,
                a,
                active,
                self._cfg,
                self._table,
                self._eph,
                p.w_by_time,
                p.ao_shape,
                p.daily,
                self._obs,
                self._info,
                self._parallel,
                p.full,
            )
        self._steps += active
        rewards = np.where(active, self._info[:, I_REWARD], 0.0)
        terminated = active & (self._info[:, I_TERMINATED] > 0.5)
        truncated = active & (self._steps >= self.max_episode_steps)
        if self.render_mode:
            self._record(np.flatnonzero(active))
        done = terminated | truncated
        infos: dict[str, Any] = {}
        if next_step:
            if restarting.any():
                self._reset_rows(np.flatnonzero(restarting), {})
            self._autoreset = done
        elif done.any():
            infos["final_obs"] = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                infos["final_obs"][i] = self._obs[i].copy()
            infos["_final_obs"] = done.copy()
            infos["final_info"] = self._infos(done)
            infos["_final_info"] = done.copy()
            self._reset_rows(np.flatnonzero(done), {})
        infos.update(self._infos(self._all))
        return self._obs.copy(), rewards, terminated, truncated, infos

    def _reset_rows(self, rows: NDArray[np.int64], pinned: Pinned) -> None:
        draws = np.empty((len(rows), N_DRAWS))
        for k, i in enumerate(rows):
            draws[k] = draw_scenario(self._rngs[i], self.config, pinned)  # type: ignore[arg-type]
        p = self._packed
        reset_rows(
            self._sim,
            rows.astype(np.int64),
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
        self._steps[rows] = 0
        if self.render_mode:
            for i in rows:
                self._histories[i] = []
            self._record(rows)

    def _infos(self, mask: NDArray[np.bool_]) -> dict[str, Any]:
        """Dict of arrays with `_key` masks (zeros outside the mask, as SyncVectorEnv gives them)."""
        values = np.where(mask[:, None], self._info[:, self._index], 0.0).T
        masks = np.repeat(mask[None], len(self._keys), axis=0)
        infos: dict[str, Any] = {}
        for j, key in enumerate(self._keys):
            infos[key] = values[j] > 0.5 if key in BOOL_KEYS else values[j]
            infos[f"_{key}"] = masks[j]
        return infos

    # --- rendering ----------------------------------------------------------------------

    def _record(self, rows: NDArray[np.int64]) -> None:
        for i in rows:
            self._histories[i].append(history_record(self._sim[i], self._info[i], error_entry(self.task)))

    def render(self) -> tuple[NDArray[np.uint8], ...] | None:
        """One rgb frame per sub-env (render_mode="rgb_array"), else None."""
        if self.render_mode is None:
            return None
        while len(self._renderers) < self.num_envs:
            self._renderers.append(make_renderer(self.task, self.config))
        return tuple(r.draw(np.asarray(h)) for r, h in zip(self._renderers, self._histories, strict=True))

    def close_extras(self, **kwargs: Any) -> None:
        # getattr: VectorEnv.__del__ closes an env whose __init__ raised before it had renderers
        for r in getattr(self, "_renderers", ()):
            r.close()
        self._renderers = []


class OrbitKeepVectorEnv(TaskVectorEnv):
    """`num_envs` independent OrbitKeep-v0 satellites in one batched numba kernel (see `TaskVectorEnv`)."""

    task = ORBIT_KEEP


def _autoreset_mode(mode: AutoresetMode | str) -> AutoresetMode:
    """An AutoresetMode from itself or its name / value ("next_step", "SameStep", ...)."""
    if isinstance(mode, str):
        names = {m.name.lower(): m for m in AutoresetMode} | {m.value.lower(): m for m in AutoresetMode}
        mode = names.get(mode.lower(), mode)
    if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        raise ValueError(f"autoreset_mode: must be AutoresetMode.NEXT_STEP or AutoresetMode.SAME_STEP (got {mode!r})")
    return mode


def _is_count(x: Any) -> bool:
    return bool(not isinstance(x, bool) and isinstance(x, int | np.integer) and x >= 1)
