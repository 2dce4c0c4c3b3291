"""The slot task (SlotKeep-v0): stay within an along-track window of a slot moving on the target orbit.

The slot is a reference satellite on the circular target orbit (energy-based
semi-major axis = the target, the satellite's orbit plane at reset),
propagated under the zonal gravity alone (J2.. the force model's degree):
it moves at the nominal mean motion with J2's secular rates, and shares the
satellite's short-period J2 motion, so that the slot error, the along-track
angle from the slot to the satellite in the slot's orbit plane times its
radius (positive ahead), is free of it. A sma error da drifts the slot error
at -(3/2) n da (Kepler's third law), so the error integrates the sma error
twice against drag: a double integrator with an unknown disturbance.

Observation: slot error / window, its change over the last decision / the
drift of one step at a one-band sma error (1.5 n band dt), sma error / band,
its change / the sma gain of a full-thrust step, then the entries the band
task also has (eccentricity, sin and cos u, propellant, time left, last
thrust). Reward terms: in window, -(slot error / window)^2 saturating at the
window box, -delta-v / full-step delta-v, terminal penalty. Terminated: the
slot error leaves the window box, the sma error the sma box, or the satellite
falls below the floor.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from orbit_gym.physics.forces import zonal_gravity_model
from orbit_gym.physics.integrators import integrate

from ..layout import (
    C_A_TARGET,
    C_BAND,
    C_BOX,
    C_DT,
    C_METHOD,
    C_NSUB,
    C_PARAMS,
    C_RATE_SCALE,
    C_RE,
    C_SLOT_RATE_SCALE,
    C_SMA_OBS_MAX,
    C_W_IN,
    C_WINDOW,
    C_WINDOW_BOX,
    I_IN_WINDOW,
    I_R_IN,
    I_SLOT,
    RATE_OBS_MAX,
    S_A_PREV,
    S_REF,
    S_SLOT_PREV,
)
from .band import clip, observe_orbit, penalties

O_SLOT, O_SLOT_RATE, O_SMA, O_RATE, O_ORBIT = 0, 1, 2, 3, 4
N_OBS = 12


def bounds(cfg: NDArray[np.float64]) -> tuple[list[float], list[float]]:
    """(low, high) of the task's own observation entries."""
    wbox = float(cfg[C_WINDOW_BOX] / cfg[C_WINDOW] + 1.0)
    box = float(cfg[C_SMA_OBS_MAX])
    low = [-wbox, -RATE_OBS_MAX, -box, -RATE_OBS_MAX, 0.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, -1.0]
    high = [wbox, RATE_OBS_MAX, box, RATE_OBS_MAX, 10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    return low, high


@njit(cache=True, error_model="numpy")
def slot_error(ref: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Along-track distance [m] from the slot `ref` to the satellite `y` (positive ahead): the angle about the
    slot's orbit normal from its position to the satellite's projection, times the slot's radius."""
    rx, ry, rz = ref[0], ref[1], ref[2]
    hx, hy, hz = ry * ref[5] - rz * ref[4], rz * ref[3] - rx * ref[5], rx * ref[4] - ry * ref[3]
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    r = math.sqrt(rx * rx + ry * ry + rz * rz)
    cx, cy, cz = ry * y[2] - rz * y[1], rz * y[0] - rx * y[2], rx * y[1] - ry * y[0]  # r_ref x r
    sin_part = (hx * cx + hy * cy + hz * cz) / (hn * r)
    cos_part = (rx * y[0] + ry * y[1] + rz * y[2]) / r
    return r * math.atan2(sin_part, cos_part)


@njit(cache=True, error_model="numpy")
def move_slot(sim, cfg, table, eph, t_start: float, steps: int) -> None:  # type: ignore[no-untyped-def]
    """Propagate the slot by the `steps` integrator steps the satellite took from `t_start` [s] (zonal
    gravity, the same integrator and step; fewer than a decision's when the satellite fell). The slot's
    gravity is static, so the time window plays no part."""
    if steps == 0:
        return
    h = cfg[C_DT] / int(cfg[C_NSUB])
    fm = zonal_gravity_model(cfg[C_PARAMS:])
    ref = sim[S_REF : S_REF + 6]
    integrate(ref, steps, h, int(cfg[C_METHOD]), fm, table, 1.0, 0.0, 0.0, 0.0, True, -cfg[C_RE], t_start, eph)


@njit(cache=True, error_model="numpy")
def observe(
    sim: NDArray[np.float64], cfg: NDArray[np.float64], est: NDArray[np.float64], a_obs: float, obs: NDArray[np.float32]
) -> tuple[float, float]:
    """The task's observation from the estimate `est` and its tracked sma `a_obs` [m]; returns the observed
    slot error [m] and the estimate's eccentricity (S_SLOT_PREV and S_A_PREV hold the previous decision's)."""
    s_obs = slot_error(sim[S_REF : S_REF + 6], est)
    wbox = cfg[C_WINDOW_BOX] / cfg[C_WINDOW] + 1.0
    box = cfg[C_SMA_OBS_MAX]
    obs[O_SLOT] = clip(s_obs / cfg[C_WINDOW], -wbox, wbox)
    obs[O_SLOT_RATE] = clip((s_obs - sim[S_SLOT_PREV]) / cfg[C_SLOT_RATE_SCALE], -RATE_OBS_MAX, RATE_OBS_MAX)
    obs[O_SMA] = clip((a_obs - cfg[C_A_TARGET]) / cfg[C_BAND], -box, box)
    obs[O_RATE] = clip((a_obs - sim[S_A_PREV]) / cfg[C_RATE_SCALE], -RATE_OBS_MAX, RATE_OBS_MAX)
    return s_obs, observe_orbit(sim, cfg, est, obs, O_ORBIT)


@njit(cache=True, error_model="numpy")
def reward(
    sim: NDArray[np.float64],
    cfg: NDArray[np.float64],
    a_true: float,
    step_dv: float,
    fell: bool,
    info: NDArray[np.float64],
) -> bool:
    """Slot info and reward terms into `info` from the truth; returns whether the episode terminates."""
    s = slot_error(sim[S_REF : S_REF + 6], sim[0:6])
    info[I_SLOT] = s
    info[I_IN_WINDOW] = 1.0 if abs(s) <= cfg[C_WINDOW] else 0.0
    err = a_true - cfg[C_A_TARGET]
    terminated = fell or not abs(s) <= cfg[C_WINDOW_BOX] or not abs(err) <= cfg[C_BOX]
    info[I_R_IN] = cfg[C_W_IN] * info[I_IN_WINDOW]
    penalties(cfg, s / cfg[C_WINDOW], cfg[C_WINDOW_BOX] / cfg[C_WINDOW], step_dv, terminated, info)
    return terminated
