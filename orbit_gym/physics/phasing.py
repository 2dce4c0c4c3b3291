"""Along-track phasing of co-orbiting satellites: argument of latitude, its mean rate, relative drift, and a fleet
advanced in one kernel call with each satellite's mean phase fitted over the interval.

Sources: Vallado, *Fundamentals of Astrodynamics and Applications* (4th ed.), Eq. 2-89 (argument of latitude),
Eqs. 9-41 (secular J2 rates of M and the argument of perigee) and 11-14 (sun-synchronous node rate); the
linearised drift of a near-circular orbit, d(du)/dt = -(3/2) n da / a, is Kepler's third law differentiated
(Sin, Arcak & Packard, arXiv 1710.00104, Sec. II, the relative dynamics of differential-drag phasing).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._validation import finite_array, finite_rv
from .constants import J2_EARTH, MU_EARTH, R_EARTH
from .forces import unpack, zonal_energy_sma
from .integrators import DOP853, integrate

DAY_S = 86400.0
"""One day [s]."""
TROPICAL_YEAR_S = 365.2421897 * DAY_S
"""The tropical year [s]: a sun-synchronous node turns once in it (Vallado Sec. 11.2)."""

F_PHASE, F_RATE, F_SMA, F_STEPS = 0, 1, 2, 3
"""Columns of `advance_fleet`'s output: mean argument of latitude [rad, 0..2 pi), its rate [rad/s], energy
semi-major axis [m], substeps taken."""
N_FLEET_OUT = 4


@njit(cache=True, error_model="numpy", inline="always")
def latitude_argument(x: float, y: float, z: float, vx: float, vy: float, vz: float) -> float:
    """Argument of latitude u [rad, (-pi, pi]] of an ECI state: the angle from the ascending node to r about
    h = r x v (Vallado Eq. 2-89). The node is n = K x h; an equatorial orbit takes the x axis instead."""
    hx = y * vz - z * vy
    hy = z * vx - x * vz
    hz = x * vy - y * vx
    hmag = math.sqrt(hx * hx + hy * hy + hz * hz)
    nx, ny = -hy, hx
    nn = math.sqrt(nx * nx + ny * ny)
    if nn <= 1e-12 * hmag:
        nx, ny, nn = 1.0, 0.0, 1.0
    nx, ny = nx / nn, ny / nn
    # (n x r) . h / |h| and n . r
    s = ((ny * z) * hx - (nx * z) * hy + (nx * y - ny * x) * hz) / hmag
    return math.atan2(s, nx * x + ny * y)


@njit(cache=True)
def _latitude_many(states: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.empty(states.shape[0])
    for i in range(states.shape[0]):
        s = states[i]
        out[i] = latitude_argument(s[0], s[1], s[2], s[3], s[4], s[5])
    return out


def argument_of_latitude(r: Any, v: Any) -> Any:
    """Argument of latitude u [rad, (-pi, pi]] of ECI positions `r` (..., 3) [m] and velocities `v` [m/s]
    (Vallado Eq. 2-89: from the ascending node to r, in the orbit's direction)."""
    rr, vv = finite_rv(r, v)
    shape = rr.shape[:-1]
    states = np.ascontiguousarray(np.concatenate([rr, vv], axis=-1).reshape(-1, 6))
    out = _latitude_many(states).reshape(shape)
    return out[()] if out.ndim == 0 else out


def wrap_deg(angle_deg: Any) -> Any:
    """Angle [deg] wrapped to (-180, 180]."""
    a = np.asarray(angle_deg, dtype=np.float64)
    w = 180.0 - np.mod(180.0 - a, 360.0)
    return w[()] if w.ndim == 0 else w


def mean_latitude_rate(
    a: Any, i: Any, e: Any = 0.0, *, mu: float = MU_EARTH, j2: float = J2_EARTH, r_earth: float = R_EARTH
) -> Any:
    """Secular rate of the mean argument of latitude u = omega + M [rad/s] under J2 (Vallado Eq. 9-41):

    du/dt = n [1 + (3/4) J2 (R/p)^2 (sqrt(1 - e^2) (3 cos^2 i - 1) + (5 cos^2 i - 1))], n = sqrt(mu / a^3),
    p = a (1 - e^2); mean semi-major axis `a` [m], inclination `i` [rad], eccentricity `e` [-].
    """
    aa = finite_array("a", a)
    if np.any(aa <= 0.0):
        raise ValueError("a: must be > 0 m")
    ee = finite_array("e", e)
    if np.any((ee < 0.0) | (ee >= 1.0)):
        raise ValueError("e: must be in [0, 1)")
    c2 = np.cos(finite_array("i", i)) ** 2
    n = np.sqrt(mu / aa**3)
    p = aa * (1.0 - ee**2)
    k = 0.75 * j2 * (r_earth / p) ** 2
    out = n * (1.0 + k * (np.sqrt(1.0 - ee**2) * (3.0 * c2 - 1.0) + (5.0 * c2 - 1.0)))
    return out[()] if out.ndim == 0 else out


def relative_drift_rate(delta_a: Any, a: Any, *, mu: float = MU_EARTH) -> Any:
    """Along-track drift [rad/s] of a near-circular orbit `delta_a` [m] above one of semi-major axis `a` [m]:
    d(du)/dt = -(3/2) n delta_a / a (Kepler's third law, linearised; Sin et al. Sec. II). Negative: higher
    is slower."""
    da = finite_array("delta_a", delta_a)
    aa = finite_array("a", a)
    if np.any(aa <= 0.0):
        raise ValueError("a: must be > 0 m")
    out = -1.5 * np.sqrt(mu / aa**3) * da / aa
    return out[()] if out.ndim == 0 else out


def sun_synchronous_inclination(a: Any, *, mu: float = MU_EARTH, j2: float = J2_EARTH, r_earth: float = R_EARTH) -> Any:
    """Inclination [rad] of the circular orbit of semi-major axis `a` [m] whose node turns with the mean Sun:
    cos i = -(2/3) a^(7/2) (2 pi / year) / (J2 R^2 sqrt(mu)) (Vallado Eq. 11-14). ValueError where none exists."""
    aa = finite_array("a", a)
    if np.any(aa <= r_earth):
        raise ValueError(f"a: must be > r_earth = {r_earth} m")
    c = -(2.0 / 3.0) * aa**3.5 * (2.0 * math.pi / TROPICAL_YEAR_S) / (j2 * r_earth**2 * math.sqrt(mu))
    if np.any(c < -1.0):
        raise ValueError("a: no sun-synchronous circular orbit this high (cos i < -1)")
    out = np.arccos(c)
    return out[()] if out.ndim == 0 else out


# --- the fleet kernel ---------------------------------------------------------------------------------------
N_FIT = 7
ENERGY_GAIN_LIMIT_M = 1e3
"""A step that raises the zonal energy semi-major axis by more than this [m] blew up: drag only takes energy
and J2 conserves it, so a real step changes it by DOP853's error (~1e-3 m a 432 s step) and drag's loss."""
"""Regressors of the mean-phase fit: 1, tau, tau^2 (the mean phase), cos u, sin u, cos 2u, sin 2u (the
short-period terms once and twice an orbit)."""


@njit(cache=True, error_model="numpy")
def _solve(g: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    """Solve g x = b in place (b becomes x) by Gaussian elimination with partial pivoting; False if singular."""
    n = b.size
    for col in range(n):
        piv = col
        for r in range(col + 1, n):
            if abs(g[r, col]) > abs(g[piv, col]):
                piv = r
        if not abs(g[piv, col]) > 1e-300:
            return False
        if piv != col:
            for c in range(n):
                g[col, c], g[piv, c] = g[piv, c], g[col, c]
            b[col], b[piv] = b[piv], b[col]
        for r in range(col + 1, n):
            f = g[r, col] / g[col, col]
            for c in range(col, n):
                g[r, c] -= f * g[col, c]
            b[r] -= f * b[col]
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for c in range(r + 1, n):
            acc -= g[r, c] * b[c]
        b[r] = acc / g[r, r]
    return True


@njit(cache=True, error_model="numpy")
def _advance_one(
    y: NDArray[np.float64],
    n_steps: int,
    h: float,
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    rho_scale: float,
    floor: float,
    t: float,
    eph: NDArray[np.float64],
    params: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """One satellite of `advance_fleet`: the interval in `n_steps` DOP853 steps, u sampled at each step end."""
    span = n_steps * h
    g = np.zeros((N_FIT, N_FIT))
    b = np.zeros(N_FIT)
    x = np.empty(N_FIT)
    u_prev = latitude_argument(y[0], y[1], y[2], y[3], y[4], y[5])
    u0 = u_prev
    acc = 0.0  # u unwrapped, from u0
    taken = 0
    last = np.empty(6)
    a_prev = zonal_energy_sma(y, params)
    for k in range(n_steps + 1):
        if k > 0:
            for j in range(6):
                last[j] = y[j]
            done = integrate(y, 1, h, DOP853, fm, table, rho_scale, 0.0, 0.0, 0.0, False, floor, t + (k - 1) * h, eph)
            a_end = zonal_energy_sma(y, params)
            # a step that blew up (absurd drag: the orbit plunged through the Earth and was flung out, unbound or
            # non-finite, or gained energy) keeps the state it started from and stops there, as at the floor
            if not (np.all(np.isfinite(y)) and math.isfinite(a_end) and 0.0 < a_end <= a_prev + ENERGY_GAIN_LIMIT_M):
                for j in range(6):
                    y[j] = last[j]
                break
            if done < 1:  # ended below the floor: it stops there
                break
            a_prev = a_end
            taken = k
            u = latitude_argument(y[0], y[1], y[2], y[3], y[4], y[5])
            d = u - u_prev
            if d > math.pi:
                d -= 2.0 * math.pi
            elif d < -math.pi:
                d += 2.0 * math.pi
            acc += d
            u_prev = u
        tau = (k * h - span) / span
        cu, su = math.cos(u_prev), math.sin(u_prev)
        x[0], x[1], x[2] = 1.0, tau, tau * tau
        x[3], x[4], x[5], x[6] = cu, su, cu * cu - su * su, 2.0 * su * cu
        for p in range(N_FIT):
            b[p] += acc * x[p]
            for q in range(N_FIT):
                g[p, q] += x[p] * x[q]
    if taken == n_steps and _solve(g, b):
        out[F_PHASE] = (u0 + b[0]) % (2.0 * math.pi)
        out[F_RATE] = b[1] / span
    else:  # below the floor (or too few samples): no fit, the last sample
        out[F_PHASE] = u_prev % (2.0 * math.pi)
        out[F_RATE] = 0.0
    out[F_SMA] = zonal_energy_sma(y, params)
    out[F_STEPS] = taken


@njit(cache=True, parallel=True)
def advance_fleet(
    states: NDArray[np.float64],
    n_steps: int,
    h: float,
    params: NDArray[np.float64],
    table: NDArray[np.float64],
    rho_scale: NDArray[np.float64],
    floor: float,
    t: float,
    eph: NDArray[np.float64],
    eph_t0: float,
    eph_dt: float,
    parallel: bool,
    out: NDArray[np.float64],
) -> None:
    """Advance N co-orbiting satellites `states` (N, 6) [m, m/s] in place from time `t` [s after the epoch] by
    `n_steps` fixed DOP853 steps of `h` [s], each with its density multiplier `rho_scale` (N,) [-] on the force
    model `params` (`forces.P_*`), and write `out` (N, N_FLEET_OUT).

    The Sun, Moon and NRLMSIS rows of `eph` (`ForceModel.ephemeris`) depend only on time: the fleet shares
    them. The mean argument of latitude and its rate are the end value and slope of the quadratic part of a
    least-squares fit through u at the interval's n_steps + 1 step ends (unwrapped) that also fits the
    short-period terms once and twice an orbit (in cos u, sin u, cos 2u, sin 2u: J2's, and those of a small
    eccentricity), as a day's orbit determination separates mean from osculating elements. On one orbit
    time-shifted, the fitted phases agree to 1e-4 deg and the rates to 1e-3 deg/day (a quadratic alone:
    6e-3 deg and 0.06 deg/day). A satellite that ends a step below the altitude `floor` [m] stops there
    (F_STEPS < n_steps; a step that ends non-finite, unbound or with more energy than it started with, beyond
    ENERGY_GAIN_LIMIT_M, is undone and stops the row the same way). Rows are independent: results depend neither
    on N nor on `parallel` (callers decide with `orbit_gym._threading.run_parallel` and hold its lock).
    """
    fm = unpack(params, eph_t0, eph_dt)
    n = states.shape[0]
    if parallel:
        for i in prange(n):
            _advance_one(states[i], n_steps, h, fm, table, rho_scale[i], floor, t, eph, params, out[i])
    else:
        for i in range(n):
            _advance_one(states[i], n_steps, h, fm, table, rho_scale[i], floor, t, eph, params, out[i])


__all__ = [
    "DAY_S",
    "F_PHASE",
    "F_RATE",
    "F_SMA",
    "F_STEPS",
    "N_FLEET_OUT",
    "advance_fleet",
    "argument_of_latitude",
    "mean_latitude_rate",
    "relative_drift_rate",
    "sun_synchronous_inclination",
    "wrap_deg",
]
