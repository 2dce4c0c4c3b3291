"""J2's secular drift of the orbit: the rates of the node, the periapsis and the mean anomaly, and the orbits
that use them (sun-synchronous, frozen apsides).

First-order averaged J2 theory, Vallado, *Fundamentals of Astrodynamics and
Applications* (4th ed.), Eq. 9-41; Curtis, *Orbital Mechanics for
Engineering Students* (3rd ed.), Eqs. 4.52-4.53. With n = sqrt(mu / a^3),
p = a (1 - e^2):

    dRAAN/dt = -3/2 n J2 (R / p)^2 cos i                                    [rad/s]
    dargp/dt =  3/4 n J2 (R / p)^2 (4 - 5 sin^2 i)                          [rad/s]
    dM/dt    =  n + 3/4 n J2 (R / p)^2 sqrt(1 - e^2) (2 - 3 sin^2 i)        [rad/s]

Valid for J2-dominated drift (Earth orbits where J2 dwarfs the other
perturbations, e < 1); the short-period terms average out over an orbit.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .constants import J2_EARTH, MU_EARTH, R_EARTH

TROPICAL_YEAR_S = 365.2421897 * 86400.0
"""the mean tropical year [s] (Astronomical Almanac): the Sun's mean motion, 2 pi per this, is what a
sun-synchronous orbit's node must follow"""

CRITICAL_INCLINATION = math.asin(math.sqrt(0.8))
"""63.4349 deg [rad]: where 4 - 5 sin^2 i = 0 and J2 leaves the periapsis in place (Molniya, Tundra)"""


def _factor(a: Any, e: Any, mu: float, r_earth: float, j2: float) -> tuple[Any, Any]:
    a, e = np.asarray(a, dtype=float), np.asarray(e, dtype=float)
    if np.any(a <= 0) or np.any((e < 0) | (e >= 1)):
        raise ValueError("a, e: the secular rates need an ellipse, a > 0 m and 0 <= e < 1")
    n = np.sqrt(mu / a**3)
    return n, n * j2 * (r_earth / (a * (1.0 - e**2))) ** 2


def j2_secular_rates(
    a: Any, e: Any, i: Any, mu: float = MU_EARTH, r_earth: float = R_EARTH, j2: float = J2_EARTH
) -> tuple[Any, Any, Any]:
    """(dRAAN/dt, dargp/dt, dM/dt) [rad/s] of an orbit of semi-major axis `a` [m], eccentricity `e` [-] and
    inclination `i` [rad] under J2 (the module's equations; arrays broadcast)."""
    n, k = _factor(a, e, mu, r_earth, j2)
    s2 = np.sin(i) ** 2
    raan = -1.5 * k * np.cos(i)
    argp = 0.75 * k * (4.0 - 5.0 * s2)
    mean = n + 0.75 * k * np.sqrt(1.0 - np.asarray(e, dtype=float) ** 2) * (2.0 - 3.0 * s2)
    return raan, argp, mean


def sun_synchronous_inclination(
    a: Any, e: Any = 0.0, mu: float = MU_EARTH, r_earth: float = R_EARTH, j2: float = J2_EARTH
) -> Any:
    """Inclination [rad] whose J2 nodal drift follows the mean Sun, +2 pi per tropical year (a retrograde
    orbit: i > 90 deg); ValueError where no inclination is fast enough (a above ~12,350 km for e = 0)."""
    _, k = _factor(a, e, mu, r_earth, j2)
    cos_i = -(2.0 * math.pi / TROPICAL_YEAR_S) / (1.5 * k)
    if np.any(cos_i < -1.0):
        raise ValueError("a: too high for a sun-synchronous orbit (J2 cannot turn the node a full turn a year)")
    return np.arccos(cos_i)


__all__ = ["CRITICAL_INCLINATION", "TROPICAL_YEAR_S", "j2_secular_rates", "sun_synchronous_inclination"]
