"""The OrbitKeep MDP as numba kernels: one reset and one step per satellite, shared by every env class.

A satellite's whole simulation state lives in one float64 row `sim` (indices
`S_*`), the scenario in one float64 vector `cfg` (indices `C_*`, built by
`pack_config`). `step_one` does a decision step's work in one call (action
clipping, rocket equation, propagation, drag delta-v, tracked semi-major axis,
reward terms, termination, observation, info) and writes into preallocated
arrays, so the Python env classes only move scalars. No gymnasium here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from orbit_gym.physics import G0, J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH
from orbit_gym.physics.atmosphere import floored_table
from orbit_gym.physics.element_kernels import coe2rv, rv2coe
from orbit_gym.physics.forces import (
    NO_EPHEMERIS,
    above_floor,
    density_height,
    drag_along_velocity,
    energy_sma,
    j2_drag_model,
    j2_potential,
)
from orbit_gym.physics.integrators import EVALUATIONS_PER_STEP, METHODS, integrate

from .config import OrbitKeepConfig

# --- sim row -------------------------------------------------------------------------------
S_MASS = 6  # [kg]; 0..5 hold the ECI state [m, m/s]
S_TIME = 7  # simulated time since reset [s]
S_DV = 8  # delta-v spent by thrust [m/s]
S_DRAG_DV = 9  # delta-v drag took along the velocity [m/s]
S_A_PREV = 10  # tracked semi-major axis at the previous decision [m]
S_RHO = 11  # density scale factor of the episode [-]
S_LAST = 12  # 12..14: last applied action (RTN, fraction of the maximum thrust)
N_SIM = 15

# --- cfg vector ----------------------------------------------------------------------------
C_MU, C_RE, C_J2, C_OMEGA, C_CDA, C_DRY, C_FMAX, C_VE, C_WET = 0, 1, 2, 3, 4, 5, 6, 7, 8
C_A_TARGET, C_INC, C_BAND, C_BOX, C_R_FLOOR, C_DT, C_NSUB, C_METHOD, C_HORIZON = 9, 10, 11, 12, 13, 14, 15, 16, 17
C_W_IN, C_W_TRACK, C_W_PROP, C_W_TERM, C_DV_SCALE, C_RATE_SCALE, C_E_SCALE, C_SMA_OBS_MAX = (
    18,
    19,
    20,
    21,
    22,
    23,
    24,
    25,
)
C_PROP0 = 26
C_GEODETIC = 27  # 1: density and altitude at the height over the WGS-84 ellipsoid, 0: at |r| - R
N_CFG = 28

# --- observation ---------------------------------------------------------------------------
O_SMA, O_RATE, O_ECC, O_SIN_U, O_COS_U, O_PROP, O_TIME_LEFT, O_LAST = 0, 1, 2, 3, 4, 5, 6, 7
N_OBS = 10
RATE_OBS_MAX = 2.0
ECC_OBS_MAX = 10.0
ECC_SCALE = 1e-3

# --- info ----------------------------------------------------------------------------------
INFO_KEYS = (
    "sma_error_m",
    "altitude_m",
    "in_band",
    "delta_v_mps",
    "drag_delta_v_mps",
    "propellant_kg",
    "sim_time_s",
    "reward_in_band",
    "reward_tracking",
    "reward_propellant",
    "reward_terminal",
    "step_delta_v_mps",
    "density_scale",
    "eccentricity",
)
REWARD_KEYS = ("reward_in_band", "reward_tracking", "reward_propellant", "reward_terminal")
I_SMA, I_ALT, I_IN_BAND, I_DV, I_DRAG_DV, I_PROP, I_TIME = 0, 1, 2, 3, 4, 5, 6
I_R_IN, I_R_TRACK, I_R_PROP, I_R_TERM, I_STEP_DV, I_RHO, I_ECC = 7, 8, 9, 10, 11, 12, 13
I_REWARD, I_TERMINATED = 14, 15  # returned by step(), not put in the info dict
N_INFO = 16

# --- draws for reset (sampled in Python from the env's np_random) --------------------------
D_RHO, D_OFFSET, D_ARG_LAT, D_RAAN, D_ECC, D_ARGP = 0, 1, 2, 3, 4, 5
N_DRAWS = 6

OK = 0
NONFINITE_ACTION = 1


def pack_config(config: OrbitKeepConfig) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(cfg, atmosphere table) for the kernels, from a validated config."""
    a_target = R_EARTH + config.target_altitude_km * 1e3
    # Below the re-entry floor (where the episode ends) the air is held at its floor density, so the
    # substep that crosses the floor stays finite (orbit_gym.physics.limits).
    table = floored_table(config.density_table(), config.reentry_altitude_km * 1e3)
    f_max, wet = config.max_thrust_n, config.wet_mass_kg
    dt = config.decision_interval_s
    cfg = np.zeros(N_CFG)
    cfg[C_MU] = MU_EARTH
    cfg[C_RE] = R_EARTH
    cfg[C_J2] = J2_EARTH if config.j2 else 0.0
    cfg[C_OMEGA] = OMEGA_EARTH if config.rotating_atmosphere else 0.0
    cfg[C_CDA] = config.drag_coefficient * config.drag_area_m2 if config.drag else 0.0
    cfg[C_DRY] = wet - config.propellant_kg
    cfg[C_PROP0] = config.propellant_kg
    cfg[C_GEODETIC] = 1.0 if config.geodetic_height else 0.0
    cfg[C_FMAX] = f_max
    cfg[C_VE] = config.isp_s * G0
    cfg[C_WET] = wet
    cfg[C_A_TARGET] = a_target
    cfg[C_INC] = math.radians(config.target_inclination_deg)
    cfg[C_BAND] = config.band_m
    cfg[C_BOX] = config.box_multiple * config.band_m
    cfg[C_R_FLOOR] = R_EARTH + config.reentry_altitude_km * 1e3
    cfg[C_DT] = dt
    cfg[C_NSUB] = config.substeps
    cfg[C_METHOD] = METHODS[config.integrator]
    cfg[C_HORIZON] = config.episode_days * 86400.0
    cfg[C_W_IN] = config.reward_in_band
    cfg[C_W_TRACK] = config.reward_tracking
    cfg[C_W_PROP] = config.reward_propellant
    cfg[C_W_TERM] = config.terminal_penalty
    cfg[C_DV_SCALE] = f_max / wet * dt  # delta-v of one step at full thrust [m/s]
    # sma change of one step at full along-track thrust, Gauss: da/dt = 2 a^2 v T / mu [m]
    cfg[C_RATE_SCALE] = 2.0 * (f_max / wet) * math.sqrt(a_target**3 / MU_EARTH) * dt
    cfg[C_E_SCALE] = ECC_SCALE
    cfg[C_SMA_OBS_MAX] = config.box_multiple + 1.0
    return cfg, table


@njit(cache=True, error_model="numpy", inline="always")
def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, error_model="numpy", inline="always")
def _finite6(y: NDArray[np.float64]) -> bool:
    return (
        math.isfinite(y[0])
        and math.isfinite(y[1])
        and math.isfinite(y[2])
        and math.isfinite(y[3])
        and math.isfinite(y[4])
        and math.isfinite(y[5])
    )


@njit(cache=True, error_model="numpy")
def observe(sim: NDArray[np.float64], cfg: NDArray[np.float64], a: float, obs: NDArray[np.float32]) -> float:
    """Write the observation of `sim` (tracked sma `a` [m]) into `obs`; returns the eccentricity."""
    _, _, e, _, _, argp, nu = rv2coe(sim[0], sim[1], sim[2], sim[3], sim[4], sim[5], cfg[C_MU])
    u = argp + nu
    box = cfg[C_SMA_OBS_MAX]
    obs[O_SMA] = _clip((a - cfg[C_A_TARGET]) / cfg[C_BAND], -box, box)
    obs[O_RATE] = _clip((a - sim[S_A_PREV]) / cfg[C_RATE_SCALE], -RATE_OBS_MAX, RATE_OBS_MAX)
    obs[O_ECC] = _clip(e / cfg[C_E_SCALE], 0.0, ECC_OBS_MAX)
    obs[O_SIN_U] = math.sin(u)
    obs[O_COS_U] = math.cos(u)
    prop0 = cfg[C_PROP0]
    obs[O_PROP] = _clip((sim[S_MASS] - cfg[C_DRY]) / prop0, 0.0, 1.0) if prop0 > 0.0 else 0.0
    obs[O_TIME_LEFT] = _clip(1.0 - sim[S_TIME] / cfg[C_HORIZON], 0.0, 1.0)
    for k in range(3):
        obs[O_LAST + k] = sim[S_LAST + k]
    return e


@njit(cache=True, error_model="numpy", inline="always")
def _tracked_sma(sim: NDArray[np.float64], cfg: NDArray[np.float64]) -> float:
    return energy_sma(sim, cfg[C_MU], cfg[C_RE], cfg[C_J2])


@njit(cache=True, error_model="numpy")
def _fill_info(sim, cfg, a, e, step_dv, info) -> None:  # type: ignore[no-untyped-def]
    x, y, z = sim[0], sim[1], sim[2]
    err = a - cfg[C_A_TARGET]
    info[I_SMA] = err
    r = math.sqrt(x * x + y * y + z * z)
    info[I_ALT] = density_height(x, y, z, r, 1.0 / r, cfg[C_RE], cfg[C_GEODETIC])
    info[I_IN_BAND] = 1.0 if abs(err) <= cfg[C_BAND] else 0.0
    info[I_DV] = sim[S_DV]
    info[I_DRAG_DV] = sim[S_DRAG_DV]
    info[I_PROP] = sim[S_MASS] - cfg[C_DRY]
    info[I_TIME] = sim[S_TIME]
    info[I_STEP_DV] = step_dv
    info[I_RHO] = sim[S_RHO]
    info[I_ECC] = e


@njit(cache=True, error_model="numpy")
def reset_one(
    sim: NDArray[np.float64],
    cfg: NDArray[np.float64],
    draws: NDArray[np.float64],
    obs: NDArray[np.float32],
    info: NDArray[np.float64],
) -> None:
    """Start an episode from `draws` (indices D_*): a near-circular orbit whose tracked sma is target + offset."""
    mu, re, j2 = cfg[C_MU], cfg[C_RE], cfg[C_J2]
    a_goal = cfg[C_A_TARGET] + draws[D_OFFSET]
    e, argp = draws[D_ECC], draws[D_ARGP]
    x, y, z, vx, vy, vz = coe2rv(
        a_goal * (1.0 - e * e), e, cfg[C_INC], draws[D_RAAN], argp, draws[D_ARG_LAT] - argp, mu
    )
    # Rescale |v| so that the J2-inclusive energy gives exactly a_E = a_goal: v^2/2 + U = -mu / (2 a_goal).
    k = math.sqrt(2.0 * (-mu / (2.0 * a_goal) - j2_potential(x, y, z, mu, re, j2)) / (vx * vx + vy * vy + vz * vz))
    sim[0], sim[1], sim[2], sim[3], sim[4], sim[5] = x, y, z, k * vx, k * vy, k * vz
    sim[S_MASS] = cfg[C_WET]
    sim[S_TIME] = 0.0
    sim[S_DV] = 0.0
    sim[S_DRAG_DV] = 0.0
    sim[S_RHO] = draws[D_RHO]
    for j in range(3):
        sim[S_LAST + j] = 0.0
    a = _tracked_sma(sim, cfg)
    sim[S_A_PREV] = a
    e_now = observe(sim, cfg, a, obs)
    info[:] = 0.0
    _fill_info(sim, cfg, a, e_now, 0.0, info)


@njit(cache=True, error_model="numpy")
def step_one(
    sim: NDArray[np.float64],
    action: NDArray[np.float64],
    cfg: NDArray[np.float64],
    table: NDArray[np.float64],
    obs: NDArray[np.float32],
    info: NDArray[np.float64],
) -> int:
    """Advance one decision interval under `action` (3,); returns OK, or NONFINITE_ACTION with `sim` untouched."""
    u0, u1, u2 = action[0], action[1], action[2]
    if not (math.isfinite(u0) and math.isfinite(u1) and math.isfinite(u2)):
        return NONFINITE_ACTION
    # Clip each axis to [-1, 1], then limit the norm to 1: one thruster, pointed anywhere, at most F_max.
    u0, u1, u2 = _clip(u0, -1.0, 1.0), _clip(u1, -1.0, 1.0), _clip(u2, -1.0, 1.0)
    norm = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    if norm > 1.0:
        u0, u1, u2, norm = u0 / norm, u1 / norm, u2 / norm, 1.0

    # Rocket equation over the interval; with too little propellant the thrust is cut to what is left.
    dt = cfg[C_DT]
    ve = cfg[C_VE]
    m0 = sim[S_MASS]
    burn = norm * cfg[C_FMAX] / ve * dt
    propellant = max(m0 - cfg[C_DRY], 0.0)
    delivered = 1.0
    if burn > propellant:
        delivered = propellant / burn
        burn = propellant
    m1 = m0 - burn
    step_dv = ve * math.log(m0 / m1) if burn > 0.0 else 0.0
    t0 = t1 = t2 = 0.0
    if norm > 0.0:
        acc = step_dv / dt / norm  # mean acceleration: integrates to exactly the rocket equation's delta-v
        t0, t1, t2 = acc * u0, acc * u1, acc * u2

    bc = cfg[C_CDA] / (0.5 * (m0 + m1))
    fm = j2_drag_model(cfg[C_MU], cfg[C_RE], cfg[C_J2], bc, cfg[C_OMEGA], cfg[C_GEODETIC])
    n_sub = int(cfg[C_NSUB])
    h = dt / n_sub
    method = int(cfg[C_METHOD])
    rho = sim[S_RHO]
    floor = cfg[C_R_FLOOR] - cfg[C_RE]
    y = sim[0:6]
    # Drag's delta-v along the velocity, by the trapezoid rule on the integrator's steps. The satellite
    # is checked after each step: below the floor the episode ends there; a step that breaks down (only
    # possible deep in the air, the config keeps the drag resolved above the floor) is undone.
    drag_dv = 0.0
    g0 = drag_along_velocity(y, fm, table, rho, 0.0, NO_EPHEMERIS) if bc > 0.0 else 0.0
    taken = 0
    fell = False
    t_start = sim[S_TIME]
    no_floor = -cfg[C_RE]  # integrate checks only for NaN: the floor is checked here, step by step
    for k in range(n_sub):
        p0, p1, p2, p3, p4, p5 = y[0], y[1], y[2], y[3], y[4], y[5]
        integrate(y, 1, h, method, fm, table, rho, t0, t1, t2, True, no_floor, t_start + k * h, NO_EPHEMERIS)
        if not _finite6(y):
            y[0], y[1], y[2], y[3], y[4], y[5] = p0, p1, p2, p3, p4, p5
            fell = True
            break
        g1 = drag_along_velocity(y, fm, table, rho, 0.0, NO_EPHEMERIS) if bc > 0.0 else 0.0
        drag_dv += 0.5 * h * (g0 + g1)
        g0 = g1
        taken += 1
        if not above_floor(y[0], y[1], y[2], fm, floor):
            fell = True
            break
    elapsed = dt
    if taken < n_sub:  # thrust stopped with the episode: the burn of the elapsed time only
        elapsed = taken * h
        step_dv *= taken / n_sub
        m1 = m0 * math.exp(-step_dv / ve)

    sim[S_MASS] = m1
    sim[S_TIME] += elapsed
    sim[S_DV] += step_dv
    sim[S_DRAG_DV] += drag_dv
    sim[S_LAST] = u0 * delivered
    sim[S_LAST + 1] = u1 * delivered
    sim[S_LAST + 2] = u2 * delivered

    a = _tracked_sma(sim, cfg)
    e = observe(sim, cfg, a, obs)
    sim[S_A_PREV] = a
    _fill_info(sim, cfg, a, e, step_dv, info)

    err = a - cfg[C_A_TARGET]
    terminated = fell or not abs(err) <= cfg[C_BOX]  # NaN-safe: a NaN error terminates too
    # The tracking penalty saturates at the box (where the episode ends): every reward term stays bounded.
    box = cfg[C_BOX] / cfg[C_BAND]
    scaled = _clip(err / cfg[C_BAND], -box, box)
    info[I_R_IN] = cfg[C_W_IN] * info[I_IN_BAND]
    info[I_R_TRACK] = -cfg[C_W_TRACK] * scaled * scaled
    info[I_R_PROP] = -cfg[C_W_PROP] * step_dv / cfg[C_DV_SCALE]
    info[I_R_TERM] = -cfg[C_W_TERM] if terminated else 0.0
    info[I_REWARD] = info[I_R_IN] + info[I_R_TRACK] + info[I_R_PROP] + info[I_R_TERM]
    info[I_TERMINATED] = 1.0 if terminated else 0.0
    return OK


@njit(cache=True, parallel=True)
def step_batch(
    sim: NDArray[np.float64],
    actions: NDArray[np.float64],
    active: NDArray[np.bool_],
    cfg: NDArray[np.float64],
    table: NDArray[np.float64],
    obs: NDArray[np.float32],
    info: NDArray[np.float64],
    parallel: bool,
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
                step_one(sim[i], actions[i], cfg, table, obs[i], info[i])
    else:
        for i in range(n):
            if active[i]:
                step_one(sim[i], actions[i], cfg, table, obs[i], info[i])


def evaluations_per_step(cfg: NDArray[np.float64]) -> float:
    """Force evaluations of one satellite's decision step (for `orbit_gym._threading.run_parallel`).

    The substeps' integration, plus the rest of the step (drag delta-v,
    elements, observation) at about ten evaluations' cost.
    """
    per_substep = EVALUATIONS_PER_STEP["rk4" if int(cfg[C_METHOD]) == METHODS["rk4"] else "dop853"] + 1
    return cfg[C_NSUB] * per_substep + 10.0


@njit(cache=True)
def reset_rows(
    sim: NDArray[np.float64],
    rows: NDArray[np.int64],
    cfg: NDArray[np.float64],
    draws: NDArray[np.float64],
    obs: NDArray[np.float32],
    info: NDArray[np.float64],
) -> None:
    """`reset_one` on sim[rows[k]] with draws[k]."""
    for k in range(rows.shape[0]):
        i = rows[k]
        reset_one(sim[i], cfg, draws[k], obs[i], info[i])
