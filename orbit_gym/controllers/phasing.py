"""The flock's classical phasing law (PhaseDrag-v0): a braking-curve PD on each satellite's slot error.

The relative dynamics of differential-drag phasing (Sin, Arcak & Packard, arXiv 1710.00104, Sec. II):
a satellite's slot error e [deg] moves with its relative drift d [deg/day], and d moves with the
satellite's high-drag share s above the flock's mean (more drag, a lower and faster orbit):

    de/dt = d,    dd/dt = beta (s - mean s),    beta ~ (3/2) n (da/dt per unit share) / a.

`PhasePD` asks each satellite for the drift d* = -sign(e) min(k_p |e|, sqrt(2 b |e|)) (the time-optimal
braking curve of a bounded deceleration b, capped by a linear gain near the slot) and commands shares in
proportion to d* - d, shifted so that the satellite that needs drag least flies the low-drag attitude:
only the differences move the phases, and every share above zero costs the flock altitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.controllers.laws import Controller
from orbit_gym.envs.phase_drag import (
    ALTITUDE_SCALE_M,
    DRIFT_SCALE_DEG_PER_DAY,
    N_FEATURES,
    O_ALTITUDE,
    O_DRIFT,
    O_FREE,
    O_PHASE,
    PHASE_SCALE_DEG,
)
from orbit_gym.physics import MU_EARTH, R_EARTH
from orbit_gym.physics.phasing import DAY_S


@dataclass
class PhasePD(Controller):
    """Braking-curve PD phasing on PhaseDrag-v0's observation (4N + 1 entries; actions (N,)).

    `k_p` [1/day]: drift asked per degree of error near the slot; `brake` [deg/day^2]: the deceleration
    the braking curve assumes (below the nominal authority, ~0.08 deg/day^2 per unit share at 500 km and
    moderate solar activity, since the hidden authority may be half of it); `gain` [day/deg]: share per
    deg/day of drift error. Defaults from a grid of 12 (k_p in 0.05, 0.2; brake in 0.005, 0.01, 0.02; gain
    in 2, 10) on 8 training episodes (seeds 10-17, 96 episodes, ~4 min): 5 of 8 phased, in 253 days on
    average (the first defaults, 0.05 / 0.01 / 2: none).
    """

    k_p: float = 0.2
    brake: float = 0.005
    gain: float = 10.0

    obs_size = N_FEATURES + 1
    tasks = ("PhaseDrag-v0",)

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """Actions (n, N) in [-1, 1] for observations (n, 4N + 1)."""
        k = obs.shape[-1]
        if (k - 1) % N_FEATURES:
            raise ValueError(f"observation: expected 4N + 1 entries (PhaseDrag-v0), got {k}")
        f = obs[:, :-1].reshape(obs.shape[0], -1, N_FEATURES).astype(np.float64)
        err = f[..., O_PHASE] * PHASE_SCALE_DEG
        drift = f[..., O_DRIFT] * DRIFT_SCALE_DEG_PER_DAY
        mag = np.abs(err)
        wanted = -np.sign(err) * np.minimum(self.k_p * mag, np.sqrt(2.0 * self.brake * mag))
        c = self.gain * (wanted - drift)
        share = np.clip(c - c.min(axis=1, keepdims=True), 0.0, 1.0)
        return (2.0 * share - 1.0).astype(np.float32)


@dataclass
class _LPState:
    """What `PhaseLPMPC` remembers of one episode: the last observation and shares, the decay fit, the horizon."""

    altitude_m: NDArray[np.float64]
    shares: NDArray[np.float64] | None = None
    sums: NDArray[np.float64] = field(default_factory=lambda: np.zeros(5))
    horizon: int = 0


@dataclass
class PhaseLPMPC(Controller):
    """Shrinking-horizon LP phasing after Sin, Arcak & Packard (arXiv 1710.00104), on PhaseDrag-v0's observation.

    Each day it solves a linear programme over the high-drag shares s_kj of every satellite k and day j of a
    horizon of H days (SciPy's HiGHS), on the linearised dynamics of Sin et al. (their Eqs. for r, omega and
    theta with the area as input): a day at share s lowers the semi-major axis by c0 + c1 s [m] and raises
    the mean motion by gamma s = (3/2) n c1 s / a, so at the horizon

        e_k(H) = e_k + H d_k + gamma sum_j (H - j - 1/2) s_kj,    d_k(H) = d_k + gamma sum_j s_kj

    (up to terms common to the flock). Constraints: every pair of satellites within `phase_margin_deg` of
    each other's slot-relative phase and `drift_margin_deg_per_day` of each other's drift at H; the day's
    shares inside what pre-emption leaves (known for the coming day, `expected_free` after it). Objective:
    Sin et al.'s lifetime, the largest total share of any satellite (the lowest final orbit), minimised.
    H is the shortest feasible horizon (a shrinking horizon while it stays feasible, else searched up to
    `max_horizon_days`; beyond it, the terminal constraints are softened). c0 and c1 are fitted online to
    the observed semi-major-axis changes against the shares flown (forgetting factor `forgetting`), from the
    prior `prior_c1_m` m/day per unit share; n and a are those of `altitude_km`. The law does not know the
    hidden per-satellite errors: the daily re-plan absorbs them. One day's command: the first day's shares.
    """

    altitude_km: float = 500.0
    preempt_duty: float = 0.3
    expected_free: float = 0.91
    phase_margin_deg: float = 0.05
    drift_margin_deg_per_day: float = 0.004
    prior_c1_m: float = 50.0
    forgetting: float = 0.8
    max_horizon_days: int = 365

    obs_size = N_FEATURES + 1
    tasks = ("PhaseDrag-v0",)

    def act(self, obs: NDArray[np.float32], state: Any, episode_start: Any) -> tuple[NDArray[Any], Any]:
        n_env = obs.shape[0]
        starts = np.ones(n_env, bool) if episode_start is None else np.asarray(episode_start, bool).reshape(-1)
        states = list(state) if isinstance(state, list) and len(state) == n_env else [None] * n_env
        actions = []
        for i in range(n_env):
            s = None if starts[i] else states[i]
            a, states[i] = self._one(obs[i].astype(np.float64), s)
            actions.append(a)
        return np.stack(actions), states

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        return self.act(obs, None, None)[0].astype(np.float32)

    # --- one flock --------------------------------------------------------------------------------------
    def _one(self, obs: NDArray[np.float64], state: _LPState | None) -> tuple[NDArray[np.float64], _LPState]:
        k = obs.shape[-1]
        if (k - 1) % N_FEATURES:
            raise ValueError(f"observation: expected 4N + 1 entries (PhaseDrag-v0), got {k}")
        f = obs[:-1].reshape(-1, N_FEATURES)
        err = f[:, O_PHASE] * PHASE_SCALE_DEG
        drift = f[:, O_DRIFT] * DRIFT_SCALE_DEG_PER_DAY
        altitude = f[:, O_ALTITUDE] * ALTITUDE_SCALE_M
        free = np.clip(f[:, O_FREE], 0.0, 1.0)
        if state is None:
            state = _LPState(altitude_m=altitude.copy())
        elif state.shares is not None:  # fit the day's decay: loss = c0 + c1 s
            loss = state.altitude_m - altitude
            s = state.shares
            lam = self.forgetting
            state.sums = lam * state.sums + np.array([s.size, s.sum(), (s * s).sum(), loss.sum(), (s * loss).sum()])
        state.altitude_m = altitude.copy()
        gamma = self._gamma(state)
        lo0 = self.preempt_duty * (1.0 - free)
        hi0 = lo0 + free
        shares, state.horizon = self._plan(err, drift, gamma, lo0, hi0, state.horizon)
        state.shares = shares
        duty = np.where(free > 1e-9, (shares - lo0) / np.maximum(free, 1e-9), 0.0)
        return np.clip(2.0 * duty - 1.0, -1.0, 1.0), state

    def _gamma(self, state: _LPState) -> float:
        """Drift gained per day at a unit share [deg/day^2], from the fitted c1 [m/day]."""
        m, sx, sxx, sy, sxy = state.sums
        c1 = self.prior_c1_m
        var = m * sxx - sx * sx
        if m > 0 and var > 1e-6 * max(m * m, 1.0):
            c1 = max((m * sxy - sx * sy) / var, 0.05 * self.prior_c1_m)
        a = R_EARTH + self.altitude_km * 1e3
        n = math.sqrt(MU_EARTH / a**3)
        return math.degrees(1.5 * n * c1 / a) * DAY_S

    def _plan(
        self,
        err: NDArray[np.float64],
        drift: NDArray[np.float64],
        gamma: float,
        lo0: NDArray[np.float64],
        hi0: NDArray[np.float64],
        previous: int,
    ) -> tuple[NDArray[np.float64], int]:
        """The first day's shares of the shortest feasible horizon, and that horizon."""
        h_max = int(self.max_horizon_days)
        tried: dict[int, NDArray[np.float64] | None] = {}

        def solve(h: int) -> NDArray[np.float64] | None:
            if h not in tried:
                tried[h] = self._lp(err, drift, gamma, lo0, hi0, h, soft=False)
            return tried[h]

        if previous > 1 and solve(previous - 1) is not None:
            low_ok = previous - 1
            # shrink further while it stays feasible (the model may have been pessimistic)
            while low_ok > 1 and solve(low_ok - 1) is not None:
                low_ok -= 1
            plan = solve(low_ok)
            assert plan is not None
            return plan, low_ok
        if solve(h_max) is None:
            plan = self._lp(err, drift, gamma, lo0, hi0, h_max, soft=True)
            assert plan is not None
            return plan, h_max
        lo, hi = 0, h_max  # lo infeasible (or zero), hi feasible
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if solve(mid) is not None:
                hi = mid
            else:
                lo = mid
        plan = solve(hi)
        assert plan is not None
        return plan, hi

    def _lp(
        self,
        err: NDArray[np.float64],
        drift: NDArray[np.float64],
        gamma: float,
        lo0: NDArray[np.float64],
        hi0: NDArray[np.float64],
        h: int,
        soft: bool,
    ) -> NDArray[np.float64] | None:
        """Solve the horizon-h LP; the first day's shares (N,), or None when infeasible."""
        try:
            from scipy.optimize import linprog
            from scipy.sparse import coo_matrix, hstack, vstack
        except ImportError as e:  # pragma: no cover - scipy comes with the flock extra
            raise ImportError("phase_lp_mpc needs SciPy: pip install orbit_gym[flock]") from e
        n = err.size
        nv = n * h  # shares s_kj at column k * h + j; then z (the largest total share), m_p, m_d; then slacks
        iz, ip, idd, nx = nv, nv + 1, nv + 2, nv + 3
        weights = gamma * (h - np.arange(h) - 0.5)
        # every satellite's terminal phase within eps_p of a common m_p, its drift within eps_d of m_d
        k_of = np.repeat(np.arange(n), h)
        cols = np.arange(nv)
        phase = coo_matrix(
            (np.concatenate([np.tile(weights, n), -np.ones(n)]), (np.r_[k_of, np.arange(n)], np.r_[cols, [ip] * n])),
            shape=(n, nx),
        ).tocsr()
        drift_rows = coo_matrix(
            (np.concatenate([np.full(nv, gamma), -np.ones(n)]), (np.r_[k_of, np.arange(n)], np.r_[cols, [idd] * n])),
            shape=(n, nx),
        ).tocsr()
        e_now = err + h * drift  # the terminal phases without control
        eps_p, eps_d = self.phase_margin_deg, self.drift_margin_deg_per_day
        total = coo_matrix(  # z >= sum_j s_kj
            (np.concatenate([np.ones(nv), -np.ones(n)]), (np.r_[k_of, np.arange(n)], np.r_[cols, [iz] * n])),
            shape=(n, nx),
        ).tocsr()
        a_ub = vstack([phase, -phase, drift_rows, -drift_rows, total]).tocsr()
        b_ub = np.concatenate([eps_p - e_now, eps_p + e_now, eps_d - drift, eps_d + drift, np.zeros(n)])
        lo_f = self.preempt_duty * (1.0 - self.expected_free)
        bounds = np.empty((nx, 2))
        bounds[:nv, 0] = lo_f
        bounds[:nv, 1] = lo_f + self.expected_free
        bounds[0:nv:h, 0] = lo0
        bounds[0:nv:h, 1] = hi0
        bounds[iz] = (0.0, np.inf)
        bounds[ip] = bounds[idd] = (-np.inf, np.inf)
        c = np.zeros(nx)
        c[iz] = 1.0
        c[:nv] = 1e-3 / max(h, 1)  # prefer less drag overall among the min-max solutions
        if soft:  # slack on every terminal row, priced far above the lifetime
            m = a_ub.shape[0] - n
            slack = coo_matrix((-np.ones(m), (np.arange(m), np.arange(m))), shape=(a_ub.shape[0], m))
            a_ub = hstack([a_ub, slack]).tocsr()
            c = np.concatenate([c, np.full(m, 1e3 / max(eps_p, 1e-9))])
            bounds = np.vstack([bounds, np.column_stack([np.zeros(m), np.full(m, np.inf)])])
        res = linprog(c, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
        if res.status != 0:
            return None
        return np.asarray(res.x[:nv:h], dtype=np.float64)


__all__ = ["PhaseLPMPC", "PhasePD"]
