"""What the spacecraft knows: its navigation estimate, and its own power, thruster and sunlight state.

Navigation: the onboard position/velocity estimate is the truth plus white
Gaussian errors of C_NAV_R [m] and C_NAV_V [m/s] per ECI axis, drawn afresh
each decision (a real-time GNSS fix of ~10 m / ~0.1 m/s; a filtered
solution ~0.5-1 m / ~1 mm/s: Montenbruck & Ramos-Bosch 2008, GPS Solutions
12:187). To first order the energy-based semi-major axis a_E = -mu/(2E) then
errs by (2 a^2 / mu) dE with dE = v . dv + (mu / r^3) r . dr, 1 sigma
`sma_sigma` = (2 a^2 / mu) sqrt(v^2 s_v^2 + (mu / r^2)^2 s_r^2): 174 m at
300 km for 10 m / 0.1 m/s.

Shadow timing: the spacecraft predicts its next shadow entry and exit on the
circle of its current radius and orbit plane, with the Earth's shadow as a
cylinder of radius R (Vallado, Fundamentals of Astrodynamics, Sec. 5.3,
the cylindrical model): seconds off the conical shadow of `physics.shadow`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from orbit_gym.physics import MU_EARTH, R_EARTH
from orbit_gym.physics.forces import body_positions
from orbit_gym.physics.forecast import WATCH_AP, forecast_days

from .layout import (
    C_BATTERY_J,
    C_EPHEMERIS,
    C_NAV_R,
    C_NAV_V,
    C_OUT_RATE,
    C_SOLAR_W,
    S_BATTERY,
    S_EPOCH,
    S_KEY,
    S_OUT_END,
    S_OUT_START,
    S_SUNLIT,
    S_TIME,
)
from .noise import keyed_normal, normal_pair
from .spacecraft import force_model, thruster_available

SPACE_WEATHER_F107_MID = 150.0
"""observed F10.7 enters the observation as (F10.7 - 150) / 100"""
OUTAGE_HORIZON_S = 86400.0
"""outage times are observed as a fraction of one day, clipped to [0, 1]"""
DAY = 86400.0


def sma_sigma(a: float, r: float, v: float, sigma_r: float, sigma_v: float, mu: float = MU_EARTH) -> float:
    """1-sigma error [m] of a_E computed from a position/velocity estimate with per-axis errors sigma_r [m],
    sigma_v [m/s], at radius r [m], speed v [m/s], semi-major axis a [m] (first order, isotropic errors)."""
    return 2.0 * a * a / mu * math.sqrt((v * sigma_v) ** 2 + (mu / (r * r) * sigma_r) ** 2)


@njit(cache=True, error_model="numpy", inline="always")
def estimate(sim: NDArray[np.float64], cfg: NDArray[np.float64], est: NDArray[np.float64]) -> bool:
    """The navigation estimate of the state into `est` (6,): truth + per-axis Gaussian errors; returns whether
    it has errors (False: `est` is the truth)."""
    sr, sv = cfg[C_NAV_R], cfg[C_NAV_V]
    for k in range(6):
        est[k] = sim[k]
    if sr > 0.0 or sv > 0.0:
        for k in range(3):
            a, b = normal_pair(sim)
            est[k] += sr * a
            est[k + 3] += sv * b
        return True
    return False


@njit(cache=True, error_model="numpy")
def shadow_ahead(y: NDArray[np.float64], sx: float, sy: float, sz: float) -> tuple[float, float]:
    """(fraction of an orbit to the next shadow entry, to the next exit), each in [0, 1]; (1, 1) without shadow.

    On the circle through the position of `y` in its orbit plane, the cylindrical shadow is where
    r . s_hat < -sqrt(r^2 - R^2): with r . s_hat = r A cos(u - phi) (u from the current position), an arc
    of half-width arccos(sqrt(1 - R^2/r^2) / A) about u = phi + pi, when A exceeds sqrt(1 - R^2/r^2).
    """
    x, yy, z, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    r = math.sqrt(x * x + yy * yy + z * z)
    hx, hy, hz = yy * vz - z * vy, z * vx - x * vz, x * vy - yy * vx
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    px, py, pz = x / r, yy / r, z / r
    hx, hy, hz = hx / hn, hy / hn, hz / hn
    qx, qy, qz = hy * pz - hz * py, hz * px - hx * pz, hx * py - hy * px  # h x p: along-track
    sn = math.sqrt(sx * sx + sy * sy + sz * sz)
    ps = (px * sx + py * sy + pz * sz) / sn
    qs = (qx * sx + qy * sy + qz * sz) / sn
    amp = math.sqrt(ps * ps + qs * qs)
    c = math.sqrt(max(1.0 - (R_EARTH / r) ** 2, 0.0))
    if amp <= c:
        return 1.0, 1.0
    half = math.acos(c / amp)
    centre = math.atan2(qs, ps) + math.pi
    two_pi = 2.0 * math.pi
    entry = (centre - half) % two_pi
    leave = (centre + half) % two_pi
    return entry / two_pi, leave / two_pi


@njit(cache=True, error_model="numpy")
def observe_spacecraft(
    sim: NDArray[np.float64],
    cfg: NDArray[np.float64],
    est: NDArray[np.float64],
    eph: NDArray[np.float64],
    daily: NDArray[np.float64],
    first_day_s: float,
    obs: NDArray[np.float32],
    o: int,
) -> None:
    """The spacecraft's own state into obs[o:o + 8]: sunlit (sun sensor), orbit fractions to the next
    shadow entry and exit (predicted from `est`), battery state of charge, thruster available, days (of one)
    to the next outage start, or to the end of the current one, yesterday's observed F10.7 and daily Ap."""
    obs[o] = 1.0 if sim[S_SUNLIT] >= 0.5 else 0.0
    entry, leave = 1.0, 1.0
    if cfg[C_EPHEMERIS] != 0.0:
        sx, sy, sz, _, _, _ = body_positions(sim[S_TIME], force_model(cfg, sim, 0.0), eph)
        entry, leave = shadow_ahead(est, sx, sy, sz)
    obs[o + 1] = entry
    obs[o + 2] = leave
    obs[o + 3] = min(max(sim[S_BATTERY] / cfg[C_BATTERY_J], 0.0), 1.0) if cfg[C_SOLAR_W] > 0.0 else 1.0
    available = thruster_available(sim, cfg)
    obs[o + 4] = 1.0 if available else 0.0
    if cfg[C_OUT_RATE] > 0.0:
        wait = (sim[S_OUT_START] if available else sim[S_OUT_END]) - sim[S_TIME]
        obs[o + 5] = min(max(wait / OUTAGE_HORIZON_S, 0.0), 1.0)
    else:
        obs[o + 5] = 1.0
    f107, ap = SPACE_WEATHER_F107_MID, 0.0
    if cfg[C_EPHEMERIS] != 0.0:
        k = math.floor((sim[S_EPOCH] + sim[S_TIME] - first_day_s) / DAY) - 1  # yesterday: published
        k = min(max(k, 0), daily.shape[1] - 1)
        f107, ap = daily[0, k], daily[2, k]
    obs[o + 6] = min(max((f107 - SPACE_WEATHER_F107_MID) / 100.0, -1.0), 2.5)
    obs[o + 7] = min(max(ap / 100.0, 0.0), 4.0)


SPACECRAFT_LOW = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0)
SPACECRAFT_HIGH = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.5, 4.0)
SPACECRAFT_ROWS = (
    ("sunlit (the end state sees at least half the Sun's disc)", "0 or 1", "-"),
    ("time to the next shadow entry (predicted, cylindrical shadow)", "0 .. 1", "orbital period"),
    ("time to the next shadow exit", "0 .. 1", "orbital period"),
    ("battery state of charge (1 without a power limit)", "0 .. 1", "capacity"),
    ("thruster available (not in an outage)", "0 or 1", "-"),
    ("time to the next outage start (to its end during one)", "0 .. 1", "day"),
    ("yesterday's observed F10.7: (F10.7 - 150) / 100", "-1 .. 2.5", "100 sfu"),
    ("yesterday's daily Ap / 100", "0 .. 4", "100"),
)
"""(meaning, range, unit) of each appended entry, for the docstrings"""


FORECAST_STREAM = 2.0**41
"""counter offset of the forecast's draws in the satellite's stream (three normals per issue day), keyed by the
history's day index: the same key and day give the same forecast, whatever else the episode drew"""


@njit(cache=True, error_model="numpy")
def issued_forecast(key: float, day: int, daily: NDArray[np.float64]) -> tuple[float, float, float]:
    """The daily-Ap forecast issued at 00 UT of history day `day` for that day and the two after
    (`physics.forecast.forecast_days`), its errors from stream `key`."""
    c = FORECAST_STREAM + 6.0 * day
    eps = (keyed_normal(key, c), keyed_normal(key, c + 2.0), keyed_normal(key, c + 4.0))
    return forecast_days(daily[2], day, eps)


@njit(cache=True, error_model="numpy")
def observe_forecast(
    sim: NDArray[np.float64], daily: NDArray[np.float64], first_day_s: float, obs: NDArray[np.float32], o: int
) -> None:
    """The latest forecast into obs[o:o + 4]: daily Ap forecast / 100 for today, tomorrow and the day after,
    and the storm watch (1 when one of them reaches WATCH_AP)."""
    day = math.floor((sim[S_EPOCH] + sim[S_TIME] - first_day_s) / DAY)
    f0, f1, f2 = issued_forecast(sim[S_KEY], day, daily)
    obs[o] = f0 / 100.0
    obs[o + 1] = f1 / 100.0
    obs[o + 2] = f2 / 100.0
    obs[o + 3] = 1.0 if max(f0, f1, f2) >= WATCH_AP else 0.0


FORECAST_LOW = (0.0, 0.0, 0.0, 0.0)
FORECAST_HIGH = (4.0, 4.0, 4.0, 1.0)
FORECAST_ROWS = (
    ("forecast daily Ap of today (issued 00 UT) / 100", "0 .. 4", "100"),
    ("forecast daily Ap of tomorrow / 100", "0 .. 4", "100"),
    ("forecast daily Ap of the day after / 100", "0 .. 4", "100"),
    ("storm watch (a forecast Ap >= 30)", "0 or 1", "-"),
)
"""(meaning, range, unit) of each entry `observe_forecast` appends, for the docstrings"""
