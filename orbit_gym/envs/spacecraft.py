"""The dynamics step every task shares: thruster limits and errors, power and battery, rocket equation,
propagation under the force model, drag delta-v bookkeeping, and the Sun/Moon/NRLMSIS time window.

`advance` moves one satellite's `sim` row (layout.S_*) through one decision
interval under an RTN thrust command; the tasks (`tasks/`) turn the result
into observation, reward and termination. No gymnasium here.

Thruster and power model (per integrator substep of h seconds, thrust held
constant within it, so the fixed-step integrator sees a smooth force):

- commanded fraction f = |a| <= 1; below `C_MIN_THROTTLE` the thruster stays off;
- no thrust during an outage window [S_OUT_START, S_OUT_END);
- power: the array gives P_solar * (visible fraction of the Sun's disc,
  `physics.shadow`), the bus takes P_bus, the thruster f * P_thruster with
  P_thruster = F v_e / (2 eta) (jet power over efficiency); thrust may use the
  battery only above its reserve: f is cut to what (E - E_reserve) +
  (P_sun - P_bus) h pays for, and off if that is below the minimum throttle;
  the battery gains min(P_sun - P_bus - f P_thruster, P_charge) h, within
  [0, capacity];
- the delivered thrust is F f s (s: the episode's hidden calibration factor)
  along the commanded direction turned by the step's pointing error; mass
  falls by the rocket equation at the nominal flow F f / v_e.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from orbit_gym.physics.ephemeris import moon_kernel, sun_kernel
from orbit_gym.physics.forces import (
    EPH_ATM_COLUMN,
    P_ATM,
    P_ZONAL,
    above_floor,
    body_positions,
    drag_along_velocity,
    j2_drag_model,
    model_tuple,
)
from orbit_gym.physics.integrators import integrate
from orbit_gym.physics.model_error import error_moments, error_step
from orbit_gym.physics.nrlmsis import ROW_LENGTH, atmosphere_row, scale_row
from orbit_gym.physics.shadow import shadow_kernel

from .layout import (
    C_ATM_MODE,
    C_BATTERY_J,
    C_BATTERY_MIN_J,
    C_BUS_W,
    C_CDA,
    C_CHARGE_W,
    C_DRY,
    C_DT,
    C_EPHEMERIS,
    C_ERR_BIAS,
    C_ERR_PHI,
    C_ERR_QUIET,
    C_ERR_STORM,
    C_FIRST_DAY,
    C_FMAX,
    C_GEODETIC,
    C_J2,
    C_METHOD,
    C_MIN_THROTTLE,
    C_MU,
    C_NSUB,
    C_OMEGA,
    C_OUT_MAX,
    C_OUT_MIN,
    C_OUT_RATE,
    C_PARAMS,
    C_POINTING,
    C_R_FLOOR,
    C_RE,
    C_SOLAR_W,
    C_THRUSTER_W,
    C_VE,
    S_BATTERY,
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
    S_RHO,
    S_THRUST_SCALE,
    S_TIME,
)
from .noise import exponential, keyed_normal, normal_pair, uniform

EPHEMERIS_STEP = 3600.0
"""spacing of the Sun, Moon and NRLMSIS rows [s] (as `physics.propagator.EPHEMERIS_STEP`)"""
WINDOW_ROWS = 5
"""rows of the moving window: cubic interpolation over a step shorter than a row spacing needs five"""
NO_WINDOW = -1e18


ERROR_COLUMN = EPH_ATM_COLUMN + ROW_LENGTH
"""the window's column after the NRLMSIS row: ln(truth / model) of the density error process at the row"""
ERROR_STREAM = 2.0**40
"""counter offset of the density error's draws in the satellite's stream (two uniforms an hour), far from the
sequential draws, so that they depend only on the key and the hour"""


def window_shape(ephemeris: bool, msis: bool) -> tuple[int, int]:
    """Shape of one satellite's ephemeris window: Sun and Moon, then the NRLMSIS row and its error when `msis`."""
    if not ephemeris:
        return (4, 6)
    return (WINDOW_ROWS, EPH_ATM_COLUMN + (ROW_LENGTH + 1 if msis else 0))


@njit(cache=True, error_model="numpy", inline="always")
def params(cfg: NDArray[np.float64]) -> NDArray[np.float64]:
    """The force model's packed parameters inside `cfg`."""
    return cfg[C_PARAMS:]


@njit(cache=True, error_model="numpy", inline="always")
def force_model(cfg: NDArray[np.float64], sim: NDArray[np.float64], bc: float) -> tuple[float, ...]:
    """The kernels' force-model tuple for ballistic coefficient `bc` [m^2/kg], its time window placed at S_EPH_K."""
    return model_tuple(params(cfg), bc, sim[S_EPH_K] * EPHEMERIS_STEP, EPHEMERIS_STEP)


@njit(cache=True, error_model="numpy")
def _density_error(sim: NDArray[np.float64], cfg: NDArray[np.float64], hour: float, activity: float) -> float:
    """ln(truth / NRLMSIS) at the row of hour `hour` (since reset) and activity [ap]: the unit OU process
    (`physics.model_error`) advanced to that hour from the previous row's, its draws keyed by the hour."""
    eps = keyed_normal(sim[S_KEY], ERROR_STREAM + 2.0 * (hour + 8.0))  # hours from -1: the window starts before
    sim[S_ERR_Z] = error_step(sim[S_ERR_Z], eps, cfg[C_ERR_PHI], hour != sim[S_ERR_K] + 1.0)
    sim[S_ERR_K] = hour
    mean, sd = error_moments(activity, cfg[C_ERR_QUIET], cfg[C_ERR_STORM], cfg[C_ERR_BIAS])
    return mean + sd * sim[S_ERR_Z]


@njit(cache=True, error_model="numpy")
def _fill_row(
    sim: NDArray[np.float64],
    eph_row: NDArray[np.float64],
    hour: float,
    cfg: NDArray[np.float64],
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    daily: NDArray[np.float64],
) -> None:
    t_abs = sim[S_EPOCH] + hour * EPHEMERIS_STEP
    eph_row[0], eph_row[1], eph_row[2] = sun_kernel(t_abs)
    eph_row[3], eph_row[4], eph_row[5] = moon_kernel(t_abs)
    if params(cfg)[P_ATM] != 0.0:
        atm = eph_row[EPH_ATM_COLUMN:ERROR_COLUMN]
        activity = atmosphere_row(t_abs, cfg[C_FIRST_DAY], daily, int(cfg[C_ATM_MODE]), w_by_time, ao_shape, atm)
        x = 0.0
        if cfg[C_ERR_QUIET] != 0.0 or cfg[C_ERR_STORM] != 0.0 or cfg[C_ERR_BIAS] != 0.0:
            x = _density_error(sim, cfg, hour, activity)
            scale_row(atm, x)
        eph_row[ERROR_COLUMN] = x


@njit(cache=True, error_model="numpy", inline="always")
def model_error_factor(sim: NDArray[np.float64], eph: NDArray[np.float64], t: float) -> float:
    """truth / NRLMSIS density at `t` [s since reset]: the error process between the window's hourly rows (as
    the density interpolates them) times the episode's scale."""
    u = t / EPHEMERIS_STEP - sim[S_EPH_K]
    k = min(max(math.floor(u), 0), eph.shape[0] - 2)
    w = min(max(u - k, 0.0), 1.0)
    x = eph[k, ERROR_COLUMN] + w * (eph[k + 1, ERROR_COLUMN] - eph[k, ERROR_COLUMN])
    return sim[S_RHO] * math.exp(x)


@njit(cache=True, error_model="numpy")
def refresh_window(
    sim: NDArray[np.float64],
    eph: NDArray[np.float64],
    cfg: NDArray[np.float64],
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    daily: NDArray[np.float64],
    t: float,
) -> None:
    """Move the window so that it covers an integrator step (shorter than an hour) from `t` [s since reset]:
    rows at hours k0 .. k0 + 4, k0 = floor(t / 1 h) - 1, reusing the rows it already holds (about one new
    row per simulated hour)."""
    if cfg[C_EPHEMERIS] == 0.0:
        return
    k0 = math.floor(t / EPHEMERIS_STEP) - 1.0
    shift = k0 - sim[S_EPH_K]
    if shift == 0.0:
        return
    n = eph.shape[0]
    keep = 0
    if 0.0 < shift < n:
        s = int(shift)
        keep = n - s
        for j in range(keep):
            for c in range(eph.shape[1]):  # element by element: a slice assignment compiles numba's
                eph[j, c] = eph[j + s, c]  # shape-mismatch error path, ~2 s of every first compile
    for j in range(keep, n):
        _fill_row(sim, eph[j], k0 + j, cfg, w_by_time, ao_shape, daily)
    sim[S_EPH_K] = k0


@njit(cache=True, error_model="numpy", inline="always")
def sunlight(sim: NDArray[np.float64], y: NDArray[np.float64], t: float, cfg: NDArray[np.float64], eph) -> float:  # type: ignore[no-untyped-def]
    """Visible fraction of the Sun's disc at state `y` and time `t` [s since reset] (1 without a calendar)."""
    if cfg[C_EPHEMERIS] == 0.0:
        return 1.0
    fm = force_model(cfg, sim, 0.0)
    sx, sy, sz, _, _, _ = body_positions(t, fm, eph)
    return shadow_kernel(y[0], y[1], y[2], sx, sy, sz)


@njit(cache=True, error_model="numpy", inline="always")
def _in_outage(sim: NDArray[np.float64], cfg: NDArray[np.float64], t: float) -> bool:
    """Whether `t` lies in the outage window; draws the next window once the current one has passed."""
    if cfg[C_OUT_RATE] <= 0.0:
        return False
    while t >= sim[S_OUT_END]:
        schedule_outage(sim, cfg, sim[S_OUT_END])
    return t >= sim[S_OUT_START]


@njit(cache=True, error_model="numpy", inline="always")
def schedule_outage(sim: NDArray[np.float64], cfg: NDArray[np.float64], after: float) -> None:
    """The next outage: starts an exponential wait (rate C_OUT_RATE) after `after`, lasts uniform [min, max]."""
    start = after + exponential(sim, 1.0 / cfg[C_OUT_RATE])
    sim[S_OUT_START] = start
    sim[S_OUT_END] = start + cfg[C_OUT_MIN] + (cfg[C_OUT_MAX] - cfg[C_OUT_MIN]) * uniform(sim)


@njit(cache=True, error_model="numpy", inline="always")
def thruster_available(sim: NDArray[np.float64], cfg: NDArray[np.float64]) -> bool:
    """Whether the thruster is outside an outage window now."""
    return not _in_outage(sim, cfg, sim[S_TIME])


@njit(cache=True, error_model="numpy", inline="always")
def _pointed(sim, cfg, u0, u1, u2, norm):  # type: ignore[no-untyped-def]
    """The unit thrust direction: the command turned by the step's pointing error (small random rotation)."""
    d0, d1, d2 = u0 / norm, u1 / norm, u2 / norm
    sigma = cfg[C_POINTING]
    if sigma > 0.0:
        e0, e1 = normal_pair(sim)
        e2, _ = normal_pair(sim)
        # rotate by the vector e sigma: d + (e sigma) x d, renormalised (first order in a ~1 deg angle)
        w0, w1, w2 = e0 * sigma, e1 * sigma, e2 * sigma
        d0, d1, d2 = d0 + w1 * d2 - w2 * d1, d1 + w2 * d0 - w0 * d2, d2 + w0 * d1 - w1 * d0
        k = 1.0 / math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        d0, d1, d2 = d0 * k, d1 * k, d2 * k
    return d0, d1, d2


@njit(cache=True, error_model="numpy", inline="always")
def _drag(simple: bool, y, cfg, fm, table, rho: float, t: float, eph) -> float:  # type: ignore[no-untyped-def]
    """`drag_along_velocity` under `fm`, through the J2 + table model's literal tuple when `simple`."""
    if simple:
        return drag_along_velocity(
            y, j2_drag_model(cfg[C_MU], cfg[C_RE], cfg[C_J2], fm[3], cfg[C_OMEGA], cfg[C_GEODETIC]), table, rho, t, eph
        )
    return drag_along_velocity(y, fm, table, rho, t, eph)


@njit(cache=True, error_model="numpy")
def advance(
    sim: NDArray[np.float64],
    u0: float,
    u1: float,
    u2: float,
    cfg: NDArray[np.float64],
    table: NDArray[np.float64],
    eph: NDArray[np.float64],
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    daily: NDArray[np.float64],
    full: Any,
) -> tuple[float, bool, int]:
    """One decision interval under the RTN command (u0, u1, u2) (clipped, |u| <= 1): returns (delta-v
    delivered [m/s], whether the satellite fell below the floor, integrator steps taken). Updates the
    state, mass, time, battery, delta-v and drag delta-v sums and the last applied thrust in `sim`, and
    moves the ephemeris window along (`refresh_window`, each substep: a decision may be hours long). `full`:
    `kernel.machinery(cfg)` (None leaves the calendar, power and outages out of the compiled code)."""
    if full is not None:
        refresh_window(sim, eph, cfg, w_by_time, ao_shape, daily, sim[S_TIME])
    norm = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    if norm < cfg[C_MIN_THROTTLE]:
        norm = 0.0
    d0 = d1 = d2 = 0.0
    if norm > 0.0:
        d0, d1, d2 = _pointed(sim, cfg, u0, u1, u2, norm)
    dt = cfg[C_DT]
    n_sub = int(cfg[C_NSUB])
    h = dt / n_sub
    ve = cfg[C_VE]
    f_max = cfg[C_FMAX]
    scale = sim[S_THRUST_SCALE]
    method = int(cfg[C_METHOD])
    rho = sim[S_RHO]
    floor = cfg[C_R_FLOOR] - cfg[C_RE]
    no_floor = -cfg[C_RE]  # integrate checks only for NaN: the floor is checked here, step by step
    power = cfg[C_SOLAR_W] > 0.0
    simple = cfg[C_EPHEMERIS] == 0.0 and params(cfg)[P_ZONAL] == 2.0
    y = sim[0:6]
    m = sim[S_MASS]
    t_start = sim[S_TIME]
    cda = cfg[C_CDA]
    fm = force_model(cfg, sim, cda / m)
    # Drag's delta-v along the velocity, by the trapezoid rule on the integrator's steps. The satellite is
    # checked after each step: below the floor the episode ends there; a step that breaks down (only possible
    # deep in the air, the config keeps the drag resolved above the floor) is undone.
    g0 = _drag(simple, y, cfg, fm, table, rho, t_start, eph) if cda > 0.0 else 0.0
    drag_dv = 0.0
    step_dv = 0.0
    throttle_sum = 0.0
    fell = False
    taken = 0
    for k in range(n_sub):
        t = t_start + k * h
        if full is not None and k > 0:
            refresh_window(sim, eph, cfg, w_by_time, ao_shape, daily, t)
        f = norm
        if full is not None and f > 0.0 and _in_outage(sim, cfg, t):
            f = 0.0
        if full is not None and power:
            p_sun = cfg[C_SOLAR_W] * sunlight(sim, y, t, cfg, eph)
            if f > 0.0:
                budget = sim[S_BATTERY] - cfg[C_BATTERY_MIN_J] + (p_sun - cfg[C_BUS_W]) * h
                need = cfg[C_THRUSTER_W] * f * h
                if need > budget:
                    f = max(budget, 0.0) / (cfg[C_THRUSTER_W] * h)
                    if f < cfg[C_MIN_THROTTLE] or f <= 0.0:
                        f = 0.0
            net = min(p_sun - cfg[C_BUS_W] - cfg[C_THRUSTER_W] * f, cfg[C_CHARGE_W])
            sim[S_BATTERY] = min(max(sim[S_BATTERY] + net * h, 0.0), cfg[C_BATTERY_J])
        # rocket equation over the substep; with too little propellant the thrust is cut to what is left
        burn = f * f_max / ve * h
        propellant = max(m - cfg[C_DRY], 0.0)
        if burn > propellant:
            f *= propellant / burn
            burn = propellant
        m1 = m - burn
        dv = scale * ve * math.log(m / m1) if burn > 0.0 else 0.0
        acc = dv / h  # mean acceleration: integrates to exactly the rocket equation's delta-v
        bc = cda / (0.5 * (m + m1))
        fm = force_model(cfg, sim, bc)
        p0, p1, p2, p3, p4, p5 = y[0], y[1], y[2], y[3], y[4], y[5]
        if simple:  # the same equations; the literal zeros of the J2 + table model let the compiler drop the rest
            fm_simple = j2_drag_model(cfg[C_MU], cfg[C_RE], cfg[C_J2], bc, cfg[C_OMEGA], cfg[C_GEODETIC])
            integrate(y, 1, h, method, fm_simple, table, rho, acc * d0, acc * d1, acc * d2, True, no_floor, t, eph)
        else:
            integrate(y, 1, h, method, fm, table, rho, acc * d0, acc * d1, acc * d2, True, no_floor, t, eph)
        if not (
            math.isfinite(y[0])
            and math.isfinite(y[1])
            and math.isfinite(y[2])
            and math.isfinite(y[3])
            and math.isfinite(y[4])
            and math.isfinite(y[5])
        ):
            y[0], y[1], y[2], y[3], y[4], y[5] = p0, p1, p2, p3, p4, p5
            fell = True
            break
        m = m1
        step_dv += dv
        throttle_sum += f
        g1 = _drag(simple, y, cfg, fm, table, rho, t + h, eph) if cda > 0.0 else 0.0
        drag_dv += 0.5 * h * (g0 + g1)
        g0 = g1
        taken += 1
        if not above_floor(y[0], y[1], y[2], fm, floor):
            fell = True
            break
    sim[S_MASS] = m
    sim[S_TIME] += taken * h if fell else dt
    sim[S_DV] += step_dv
    sim[S_DRAG_DV] += drag_dv
    # the thrust the spacecraft knows it applied: the command's direction at the mean throttle it ran
    applied = throttle_sum / n_sub / norm if norm > 0.0 else 0.0
    sim[S_LAST] = u0 * applied
    sim[S_LAST + 1] = u1 * applied
    sim[S_LAST + 2] = u2 * applied
    return step_dv, fell, taken
