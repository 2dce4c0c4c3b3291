"""The Earth's shadow: the fraction of the solar disc a satellite sees (conical model with penumbra).

Montenbruck & Gill, *Satellite Orbits* (2000), Sec. 3.4.2: seen from the
satellite, the Sun's disc (apparent radius a = asin(R_sun / |s - r|)) and the
Earth's (b = asin(R_earth / |r|)) are c apart, c the angle between the
directions to the Earth's and the Sun's centres. Then the visible fraction is
1 for c >= a + b (sunlit), 0 for c <= b - a (umbra), 1 - (b/a)^2 for
c <= a - b (annular; never in LEO), and otherwise (penumbra) 1 - A / (pi a^2)
with the area of overlap A = a^2 acos(x/a) + b^2 acos((c - x)/b) - c y,
x = (c^2 + a^2 - b^2) / (2c), y = sqrt(a^2 - x^2). The Earth is a sphere of
the equatorial radius; its atmosphere is ignored.

A cylindrical shadow puts a satellite at radius r in shadow while the Sun is
below its horizon by more than the Earth's limb: no eclipse at all when the
Sun is more than asin(R / r) above or below the orbit plane (|beta| >
71.4 deg at 350 km).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._validation import finite_array
from .constants import R_EARTH
from .ephemeris import R_SUN


@njit(cache=True, error_model="numpy", inline="always")
def shadow_kernel(rx: float, ry: float, rz: float, sx: float, sy: float, sz: float) -> float:
    """Visible fraction [0, 1] of the Sun's disc at ECI position r [m], Sun at s [m] (both geocentric)."""
    dx, dy, dz = sx - rx, sy - ry, sz - rz  # satellite -> Sun
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    r = math.sqrt(rx * rx + ry * ry + rz * rz)
    cos_c = -(rx * dx + ry * dy + rz * dz) / (r * d)  # angle between -r (to the Earth) and d (to the Sun)
    if cos_c <= 0.0 and R_EARTH < 0.99995 * r:  # (b < 89.4 deg, a < 0.3 deg: c >= 90 deg > a + b)
        return 1.0  # the Sun is above the satellite's horizon plane: the Earth cannot hide it
    a = math.asin(min(R_SUN / d, 1.0))
    b = math.asin(min(R_EARTH / r, 1.0))
    c = math.acos(max(-1.0, min(1.0, cos_c)))
    if c >= a + b:
        return 1.0
    if c <= b - a:
        return 0.0
    if c <= a - b:
        return 1.0 - (b * b) / (a * a)
    x = (c * c + a * a - b * b) / (2.0 * c)
    y = math.sqrt(max(a * a - x * x, 0.0))
    area = a * a * math.acos(max(-1.0, min(1.0, x / a))) + b * b * math.acos(max(-1.0, min(1.0, (c - x) / b))) - c * y
    return min(1.0, max(0.0, 1.0 - area / (math.pi * a * a)))


@njit(cache=True)
def _shadow_many(r: NDArray[np.float64], s: NDArray[np.float64], out: NDArray[np.float64]) -> None:
    for i in range(r.shape[0]):
        out[i] = shadow_kernel(r[i, 0], r[i, 1], r[i, 2], s[i, 0], s[i, 1], s[i, 2])


def shadow_fraction(r_eci: Any, r_sun_eci: Any) -> Any:
    """Fraction of the solar disc visible from `r_eci` (..., 3) [m]: 1 sunlit, 0 umbra (conical model).

    `r_sun_eci` (..., 3) [m] is the Sun's geocentric position (`sun_position`), broadcast against `r_eci`.
    """
    r, s = np.broadcast_arrays(
        finite_array("r_eci", r_eci, last_dim=3), finite_array("r_sun_eci", r_sun_eci, last_dim=3)
    )
    if np.any(np.sum(r * r, axis=-1) == 0.0):
        raise ValueError("r_eci: must not be the Earth's centre (|r| > 0)")
    fr, fs = (np.ascontiguousarray(a.reshape(-1, 3)) for a in (r, s))
    flat = np.empty(fr.shape[0])
    _shadow_many(fr, fs, flat)
    out = flat.reshape(r.shape[:-1])
    return out[()] if out.ndim == 0 else out


__all__ = ["shadow_fraction", "shadow_kernel"]
