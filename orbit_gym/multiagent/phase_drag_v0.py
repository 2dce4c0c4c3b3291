"""PhaseDrag-v0 as a PettingZoo ParallelEnv: agent "sat_k" flies satellite k of the centralised env.

Each agent sees its own four observation entries (`PhaseDragEnv`'s table), those of its two neighbours on
the ring of slots (the satellites whose slots are just ahead and just behind its own), and the days elapsed:
13 entries. It sets its own high-drag share (Box(-1, 1, (1,))). Stepping the parallel env steps one
`PhaseDragEnv` with the agents' actions gathered in satellite order, so given the same actions it is bit for
bit the centralised env. Rewards: `"shared"` (default) gives every agent the centralised reward;
`"individual"` gives agent k its own terms (its slot-error progress, its altitude loss) plus the shared
success bonus.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

try:
    from pettingzoo import ParallelEnv
except ImportError as e:  # pragma: no cover - pettingzoo comes with the multiagent extra
    raise ImportError("orbit_gym.multiagent needs PettingZoo: pip install orbit_gym[multiagent]") from e

from orbit_gym.envs.phase_drag import FEATURE_LIMIT, N_FEATURES, PhaseDragEnv

REWARDS = ("shared", "individual")
N_LOCAL = 3 * N_FEATURES + 1


def parallel_env(**kwargs: Any) -> PhaseDragParallelEnv:
    """The flock as a PettingZoo ParallelEnv: `reward` ("shared" or "individual") and PhaseDrag-v0's kwargs."""
    return PhaseDragParallelEnv(**kwargs)


class PhaseDragParallelEnv(ParallelEnv[str, NDArray[np.float32], NDArray[np.float32]]):
    """One agent per satellite of `PhaseDragEnv` (see the module docstring)."""

    metadata = {"name": "phase_drag_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}  # noqa: RUF012

    def __init__(self, reward: str = "shared", render_mode: str | None = None, **kwargs: Any) -> None:
        if reward not in REWARDS:
            raise ValueError(f"reward: must be one of {REWARDS} (got {reward!r})")
        self.reward_mode = reward
        self.env = PhaseDragEnv(render_mode=render_mode, **kwargs)
        self.render_mode = render_mode
        n = self.env.n_satellites
        self.possible_agents = [f"sat_{k}" for k in range(n)]
        self.agents: list[str] = []
        self._index = {a: k for k, a in enumerate(self.possible_agents)}
        box = self.env.observation_space
        assert isinstance(box, spaces.Box)
        low, high = box.low[: 3 * N_FEATURES], box.high[: 3 * N_FEATURES]
        self._obs_space = spaces.Box(
            np.append(low, np.float32(0.0)), np.append(high, np.float32(1.0)), dtype=np.float32
        )
        assert self._obs_space.shape == (N_LOCAL,) and float(high.max()) == FEATURE_LIMIT
        self._act_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self._neighbours = np.zeros((n, 2), dtype=np.int64)

    def observation_space(self, agent: str) -> spaces.Box:
        """The same local observation space for every agent."""
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        """Every agent's own high-drag share, in [-1, 1]."""
        return self._act_space

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, NDArray[np.float32]], dict[str, dict[str, Any]]]:
        # PettingZoo's API test resets with options of its own: keep the env's, ignore the rest
        known = None if options is None else {k: v for k, v in options.items() if k == "start_date"}
        obs, info = self.env.reset(seed=seed, options=known)
        # ring neighbours: the satellites of the slots just ahead (slot - 1) and just behind (slot + 1)
        slot_of = self.env.slots
        sat_of = np.argsort(slot_of)
        n = self.env.n_satellites
        self._neighbours[:, 0] = sat_of[(slot_of - 1) % n]
        self._neighbours[:, 1] = sat_of[(slot_of + 1) % n]
        self.agents = self.possible_agents[:]
        return self._local(obs), self._infos(info)

    def step(
        self, actions: dict[str, Any]
    ) -> tuple[
        dict[str, NDArray[np.float32]],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        if not self.agents:
            raise RuntimeError("Call reset() before step(): the episode is over")
        missing = [a for a in self.agents if a not in actions]
        if missing or len(actions) != len(self.agents):
            raise ValueError(f"actions: need one action for each of the agents {self.agents} (missing {missing})")
        a = np.empty(self.env.n_satellites, dtype=np.float32)
        for agent, act in actions.items():
            arr = np.asarray(act, dtype=np.float32).reshape(-1)
            if arr.shape != (1,):
                raise ValueError(f"actions[{agent!r}]: must be one number in [-1, 1] (got {act!r})")
            a[self._index[agent]] = arr[0]
        obs, reward, terminated, truncated, info = self.env.step(a)
        c = self.env.config
        if self.reward_mode == "shared":
            rewards = dict.fromkeys(self.agents, float(reward))
        else:
            own = c.reward_progress * info["progress_deg"] - c.reward_altitude * info["altitude_loss_day_m"] / 1e3
            rewards = {ag: float(own[k]) + info["reward_success"] for ag, k in self._index.items()}
        terminations = dict.fromkeys(self.agents, bool(terminated))
        truncations = dict.fromkeys(self.agents, bool(truncated))
        out = self._local(obs), rewards, terminations, truncations, self._infos(info)
        if terminated or truncated:
            self.agents = []
        return out

    def local_observations(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """Every agent's local observation (N, 13), in satellite order, from the centralised one (4N + 1,)."""
        f = obs[:-1].reshape(-1, N_FEATURES)
        n = f.shape[0]
        time = np.broadcast_to(obs[-1:], (n, 1))
        return np.concatenate([f, f[self._neighbours[:, 0]], f[self._neighbours[:, 1]], time], axis=1)

    def _local(self, obs: NDArray[np.float32]) -> dict[str, NDArray[np.float32]]:
        rows = self.local_observations(obs)
        return {agent: rows[k] for agent, k in self._index.items()}

    def _infos(self, info: dict[str, Any]) -> dict[str, dict[str, Any]]:
        shared = {k: v for k, v in info.items() if not isinstance(v, np.ndarray)}
        return {
            agent: {**shared, **{key: float(v[k]) for key, v in info.items() if isinstance(v, np.ndarray)}}
            for agent, k in self._index.items()
        }

    def state(self) -> NDArray[np.float32]:
        """The centralised observation (PhaseDrag-v0's), for centralised critics."""
        return self.env.last_observation.copy()

    def render(self) -> NDArray[np.uint8] | None:
        """The centralised env's frame (render_mode "rgb_array"): the flock on its ring, its slot errors."""
        return self.env.render()

    def close(self) -> None:
        self.env.close()


__all__ = ["REWARDS", "PhaseDragParallelEnv", "parallel_env"]
