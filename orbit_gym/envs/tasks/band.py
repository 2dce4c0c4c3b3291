"""The band task (OrbitKeep-v0, OrbitKeepRealistic-v0): keep the tracked semi-major axis inside a band.

Observation (from the navigation estimate): sma error / band, its change over
the last decision / the sma gain of a full-thrust step, eccentricity / 1e-3,
sin and cos of the argument of latitude, propellant fraction, time left,
last applied thrust (R, T, N). Reward terms: in band, -(error / band)^2
saturating at the box, -delta-v / full-step delta-v, terminal penalty.
Terminated: the true sma error leaves the box, or the satellite falls below
the floor.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from orbit_gym.physics.element_kernels import rv2coe

from ..layout import (
    C_A_TARGET,
    C_BAND,
    C_BOX,
    C_DRY,
    C_DV_SCALE,
    C_E_SCALE,
    C_HORIZON,
    C_MU,
    C_PROP0,
    C_RATE_SCALE,
    C_SMA_OBS_MAX,
    C_W_IN,
    C_W_PROP,
    C_W_TERM,
    C_W_TRACK,
    ECC_OBS_MAX,
    I_IN_BAND,
    I_R_IN,
    I_R_PROP,
    I_R_TERM,
    I_R_TRACK,
    RATE_OBS_MAX,
    S_A_PREV,
    S_LAST,
    S_MASS,
    S_TIME,
)

O_SMA, O_RATE, O_ECC, O_SIN_U, O_COS_U, O_PROP, O_TIME_LEFT, O_LAST = 0, 1, 2, 3, 4, 5, 6, 7
N_OBS = 10


def bounds(cfg: NDArray[np.float64]) -> tuple[list[float], list[float]]:
    """(low, high) of the task's own observation entries."""
    box = float(cfg[C_SMA_OBS_MAX])
    low = [-box, -RATE_OBS_MAX, 0.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, -1.0]
    high = [box, RATE_OBS_MAX, ECC_OBS_MAX, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    return low, high


@njit(cache=True, error_model="numpy", inline="always")
def clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, error_model="numpy")
def observe_orbit(
    sim: NDArray[np.float64], cfg: NDArray[np.float64], est: NDArray[np.float64], obs: NDArray[np.float32], o: int
) -> float:
    """Eccentricity / 1e-3, sin u, cos u, propellant, time left and the last thrust into obs[o:o + 8] (the
    entries every task shares); returns the estimate's eccentricity."""
    _, _, e, _, _, argp, nu = rv2coe(est[0], est[1], est[2], est[3], est[4], est[5], cfg[C_MU])
    u = argp + nu
    obs[o] = clip(e / cfg[C_E_SCALE], 0.0, ECC_OBS_MAX)
    obs[o + 1] = math.sin(u)
    obs[o + 2] = math.cos(u)
    prop0 = cfg[C_PROP0]
    obs[o + 3] = clip((sim[S_MASS] - cfg[C_DRY]) / prop0, 0.0, 1.0) if prop0 > 0.0 else 0.0
    obs[o + 4] = clip(1.0 - sim[S_TIME] / cfg[C_HORIZON], 0.0, 1.0)
    for k in range(3):
        obs[o + 5 + k] = sim[S_LAST + k]
    return e


@njit(cache=True, error_model="numpy")
def observe(
    sim: NDArray[np.float64], cfg: NDArray[np.float64], est: NDArray[np.float64], a_obs: float, obs: NDArray[np.float32]
) -> float:
    """The task's observation from the estimate `est` and its tracked sma `a_obs` [m] (S_A_PREV is the
    previous decision's); returns the estimate's eccentricity."""
    box = cfg[C_SMA_OBS_MAX]
    obs[O_SMA] = clip((a_obs - cfg[C_A_TARGET]) / cfg[C_BAND], -box, box)
    obs[O_RATE] = clip((a_obs - sim[S_A_PREV]) / cfg[C_RATE_SCALE], -RATE_OBS_MAX, RATE_OBS_MAX)
    return observe_orbit(sim, cfg, est, obs, O_ECC)


@njit(cache=True, error_model="numpy", inline="always")
def penalties(cfg: NDArray[np.float64], scaled: float, box: float, step_dv: float, terminated: bool, info) -> None:  # type: ignore[no-untyped-def]
    """The tracking, propellant and terminal terms every task shares (tracking saturating at `box`)."""
    s = clip(scaled, -box, box)
    info[I_R_TRACK] = -cfg[C_W_TRACK] * s * s
    info[I_R_PROP] = -cfg[C_W_PROP] * step_dv / cfg[C_DV_SCALE]
    info[I_R_TERM] = -cfg[C_W_TERM] if terminated else 0.0


@njit(cache=True, error_model="numpy")
def reward(cfg: NDArray[np.float64], a_true: float, step_dv: float, fell: bool, info: NDArray[np.float64]) -> bool:
    """Reward terms into `info` from the true sma `a_true` [m]; returns whether the episode terminates."""
    err = a_true - cfg[C_A_TARGET]
    terminated = fell or not abs(err) <= cfg[C_BOX]  # NaN-safe: a NaN error terminates too
    info[I_R_IN] = cfg[C_W_IN] * info[I_IN_BAND]
    penalties(cfg, err / cfg[C_BAND], cfg[C_BOX] / cfg[C_BAND], step_dv, terminated, info)
    return terminated
