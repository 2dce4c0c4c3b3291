"""Classical station-keeping controllers: the baselines a learned policy must beat.

They act on the observation alone (the agent's information: drag is unknown
to them too) and follow Stable-Baselines3's policy interface,
`predict(obs, state=None, episode_start=None, deterministic=True) -> (action, state)`,
so one evaluation path serves every policy and
`stable_baselines3.common.evaluation.evaluate_policy` accepts them. Batched
observations (n, k) give batched actions (n, 3).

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

from orbit_gym.envs.tasks import band, slot

O_LAST, O_RATE, O_SMA = band.O_LAST, band.O_RATE, band.O_SMA
_T = O_LAST + 1  # along-track entry of the last applied thrust


class Controller:
    """Base: maps observations to RTN thrust commands, memoryless (state passes through)."""

    obs_size = band.N_OBS
    """the observation entries the law reads (the task's first ones)"""
    tasks: tuple[str, ...] = ("OrbitKeep-v0", "OrbitKeepRealistic-v0")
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
        obs = self._observations(observation)
        actions = self.command(np.atleast_2d(obs)).astype(np.float32)
        return (actions[0] if obs.ndim == 1 else actions), state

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
    tasks = ("OrbitKeep-v0", "OrbitKeepRealistic-v0", "SlotKeep-v0")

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
    tasks = ("SlotKeep-v0",)

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        goal = np.clip(self.slot_gain * obs[:, slot.O_SLOT], -self.max_offset, self.max_offset)
        error = obs[:, slot.O_SMA] - goal  # [band]
        burning = obs[:, slot.O_ORBIT + 6] > 0.0  # the last applied thrust's T entry
        fire = (error < self.low) | (burning & (error < self.high))
        actions = np.zeros((obs.shape[0], 3), dtype=np.float32)
        actions[:, 1] = np.where(fire, self.thrust, 0.0)
        return actions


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

    state_size = 6
    """estimate e, r, covariance P00, P01, P11, pulse accumulator"""

    def initial_state(self, obs: NDArray[np.float32]) -> NDArray[np.float64]:
        s = np.zeros((obs.shape[0], self.state_size))
        s[:, 0] = obs[:, O_SMA]
        s[:, 2] = self.sigma**2 + 1e-6
        s[:, 4] = (0.05) ** 2  # drag's rate unknown at the start: up to ~0.1 band a step
        return s

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        checked = self._observations(observation)
        single = checked.ndim == 1
        obs = np.atleast_2d(checked)
        n = obs.shape[0]
        fresh = self.initial_state(obs)
        if state is None or np.shape(state) != (n, self.state_size):
            s = fresh
        else:
            s = np.array(state, dtype=np.float64)
            if episode_start is not None:
                start = np.asarray(episode_start, dtype=bool).reshape(-1)
                s[start] = fresh[start]
            # predict with the thrust applied in the last step, then update with the observed error
            e, r, p00, p01, p11 = s[:, 0], s[:, 1], s[:, 2], s[:, 3], s[:, 4]
            e = e + r + self.band_per_step * obs[:, _T]
            q = self.rate_noise**2
            p00, p01, p11 = p00 + 2.0 * p01 + p11, p01 + p11, p11 + q
            k0 = p00 / (p00 + self.sigma**2 + 1e-12)
            k1 = p01 / (p00 + self.sigma**2 + 1e-12)
            innovation = obs[:, O_SMA] - e
            s[:, 0] = e + k0 * innovation
            s[:, 1] = r + k1 * innovation
            s[:, 2], s[:, 3], s[:, 4] = (1.0 - k0) * p00, (1.0 - k0) * p01, p11 - k1 * p01
        want = np.clip(-(s[:, 1] + self.gain * s[:, 0]) / self.band_per_step, 0.0, 1.0)
        if self.min_throttle > 0.0:
            s[:, 5] += want
            fire = s[:, 5] >= self.min_throttle
            along = np.where(fire, np.maximum(want, self.min_throttle), 0.0)
            s[:, 5] = np.where(fire, s[:, 5] - along, s[:, 5])
        else:
            along = want
        actions = np.zeros((n, 3), dtype=np.float32)
        actions[:, 1] = along
        return (actions[0] if single else actions), s


CONTROLLERS: dict[str, type[Controller]] = {
    "noop": NoOp,
    "deadband": Deadband,
    "feedback": Feedback,
    "kalman_feedback": KalmanFeedback,
    "slot_deadband": SlotDeadband,
}
"""Command-line names of the classical controllers."""

__all__ = ["CONTROLLERS", "Controller", "Deadband", "Feedback", "KalmanFeedback", "NoOp", "SlotDeadband"]
