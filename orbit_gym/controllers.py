"""Classical station-keeping controllers: the baselines a learned policy must beat.

They act on the observation alone (the agent's information: drag is unknown
to them too) and follow Stable-Baselines3's policy interface,
`predict(obs, state=None, episode_start=None, deterministic=True) -> (action, state)`,
so one evaluation path serves every policy and
`stable_baselines3.common.evaluation.evaluate_policy` accepts them. Batched
observations (n, 10) give batched actions (n, 3).

Observation entries used (see OrbitKeepEnv): 0 tracked sma error [band],
1 its change over the last step [sma gain of a full-thrust step], 8 the
along-track thrust applied in the last step [fraction of the maximum].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.envs.kernel import O_LAST, O_RATE, O_SMA

_T = O_LAST + 1  # along-track entry of the last applied thrust


class Controller:
    """Base: maps observations to RTN thrust commands, memoryless (state passes through)."""

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """Actions (n, 3) for observations (n, 10)."""
        raise NotImplementedError

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        obs = np.asarray(observation, dtype=np.float32)
        if obs.ndim not in (1, 2) or obs.shape[-1] != 10:
            raise ValueError(f"observation: expected shape (10,) or (n, 10), got {obs.shape}")
        actions = self.command(np.atleast_2d(obs)).astype(np.float32)
        return (actions[0] if obs.ndim == 1 else actions), state


class NoOp(Controller):
    """Never thrusts: what drag does alone."""

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        return np.zeros((obs.shape[0], 3), dtype=np.float32)


@dataclass
class Deadband(Controller):
    """Prograde burns with hysteresis: start below `low`, stop above `high` (in bands of sma error).

    Whether it is burning is read from the last applied thrust (observation 8),
    so the controller needs no memory of its own. Thrust is along-track only:
    every m/s goes into the semi-major axis.
    """

    low: float = -0.25
    """start burning when the sma error falls below this [band]"""
    high: float = 0.25
    """stop burning when the sma error rises above this [band]"""
    thrust: float = 0.5
    """along-track command while burning [fraction of the maximum thrust]"""

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        err = obs[:, O_SMA]
        burning = obs[:, _T] > 0.0
        fire = (err < self.low) | (burning & (err < self.high))
        actions = np.zeros((obs.shape[0], 3), dtype=np.float32)
        actions[:, 1] = np.where(fire, self.thrust, 0.0)
        return actions


@dataclass
class Feedback(Controller):
    """Cancel the estimated decay, plus a proportional pull toward the target.

    The sma change of the last step (observation 1, in units of one
    full-thrust step's gain) minus the thrust applied then (observation 8)
    is drag's share: commanding its negative cancels the decay; `gain`
    [full-thrust steps per band of error] removes the remaining error over a
    few steps. Along-track only, clipped to [0, 1] (drag only ever lowers
    the orbit, so braking is never worth its delta-v).
    """

    gain: float = 0.1

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        drag = obs[:, O_RATE] - obs[:, _T]  # negative: drag lowers a_E
        along = np.clip(-drag - self.gain * obs[:, O_SMA], 0.0, 1.0)
        actions = np.zeros((obs.shape[0], 3), dtype=np.float32)
        actions[:, 1] = along
        return actions


CONTROLLERS: dict[str, type[Controller]] = {"noop": NoOp, "deadband": Deadband, "feedback": Feedback}
"""Command-line names of the classical controllers."""

__all__ = ["CONTROLLERS", "Controller", "Deadband", "Feedback", "NoOp"]
