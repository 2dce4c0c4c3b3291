"""Model-predictive station keeping: a small quadratic programme over the next hours, solved at every decision.

The model is the mean dynamics the filter of `estimation` tracks, in the
observation's units (band, window, steps): the sma error grows by drag's
estimated per-step change r and by b u for an along-track thrust u; in
`SlotMPC` the slot error drifts by Kepler's third law. Over a horizon of H
steps the plan u_0..u_{H-1} minimises

    J(u) = sum_k w_s s_k^2 + w_e e_k^2 + rho sum_k u_k,   0 <= u_k <= ub_k,

(w_s = 0 in `MPC`), a convex box-constrained QP (the outputs are linear in
u). The bound ub_k is what the observation says the thruster can do in step
k: 0 while an outage runs (and for `outage_guess_steps` after one is due),
and in the Earth's shadow what the battery above its reserve pays for,
spread over the shadow's length. The QP is solved for every satellite at
once by accelerated projected gradient (FISTA: Beck & Teboulle, SIAM J.
Imaging Sci. 2, 2009), warm-started from the previous plan shifted by a
step; only u_0 is applied (receding horizon: Rawlings, Mayne & Diehl,
*Model Predictive Control*, 2nd ed., 2017, Ch. 1-2), through the pulse
modulator when the thruster has a minimum throttle. The plan and the filter
go through SB3's `state` argument of `predict`.

With the forecast of the -v1 tasks in the observation, drag's change over
the horizon follows it: the rate r of step k is r m_k with
m_k = exp(gamma (g(A_k) - g(A_0))), A_k the forecast daily Ap of the UTC day
step k falls in (episodes start at UTC midnight), A_0 today's, and
g(A) = 0.2 ln(1 + A / 20) the orbit-averaged response of NRLMSIS 2.1's
ln density to a steady ap at 300 km (F10.7 180: +0.16 at Ap 30, +0.31 at
100, +0.49 at 200 over Ap 4; fitted to within 0.03); gamma =
`forecast_gain` (1: the model's own response).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.controllers.estimation import FILTER_COLUMNS, filter_start, filter_update, pulses
from orbit_gym.controllers.laws import Controller, resume_state
from orbit_gym.envs.layout import N_FORECAST_OBS, N_SPACECRAFT_OBS
from orbit_gym.envs.tasks import band, slot

_SAMPLES = 8
"""samples per step of the sunlit and available fractions"""
_DAY_S = 86400.0


@dataclass
class MPC(Controller):
    """MPC on the mean sma for the band tasks (OrbitKeep-v0, OrbitKeepRealistic-v0).

    Defaults are for OrbitKeepRealistic-v0 (300 km, 600 s decisions, 500 m band, its spacecraft); the
    weights and horizon come from a search on training seeds (benchmarks/tune_controllers.py). On
    OrbitKeep-v0 (no power or outage entries in the observation) the bounds are 1.
    """

    horizon: int = 72
    """steps planned ahead [-] (72 = 12 h: longer than the longest outage)"""
    propellant_weight: float = 0.05
    """rho: cost of a full-thrust step against a squared band of error held for a step [-]"""
    band_per_step: float = 0.207
    """sma gain of a full-thrust step [band]: 2 (F/m) dt / (n band)"""
    sigma: float = 0.35
    """navigation noise of the observed sma error [band]"""
    rate_noise: float = 0.002
    """random walk of drag's per-step change [band/step per step]"""
    min_throttle: float = 0.3
    """the thruster's minimum throttle [-] (0: continuous)"""
    decision_interval_s: float = 600.0
    """the task's step [s]"""
    period_s: float = 5431.0
    """orbital period [s]: 2 pi sqrt(a^3 / mu) at 300 km"""
    battery_usable_wh: float = 45.0
    """battery energy above the reserve at full charge [Wh]: 30 % of 150 Wh"""
    thruster_w: float = 163.0
    """thruster input at full thrust [W]"""
    battery_reserve: float = 0.7
    """state of charge the thruster may not draw below [-]"""
    outage_guess_steps: float = 30.0
    """assumed length of an announced outage [steps]: 5 h, the mean of 2-8 h"""
    iterations: int = 60
    """FISTA iterations per decision [-]"""
    forecast_gain: float = 1.0
    """gamma: how strongly the forecast Ap moves the predicted drag (0: ignore the forecast) [-]"""

    @property
    def state_size(self) -> int:
        """the filter's columns (`estimation`), the last plan (horizon entries), then the decisions since the
        episode's start"""
        return FILTER_COLUMNS + self.horizon + 1

    def drag_profile(self, obs: NDArray[np.float32], s: NDArray[np.float64]) -> NDArray[np.float64] | None:
        """m (n, H): drag's predicted rate of each planned step over the current one, from the forecast entries
        (None without them, or with a zero gain)."""
        o = self.obs_size + N_SPACECRAFT_OBS  # the forecast follows the spacecraft's entries
        if obs.shape[1] < o + N_FORECAST_OBS or self.forecast_gain == 0.0:
            return None
        forecast = obs[:, o : o + 3].astype(np.float64) * 100.0  # Ap of today, tomorrow, the day after
        day = np.floor((s[:, -1:] + np.arange(self.horizon)) * self.decision_interval_s / _DAY_S)
        day -= np.floor(s[:, -1:] * self.decision_interval_s / _DAY_S)
        ap = np.take_along_axis(forecast, np.clip(day, 0, 2).astype(np.int64), axis=1)
        g = 0.2 * np.log1p(ap / 20.0) - 0.2 * np.log1p(forecast[:, :1] / 20.0)
        return np.exp(self.forecast_gain * g)

    # -- the model: outputs y = y_free + G u -------------------------------------------------------------
    sma_entry = band.O_SMA
    thrust_entry = band.O_LAST + 1

    def _drift(self, s: NDArray[np.float64], obs: NDArray[np.float32], first: int) -> NDArray[np.float64]:
        """e_k with no thrust for k = first..H: the filter's sma error plus drag's rate summed over the steps
        before k (each scaled by `drag_profile` when the forecast is there)."""
        m = self.drag_profile(obs, s)
        if m is None:
            k = np.arange(first, self.horizon + 1)
            return s[:, 0:1] + k * s[:, 1:2]
        steps = np.concatenate([np.zeros((s.shape[0], 1)), np.cumsum(m, axis=1)], axis=1)[:, first:]
        return s[:, 0:1] + steps * s[:, 1:2]

    def _outputs(self, s: NDArray[np.float64], obs: NDArray[np.float32]) -> NDArray[np.float64]:
        """y_free (n, ny): the outputs with no thrust."""
        return self._drift(s, obs, 1)

    @cached_property
    def _gain(self) -> NDArray[np.float64]:
        """G (ny, H): the outputs' response to the plan."""
        h = self.horizon
        return self.band_per_step * np.tril(np.ones((h, h)))

    @cached_property
    def _step(self) -> float:
        """1 / the gradient's Lipschitz constant, 2 lambda_max(G^T G)."""
        g = self._gain
        return 1.0 / (2.0 * float(np.linalg.eigvalsh(g.T @ g)[-1]))

    # -- what the thruster can do ---------------------------------------------------------------------------
    def bounds(self, obs: NDArray[np.float32]) -> NDArray[np.float64]:
        """ub (n, H): the fraction of each planned step the thruster is available and powered for."""
        n, h = obs.shape[0], self.horizon
        o = self.obs_size
        if obs.shape[1] < o + 8:
            return np.ones((n, h))
        entry, leave, charge, available, wait = (obs[:, o + i, None, None].astype(np.float64) for i in range(1, 6))
        dt = self.decision_interval_s
        t = np.arange(h)[:, None] + (np.arange(_SAMPLES) + 0.5) / _SAMPLES  # (H, samples) [steps]
        dark_length = np.mod(leave - entry, 1.0)  # [orbits]
        dark = np.mod(t * dt / self.period_s - entry, 1.0) < dark_length
        # what the battery's usable share pays for, spread over the shadow (it recharges in the sunlit arc)
        usable_j = np.clip((charge - self.battery_reserve) / (1.0 - self.battery_reserve), 0.0, 1.0)
        usable_j = usable_j * self.battery_usable_wh * 3600.0
        dark_s = np.maximum(dark_length * self.period_s, 1.0)
        power = np.where(dark, np.clip(usable_j / (self.thruster_w * dark_s), 0.0, 1.0), 1.0)
        due = wait * _DAY_S / dt  # [steps] to the outage's start (to its end during one)
        out = np.where(available > 0.5, (t >= due) & (t < due + self.outage_guess_steps) & (wait < 1.0), t < due)
        return np.mean(np.where(out, 0.0, power), axis=2)

    # -- the law -----------------------------------------------------------------------------------------
    def plan(
        self, y_free: NDArray[np.float64], ub: NDArray[np.float64], start: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """argmin over 0 <= u <= ub of ||y_free + u G^T||^2 + rho sum u, from `start` (n, H); FISTA."""
        g, step, rho = self._gain, self._step, self.propellant_weight
        u = np.clip(start, 0.0, ub)
        z, t = u.copy(), 1.0
        for _ in range(self.iterations):
            grad = 2.0 * (y_free + z @ g.T) @ g + rho
            u_next = np.clip(z - step * grad, 0.0, ub)
            t_next = 0.5 * (1.0 + math.sqrt(1.0 + 4.0 * t * t))
            z = u_next + ((t - 1.0) / t_next) * (u_next - u)
            u, t = u_next, t_next
        return u

    def act(self, obs: NDArray[np.float32], state: Any, episode_start: Any) -> tuple[NDArray[Any], Any]:
        sma = obs[:, self.sma_entry]
        fresh = filter_start(sma, self.sigma, self.state_size)
        s, resumed = resume_state(state, episode_start, fresh)
        if resumed:
            filter_update(s, sma, obs[:, self.thrust_entry], self.band_per_step, self.sigma, self.rate_noise)
        plan = slice(FILTER_COLUMNS, FILTER_COLUMNS + self.horizon)
        previous = s[:, plan]
        start = np.concatenate([previous[:, 1:], previous[:, -1:]], axis=1)  # the last plan, a step on
        u = self.plan(self._outputs(s, obs), self.bounds(obs), start)
        s[:, plan] = u
        s[:, -1] += 1.0
        actions = np.zeros((obs.shape[0], 3), dtype=np.float32)
        actions[:, 1] = pulses(s, u[:, 0].copy(), self.min_throttle)
        return actions, s


@dataclass
class SlotMPC(MPC):
    """MPC on the slot error and the mean sma for SlotKeep-v0 (its defaults: 1 km band, 10 km window; horizon
    and sma weight from a 9-point search on training seeds, benchmarks/tune_controllers.py).

    The slot error s [window] drifts by ds/dt = -(3/2) n da (Kepler's third law; Vallado, Fundamentals of
    Astrodynamics and Applications, 4th ed., Sec. 11.5): per step s' = s + c (e + e') / 2 with
    c = -(3/2) n dt band / window, e the sma error [band]; the cost weighs s^2 (the task's tracking term)
    and `sma_weight` e^2 (the sma box ends the episode).
    """

    horizon: int = 36
    band_per_step: float = 0.1035
    """sma gain of a full-thrust step [band]: 0.207 x 500 m / 1000 m"""
    sigma: float = 0.174
    """navigation noise of the observed sma error [band]: 174 m over 1000 m"""
    slot_per_step: float = -1.5 * (2.0 * math.pi / 5431.0) * 600.0 * 1000.0 / 10000.0
    """c: slot drift per step per band of sma error [window]"""
    sma_weight: float = 0.03
    """w_e: weight of the squared sma error against the squared slot error [-]"""
    propellant_weight: float = 0.05

    obs_size = slot.N_OBS
    tasks = ("SlotKeep-v0", "SlotKeep-v1")
    sma_entry = slot.O_SMA
    thrust_entry = slot.O_ORBIT + 6

    def _outputs(self, s: NDArray[np.float64], obs: NDArray[np.float32]) -> NDArray[np.float64]:
        e = self._drift(s, obs, 0)  # e_0..e_H with no thrust
        slot_error = obs[:, slot.O_SLOT, None] + (e @ self._trapezoid.T) * self.slot_per_step
        return np.concatenate([slot_error, math.sqrt(self.sma_weight) * e[:, 1:]], axis=1)

    @cached_property
    def _trapezoid(self) -> NDArray[np.float64]:
        """A (H, H+1): s_k - s_0 = c (A e)_k, the trapezoidal sum of e_0..e_k."""
        h = self.horizon
        lower = np.tril(np.ones((h, h + 1)))  # m <= k-1 in row k-1
        upper = np.tril(np.ones((h, h + 1)), 1)  # m <= k
        upper[:, 0] = 0.0  # 1 <= m <= k
        return 0.5 * (lower + upper)

    @cached_property
    def _gain(self) -> NDArray[np.float64]:
        h = self.horizon
        e_gain = self.band_per_step * np.tril(np.ones((h + 1, h)), -1)  # e_k gains b u_j for j < k
        slot_gain = self.slot_per_step * self._trapezoid @ e_gain
        return np.concatenate([slot_gain, math.sqrt(self.sma_weight) * e_gain[1:]], axis=0)


__all__ = ["MPC", "SlotMPC"]
