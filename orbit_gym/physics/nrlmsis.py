"""NRLMSIS 2.1 at table cost: thermospheric density from a fitted surrogate of the model.

NRLMSIS 2.x (Emmert et al. 2021, *Earth and Space Science* 8, e2020EA001321;
2.1: Emmert et al. 2022, *JGR Space Physics* 127, e2022JA030896) describes
the thermosphere by a Bates temperature profile and per-species diffusive
density profiles whose parameters are linear in a set of global basis
functions of latitude, local time, season, UT/longitude, F10.7 and Ap. This
module keeps that structure and fits it to the model's own output (pymsis,
offline, at explicit indices; `data/build_nrlmsis_table.py`):

- temperature: T(zeta) = T_inf - (T_inf - T_B) exp(-sigma zeta), the Bates
  profile in geopotential height zeta above 120 km (`geopotential`, WGS-84
  normal gravity), sigma = (dT/dzeta)_B / (T_inf - T_B);
- density: the mass density of five species groups (N2 + O2 + Ar + NO,
  O + N, He, H, anomalous O), each log rho_g = A_g + p_g ln(T / T_inf)
  + q_g W with W = g0 u / k * int_0^zeta dzeta / T (closed form for the Bates
  profile; p = -(1 + alpha) and q = -m / u of a diffusive species; here both
  are fitted), anomalous O as A + a fixed shape in height;
- the 16 profile parameters (T_inf, T_B, gradient, 4 x (A, p, q), A_aO) are
  each sum_s sum_q W[s, q, i] S_s(lat, LST) Q_q(t): 44 spatial functions
  S_s = P_n^m(sin lat) (cos, sin)(m LST), m <= 3, n <= 7, times 156 temporal
  ones Q_q (F10.7 and its 81-day mean to second order, annual and
  semiannual harmonics, the UT harmonics that carry the longitude and
  geomagnetic-pole structure, and three functions of Ap).

Because the spatial and temporal parts separate, the coefficients of the 44
spatial functions depend on time alone: `coefficient_rows` contracts them for
a list of times (indices interpolated from the space-weather history, or
fixed), folding the Sun's local-time rotation in, and the kernel
(`msis_density`) evaluates one point with 2 x 704 multiply-adds, interpolating
linearly between rows an hour apart. Accuracy against pymsis (NRLMSIS 2.1,
random points 200-700 km, all latitudes and local times, F10.7 65-300, Ap
0-400): see `tests/physics/test_nrlmsis.py` and docs/physics.md.

Inputs outside the fitted domain are clamped: F10.7 and its mean to
[F107_MIN, F107_MAX], Ap to [0, AP_MAX], F10.7 - F10.7a to +-DF_MAX. Heights
are fitted from 180 to 800 km; below 120 km the density continues with the
scale height at 120 km and is held constant below 90 km (the re-entry floor
stops a propagation at 100 km).

NRLMSIS is NRL software under its own academic, non-commercial licence
(NRL-SOF-014-1); the coefficients here are a fit to its output, made with
pymsis (MIT). `data/README.md` states the provenance.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numba import carray, njit
from numpy.typing import NDArray

from ._validation import finite_array
from .geodesy import WGS84_A, WGS84_E2, WGS84_F, geodetic_kernel
from .scratch import BLOCK, EXP_LANES, add_scaled_block, exp_block, stack_pointer
from .space_weather import history
from .time import DAY, gmst_kernel, seconds_since_j2000

DATA_FILE = Path(__file__).resolve().parent / "data" / "nrlmsis_table.npz"

N_SPATIAL = 44
"""spatial functions P_n^m(sin lat) (cos, sin)(m LST), m <= 3, m <= n <= 7"""
N_TEMPORAL = 156
"""temporal functions of (day of year, UT, F10.7, F10.7a, Ap) (`temporal_basis`)"""
N_TEMPORAL_STORM = N_TEMPORAL + 18
"""the storm-time fit's: the same with the geomagnetic functions over the ap history, plus 18 slow-decay ones"""
N_OUT = 16
"""profile parameters: T_inf [K], T_B [K], (dT/dzeta)_B [K/km], then (A, p, q) of N2-like, O, He, H, then A_aO"""
if N_OUT != BLOCK or N_SPATIAL % 4:  # `_parameters` updates a row's N_OUT sums as one block, in four chains
    raise RuntimeError(f"N_OUT ({N_OUT}) must equal scratch.BLOCK ({BLOCK}), N_SPATIAL ({N_SPATIAL}) divide by 4")
N_COEF = N_SPATIAL * N_OUT
"""coefficients of a row: parameter i of spatial function j at column j * N_OUT + i"""

ZETA_B_HEIGHT = 120e3
"""geodetic height [m] whose geopotential is the profile's base (zeta = 0)"""
AO_H0 = 100e3
"""first height [m] of the anomalous-oxygen shape table"""
AO_DH = 10e3
"""its spacing [m]"""
N_AO = 141
"""its length (100 to 1500 km)"""
ROW_LENGTH = N_COEF + N_AO

F107_MIN, F107_MAX = 60.0, 310.0
"""fitted range of F10.7 and of its 81-day mean [sfu]"""
DF_MAX = 160.0
"""fitted range of |F10.7 - F10.7a| [sfu]"""
AP_MAX = 400.0
"""fitted range of daily Ap [-]"""

G0 = 9.80665
"""standard gravity [m/s^2], the geopotential's unit"""
K_B = 1.380649e-23
"""Boltzmann constant [J/K] (SI 2019)"""
AMU = 1.66053906660e-27
"""atomic mass constant [kg] (CODATA 2018)"""
_GAMMA_E = 9.7803253359
"""WGS-84 normal gravity at the equator [m/s^2]"""
_GAMMA_P = 9.8321849378
"""WGS-84 normal gravity at the poles [m/s^2]"""
_K_SOMIGLIANA = (WGS84_A * (1.0 - WGS84_F) * _GAMMA_P - WGS84_A * _GAMMA_E) / (WGS84_A * _GAMMA_E)
_M_GEO = 0.00344978650684
"""omega^2 a^2 b / GM of WGS-84 [-]"""
_M_MEAN_BASE = 26.0
"""mean molecular mass [u] near 120 km, for the scale height below the base"""
_ZETA_HOLD = -30e3
"""geopotential [m] below the base under which the density is held constant"""
_INV_A, _INV_A2 = 1.0 / WGS84_A, 1.0 / WGS84_A**2
_RECURRENCE = tuple(
    tuple(((2 * n - 1) / (n - m), (n + m - 1) / (n - m)) if n > m + 1 else (0.0, 0.0) for n in range(8))
    for m in range(4)
)
"""P_n^m = c1 s P_(n-1)^m - c2 P_(n-2)^m: (c1, c2) by [m][n], so the recurrence multiplies and never divides"""


# --- kernels ------------------------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy", inline="always")
def geopotential_difference(h: float, h0: float, s2: float) -> float:
    """Geopotential height [m] of geodetic height `h` [m] above geodetic height `h0` [m], at geodetic latitude
    with sin^2 = `s2`.

    zeta = (1/g0) int_h0^h gamma dh with WGS-84 normal gravity: Somigliana's
    surface value and the second-order free-air reduction (NIMA TR8350.2,
    Eqs. 4-1 and 4-3), gamma = gamma_0 [1 - 2 (1 + f + m - 2 f s2) h/a + 3 h^2/a^2].
    """
    gamma0 = _GAMMA_E * (1.0 + _K_SOMIGLIANA * s2) / math.sqrt(1.0 - WGS84_E2 * s2)
    k = (1.0 + WGS84_F + _M_GEO - 2.0 * WGS84_F * s2) * _INV_A
    return gamma0 / G0 * ((h - h0) - k * (h * h - h0 * h0) + (h**3 - h0**3) * _INV_A2)


@njit(cache=True, error_model="numpy", inline="always")
def geopotential(h: float, s2: float) -> float:
    """Geopotential height [m] of geodetic height `h` [m] at geodetic latitude with sin^2 = `s2`
    (`geopotential_difference` above the ellipsoid)."""
    return geopotential_difference(h, 0.0, s2)


@njit(cache=True, error_model="numpy", inline="always")
def spatial_into(s: float, c: float, ca: float, sa: float, out: NDArray[np.float64]) -> None:
    """The 44 spatial functions S_j into `out`: for m = 0..3, n = m..7, P_n^m(s) (m = 0), then
    P_n^m(s) cos(m a), P_n^m(s) sin(m a).

    `s`, `c`: sine and cosine of the latitude; (`ca`, `sa`): of the angle a
    (local solar time, or right ascension once the Sun's rotation is folded
    into the coefficients). P_n^m unnormalised, without the Condon-Shortley
    phase, by the standard recurrences (Abramowitz & Stegun 8.5.3, 8.6.18).
    """
    j = 0
    pmm = 1.0
    cm, sm = 1.0, 0.0  # cos(m a), sin(m a)
    for m in range(4):
        if m > 0:
            pmm *= (2 * m - 1) * c
            cm, sm = cm * ca - sm * sa, sm * ca + cm * sa
        p_prev, p = 0.0, pmm
        for n in range(m, 8):
            if n == m + 1:
                p_prev, p = p, (2 * m + 1) * s * pmm
            elif n > m + 1:
                c1, c2 = _RECURRENCE[m][n]
                p_prev, p = p, c1 * s * p - c2 * p_prev
            if m == 0:
                out[j] = p
                j += 1
            else:
                out[j] = p * cm
                out[j + 1] = p * sm
                j += 2


@njit(cache=True, error_model="numpy", inline="always")
def _parameters(
    basis: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64], col0: int, w: float, out: Any
) -> None:
    """out[i] = (1 - w) (S . a_i) + w (S . b_i): the 16 parameters of two rows, lerped in time.

    The rows hold coefficient j of parameter i at column j * 16 + i, so the 16 sums of a row advance together
    as one vector update per spatial function (`add_scaled_block`). Each sum runs as four partial sums (j = 0,
    1, 2, 3 mod 4), added as (s0 + s1) + (s2 + s3): four independent chains of multiply-adds instead of one
    44 long, in a fixed order, so the bits do not depend on the vector width.
    """
    a0: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    a1: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    a2: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    a3: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    b0: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    b1: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    b2: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    b3: Any = stack_pointer(N_OUT)  # type: ignore[call-arg]
    va0, va1, va2, va3 = carray(a0, (N_OUT,)), carray(a1, (N_OUT,)), carray(a2, (N_OUT,)), carray(a3, (N_OUT,))  # type: ignore[call-arg]
    vb0, vb1, vb2, vb3 = carray(b0, (N_OUT,)), carray(b1, (N_OUT,)), carray(b2, (N_OUT,)), carray(b3, (N_OUT,))  # type: ignore[call-arg]
    for i in range(N_OUT):
        va0[i] = va1[i] = va2[i] = va3[i] = vb0[i] = vb1[i] = vb2[i] = vb3[i] = 0.0
    for j in range(0, N_SPATIAL, 4):
        c = col0 + j * N_OUT
        add_scaled_block(a0, basis[j], a, c)
        add_scaled_block(b0, basis[j], b, c)
        add_scaled_block(a1, basis[j + 1], a, c + N_OUT)
        add_scaled_block(b1, basis[j + 1], b, c + N_OUT)
        add_scaled_block(a2, basis[j + 2], a, c + 2 * N_OUT)
        add_scaled_block(b2, basis[j + 2], b, c + 2 * N_OUT)
        add_scaled_block(a3, basis[j + 3], a, c + 3 * N_OUT)
        add_scaled_block(b3, basis[j + 3], b, c + 3 * N_OUT)
    for i in range(N_OUT):
        sa = (va0[i] + va1[i]) + (va2[i] + va3[i])
        sb = (vb0[i] + vb1[i]) + (vb2[i] + vb3[i])
        out[i] = sa + w * (sb - sa)


@njit(cache=True)
def _spatial_many(lat: NDArray[np.float64], angle: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.empty((lat.size, N_SPATIAL))
    for i in range(lat.size):
        spatial_into(math.sin(lat[i]), math.cos(lat[i]), math.cos(angle[i]), math.sin(angle[i]), out[i])
    return out


def spatial_values(lat: Any, angle: Any) -> NDArray[np.float64]:
    """The 44 spatial functions (..., 44) at latitude `lat` [rad] and angle `angle` [rad] (`spatial_into`)."""
    la, an = np.broadcast_arrays(np.asarray(lat, dtype=np.float64), np.asarray(angle, dtype=np.float64))
    return _spatial_many(np.ascontiguousarray(la.reshape(-1)), np.ascontiguousarray(an.reshape(-1))).reshape(
        (*la.shape, N_SPATIAL)
    )


@njit(cache=True, error_model="numpy", inline="always")
def bates_terms(zeta: float, t_inf: float, t_b: float, sigma: float) -> tuple[float, float]:
    """(ln(T / T_inf), W) at geopotential `zeta` [m] above the base of a Bates profile (T_inf, T_B [K], sigma [1/m]).

    T = T_inf - (T_inf - T_B) exp(-sigma zeta) (Bates 1959; NRLMSIS 2.0 above
    its base); W = (g0 u / k) int_0^zeta dzeta / T = (g0 u / k) (sigma zeta +
    ln(T / T_B)) / (sigma T_inf) [1/u], so that a diffusive species of mass m
    has ln n = const - (1 + alpha) ln T - m W.
    """
    t = t_inf - (t_inf - t_b) * math.exp(-sigma * zeta)
    return math.log(t / t_inf), (sigma * zeta + math.log(t / t_b)) * (G0 * AMU / K_B) / (sigma * t_inf)


@njit(cache=True, error_model="numpy", inline="always")
def profile_density(h: float, s2: float, p: Any, row: NDArray[np.float64], ao0: int) -> float:
    """Mass density [kg/m^3] at geodetic height `h` [m], sin^2(lat) `s2`, from the 16 profile parameters `p`.

    `row[ao0:ao0 + N_AO]` is the anomalous-oxygen shape (log density relative
    to 550 km every AO_DH from AO_H0). Parameters are kept physical (T_inf >
    T_B + 1 K, sigma in (1e-7, 1e-3) 1/m) so that any input gives a finite,
    positive density.
    """
    t_inf = min(max(p[0], 300.0), 6000.0)
    t_b = min(max(p[1], 100.0), t_inf - 1.0)
    sigma = min(max(p[2] * 1e-3 / (t_inf - t_b), 1e-7), 1e-3)
    zeta = geopotential_difference(h, ZETA_B_HEIGHT, s2)
    below = 0.0
    if zeta < 0.0:
        below = max(zeta, _ZETA_HOLD)
        zeta = 0.0
    lg, w = bates_terms(zeta, t_inf, t_b, sigma)
    # the species' log densities, anomalous O's and the log factor below the base, exponentiated as one vector
    e: Any = stack_pointer(EXP_LANES)  # type: ignore[call-arg]
    x = carray(e, (EXP_LANES,))  # type: ignore[call-arg]
    for g in range(4):
        x[g] = min(p[3 + 3 * g] + p[4 + 3 * g] * lg + p[5 + 3 * g] * w, 0.0)
    u = (h - AO_H0) * (1.0 / AO_DH)
    k = min(max(math.floor(u), 0), N_AO - 2)
    f = u - k  # linear in the table, extrapolated beyond its ends
    shape = row[ao0 + k] + f * (row[ao0 + k + 1] - row[ao0 + k])
    x[4] = min(p[15] + shape, 0.0)
    x[5] = -below * (_M_MEAN_BASE * AMU * G0) / (K_B * t_b)  # 0 above the base: a factor of exactly 1
    x[6] = x[7] = 0.0
    exp_block(e)
    return ((((x[0] + x[1]) + x[2]) + x[3]) + x[4]) * x[5]


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def msis_density(
    x: float, y: float, z: float, t: float, t0: float, dt: float, rows: NDArray[np.float64], col0: int
) -> float:
    """Density [kg/m^3] at ECI position (x, y, z) [m], time `t` [s], from coefficient rows every `dt` s from `t0`.

    `rows[:, col0:col0 + ROW_LENGTH]` hold `NRLMSISTable.coefficient_rows`
    (right-ascension frame); linear interpolation in time, clamped at the ends.
    """
    u = (t - t0) / dt
    k = min(max(math.floor(u), 0), rows.shape[0] - 2)
    w = min(max(u - k, 0.0), 1.0)
    s, c, h, rxy = geodetic_kernel(x, y, z)
    if rxy > 0.0:
        ca, sa = x / rxy, y / rxy
    else:
        ca, sa = 1.0, 0.0
    basis = carray(stack_pointer(N_SPATIAL), (N_SPATIAL,))  # type: ignore[call-arg]  # stack scratch, no allocation
    p = carray(stack_pointer(N_OUT), (N_OUT,))  # type: ignore[call-arg]
    spatial_into(s, c, ca, sa, basis)
    a = rows[k]
    _parameters(basis, a, rows[k + 1], col0, w, p)
    return profile_density(h, s * s, p, a, col0 + N_COEF)


@njit(cache=True)
def _density_points(
    r: NDArray[np.float64], rows: NDArray[np.float64], index: NDArray[np.int64], out: NDArray[np.float64]
) -> None:
    for n in range(r.shape[0]):
        k = index[n]
        out[n] = msis_density(r[n, 0], r[n, 1], r[n, 2], 0.0, 0.0, 1.0, rows[k : k + 2], 0)


# --- the temporal basis and the table -------------------------------------------------------------------------
@njit(cache=True, error_model="numpy", inline="always")
def geomagnetic_functions(ap: float) -> tuple[float, float, float]:
    """The three functions of ap [-] in the temporal basis: (ap/100, exp(-0.02 ap) - 1, exp(-0.1 ap) - 1)."""
    return ap / 100.0, math.exp(-0.02 * ap) - 1.0, math.exp(-0.1 * ap) - 1.0


@njit(cache=True, error_model="numpy")
def temporal_geo_into(
    doy: float,
    ut_h: float,
    f107: float,
    f107a: float,
    geomagnetic: tuple[float, float, float],
    slow: tuple[float, float, float],
    out: NDArray[np.float64],
) -> None:
    """The temporal functions into `out` (156, or 174 for the storm-time fit), the geomagnetic functions given.

    `geomagnetic`: the three functions of Ap (`geomagnetic_functions`; in storm time their weighted means over
    the ap history with the fast decay, `storm_geomagnetic`); `slow`: storm time only, the slow-decay means
    less the fast ones (zero for a constant history), entering as 18 more functions x (1, dFa) x season[:3].
    """
    d = 2.0 * math.pi * doy / 365.25
    u = 2.0 * math.pi * ut_h / 24.0
    df, dfa = (f107 - f107a) / 100.0, (f107a - 150.0) / 100.0
    solar = (1.0, df, df * df, dfa, dfa * dfa, df * dfa)
    season = (1.0, math.cos(d), math.sin(d), math.cos(2.0 * d), math.sin(2.0 * d))
    ut = (math.cos(u), math.sin(u), math.cos(2.0 * u), math.sin(2.0 * u))
    k = 0
    for x in solar:
        for y in season:
            out[k] = x * y
            k += 1
    for x in (1.0, df, dfa):
        for j in range(3):
            for z in ut:
                out[k] = x * season[j] * z
                k += 1
    for g in geomagnetic:
        for x in (1.0, dfa):
            for j in range(3):
                out[k] = g * x * season[j]
                k += 1
                for z in ut:
                    out[k] = g * x * season[j] * z
                    k += 1
    if out.shape[0] > N_TEMPORAL:
        for g in slow:
            for x in (1.0, dfa):
                for j in range(3):
                    out[k] = g * x * season[j]
                    k += 1


@njit(cache=True, error_model="numpy")
def temporal_into(doy: float, ut_h: float, f107: float, f107a: float, ap: float, out: NDArray[np.float64]) -> None:
    """The 156 temporal functions into `out`, of the day of year (0 at 1 January 00:00 UTC) [days], UT [h],
    F10.7 and its 81-day mean [sfu] and daily Ap [-] (already clamped to the fitted domain).

    Order: solar (1, dF, dF^2, dFa, dFa^2, dF dFa) x season (1, cos d, sin d, cos 2d, sin 2d); then
    (1, dF, dFa) x season[:3] x UT (cos u, sin u, cos 2u, sin 2u); then the geomagnetic functions
    (Ap/100, exp(-0.02 Ap) - 1, exp(-0.1 Ap) - 1) x (1, dFa) x season[:3] x (1, UT); dF = (F10.7 - F10.7a)/100,
    dFa = (F10.7a - 150)/100, d and u the annual and daily phase angles.
    """
    temporal_geo_into(doy, ut_h, f107, f107a, geomagnetic_functions(ap), (0.0, 0.0, 0.0), out)


@njit(cache=True)
def _temporal_many(
    doy: NDArray[np.float64],
    ut: NDArray[np.float64],
    f: NDArray[np.float64],
    fa: NDArray[np.float64],
    a: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    for n in range(doy.size):
        temporal_into(doy[n], ut[n], f[n], fa[n], a[n], out[n])


def temporal_basis(doy: Any, ut_h: Any, f107: Any, f107a: Any, ap: Any) -> NDArray[np.float64]:
    """The 156 temporal functions (`temporal_into`), shape (..., 156), of arrays that broadcast together."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (doy, ut_h, f107, f107a, ap)))
    flat = [np.ascontiguousarray(v.reshape(-1)) for v in arrays]
    out = np.empty((flat[0].size, N_TEMPORAL))
    _temporal_many(flat[0], flat[1], flat[2], flat[3], flat[4], out)
    return out.reshape((*arrays[0].shape, N_TEMPORAL))


@njit(cache=True)
def _storm_temporal_many(
    doy: NDArray[np.float64],
    ut: NDArray[np.float64],
    f: NDArray[np.float64],
    fa: NDArray[np.float64],
    aps: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    for n in range(doy.size):
        a = aps[n]
        fast, slow = storm_geomagnetic(a[0], a[1], a[2], a[3], a[4], a[5])
        temporal_geo_into(doy[n], ut[n], f[n], fa[n], fast, slow, out[n])


def storm_temporal_basis(doy: Any, ut_h: Any, f107: Any, f107a: Any, ap_history: Any) -> NDArray[np.float64]:
    """The storm-time fit's 174 temporal functions (n, 174) of 1-D arrays and the (n, 6) ap-history entries."""
    cols = [np.ascontiguousarray(np.asarray(v, dtype=np.float64).reshape(-1)) for v in (doy, ut_h, f107, f107a)]
    aps = np.ascontiguousarray(np.asarray(ap_history, dtype=np.float64).reshape(-1, 6))
    out = np.empty((cols[0].size, N_TEMPORAL_STORM))
    _storm_temporal_many(cols[0], cols[1], cols[2], cols[3], aps, out)
    return out


@njit(cache=True, error_model="numpy")
def day_of_year(t: float) -> tuple[float, float]:
    """(days since 1 January 00:00 UTC of the year, UT [h]) at `t` [s since J2000, UTC without leap seconds].

    The year from the day count by the civil-from-days algorithm of the proleptic Gregorian calendar
    (H. Hinnant, "chrono-compatible low-level date algorithms").
    """
    days = math.floor((t + 43200.0) / DAY)  # whole days since 2000-01-01 00:00 UTC (J2000 is at noon)
    ut = (t + 43200.0 - days * DAY) / 3600.0
    z = days + 10957 + 719468  # days since 0000-03-01
    era = (z if z >= 0 else z - 146096) // 146097
    doe = z - era * 146097
    yoe = (doe - doe // 1460 + doe // 36524 - doe // 146096) // 365
    doy_march = doe - (365 * yoe + yoe // 4 - yoe // 100)  # day of the year starting 1 March
    year = yoe + era * 400 + (1 if doy_march >= 306 else 0)
    # 1 January of `year`, as days since 2000-01-01 (days_from_civil for month 1, day 1)
    y = year - 1
    era1 = (y if y >= 0 else y - 399) // 400
    yoe1 = y - era1 * 400
    doe1 = yoe1 * 365 + yoe1 // 4 - yoe1 // 100 + 306
    jan1 = era1 * 146097 + doe1 - 719468 - 10957
    return (days - jan1) + ut / 24.0, ut


@njit(cache=True, error_model="numpy", inline="always")
def clamp_indices(f107: float, f107a: float, ap: float) -> tuple[float, float, float]:
    """(F10.7, F10.7a, Ap) clamped to the fitted domain (F10.7 also within DF_MAX of F10.7a)."""
    fa = min(max(f107a, F107_MIN), F107_MAX)
    f = min(max(f107, F107_MIN), F107_MAX)
    f = min(max(f, fa - DF_MAX), fa + DF_MAX)
    return f, fa, min(max(ap, 0.0), AP_MAX)


@njit(cache=True, error_model="numpy", inline="always")
def _interp_days(x: float, series: NDArray[np.float64]) -> float:
    """`series` (one value per day, at its noon) at fractional day index `x`, linear, held beyond the ends."""
    n = series.shape[0]
    if x <= 0.0:
        return series[0]
    if x >= n - 1:
        return series[n - 1]
    k = math.floor(x)
    w = x - k
    return series[k] + w * (series[k + 1] - series[k])


@njit(cache=True, error_model="numpy")
def history_indices(t: float, first_day_s: float, daily: NDArray[np.float64]) -> tuple[float, float, float]:
    """(F10.7 of the previous day, F10.7a, daily Ap) at `t` [s since J2000], from `daily` (3, days): the
    history's F10.7, F10.7a and Ap, day 0 starting at `first_day_s`; linear between the days' noons, held
    beyond the first and last, clamped to the fitted domain (`clamp_indices`)."""
    x = (t - first_day_s) / DAY - 0.5  # fractional day index, 0 at the first day's noon
    return clamp_indices(_interp_days(x - 1.0, daily[0]), _interp_days(x, daily[1]), _interp_days(x, daily[2]))


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def row_geo_into(
    t: float,
    f107: float,
    f107a: float,
    geomagnetic: tuple[float, float, float],
    slow: tuple[float, float, float],
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """One coefficient row (ROW_LENGTH,) for `msis_density` at `t` [s since J2000], clamped F10.7 indices and the
    geomagnetic functions (`temporal_geo_into`), with the fit `w_by_time` ((156 or 174), 704), [q, j * 16 + i]).

    Contracts the temporal functions with the fit, then turns the (cos, sin)(m LST) pairs into right
    ascension: LST angle = RA - phi, phi = GMST - UT angle (the mean Sun's right ascension + pi, slow). The
    anomalous-O shape follows.
    """
    nq = w_by_time.shape[0]
    q = carray(stack_pointer(N_TEMPORAL_STORM), (nq,))  # type: ignore[call-arg]
    acc = carray(stack_pointer(N_COEF), (N_COEF,))  # type: ignore[call-arg]  # contiguous, unaliased: vectorises
    doy, ut = day_of_year(t)
    temporal_geo_into(doy, ut, f107, f107a, geomagnetic, slow, q)
    for c in range(N_COEF):
        acc[c] = 0.0
    for k in range(nq):
        qk = q[k]
        wk = w_by_time[k]
        for c in range(N_COEF):
            acc[c] += qk * wk[c]
    for c in range(N_COEF):
        out[c] = acc[c]
    phi = gmst_kernel(t) - 2.0 * math.pi * ut / 24.0
    j = 8  # the m = 0 functions come first (n = 0..7)
    for m in range(1, 4):
        cm, sm = math.cos(m * phi), math.sin(m * phi)
        for _n in range(m, 8):
            for o in range(j * N_OUT, (j + 1) * N_OUT):
                a_c, b_s = out[o], out[o + N_OUT]
                out[o] = a_c * cm - b_s * sm
                out[o + N_OUT] = a_c * sm + b_s * cm
            j += 2
    for k in range(N_AO):
        out[N_COEF + k] = ao_shape[k]


@njit(cache=True, error_model="numpy")
def row_into(
    t: float,
    f107: float,
    f107a: float,
    ap: float,
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """One coefficient row (ROW_LENGTH,) of the daily-Ap fit at `t` [s since J2000] and clamped indices
    (`row_geo_into` with the functions of daily Ap)."""
    row_geo_into(t, f107, f107a, geomagnetic_functions(ap), (0.0, 0.0, 0.0), w_by_time, ao_shape, out)


# --- indices as the model takes them, from the history -------------------------------------------------------
MODE_INTERPOLATED, MODE_DAILY, MODE_STORM = 0, 1, 2
MODES = {"interpolated": MODE_INTERPOLATED, "daily": MODE_DAILY, "storm": MODE_STORM}
"""`NRLMSISTable.mode` names and the kernels' codes"""
THREE_HOURS = 10800.0
STORM_DECAYS = (0.55, 0.8)
"""per-3-hour decay factors of the storm-time fit's two ap-history weightings (fast, slow) [-]: NRLMSIS 2.1's
own storm-time response decays by 0.57-0.74 per 3 h depending on place and time (finite differences of
pymsis), so two weightings that bracket it, mixed by the fit, carry it"""


@njit(cache=True, error_model="numpy", inline="always")
def storm_weights(ex: float) -> tuple[float, float, float, float, float, float]:
    """Weights of NRLMSIS's six ap-history entries for decay `ex` per 3 h, normalised to sum 1.

    The entries: ap now, 3, 6 and 9 h before, the means of 12-33 h and 36-57 h before; the weights follow
    the storm-time form of NRLMSISE-00 (Picone et al. 2002, JGR 107(A12), 1468; its function SG0):
    1, ex, ex^2, ex^3, ex^4 (1 - ex^8) / (1 - ex), ex^12 (1 - ex^8) / (1 - ex).
    """
    tail = (1.0 - ex**8) / (1.0 - ex)
    w = (1.0, ex, ex * ex, ex**3, ex**4 * tail, ex**12 * tail)
    total = w[0] + w[1] + w[2] + w[3] + w[4] + w[5]
    return (w[0] / total, w[1] / total, w[2] / total, w[3] / total, w[4] / total, w[5] / total)


@njit(cache=True, error_model="numpy")
def storm_geomagnetic(
    a1: float, a2: float, a3: float, a4: float, a5: float, a6: float
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(fast, slow - fast): the geomagnetic functions averaged over the six ap-history entries [-] (clamped to
    [0, AP_MAX]) with the fast and the slow weights of STORM_DECAYS (`temporal_geo_into`)."""
    aps = (a1, a2, a3, a4, a5, a6)
    wf = storm_weights(STORM_DECAYS[0])
    ws = storm_weights(STORM_DECAYS[1])
    f0 = f1 = f2 = s0 = s1 = s2 = 0.0
    for i in range(6):
        g0, g1, g2 = geomagnetic_functions(min(max(aps[i], 0.0), AP_MAX))
        f0 += wf[i] * g0
        f1 += wf[i] * g1
        f2 += wf[i] * g2
        s0 += ws[i] * g0
        s1 += ws[i] * g1
        s2 += ws[i] * g2
    return (f0, f1, f2), (s0 - f0, s1 - f1, s2 - f2)


@njit(cache=True, error_model="numpy", inline="always")
def _ap3(sw: NDArray[np.float64], j: int) -> float:
    """The 3-hourly ap of interval `j` (0: 00-03 UT of the history's first day), held beyond the ends."""
    j = min(max(j, 0), 8 * sw.shape[1] - 1)
    return sw[3 + j % 8, j // 8]


@njit(cache=True, error_model="numpy")
def ap_history(
    t: float, first_day_s: float, sw: NDArray[np.float64]
) -> tuple[float, float, float, float, float, float]:
    """NRLMSIS's six storm-time ap entries at `t` [s since J2000] from the history table `sw`
    (`space_weather_rows`): the 3-hourly ap of the interval holding t, of the three before, and the means of
    the eight 3-hourly values 12-33 h and 36-57 h before (as pymsis builds its ap array)."""
    j = math.floor((t - first_day_s) / THREE_HOURS)
    m5 = 0.0
    m6 = 0.0
    for i in range(8):
        m5 += _ap3(sw, j - 4 - i)
        m6 += _ap3(sw, j - 12 - i)
    return _ap3(sw, j), _ap3(sw, j - 1), _ap3(sw, j - 2), _ap3(sw, j - 3), m5 / 8.0, m6 / 8.0


@njit(cache=True, error_model="numpy")
def daily_step_indices(t: float, first_day_s: float, sw: NDArray[np.float64]) -> tuple[float, float, float]:
    """(F10.7 of the previous UTC day, F10.7a and daily Ap of the day) at `t` [s since J2000], step-wise by UTC
    day as NRLMSIS takes them (pymsis's default), held beyond the history's ends, clamped (`clamp_indices`)."""
    n = sw.shape[1]
    k = math.floor((t - first_day_s) / DAY)
    kp = min(max(k - 1, 0), n - 1)
    k = min(max(k, 0), n - 1)
    return clamp_indices(sw[0, kp], sw[1, k], sw[2, k])


@njit(cache=True, error_model="numpy")
def storm_activity(a1: float, a2: float, a3: float, a4: float, a5: float, a6: float) -> float:
    """The ap-history entries' mean [-] with the fast storm-time weights: the activity the density feels."""
    w = storm_weights(STORM_DECAYS[0])
    aps = (a1, a2, a3, a4, a5, a6)
    total = 0.0
    for i in range(6):
        total += w[i] * min(max(aps[i], 0.0), AP_MAX)
    return total


@njit(cache=True, error_model="numpy")
def atmosphere_row(
    t: float,
    first_day_s: float,
    sw: NDArray[np.float64],
    mode: int,
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    out: NDArray[np.float64],
) -> float:
    """The coefficient row at `t` [s since J2000] of an hourly time table, driven by the history `sw`; returns
    the activity [ap] it used (daily Ap, or in storm time `storm_activity`).

    `mode` (MODES): interpolated, the daily indices linear between the days' noons (the -v0 tasks); daily and
    storm, the indices in force just before `t` (a new day's or 3-hour interval's values enter over the hour
    after it begins, never earlier: rows are an hour apart and interpolated). `w_by_time` is the mode's fit.
    """
    if mode == MODE_INTERPOLATED:
        f, fa, ap = history_indices(t, first_day_s, sw)
        row_into(t, f, fa, ap, w_by_time, ao_shape, out)
        return ap
    before = t - 1.0
    f, fa, ap = daily_step_indices(before, first_day_s, sw)
    if mode == MODE_DAILY:
        row_into(t, f, fa, ap, w_by_time, ao_shape, out)
        return ap
    a1, a2, a3, a4, a5, a6 = ap_history(before, first_day_s, sw)
    fast, slow = storm_geomagnetic(a1, a2, a3, a4, a5, a6)
    row_geo_into(t, f, fa, fast, slow, w_by_time, ao_shape, out)
    return storm_activity(a1, a2, a3, a4, a5, a6)


AMPLITUDES = (3, 6, 9, 12, 15)
"""the profile parameters that are log amplitudes (A of each species group, A_aO)"""


@njit(cache=True, error_model="numpy", inline="always")
def scale_row(row: NDArray[np.float64], log_factor: float) -> None:
    """Multiply the density a coefficient row gives everywhere by exp(`log_factor`): the constant spatial
    function (P_0^0 = 1, column i) of every log amplitude gains it."""
    for i in AMPLITUDES:
        row[i] += log_factor


@njit(cache=True)
def _rows_many(
    ts: NDArray[np.float64],
    idx: NDArray[np.float64],
    storm: bool,
    w_by_time: NDArray[np.float64],
    ao_shape: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """Rows at `ts` from per-time indices `idx`: (3, n) F10.7, F10.7a, Ap, or in storm time (8, n) F10.7,
    F10.7a and the six ap-history entries."""
    for n in range(ts.size):
        if storm:
            fast, slow = storm_geomagnetic(idx[2, n], idx[3, n], idx[4, n], idx[5, n], idx[6, n], idx[7, n])
            row_geo_into(ts[n], idx[0, n], idx[1, n], fast, slow, w_by_time, ao_shape, out[n])
        else:
            row_into(ts[n], idx[0, n], idx[1, n], idx[2, n], w_by_time, ao_shape, out[n])


@njit(cache=True)
def _history_many(
    ts: NDArray[np.float64], first_day_s: float, sw: NDArray[np.float64], mode: int, out: NDArray[np.float64]
):  # type: ignore[no-untyped-def]
    """Indices at `ts` into `out`: (F10.7, F10.7a, Ap) and, in storm time, the six ap-history entries."""
    for n in range(ts.size):
        if mode == MODE_INTERPOLATED:
            out[0, n], out[1, n], out[2, n] = history_indices(ts[n], first_day_s, sw)
        else:
            out[0, n], out[1, n], out[2, n] = daily_step_indices(ts[n], first_day_s, sw)
        if mode == MODE_STORM:
            out[3, n], out[4, n], out[5, n], out[6, n], out[7, n], out[8, n] = ap_history(ts[n], first_day_s, sw)


@njit(cache=True)
def _clamp_many(idx: NDArray[np.float64]) -> None:
    for n in range(idx.shape[1]):
        idx[0, n], idx[1, n], idx[2, n] = clamp_indices(idx[0, n], idx[1, n], idx[2, n])


def _clamped(
    shape: tuple[int, ...], f107: Any, f107a: Any, ap: Any
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(F10.7, F10.7a, Ap) broadcast to `shape` and clamped to the fitted domain (`clamp_indices`)."""
    idx = np.stack([np.broadcast_to(np.asarray(v, dtype=np.float64), shape).reshape(-1) for v in (f107, f107a, ap)])
    _clamp_many(idx)
    return idx[0].reshape(shape), idx[1].reshape(shape), idx[2].reshape(shape)


@functools.cache
def daily_indices() -> NDArray[np.float64]:
    """The history as one (11, days) array for the kernels (`history_indices`, `daily_step_indices`,
    `ap_history`): F10.7, F10.7a and daily Ap, then the eight 3-hourly ap (00-03 UT first) of each day."""
    h = history()
    out = np.ascontiguousarray(np.concatenate([np.stack([h.f107, h.f107a, h.ap]), h.ap_3h.T]))
    out.flags.writeable = False
    return out


def _fixed_index(name: str, value: Any, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"{name}: must be a number in [{low:g}, {high:g}] (got {value!r})")
    v = float(value)
    if not low <= v <= high:
        raise ValueError(
            f"{name}: must be in [{low:g}, {high:g}], the range the NRLMSIS table is fitted on (got {v!r})"
        )
    return v


@functools.cache
def _load() -> dict[str, Any]:
    with np.load(DATA_FILE) as d:
        out = {k: np.asarray(d[k]) for k in d.files}
    for key, nq in (("W", N_TEMPORAL), ("W_storm", N_TEMPORAL_STORM)):
        w = np.ascontiguousarray(out[key], dtype=np.float64)
        if w.shape != (N_SPATIAL, nq, N_OUT):
            raise RuntimeError(f"{DATA_FILE}: {key} of shape {w.shape}, expected {(N_SPATIAL, nq, N_OUT)}")
        out[key] = w
        out[key + "_by_time"] = np.ascontiguousarray(w.transpose(1, 0, 2).reshape(nq, N_COEF))  # [q, j * 16 + i]
    if tuple(out["storm_decays"]) != STORM_DECAYS:
        raise RuntimeError(
            f"{DATA_FILE}: storm-time fit made for decays {tuple(out['storm_decays'])}, not {STORM_DECAYS}"
        )
    return out


def fit_arrays(mode: str = "interpolated") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The fit of `mode` for `row_geo_into`: coefficients ((156 or 174), 704) by temporal function (the daily-Ap
    fit for "interpolated" and "daily", the storm-time fit for "storm"), and the anomalous-O shape (141,)."""
    data = _load()
    key = "W_storm_by_time" if _mode_code(mode) == MODE_STORM else "W_by_time"
    return data[key], np.ascontiguousarray(data["ao_shape"], dtype=np.float64)


def _mode_code(mode: object) -> int:
    if not isinstance(mode, str) or mode not in MODES:
        raise ValueError(f"mode: must be one of {', '.join(repr(m) for m in MODES)} (got {mode!r})")
    return MODES[mode]


@dataclass(frozen=True)
class NRLMSISTable:
    """Thermospheric density of NRLMSIS 2.1 from a fitted table, driven by the space-weather history or fixed indices.

    `mode`: how the history's indices enter, never ahead of their time except as the model defines them
    (F10.7a is an 81-day centred mean):

    - "storm" (the default): NRLMSIS 2.1's storm-time mode: previous day's F10.7, the day's F10.7a, and the
      ap history (the 3-hourly ap now, 3, 6 and 9 h before, the means of 12-33 h and 36-57 h before, as
      pymsis builds it with `geomagnetic_activity=-1`), through a fit to that mode;
    - "daily": the daily mode, step-wise by UTC day (previous day's F10.7, the day's F10.7a and daily Ap);
    - "interpolated": the daily fit with the days' values interpolated linearly between their noons, which
      looks up to half a day ahead (the -v0 tasks keep it, bit for bit).

    `f107`, `f107a`, `ap`: fixed F10.7 (of the previous day, as NRLMSIS takes
    it) and its 81-day mean [sfu], Ap [-] (in storm time: a constant ap history);
    any left None follows the history (`space_weather`). `scale` multiplies the
    density (1: the model). Use it as `ForceModel(atmosphere=NRLMSISTable(), epoch=...)`
    or directly with `density_at`.
    """

    f107: float | None = None
    f107a: float | None = None
    ap: float | None = None
    scale: float = 1.0
    mode: str = "storm"

    _fixed: tuple[float | None, float | None, float | None] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _mode_code(self.mode)
        fixed = (
            None if self.f107 is None else _fixed_index("f107", self.f107, F107_MIN, F107_MAX),
            None if self.f107a is None else _fixed_index("f107a", self.f107a, F107_MIN, F107_MAX),
            None if self.ap is None else _fixed_index("ap", self.ap, 0.0, AP_MAX),
        )
        s = self.scale
        if isinstance(s, bool) or not isinstance(s, int | float | np.integer | np.floating) or not 0.0 < float(s) < 1e3:
            raise ValueError(f"scale: must be a number in (0, 1000) (got {s!r})")
        object.__setattr__(self, "_fixed", fixed)

    @property
    def mode_code(self) -> int:
        """The kernels' code of `mode` (MODES)."""
        return MODES[self.mode]

    def _history(self, ts: NDArray[np.float64]) -> NDArray[np.float64]:
        """(9, n) indices at `ts` from the history: F10.7, F10.7a, Ap, then the six ap-history entries."""
        hist = history()
        hist.day_index(float(ts.min()), "when")  # ValueError naming the covered days
        hist.day_index(float(ts.max()), "when")
        out = np.zeros((9, ts.size))
        _history_many(ts, hist.first_day_s, daily_indices(), self.mode_code, out)
        return out

    def indices(self, t: Any) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(F10.7 of the previous day, F10.7a, ap) at times `t` [s since J2000], clamped to the fitted domain;
        ap is the daily Ap, or in storm time the (..., 7) array NRLMSIS takes (daily Ap, then the six
        ap-history entries; the model ignores the first). ValueError for a time outside the history's days."""
        ts = np.ascontiguousarray(np.atleast_1d(np.asarray(t, dtype=np.float64)))
        flat = ts.reshape(-1)
        idx = self._history(flat) if None in self._fixed else np.zeros((9, flat.size))
        for k, fixed in enumerate(self._fixed):
            if fixed is not None:
                idx[k] = fixed
                if k == 2:
                    idx[3:] = fixed
        f, fa, a = _clamped(ts.shape, idx[0], idx[1], idx[2])
        if self.mode_code != MODE_STORM:
            return f, fa, a
        aps = np.concatenate([a.reshape(1, -1), np.clip(idx[3:], 0.0, AP_MAX)]).T.reshape((*ts.shape, 7))
        return f, fa, aps

    def coefficient_rows(
        self, t: Any, f107: Any = None, f107a: Any = None, ap: Any = None, *, before: bool = False
    ) -> NDArray[np.float64]:
        """Rows (n, ROW_LENGTH) for `msis_density` at times `t` [s since J2000]: the coefficients of the spatial
        functions in right ascension (the Sun's local-time rotation folded in; parameter i of function j at
        column j * 16 + i), then the anomalous-O shape.

        Indices from `indices` unless given (arrays broadcast to t, clamped to the fitted domain; a given `ap`
        in storm time is a constant history). `before`: the history's indices in force just before each t,
        for rows a time table interpolates (a new value then enters over the interval after it begins, never
        earlier; the "interpolated" mode has no such rule). `scale` is not in the rows: the kernels multiply by it.
        """
        ts = np.atleast_1d(np.asarray(t, dtype=np.float64)).reshape(-1)
        given = f107 is not None or f107a is not None or ap is not None
        storm = self.mode_code == MODE_STORM
        if given:
            f, fa, a = _clamped(ts.shape, f107, f107a, ap)
            idx = np.stack([f, fa] + [a] * (6 if storm else 1))
        else:
            shift = 1.0 if before and self.mode_code != MODE_INTERPOLATED else 0.0
            f, fa, a = self.indices(ts - shift)
            idx = np.stack([f, fa, *np.moveaxis(a, -1, 0)[1:]]) if storm else np.stack([f, fa, a])
        w_by_time, ao_shape = fit_arrays(self.mode)
        rows = np.empty((ts.size, ROW_LENGTH))
        _rows_many(ts, np.ascontiguousarray(idx, dtype=np.float64), storm, w_by_time, ao_shape, rows)
        return rows

    def density_at(self, when: Any, r_eci: Any, *, f107: Any = None, f107a: Any = None, ap: Any = None) -> Any:
        """Density [kg/m^3] at ECI positions `r_eci` (..., 3) [m] at `when` (datetime, ISO string or seconds since
        J2000; one time, or an array broadcast against the positions). Indices: those given here, else the
        table's fixed ones, else the space-weather history (at each time exactly, as NRLMSIS takes them)."""
        r = finite_array("r_eci", r_eci, last_dim=3)
        shape = r.shape[:-1]
        if isinstance(when, np.ndarray) and when.dtype.kind in "fi":  # seconds since J2000
            ts = np.broadcast_to(finite_array("when", when), shape).reshape(-1)
        else:
            ts = np.full(int(np.prod(shape)), seconds_since_j2000(when))
        given = [
            None if v is None else _fixed_index(name, v, lo, hi)
            for name, v, lo, hi in (
                ("f107", f107, F107_MIN, F107_MAX),
                ("f107a", f107a, F107_MIN, F107_MAX),
                ("ap", ap, 0.0, AP_MAX),
            )
        ]
        uniq, inverse = np.unique(ts, return_inverse=True)
        if all(g is None for g in given):
            rows = self.coefficient_rows(uniq)
        else:
            f, fa, a = (g if g is not None else b for g, b in zip(given, self._fixed, strict=True))
            table = NRLMSISTable(f, fa, a, mode=self.mode)
            rows = table.coefficient_rows(uniq)
        rows = np.concatenate([rows, rows[-1:]])  # msis_density reads row k and k + 1
        flat = np.ascontiguousarray(r.reshape(-1, 3))
        out = np.empty(flat.shape[0])
        _density_points(flat, rows, inverse.astype(np.int64).reshape(-1), out)
        out = out.reshape(shape) * float(self.scale)
        return out[()] if out.ndim == 0 else out


__all__ = [
    "DATA_FILE",
    "MODES",
    "ROW_LENGTH",
    "NRLMSISTable",
    "geopotential",
    "msis_density",
    "profile_density",
    "spatial_into",
    "spatial_values",
    "temporal_basis",
]
