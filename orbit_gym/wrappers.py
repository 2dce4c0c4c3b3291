"""Wrappers for partial observability: memory, the onboard filter, and residual control over a classical law.

    import gymnasium as gym
    from orbit_gym.wrappers import History, KalmanEstimate, Residual, wrap

    env = History(gym.make("OrbitKeepRealistic-v0"), k=4)            # the last 4 observations
    env = KalmanEstimate(gym.make("OrbitKeepRealistic-v0"))          # + the filter's estimate and its sigma
    env = Residual(gym.make("SlotKeep-v0"), law="slot_mpc")          # slot_mpc + a bounded correction
    env = Residual(gym.make("PhaseDrag-v0"), law="phase_pd")         # the flock: phase_pd + N corrections
    env = Pulse(gym.make("OrbitKeepRealistic-v1"), levels=[0.5])      # on/off burns at half thrust
    env = wrap(gym.make("SlotKeep-v0"), [{"name": "residual", "law": "slot_mpc"}])  # the same, from a config

Each wrapper is a thin Gymnasium shell over an `Augmenter`: a batched, stateful map from the task's
observations (n, k) to the policy's observations, and from the policy's actions to the env's. The same
augmenter runs inside the single env wrapper (a batch of one), the vector wrapper `AugmentVector` (either
autoreset mode), the Stable-Baselines3 bridge (`orbit_gym.sb3.make_sb3_vec_env(..., wrappers=...)`) and the
evaluation scripts, so a policy trained through one meets exactly the same inputs through another (tested).

An augmenter reads the observation and nothing else: not `info`, not the env's hidden scenario. What it
computes is what a spacecraft's guidance computer could compute from the same telemetry. `USES` maps each
wrapper to the label it gives a policy (`history`, `filter`, `planner`; the benchmark's `uses` key; none
for `along_track` and `pulse`, action maps that read nothing).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import pairwise
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from numpy.typing import NDArray

from orbit_gym._registration import FLOCK_IDS
from orbit_gym.controllers import CONTROLLERS, MPC, SlotMPC
from orbit_gym.controllers.estimation import FILTER_COLUMNS, filter_start, filter_update
from orbit_gym.envs.phase_drag import N_FEATURES
from orbit_gym.envs.tasks import band, slot

Rows = NDArray[np.int64] | slice


class Augmenter:
    """A batched, stateful observation map (and action map) for `n` episodes run side by side.

    `step(obs, starts, rows)` takes the task's observations of the episodes `rows` (all when None), of which
    those with `starts` begin anew (their memory restarts from this observation), and returns the policy's
    observations. `action(policy_actions, rows)` returns the env's actions for the same rows. Memory lives in
    arrays of the batch's size, fixed at the first call (which must start every episode).
    """

    uses: ClassVar[str] = ""
    """the label a policy behind this wrapper carries (DESIGN's `uses`)"""

    def __init__(self, observation_space: spaces.Box) -> None:
        self.inner_space = observation_space
        self.n = 0

    # -- spaces -------------------------------------------------------------------------------------------
    @property
    def observation_space(self) -> spaces.Box:
        return self.inner_space

    def action_space(self, inner: spaces.Box) -> spaces.Box:
        """The policy's action space, given the env's."""
        return inner

    # -- the map ------------------------------------------------------------------------------------------
    def step(
        self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows | None = None
    ) -> NDArray[np.float32]:
        obs = np.asarray(obs, dtype=np.float32).reshape(-1, self.inner_space.shape[0])
        starts = np.asarray(starts, dtype=np.bool_).reshape(-1)
        if rows is None:
            if self.n != obs.shape[0]:
                if not starts.all():
                    raise ValueError("step: the first call (or a new batch size) must start every episode")
                self.n = obs.shape[0]
                self._allocate(self.n)
            rows = slice(None)
        elif self.n == 0:
            raise ValueError("step: call once with rows=None (every episode starting) before stepping some rows")
        out = self._step(obs, starts, rows)
        return np.clip(out, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def action(self, actions: NDArray[np.float32], rows: Rows | None = None) -> NDArray[np.float32]:
        """The env's actions (n, 3) for the policy's actions of `rows` (identity unless a wrapper acts)."""
        return np.asarray(actions, dtype=np.float32)

    def _allocate(self, n: int) -> None:
        """Memory for a batch of n episodes."""

    def _step(self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows) -> NDArray[np.float32]:
        raise NotImplementedError


def _box(low: Any, high: Any) -> spaces.Box:
    return spaces.Box(np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32), dtype=np.float32)


class HistoryAugmenter(Augmenter):
    """The last `k` observations, newest first; a new episode's history is its first observation k times."""

    uses = "history"

    def __init__(self, observation_space: spaces.Box, k: int = 4) -> None:
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 1 <= k <= 64:
            raise ValueError(f"k: must be an integer in [1, 64] (got {k!r})")
        super().__init__(observation_space)
        self.k = int(k)
        self._space = _box(np.tile(observation_space.low, self.k), np.tile(observation_space.high, self.k))

    @property
    def observation_space(self) -> spaces.Box:
        return self._space

    def _allocate(self, n: int) -> None:
        self._memory = np.zeros((n, self.k, self.inner_space.shape[0]), dtype=np.float32)

    def _step(self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows) -> NDArray[np.float32]:
        m = self._memory[rows]
        m = np.where(starts[:, None, None], obs[:, None, :], np.concatenate([obs[:, None, :], m[:, :-1]], axis=1))
        self._memory[rows] = m
        return m.reshape(m.shape[0], -1)


def _task_entries(env_id: str) -> tuple[type[MPC], int, int]:
    """(the task's planner class, observation entry of the sma error, of the last applied along-track thrust)."""
    if env_id == "SlotKeep-v0":
        return SlotMPC, slot.O_SMA, slot.O_ORBIT + 6
    return MPC, band.O_SMA, band.O_LAST + 1


class KalmanAugmenter(Augmenter):
    """Appends the onboard filter's estimate of the sma error e [band] and drag's change of it r [band/step],
    and their standard deviations: `orbit_gym.controllers.estimation`'s Kalman filter (the one `mpc` and
    `kalman_feedback` run), fed from the observed sma error and the applied thrust the observation reports,
    with the task's tuned planner's noise parameters (`MPC` / `SlotMPC`)."""

    uses = "filter"
    SCALE = np.array([1.0, 10.0, 1.0, 10.0], dtype=np.float32)
    """e, r, sigma_e, sigma_r scaled to O(1) [band, 0.1 band/step, band, 0.1 band/step]"""

    def __init__(self, observation_space: spaces.Box, env_id: str = "OrbitKeepRealistic-v0") -> None:
        super().__init__(observation_space)
        planner, self.sma_entry, self.thrust_entry = _task_entries(env_id)
        law = planner()
        self.band_per_step, self.sigma, self.rate_noise = law.band_per_step, law.sigma, law.rate_noise
        low, high = observation_space.low, observation_space.high
        self._space = _box([*low, -10.0, -10.0, 0.0, 0.0], [*high, 10.0, 10.0, 10.0, 10.0])

    @property
    def observation_space(self) -> spaces.Box:
        return self._space

    def _allocate(self, n: int) -> None:
        self._s = np.zeros((n, FILTER_COLUMNS))

    def _step(self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows) -> NDArray[np.float32]:
        s = self._s[rows]
        sma = obs[:, self.sma_entry]
        filter_update(s, sma, obs[:, self.thrust_entry], self.band_per_step, self.sigma, self.rate_noise)
        fresh = filter_start(sma, self.sigma, FILTER_COLUMNS)
        s = np.where(starts[:, None], fresh, s)
        self._s[rows] = s
        est = np.stack([s[:, 0], s[:, 1], np.sqrt(s[:, 2]), np.sqrt(s[:, 4])], axis=1) * self.SCALE
        return np.concatenate([obs, est.astype(np.float32)], axis=1)


class ResidualAugmenter(Augmenter):
    """A classical law's command plus the policy's bounded correction. On the single-satellite tasks: env
    along-track thrust = law + `scale` x policy action (one entry in [-1, 1]); the law's radial and normal
    commands pass through. On the flock (PhaseDrag-v0): every satellite's duty action = law + `scale` x the
    policy's entry for it (N entries), clipped to [-1, 1].

    The policy sees the observation, the law's command for this step (along-track, or the N duty actions)
    and the planner's state (the filter's e, r and sigma_e; for `mpc` / `slot_mpc` also the plan's mean
    thrust over the next `plan_entries` steps). With a zero correction the wrapped env flies the law exactly,
    so the law is the floor the policy starts from. The law runs on the observation alone, as it does on its
    own (a stateful law, such as `phase_lp_mpc`, keeps its memory per episode here).
    """

    uses = "planner"

    def __init__(
        self,
        observation_space: spaces.Box,
        env_id: str = "OrbitKeepRealistic-v0",
        law: str = "mpc",
        scale: float = 0.3,
        plan_entries: int = 6,
    ) -> None:
        if law not in CONTROLLERS:
            raise ValueError(f"law: must be one of {', '.join(CONTROLLERS)} (got {law!r})")
        if env_id not in CONTROLLERS[law].tasks:
            raise ValueError(f"law: {law} reads the observation of {', '.join(CONTROLLERS[law].tasks)}, not {env_id}")
        if not 0.0 < float(scale) <= 2.0:
            raise ValueError(f"scale: must be in (0, 2] (got {scale!r})")
        super().__init__(observation_space)
        self.law = CONTROLLERS[law]()
        self.scale, self.plan_entries = float(scale), int(plan_entries)
        self._planner = isinstance(self.law, MPC)
        # the flock: 4N + 1 observation entries, one duty action per satellite
        self._flock = env_id in FLOCK_IDS
        self._width = (observation_space.shape[0] - 1) // N_FEATURES if self._flock else 3
        extra = self._width if self._flock else 5 if self._planner else 1
        low, high = observation_space.low, observation_space.high
        self._space = _box([*low, *([-10.0] * extra)], [*high, *([10.0] * extra)])

    @property
    def observation_space(self) -> spaces.Box:
        return self._space

    def action_space(self, inner: spaces.Box) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, (self._width if self._flock else 1,), np.float32)

    def _allocate(self, n: int) -> None:
        self._state: NDArray[Any] | None = None
        self._base = np.zeros((n, self._width), dtype=np.float32)

    def _step(self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows) -> NDArray[np.float32]:
        state: Any = None
        if self._state is not None:
            state = list(self._state[rows]) if self._state.dtype == object else self._state[rows]
        base, state = self.law.act(obs, state, starts)
        if state is not None:
            if self._state is None:  # the first call covers every row
                self._state = _rows_of(state)
            else:
                self._state[rows] = _rows_of(state)
        self._base[rows] = base
        if self._flock:
            return np.concatenate([obs, np.asarray(base, dtype=np.float32)], axis=1)
        extra = [base[:, 1:2]]
        if self._planner:
            s = np.asarray(state)
            plan = s[:, FILTER_COLUMNS : FILTER_COLUMNS + self.plan_entries].mean(axis=1, keepdims=True)
            extra += [s[:, 0:1], 10.0 * s[:, 1:2], np.sqrt(s[:, 2:3]), plan]
        return np.concatenate([obs, *(np.asarray(x, dtype=np.float32) for x in extra)], axis=1)

    def action(self, actions: NDArray[np.float32], rows: Rows | None = None) -> NDArray[np.float32]:
        out = self._base[slice(None) if rows is None else rows].copy()
        if self._flock:
            a = np.asarray(actions, dtype=np.float32).reshape(out.shape)
            return np.clip(out + self.scale * np.clip(a, -1.0, 1.0), -1.0, 1.0)
        a = np.asarray(actions, dtype=np.float32).reshape(-1, 1)
        out[:, 1] = np.clip(out[:, 1] + self.scale * np.clip(a[:, 0], -1.0, 1.0), -1.0, 1.0)
        return out


def _rows_of(state: Any) -> NDArray[Any]:
    """A law's per-episode state as an array of rows: numeric (the planners' filter and plan) or objects."""
    if isinstance(state, list):
        out = np.empty(len(state), dtype=object)
        out[:] = state
        return out
    return np.array(state, dtype=np.float64)


class AlongTrackAugmenter(Augmenter):
    """The policy commands the along-track thrust alone (action Box(-1, 1, (1,))); radial and normal are 0.

    On a near-circular orbit Gauss's variational equation for the semi-major axis, da/dt = 2 a^2 v a_t / mu
    (Vallado, "Fundamentals of Astrodynamics and Applications", the Gaussian form of the variation of
    parameters), holds only the along-track acceleration a_t: radial and normal thrust spend delta-v [m/s]
    and give back none of drag's sma [m]. A policy with three free entries pays for the small radial and
    normal commands its mean never quite zeroes. The map reads nothing: the policy's `uses` is unchanged."""

    def _step(self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows) -> NDArray[np.float32]:
        return obs

    def action_space(self, inner: spaces.Box) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, (1,), np.float32)

    def action(self, actions: NDArray[np.float32], rows: Rows | None = None) -> NDArray[np.float32]:
        a = np.asarray(actions, dtype=np.float32).reshape(-1, 1)
        out = np.zeros((a.shape[0], 3), dtype=np.float32)
        out[:, 1] = np.clip(a[:, 0], -1.0, 1.0)
        return out


class PulseAugmenter(AlongTrackAugmenter):
    """Along-track burns at fixed levels: the action Box(-1, 1, (1,)) fires nothing at or below 0, and above 0
    the first, second, ... of `levels` (fractions of the maximum thrust, rising) as it passes 0, 1/L, 2/L, ...
    of (0, 1] (radial and normal 0).

    The classical laws burn in pulses at a fixed level above the minimum throttle (`Deadband`, `SlotMPC`):
    under a continuous action a Gaussian policy's mean must learn to jump from 0 to the pulse level where the
    noisy sma error crosses a threshold, and averages the two below the minimum throttle where it is unsure
    (what the behaviour clone of `mpc` showed). Here the policy learns only when to fire (and how hard). The
    map reads nothing: the policy's `uses` is unchanged."""

    def __init__(self, observation_space: spaces.Box, levels: Sequence[float] = (0.5,)) -> None:
        super().__init__(observation_space)
        lv = list(levels) if isinstance(levels, Sequence) and not isinstance(levels, str) else []
        fractions = all(isinstance(x, int | float) and not isinstance(x, bool) and 0.0 < x <= 1.0 for x in lv)
        if not lv or not fractions or any(b <= a for a, b in pairwise(lv)):
            raise ValueError(
                f"levels: must be rising fractions of the maximum thrust in (0, 1], at least one (got {levels!r})"
            )
        self.levels = np.array([0.0, *lv], dtype=np.float32)

    def action(self, actions: NDArray[np.float32], rows: Rows | None = None) -> NDArray[np.float32]:
        a = np.asarray(actions, dtype=np.float64).reshape(-1)
        n = self.levels.size - 1
        k = np.where(a > 0.0, np.minimum(np.ceil(a * n), n), 0).astype(np.int64)
        return super().action(self.levels[k], rows)  # the level as the along-track command


class ChainAugmenter(Augmenter):
    """Augmenters applied in order (observations through the first, then the next); actions go back through
    them in reverse."""

    def __init__(self, parts: Sequence[Augmenter]) -> None:
        if not parts:
            raise ValueError("wrappers: an empty list (give none instead)")
        super().__init__(parts[0].inner_space)
        self.parts = list(parts)

    @property
    def observation_space(self) -> spaces.Box:
        return self.parts[-1].observation_space

    def action_space(self, inner: spaces.Box) -> spaces.Box:
        for part in self.parts:
            inner = part.action_space(inner)
        return inner

    def step(
        self, obs: NDArray[np.float32], starts: NDArray[np.bool_], rows: Rows | None = None
    ) -> NDArray[np.float32]:
        for part in self.parts:
            obs = part.step(obs, starts, rows)
        return obs

    def action(self, actions: NDArray[np.float32], rows: Rows | None = None) -> NDArray[np.float32]:
        for part in reversed(self.parts):
            actions = part.action(actions, rows)
        return actions


WRAPPERS: dict[str, type[Augmenter]] = {
    "history": HistoryAugmenter,
    "kalman": KalmanAugmenter,
    "residual": ResidualAugmenter,
    "along_track": AlongTrackAugmenter,
    "pulse": PulseAugmenter,
}
"""the wrapper names of a config's `wrappers` list"""
USES: dict[str, str] = {name: cls.uses for name, cls in WRAPPERS.items()}
"""wrapper name -> the label it gives a policy"""


def augmenter(specs: Sequence[Mapping[str, Any]], observation_space: spaces.Box, env_id: str) -> Augmenter:
    """The augmenter of a config's `wrappers` list ([{"name": "history", "k": 4}, ...]), in order, over a task's
    observation space; ValueError naming a bad entry."""
    parts: list[Augmenter] = []
    space = observation_space
    for spec in specs:
        if not isinstance(spec, Mapping) or spec.get("name") not in WRAPPERS:
            raise ValueError(f"wrappers: each entry needs a name in {', '.join(WRAPPERS)} (got {spec!r})")
        kwargs = {k: v for k, v in spec.items() if k != "name"}
        cls = WRAPPERS[spec["name"]]
        if cls in (KalmanAugmenter, ResidualAugmenter):  # the ones that read the task's entries
            kwargs.setdefault("env_id", env_id)
        try:
            part = cls(space, **kwargs)
        except TypeError as exc:
            raise ValueError(f"wrappers: {spec['name']}: {exc}") from None
        parts.append(part)
        space = part.observation_space
    return parts[0] if len(parts) == 1 else ChainAugmenter(parts)


def uses(specs: Sequence[Mapping[str, Any]]) -> list[str]:
    """The labels of a `wrappers` list, in order, once each."""
    out: list[str] = []
    for spec in specs:
        label = USES[str(spec["name"])]
        if label and label not in out:
            out.append(label)
    return out


# -- Gymnasium shells ---------------------------------------------------------------------------------------


def _env_id(env: gym.Env[Any, Any] | VectorEnv[Any, Any, Any]) -> str:
    spec = getattr(env, "spec", None)
    if spec is not None and getattr(spec, "id", None):
        return str(spec.id).split(":")[-1]
    task = getattr(env.unwrapped, "task", None)
    return str(task.env_id) if task is not None and hasattr(task, "env_id") else "OrbitKeep-v0"


class Augment(
    gym.Wrapper[NDArray[np.float32], NDArray[np.float32], NDArray[np.float32], NDArray[np.float32]],
    gym.utils.RecordConstructorArgs,
):
    """A single env behind a config's `wrappers` list (a batch of one through the augmenter)."""

    def __init__(self, env: gym.Env[Any, Any], specs: Sequence[Mapping[str, Any]]) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, specs=[dict(w) for w in specs])  # unless a subclass did
        gym.Wrapper.__init__(self, env)
        self.aug = augmenter(specs, env.observation_space, _env_id(env))  # type: ignore[arg-type]
        self.observation_space = self.aug.observation_space  # type: ignore[assignment]
        self.action_space = self.aug.action_space(env.action_space)  # type: ignore[arg-type, assignment]

    def reset(self, **kwargs: Any) -> tuple[NDArray[np.float32], dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        return self.aug.step(obs[None], np.ones(1, dtype=np.bool_))[0], info

    def step(self, action: Any) -> tuple[NDArray[np.float32], Any, bool, bool, dict[str, Any]]:
        env_action = self.aug.action(np.asarray(action, dtype=np.float32)[None])[0]
        obs, reward, terminated, truncated, info = self.env.step(env_action)
        return self.aug.step(obs[None], np.zeros(1, dtype=np.bool_))[0], reward, terminated, truncated, info


class History(Augment):
    """The last `k` observations, newest first (a new episode repeats its first)."""

    def __init__(self, env: gym.Env[Any, Any], k: int = 4) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, k=k)
        super().__init__(env, [{"name": "history", "k": k}])


class KalmanEstimate(Augment):
    """The observation plus the onboard Kalman filter's sma-error and drag-rate estimates and their sigmas."""

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        gym.utils.RecordConstructorArgs.__init__(self)
        super().__init__(env, [{"name": "kalman"}])


class Residual(Augment):
    """`law`'s command plus `scale` x the policy's along-track correction (action Box(-1, 1, (1,))); on the
    flock, plus a correction of every satellite's duty action (action Box(-1, 1, (N,)))."""

    def __init__(self, env: gym.Env[Any, Any], law: str = "mpc", scale: float = 0.3) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, law=law, scale=scale)
        super().__init__(env, [{"name": "residual", "law": law, "scale": scale}])


class AlongTrack(Augment):
    """The policy commands the along-track thrust alone (action Box(-1, 1, (1,))); radial and normal are 0."""

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        gym.utils.RecordConstructorArgs.__init__(self)
        super().__init__(env, [{"name": "along_track"}])


class Pulse(Augment):
    """Along-track burns at fixed `levels` of the maximum thrust (action Box(-1, 1, (1,)): none at or below 0)."""

    def __init__(self, env: gym.Env[Any, Any], levels: Sequence[float] = (0.5,)) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, levels=list(levels))
        super().__init__(env, [{"name": "pulse", "levels": list(levels)}])


SHELLS: dict[str, type[Augment]] = {"history": History, "kalman": KalmanEstimate, "residual": Residual,
                                    "along_track": AlongTrack, "pulse": Pulse}  # fmt: skip
"""wrapper name -> its Gymnasium shell (rl-baselines3-zoo's `env_wrapper: orbit_gym.wrappers.<shell>`)"""


def specs_from_env_wrapper(value: Any) -> list[dict[str, Any]]:
    """rl-baselines3-zoo's `env_wrapper` (a class path, {path: kwargs}, or a list of them) naming these shells,
    as a `wrappers` list; ValueError for anything else."""
    names = {f"{__name__}.{cls.__name__}": name for name, cls in SHELLS.items()}
    out: list[dict[str, Any]] = []
    for item in value if isinstance(value, list) else [value]:
        path, kwargs = (item, {}) if isinstance(item, str) else next(iter(item.items()), (None, {}))
        if path not in names or (isinstance(item, Mapping) and len(item) != 1) or not isinstance(kwargs, Mapping):
            valid = ", ".join(names)
            raise ValueError(
                f"env_wrapper: each entry must be one of {valid}, alone or as {{path: kwargs}} (got {item!r})"
            )
        out.append({"name": names[path], **(kwargs or {})})
    return out


def wrap(env: gym.Env[Any, Any], specs: Sequence[Mapping[str, Any]]) -> gym.Env[Any, Any]:
    """`env` behind a config's `wrappers` list (unchanged when it is empty)."""
    return Augment(env, specs) if specs else env


class AugmentVector(VectorWrapper):
    """A vector env (the native one, in either autoreset mode) behind an augmenter. Under SAME_STEP,
    `infos["final_obs"]` carries the augmented last observation of each finished episode."""

    def __init__(self, env: VectorEnv[Any, Any, Any], specs: Sequence[Mapping[str, Any]]) -> None:
        super().__init__(env)
        self.aug = augmenter(specs, env.single_observation_space, _env_id(env))  # type: ignore[arg-type]
        self.single_observation_space = self.aug.observation_space
        self.single_action_space = self.aug.action_space(env.single_action_space)  # type: ignore[arg-type]
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self._mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        self._restart = np.zeros(self.num_envs, dtype=np.bool_)
        self._last: NDArray[np.float32] = np.zeros((self.num_envs, *self.single_observation_space.shape), np.float32)

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        mask = None if options is None else options.get("reset_mask")
        if mask is None or self.aug.n == 0:
            out = self.aug.step(obs, np.ones(self.num_envs, dtype=np.bool_))
        else:
            rows = np.flatnonzero(mask)
            out = self._last.copy()
            out[rows] = self.aug.step(obs[rows], np.ones(len(rows), dtype=np.bool_), rows)
        self._restart[:] = False
        self._last = out
        return out.copy(), info

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        env_actions = self.aug.action(np.asarray(actions, dtype=np.float32))
        obs, rewards, terminated, truncated, info = self.env.step(env_actions)
        done = terminated | truncated
        if self._mode == AutoresetMode.SAME_STEP and done.any():
            last = obs.copy()
            rows = np.flatnonzero(done)
            for i in rows:
                last[i] = info["final_obs"][i]
            out = self.aug.step(last, np.zeros(self.num_envs, dtype=np.bool_))
            final = np.full(self.num_envs, None, dtype=object)  # as Gymnasium's vector envs give it
            for i in rows:
                final[i] = out[i].copy()
            info = {**info, "final_obs": final}
            out[rows] = self.aug.step(obs[rows], np.ones(len(rows), dtype=np.bool_), rows)
        else:
            out = self.aug.step(obs, self._restart)
            self._restart = done.copy() if self._mode == AutoresetMode.NEXT_STEP else self._restart
        self._last = out
        return out.copy(), rewards, terminated, truncated, info


__all__ = [
    "SHELLS",
    "USES",
    "WRAPPERS",
    "AlongTrack",
    "AlongTrackAugmenter",
    "Augment",
    "AugmentVector",
    "Augmenter",
    "ChainAugmenter",
    "History",
    "HistoryAugmenter",
    "KalmanAugmenter",
    "KalmanEstimate",
    "Pulse",
    "PulseAugmenter",
    "Residual",
    "ResidualAugmenter",
    "augmenter",
    "specs_from_env_wrapper",
    "uses",
    "wrap",
]
