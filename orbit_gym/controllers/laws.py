"""The feedback laws: deadband, feedback, filtered feedback with pulses, slot deadband.

The band laws (`NoOp`, `Deadband`, `Feedback`) read the band tasks' entries
(OrbitKeep-v0, OrbitKeepRealistic-v0: the first ten): 0 tracked sma error
[band], 1 its change over the last step [sma gain of a full-thrust step], 8
the along-track thrust applied in the last step [fraction of the maximum].
`SlotDeadband` reads SlotKeep-v0's. They take the observation at face value:
under navigation error they see noise (the realistic tasks' point).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.controllers.estimation import FILTER_COLUMNS, filter_start, filter_update, pulses
from orbit_gym.envs.tasks import band, slot

O_LAST, O_RATE, O_SMA = band.O_LAST, band.O_RATE, band.O_SMA
_T = O_LAST + 1  # along-track entry of the last applied thrust


class Controller:
    """Base: maps observations to RTN thrust commands, memoryless (state passes through)."""

    obs_size = band.N_OBS
    """the observation entries the law reads (the task's first ones)"""
    tasks: tuple[str, ...] = ("OrbitKeep-v0", "OrbitKeepRealistic-v0", "OrbitKeepRealistic-v1")
    """the task ids whose observation the law reads"""

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """Actions (n, 3) for observations (n, k), k >= obs_size."""
        raise NotImplementedError

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """SB3's policy interface: actions for one observation (k,) or a batch (n, k), and the new state."""
        obs = self._observations(observation)
        actions, state = self.act(np.atleast_2d(obs), state, episode_start)
        actions = actions.astype(np.float32)
        return (actions[0] if obs.ndim == 1 else actions), state

    def act(self, obs: NDArray[np.float32], state: Any, episode_start: Any) -> tuple[NDArray[Any], Any]:
        """(actions (n, 3), new state) for observations (n, k); a memoryless law's state passes through."""
        return self.command(obs), state

    def _observations(self, observation: Any) -> NDArray[np.float32]:
        """`observation` as float32 (k,) or (n, k); ValueError unless k >= obs_size."""
        obs = np.asarray(observation, dtype=np.float32)
        if obs.ndim not in (1, 2) or obs.shape[-1] < self.obs_size:
            k = self.obs_size
            raise ValueError(f"observation: expected shape (k,) or (n, k) with k >= {k}, got {obs.shape}")
        return obs


class NoOp(Controller):
    """Never thrusts: what drag does alone."""

    obs_size = 1
    tasks = ("OrbitKeep-v0", "OrbitKeepRealistic-v0", "SlotKeep-v0", "OrbitKeepRealistic-v1", "SlotKeep-v1")

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        return np.zeros((obs.shape[0], 3), dtype=np.float32)


def dead_band(
    error: NDArray[np.float32], burning: NDArray[np.bool_], low: float, high: float, thrust: float
) -> NDArray[np.float32]:
    """Along-track actions of the dead-band rule: burn at `thrust` below `low`, keep burning up to `high`."""
    fire = (error < low) | (burning & (error < high))
    actions = np.zeros((error.shape[0], 3), dtype=np.float32)
    actions[:, 1] = np.where(fire, thrust, 0.0)
    return actions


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
        return dead_band(err, burning, self.low, self.high, self.thrust)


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


@dataclass
class SlotDeadband(Controller):
    """Slot keeping with the sma as inner loop: prograde pulses hold the sma error that drifts the slot back.

    The slot error s drifts at ds/dt = -(3/2) n da (Kepler's third law). The law asks for the sma error
    `slot_gain` * s / window [bands] that brings the slot back in a time tau (slot_gain = window /
    (1.5 n tau band): 0.5 is tau ~ 3 h at 300 km with a 10 km window and a 1 km band), and holds it by
    Deadband's hysteresis: burn `thrust` along track when the sma falls `low` below the goal, stop `high`
    above it (whether it burns is read from the last applied thrust). Pulses at `thrust` >= the minimum
    throttle keep it working where a continuous law's small commands would be cut off. The phase
    drift-parabola / dead-band strategy of ground-track keeping (Vallado, Fundamentals of Astrodynamics,
    Sec. 11.5) with the sma goal set by the phase. (The per-step slot drift would measure the sma through the
    along-track position, but it carries the once-an-orbit libration of any eccentricity the pulses
    excite: a law that reacts to it each step ratchets the orbit up.) Defaults: a 9-point search on
    training seeds, `benchmarks/tune_controllers.py`.
    """

    slot_gain: float = 0.5
    """sma goal per slot error [bands of sma per window of slot error] (benchmarks/tune_controllers.py)"""
    low: float = -0.15
    """start burning when the observed sma error falls this far below the goal [band]"""
    high: float = 0.15
    """stop burning when it rises this far above the goal [band]"""
    thrust: float = 0.5
    """along-track command while burning [fraction of the maximum thrust]"""
    max_offset: float = 0.5
    """the sma goal is held within +-max_offset [band]"""

    obs_size = slot.N_OBS
    tasks = ("SlotKeep-v0", "SlotKeep-v1")

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        goal = np.clip(self.slot_gain * obs[:, slot.O_SLOT], -self.max_offset, self.max_offset)
        error = obs[:, slot.O_SMA] - goal  # [band]
        burning = obs[:, slot.O_ORBIT + 6] > 0.0  # the last applied thrust's T entry
        return dead_band(error, burning, self.low, self.high, self.thrust)


@dataclass
class KalmanFeedback(Controller):
    """`Feedback` on a Kalman filter's estimate, with pulses for a minimum throttle: for noisy navigation.

    The filter (Kalman 1960; the constant-rate model of Bar-Shalom, Li & Kirubarajan, *Estimation with
    Applications to Tracking and Navigation*, Sec. 6.3) tracks x = (sma error e [band], drag's change of it
    per step r [band/step]): e' = e + r + b u (u the along-track thrust the observation says was applied last
    step, b = `band_per_step`, the sma gain of a full-thrust step in bands), r' = r + w, w ~ N(0,
    `rate_noise`^2); it measures e with the navigation noise `sigma` [band] (the realistic task's 174 m over
    its 500 m band: 0.35). The command cancels the estimated drag and pulls the estimate home,
    u = -(r + `gain` e) / b, in [0, 1]. A thruster with a minimum throttle cannot run a small u, so the
    requested thrust is accumulated (error diffusion) and fired at >= `min_throttle` once enough has built up.
    Its memory (estimate, covariance, accumulator) goes through SB3's `state` argument of `predict`.
    """

    band_per_step: float = 0.207
    """sma gain of a full-thrust step [band]: 2 (F/m) dt / n / band = 0.207 for OrbitKeepRealistic-v0"""
    sigma: float = 0.35
    """navigation noise of the observed sma error [band]"""
    rate_noise: float = 0.002
    """random walk of drag's per-step change [band/step per step] (benchmarks/tune_controllers.py)"""
    gain: float = 0.1
    """pull toward the target [1/step] (benchmarks/tune_controllers.py)"""
    min_throttle: float = 0.3
    """the thruster's minimum throttle [-] (0: continuous)"""

    state_size = FILTER_COLUMNS
    """estimate e, r, covariance P00, P01, P11, pulse accumulator (`estimation`)"""

    def act(self, obs: NDArray[np.float32], state: Any, episode_start: Any) -> tuple[NDArray[Any], Any]:
        s, resumed = resume_state(state, episode_start, filter_start(obs[:, O_SMA], self.sigma, self.state_size))
        if resumed:
            filter_update(s, obs[:, O_SMA], obs[:, _T], self.band_per_step, self.sigma, self.rate_noise)
        want = np.clip(-(s[:, 1] + self.gain * s[:, 0]) / self.band_per_step, 0.0, 1.0)
        actions = np.zeros((obs.shape[0], 3), dtype=np.float32)
        actions[:, 1] = pulses(s, want, self.min_throttle)
        return actions, s


def resume_state(state: Any, episode_start: Any, fresh: NDArray[np.float64]) -> tuple[NDArray[np.float64], bool]:
    """(memory to go on from, whether it is carried over): `state` (SB3's argument) with the rows of starting
    episodes replaced by `fresh`; `fresh` itself, not carried, when no state of its shape is given."""
    if state is None or np.shape(state) != fresh.shape:
        return fresh, False
    s = np.array(state, dtype=np.float64)
    if episode_start is not None:
        start = np.asarray(episode_start, dtype=bool).reshape(-1)
        s[start] = fresh[start]
    return s, True


__all__ = ["Controller", "Deadband", "Feedback", "KalmanFeedback", "NoOp", "SlotDeadband", "resume_state"]
