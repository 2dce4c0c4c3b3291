"""The MDP of every task as numba kernels: one reset and one step per satellite, shared by every env class.

A satellite's whole simulation state lives in one float64 row `sim`
(`layout.S_*`), the scenario in one float64 vector `cfg` (`layout.C_*`, from
`pack.pack_config`), its Sun/Moon/NRLMSIS rows in a small moving window
`eph`. `step_one` does a decision step's work in one call: action checks,
the shared spacecraft dynamics (`spacecraft.advance`), the navigation
estimate (`sensors`), then the task's observation, reward and termination
(`tasks.band`, `tasks.slot`, chosen by cfg[C_TASK]), writing into
preallocated arrays, so the Python env classes only move scalars. No
gymnasium here.

The last argument of every kernel, `full` (`machinery(cfg)`), is None for a
scenario without the realistic machinery: numba then compiles a kernel of its
own with every `full is not None` branch removed before typing (calendar rows,
power, outages, the spacecraft's observation, the slot), in ~11 s instead of
~23 s, and caches both. A constant argument is passed as a plain type
(`np.bool_(True)`, `np.int64(n)`), not a literal: numba compiles a separate
specialisation for each literal value.
"""

from __future__ import annotations

import math

import numpy as np
from numba import carray, njit, prange
from numpy.typing import NDArray

from orbit_gym.physics.element_kernels import coe2rv, rv2coe
from orbit_gym.physics.forces import F_ATM, density_height, model_density, zonal_energy_sma, zonal_potential
from orbit_gym.physics.integrators import EVALUATIONS_PER_STEP, METHODS
from orbit_gym.physics.scratch import stack_pointer

from . import sensors, spacecraft
from .layout import (
    C_A_TARGET,
    C_BAND,
    C_BATTERY_J,
    C_DRY,
    C_EPHEMERIS,
    C_FIRST_DAY,
    C_FORECAST,
    C_GEODETIC,
    C_INC,
    C_METHOD,
    C_MU,
    C_NSUB,
    C_OBSERVE_SPACECRAFT,
    C_OUT_RATE,
    C_PARAMS,
    C_RE,
    C_SOLAR_W,
    C_TASK,
    C_WET,
    D_ARG_LAT,
    D_ARGP,
    D_CHARGE,
    D_ECC,
    D_EPOCH,
    D_KEY,
    D_OFFSET,
    D_RAAN,
    D_RHO,
    D_SLOT,
    D_THRUST_SCALE,
    I_ALT,
    I_AVAILABLE,
    I_BATTERY,
    I_DENSITY,
    I_DRAG_DV,
    I_DV,
    I_ECC,
    I_IN_BAND,
    I_MODEL_ERROR,
    I_PROP,
    I_R_IN,
    I_R_PROP,
    I_R_TERM,
    I_R_TRACK,
    I_REWARD,
    I_RHO,
    I_SMA,
    I_STEP_DV,
    I_SUNLIT,
    I_TERMINATED,
    I_TIME,
    N_SPACECRAFT_OBS,
    NONFINITE_ACTION,
    OK,
    S_A_PREV,
    S_BATTERY,
    S_COUNTER,
    S_DRAG_DV,
    S_DV,
    S_EPH_K,
    S_EPOCH,
    S_ERR_K,
    S_ERR_Z,
    S_KEY,
    S_LAST,
    S_MASS,
    S_OUT_END,
    S_OUT_START,
    S_REF,
    S_RHO,
    S_SLOT_PREV,
    S_SUNLIT,
    S_THRUST_SCALE,
    S_TIME,
    TASK_SLOT,
)
from .tasks import band, slot


@njit(cache=True, error_model="numpy", inline="always")
def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, error_model="numpy")
def place_on_orbit(
    y: NDArray[np.float64], cfg: NDArray[np.float64], a: float, e: float, raan: float, argp: float, arg_lat: float
) -> None:
    """State `y` (6,) on the orbit (a, e, i = cfg's, raan, argp) at argument of latitude `arg_lat` [rad] whose
    energy-based semi-major axis (with the zonal potential) is exactly `a` [m]."""
    mu = cfg[C_MU]
    x, yy, z, vx, vy, vz = coe2rv(a * (1.0 - e * e), e, cfg[C_INC], raan, argp, arg_lat - argp, mu)
    # Rescale |v| so that the energy gives exactly a_E = a: v^2/2 + U = -mu / (2 a).
    u = zonal_potential(x, yy, z, cfg[C_PARAMS:])
    k = math.sqrt(2.0 * (-mu / (2.0 * a) - u) / (vx * vx + vy * vy + vz * vz))
    y[0], y[1], y[2], y[3], y[4], y[5] = x, yy, z, k * vx, k * vy, k * vz


@njit(cache=True, error_model="numpy")
def _finish(  # type: ignore[no-untyped-def]
    sim, cfg, table, eph, daily, step_dv: float, fell, obs, info, resetting, full
) -> None:
    """Observation, info and reward of the state `sim` has reached (after a step or a reset)."""
    p = cfg[C_PARAMS:]
    est = carray(stack_pointer(6), (6,))  # type: ignore[call-arg]  # stack scratch: no allocation a step
    noisy = sensors.estimate(sim, cfg, est)
    a_true = zonal_energy_sma(sim[0:6], p)
    a_obs = zonal_energy_sma(est, p) if noisy else a_true
    # numba prunes a branch on `full is None` before typing, not one on a variable: each slot branch names both
    slot_task = full is not None and int(cfg[C_TASK]) == TASK_SLOT
    if resetting:
        sim[S_A_PREV] = a_obs
        if full is not None and slot_task:
            sim[S_SLOT_PREV] = slot.slot_error(sim[S_REF : S_REF + 6], est)
    if full is not None and slot_task:
        s_obs, e_obs = slot.observe(sim, cfg, est, a_obs, obs)
        sim[S_SLOT_PREV] = s_obs
        n_task = slot.N_OBS
    else:
        e_obs = band.observe(sim, cfg, est, a_obs, obs)
        n_task = band.N_OBS
    if full is not None and cfg[C_OBSERVE_SPACECRAFT] != 0.0:
        sensors.observe_spacecraft(sim, cfg, est, eph, daily, cfg[C_FIRST_DAY], obs, n_task)
        if cfg[C_FORECAST] != 0.0:
            sensors.observe_forecast(sim, daily, cfg[C_FIRST_DAY], obs, n_task + N_SPACECRAFT_OBS)
    sim[S_A_PREV] = a_obs

    x, y, z = sim[0], sim[1], sim[2]
    r = math.sqrt(x * x + y * y + z * z)
    err = a_true - cfg[C_A_TARGET]
    info[I_SMA] = err
    info[I_ALT] = density_height(x, y, z, r, 1.0 / r, cfg[C_RE], cfg[C_GEODETIC])
    info[I_IN_BAND] = 1.0 if abs(err) <= cfg[C_BAND] else 0.0
    info[I_DV] = sim[S_DV]
    info[I_DRAG_DV] = sim[S_DRAG_DV]
    info[I_PROP] = sim[S_MASS] - cfg[C_DRY]
    info[I_TIME] = sim[S_TIME]
    info[I_STEP_DV] = step_dv
    info[I_RHO] = sim[S_RHO]
    info[I_ECC] = e_obs if not noisy else rv2coe(x, y, z, sim[3], sim[4], sim[5], cfg[C_MU])[2]
    # the realistic tasks' keys (OrbitKeep-v0 does not report them)
    if full is not None and cfg[C_OBSERVE_SPACECRAFT] != 0.0:
        info[I_SUNLIT] = 1.0 if sim[S_SUNLIT] >= 0.5 else 0.0
        fm = spacecraft.force_model(cfg, sim, 0.0)
        info[I_DENSITY] = sim[S_RHO] * model_density(x, y, z, r, 1.0 / r, fm, table, sim[S_TIME], eph)
        info[I_MODEL_ERROR] = spacecraft.model_error_factor(sim, eph, sim[S_TIME]) if fm[F_ATM] != 0.0 else 1.0
        info[I_BATTERY] = sim[S_BATTERY] / 3600.0
        info[I_AVAILABLE] = 1.0 if spacecraft.thruster_available(sim, cfg) else 0.0
    if resetting:
        for k in (I_R_IN, I_R_TRACK, I_R_PROP, I_R_TERM, I_REWARD, I_TERMINATED):
            info[k] = 0.0
        if full is not None and slot_task:
            slot.reward(sim, cfg, a_true, 0.0, False, info)
            for k in (I_R_IN, I_R_TRACK, I_R_PROP, I_R_TERM):
                info[k] = 0.0
        return
    if full is not None and slot_task:
        terminated = slot.reward(sim, cfg, a_true, step_dv, fell, info)
    else:
        terminated = band.reward(cfg, a_true, step_dv, fell, info)
    info[I_REWARD] = info[I_R_IN] + info[I_R_TRACK] + info[I_R_PROP] + info[I_R_TERM]
    info[I_TERMINATED] = 1.0 if terminated else 0.0


@njit(cache=True, error_model="numpy")
def reset_one(  # type: ignore[no-untyped-def]
    sim, cfg, draws, table, eph, w_by_time, ao_shape, daily, obs, info, full
) -> None:
    """Start an episode from `draws` (layout.D_*): a near-circular orbit whose tracked sma is target + offset.
    `full`: `machinery(cfg)`."""
    a_goal = cfg[C_A_TARGET] + draws[D_OFFSET]
    place_on_orbit(sim[0:6], cfg, a_goal, draws[D_ECC], draws[D_RAAN], draws[D_ARGP], draws[D_ARG_LAT])
    sim[S_MASS] = cfg[C_WET]
    sim[S_TIME] = 0.0
    sim[S_DV] = 0.0
    sim[S_DRAG_DV] = 0.0
    sim[S_RHO] = draws[D_RHO]
    for j in range(3):
        sim[S_LAST + j] = 0.0
    sim[S_EPOCH] = draws[D_EPOCH]
    sim[S_THRUST_SCALE] = draws[D_THRUST_SCALE]
    sim[S_KEY] = draws[D_KEY]
    sim[S_COUNTER] = 0.0
    sim[S_BATTERY] = draws[D_CHARGE] * cfg[C_BATTERY_J] if cfg[C_SOLAR_W] > 0.0 else 0.0
    sim[S_EPH_K] = spacecraft.NO_WINDOW
    sim[S_ERR_K] = spacecraft.NO_WINDOW  # the density error starts afresh at the first row
    sim[S_ERR_Z] = 0.0
    sim[S_OUT_START] = sim[S_OUT_END] = math.inf
    if full is not None and cfg[C_OUT_RATE] > 0.0:
        spacecraft.schedule_outage(sim, cfg, 0.0)
    if full is not None and int(cfg[C_TASK]) == TASK_SLOT:
        # the slot: on the circular target orbit in the satellite's plane, D_SLOT behind the satellite
        lag = draws[D_SLOT] / cfg[C_A_TARGET]
        place_on_orbit(sim[S_REF : S_REF + 6], cfg, cfg[C_A_TARGET], 0.0, draws[D_RAAN], 0.0, draws[D_ARG_LAT] - lag)
    if full is not None:
        spacecraft.refresh_window(sim, eph, cfg, w_by_time, ao_shape, daily, 0.0)
    sim[S_SUNLIT] = spacecraft.sunlight(sim, sim[0:6], 0.0, cfg, eph) if full is not None else 1.0
    # typed, not literal: numba compiles a specialisation per literal argument
    _finish(sim, cfg, table, eph, daily, 0.0, np.bool_(False), obs, info, np.bool_(True), full)


@njit(cache=True, error_model="numpy")
def step_one(  # type: ignore[no-untyped-def]
    sim, action, cfg, table, eph, w_by_time, ao_shape, daily, obs, info, full
) -> int:
    """Advance one decision interval under `action` (3,); returns OK, or NONFINITE_ACTION with `sim` untouched.
    `full`: `machinery(cfg)`."""
    u0, u1, u2 = action[0], action[1], action[2]
    if not (math.isfinite(u0) and math.isfinite(u1) and math.isfinite(u2)):
        return NONFINITE_ACTION
    # Clip each axis to [-1, 1], then limit the norm to 1: one thruster, pointed anywhere, at most F_max.
    u0, u1, u2 = _clip(u0, -1.0, 1.0), _clip(u1, -1.0, 1.0), _clip(u2, -1.0, 1.0)
    norm = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    if norm > 1.0:
        u0, u1, u2 = u0 / norm, u1 / norm, u2 / norm
    t_start = sim[S_TIME]
    step_dv, fell, taken = spacecraft.advance(sim, u0, u1, u2, cfg, table, eph, w_by_time, ao_shape, daily, full)
    sim[S_SUNLIT] = spacecraft.sunlight(sim, sim[0:6], sim[S_TIME], cfg, eph) if full is not None else 1.0
    if full is not None and int(cfg[C_TASK]) == TASK_SLOT:
        slot.move_slot(sim, cfg, table, eph, t_start, taken)
    _finish(sim, cfg, table, eph, daily, step_dv, fell, obs, info, np.bool_(False), full)
    return OK


@njit(cache=True, parallel=True)
def step_batch(  # type: ignore[no-untyped-def]
    sim, actions, active, cfg, table, eph, w_by_time, ao_shape, daily, obs, info, parallel: bool, full
) -> None:
    """`step_one` on every row with `active[i]` (actions checked finite by the caller).

    Rows are independent, so results depend neither on N, nor on `parallel`
    (rows over numba's threads: see `evaluations_per_step`), nor on the
    thread count.
    """
    n = sim.shape[0]
    if parallel:
        for i in prange(n):
            if active[i]:
                step_one(sim[i], actions[i], cfg, table, eph[i], w_by_time, ao_shape, daily, obs[i], info[i], full)
    else:
        for i in range(n):
            if active[i]:
                step_one(sim[i], actions[i], cfg, table, eph[i], w_by_time, ao_shape, daily, obs[i], info[i], full)


@njit(cache=True)
def reset_rows(  # type: ignore[no-untyped-def]
    sim, rows, cfg, draws, table, eph, w_by_time, ao_shape, daily, obs, info, full
) -> None:
    """`reset_one` on sim[rows[k]] with draws[k]."""
    for k in range(rows.shape[0]):
        i = rows[k]
        reset_one(sim[i], cfg, draws[k], table, eph[i], w_by_time, ao_shape, daily, obs[i], info[i], full)


def machinery(cfg: NDArray[np.float64]) -> bool | None:
    """The kernels' `full` argument for scenario `cfg`: None when it uses none of the realistic machinery (the
    calendar's Sun, Moon and NRLMSIS rows, the spacecraft's observation and forecast, power, outages, the
    slot), else True.

    numba compiles a kernel per argument type and drops every `full is not None` branch from the None one
    before typing it, so the ideal task compiles (and caches) about half of what the realistic ones do. The
    two give the same results, bit for bit, wherever None is chosen (`tests/envs/test_machinery.py`).
    """
    realistic = (C_EPHEMERIS, C_OBSERVE_SPACECRAFT, C_FORECAST, C_SOLAR_W, C_OUT_RATE)
    if int(cfg[C_TASK]) == TASK_SLOT or any(cfg[k] != 0.0 for k in realistic):
        return True
    return None


def evaluations_per_step(cfg: NDArray[np.float64]) -> float:
    """Force evaluations of one satellite's decision step (for `orbit_gym._threading.run_parallel`).

    The substeps' integration, plus the rest of the step (drag delta-v,
    elements, observation) at about ten evaluations' cost, in evaluations of
    the J2 + table model: the full model with NRLMSIS costs ~7 of them
    (docs/physics.md, "The space environment"), its hourly rows ~1 more a substep.
    """
    per_substep = EVALUATIONS_PER_STEP["rk4" if int(cfg[C_METHOD]) == METHODS["rk4"] else "dop853"] + 1
    weight = 7.0 if cfg[C_EPHEMERIS] != 0.0 else 1.0
    return cfg[C_NSUB] * per_substep * weight + 10.0


__all__ = ["evaluations_per_step", "machinery", "place_on_orbit", "reset_one", "reset_rows", "step_batch", "step_one"]
