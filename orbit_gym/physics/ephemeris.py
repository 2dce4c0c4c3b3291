"""Low-precision analytic positions of the Sun and the Moon, geocentric, in the J2000 ECI frame [m].

- Sun: Vallado, *Fundamentals of Astrodynamics and Applications* (4th ed.),
  Algorithm 29 (the Astronomical Almanac's low-precision formula: mean
  longitude and anomaly, equation of centre to 2M): ~0.01 deg.
- Moon: Vallado Algorithm 31 (six longitude, four latitude and five parallax
  terms of the Almanac's series): ~0.3 deg in direction, ~1,300 km in
  distance.
- Both give coordinates on the mean equator and equinox of date; the IAU-76
  precession (Vallado Eq. 3-88, Lieske et al. 1977) rotates them to J2000.

Time: `t` [s since J2000 UTC], used as TDB (see `orbit_gym.physics.time`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .time import julian_centuries, seconds_since_j2000

AU = 1.495978707e11
"""Astronomical unit [m] (IAU 2012)."""
MU_SUN = 1.32712440018e20
"""Sun's gravitational parameter [m^3/s^2] (DE405)."""
MU_MOON = 4.9028000661e12
"""Moon's gravitational parameter [m^3/s^2] (DE405)."""
R_SUN = 6.957e8
"""Solar radius [m] (IAU 2015 nominal)."""
_EARTH_RADIUS_MOON = 6378137.0
"""Earth radius [m] of the Moon's parallax series (Vallado uses the equatorial radius)."""

_DEG = math.pi / 180.0
_ARCSEC = _DEG / 3600.0


@njit(cache=True, error_model="numpy", inline="always")
def _precess_to_j2000(x: float, y: float, z: float, tc: float) -> tuple[float, float, float]:
    """Mean-of-date -> J2000 of a vector, `tc` Julian centuries after J2000 (IAU-76, Vallado Eq. 3-88)."""
    zeta = (2306.2181 * tc + 0.30188 * tc * tc + 0.017998 * tc * tc * tc) * _ARCSEC
    theta = (2004.3109 * tc - 0.42665 * tc * tc - 0.041833 * tc * tc * tc) * _ARCSEC
    zz = (2306.2181 * tc + 1.09468 * tc * tc + 0.018203 * tc * tc * tc) * _ARCSEC
    cz, sz = math.cos(zeta), math.sin(zeta)
    ct, st = math.cos(theta), math.sin(theta)
    cZ, sZ = math.cos(zz), math.sin(zz)
    # P = R3(-z) R2(theta) R3(-zeta) maps J2000 to date; its transpose maps back.
    p00 = cZ * ct * cz - sZ * sz
    p01 = -cZ * ct * sz - sZ * cz
    p02 = -cZ * st
    p10 = sZ * ct * cz + cZ * sz
    p11 = -sZ * ct * sz + cZ * cz
    p12 = -sZ * st
    p20 = st * cz
    p21 = -st * sz
    p22 = ct
    return (
        p00 * x + p10 * y + p20 * z,
        p01 * x + p11 * y + p21 * z,
        p02 * x + p12 * y + p22 * z,
    )


@njit(cache=True, error_model="numpy")
def sun_kernel(t: float) -> tuple[float, float, float]:
    """Geocentric Sun position (x, y, z) [m], J2000 ECI, at `t` [s since J2000] (Vallado Algorithm 29)."""
    tc = julian_centuries(t)
    lam_m = (280.460 + 36000.771 * tc) * _DEG
    m = (357.5291092 + 35999.05034 * tc) * _DEG
    lam = lam_m + (1.914666471 * math.sin(m) + 0.019994643 * math.sin(2.0 * m)) * _DEG
    r = (1.000140612 - 0.016708617 * math.cos(m) - 0.000139589 * math.cos(2.0 * m)) * AU
    eps = (23.439291 - 0.0130042 * tc) * _DEG
    sl = math.sin(lam)
    return _precess_to_j2000(r * math.cos(lam), r * math.cos(eps) * sl, r * math.sin(eps) * sl, tc)


@njit(cache=True, error_model="numpy")
def moon_kernel(t: float) -> tuple[float, float, float]:
    """Geocentric Moon position (x, y, z) [m], J2000 ECI, at `t` [s since J2000] (Vallado Algorithm 31)."""
    tc = julian_centuries(t)
    lam = (
        218.32
        + 481267.8813 * tc
        + 6.29 * math.sin((134.9 + 477198.85 * tc) * _DEG)
        - 1.27 * math.sin((259.2 - 413335.38 * tc) * _DEG)
        + 0.66 * math.sin((235.7 + 890534.23 * tc) * _DEG)
        + 0.21 * math.sin((269.9 + 954397.70 * tc) * _DEG)
        - 0.19 * math.sin((357.5 + 35999.05 * tc) * _DEG)
        - 0.11 * math.sin((186.6 + 966404.05 * tc) * _DEG)
    ) * _DEG
    beta = (
        5.13 * math.sin((93.3 + 483202.03 * tc) * _DEG)
        + 0.28 * math.sin((228.2 + 960400.87 * tc) * _DEG)
        - 0.28 * math.sin((318.3 + 6003.18 * tc) * _DEG)
        - 0.17 * math.sin((217.6 - 407332.20 * tc) * _DEG)
    ) * _DEG
    parallax = (
        0.9508
        + 0.0518 * math.cos((134.9 + 477198.85 * tc) * _DEG)
        + 0.0095 * math.cos((259.2 - 413335.38 * tc) * _DEG)
        + 0.0078 * math.cos((235.7 + 890534.23 * tc) * _DEG)
        + 0.0028 * math.cos((269.9 + 954397.70 * tc) * _DEG)
    ) * _DEG
    eps = (23.439291 - 0.0130042 * tc) * _DEG
    r = _EARTH_RADIUS_MOON / math.sin(parallax)
    cb, sb, cl, sl = math.cos(beta), math.sin(beta), math.cos(lam), math.sin(lam)
    ce, se = math.cos(eps), math.sin(eps)
    x = r * cb * cl
    y = r * (ce * cb * sl - se * sb)
    z = r * (se * cb * sl + ce * sb)
    return _precess_to_j2000(x, y, z, tc)


def _body(kernel: Any, when: Any) -> NDArray[np.float64]:
    x, y, z = kernel(seconds_since_j2000(when))
    return np.array([x, y, z])


def sun_position(when: Any) -> NDArray[np.float64]:
    """Geocentric position of the Sun (3,) [m] in the J2000 ECI frame at `when` (~0.01 deg; Vallado Alg. 29)."""
    return _body(sun_kernel, when)


def moon_position(when: Any) -> NDArray[np.float64]:
    """Geocentric position of the Moon (3,) [m] in the J2000 ECI frame at `when` (~0.3 deg; Vallado Alg. 31)."""
    return _body(moon_kernel, when)


__all__ = ["AU", "MU_MOON", "MU_SUN", "R_SUN", "moon_kernel", "moon_position", "sun_kernel", "sun_position"]
