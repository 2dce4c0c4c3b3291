"""Earth-fixed coordinates and geodetic latitude / height over the WGS-84 ellipsoid.

- `eci_to_ecef` / `ecef_to_eci`: rotation about the z axis by the Greenwich
  mean sidereal angle (`time.gmst`). Precession, nutation and polar motion
  are ignored, as everywhere in this package (the ECI frame is J2000 to the
  accuracy of the analytic models): longitudes are off by up to the
  precession since 2000, 0.36 deg by 2026.
- `geodetic`: latitude, longitude and height by Bowring's method (Bowring
  1976, *Survey Review* 23:323) with one iteration from the parametric
  latitude; off by < 1 mm in height from the exact solution between the
  surface and 2,000 km (tested against an iteration to convergence).
  `geodetic_kernel` gives (sin of geodetic latitude, height) without any
  trigonometric function.
- `ellipsoid_height`: the height above the ellipsoid along the radius, the
  density models' height (within 2.1 m of the geodetic height below 400 km,
  at a quarter of the cost).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._validation import finite_array
from .time import gmst_kernel, seconds_since_j2000

WGS84_A = 6378137.0
"""WGS-84 semi-major axis (equatorial radius) [m]."""
WGS84_F = 1.0 / 298.257223563
"""WGS-84 flattening [-]."""
WGS84_B = WGS84_A * (1.0 - WGS84_F)
"""WGS-84 semi-minor axis (polar radius) [m]."""
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
"""First eccentricity squared [-]."""
WGS84_EP2 = WGS84_E2 / (1.0 - WGS84_E2)
"""Second eccentricity squared [-]."""


@njit(cache=True, error_model="numpy", inline="always")
def geodetic_kernel(x: float, y: float, z: float) -> tuple[float, float, float, float]:
    """(sin lat, cos lat, height [m], distance from the axis p [m]) of an Earth-centred point (x, y, z) [m].

    Bowring's formula, one iteration from the parametric latitude beta
    (tan beta = a z / (b p)); the height is h = p cos(lat) + z sin(lat) -
    a sqrt(1 - e^2 sin^2 lat), valid at the poles and the equator alike.
    Only z and p = sqrt(x^2 + y^2) enter: the result does not depend on the
    longitude, so ECI coordinates give the same latitude and height.
    """
    a, b, e2, ep2 = WGS84_A, WGS84_B, WGS84_E2, WGS84_EP2
    p = math.sqrt(x * x + y * y)
    # parametric latitude: (cos, sin) proportional to (b p, a z)
    u, w = b * p, a * z
    k = 1.0 / math.sqrt(u * u + w * w)
    cb, sb = u * k, w * k
    num = z + ep2 * b * sb * sb * sb
    den = p - e2 * a * cb * cb * cb
    k = 1.0 / math.sqrt(num * num + den * den)
    s, c = num * k, den * k
    h = p * c + z * s - a * math.sqrt(1.0 - e2 * s * s)
    return s, c, h, p


_K1 = WGS84_E2 / 2.0
_K2 = 3.0 * WGS84_E2**2 / 8.0
_K3 = 5.0 * WGS84_E2**3 / 16.0


@njit(cache=True, error_model="numpy", inline="always")
def ellipsoid_radius(cos2_lat: float) -> float:
    """Radius [m] of the WGS-84 ellipsoid at a geocentric latitude of squared cosine `cos2_lat`.

    b / sqrt(1 - e^2 cos^2) as its series to e^6 (the e^8 term is < 4 mm): no
    square root, no division, so the force kernels can afford it.
    """
    return WGS84_B * (1.0 + cos2_lat * (_K1 + cos2_lat * (_K2 + cos2_lat * _K3)))


@njit(cache=True, error_model="numpy", inline="always")
def ellipsoid_height(x: float, y: float, z: float) -> float:
    """Height [m] above the WGS-84 ellipsoid along the geocentric radius, |r| - `ellipsoid_radius`.

    The density models' height: it differs from the geodetic height
    (`geodetic_kernel`, four square roots and two divisions) only by the small
    angle between the radius and the ellipsoid's normal: by at most 0.56 m
    below 100 km, 2.1 m below 400 km and 8.6 m below 2,000 km (tested against
    ERFA), i.e. by less than 4e-5 of the density at 400 km.
    """
    r2 = x * x + y * y + z * z
    return math.sqrt(r2) - ellipsoid_radius((x * x + y * y) / r2)


@njit(cache=True)
def _geodetic_many(r: NDArray[np.float64], out: NDArray[np.float64]) -> None:
    for i in range(r.shape[0]):
        x, y, z = r[i, 0], r[i, 1], r[i, 2]
        s, c, h, _ = geodetic_kernel(x, y, z)
        out[i, 0] = math.atan2(s, c)
        out[i, 1] = math.atan2(y, x)
        out[i, 2] = h


def geodetic(r_ecef: Any) -> tuple[Any, Any, Any]:
    """(latitude [rad], longitude [rad] in (-pi, pi], height [m]) over WGS-84 of Earth-fixed positions (..., 3) [m].

    Bowring's method (see the module docstring); the longitude is east of
    Greenwich when `r_ecef` is Earth-fixed (`eci_to_ecef`), the right
    ascension when given an ECI position.
    """
    r = finite_array("r_ecef", r_ecef, last_dim=3)
    if np.any(np.sum(r * r, axis=-1) == 0.0):
        raise ValueError("r_ecef: the Earth's centre has no geodetic latitude (|r| must be > 0)")
    flat = np.ascontiguousarray(r.reshape(-1, 3))
    out = np.empty_like(flat)
    _geodetic_many(flat, out)
    shape = r.shape[:-1]
    lat, lon, h = (out[:, k].reshape(shape) for k in range(3))
    return (lat[()], lon[()], h[()]) if lat.ndim == 0 else (lat, lon, h)


def _rotation(angle: Any) -> NDArray[np.float64]:
    c, s = np.cos(angle), np.sin(angle)
    return np.stack(
        [np.stack([c, s, 0 * c], -1), np.stack([-s, c, 0 * c], -1), np.stack([0 * c, 0 * c, 1 + 0 * c], -1)], -2
    )


def eci_to_ecef(r_eci: Any, when: Any) -> NDArray[np.float64]:
    """Earth-fixed position (..., 3) [m] of ECI positions `r_eci` (..., 3) [m] at `when` (rotation by GMST)."""
    r = finite_array("r_eci", r_eci, last_dim=3)
    return np.einsum("ij,...j->...i", _rotation(gmst_kernel(seconds_since_j2000(when))), r)


def ecef_to_eci(r_ecef: Any, when: Any) -> NDArray[np.float64]:
    """ECI position (..., 3) [m] of Earth-fixed positions `r_ecef` (..., 3) [m] at `when` (the inverse rotation)."""
    r = finite_array("r_ecef", r_ecef, last_dim=3)
    return np.einsum("ji,...j->...i", _rotation(gmst_kernel(seconds_since_j2000(when))), r)


__all__ = [
    "WGS84_A",
    "WGS84_B",
    "WGS84_E2",
    "WGS84_EP2",
    "WGS84_F",
    "ecef_to_eci",
    "eci_to_ecef",
    "ellipsoid_height",
    "ellipsoid_radius",
    "geodetic",
    "geodetic_kernel",
]
