"""True, eccentric and mean anomaly of elliptic orbits, and Kepler's equation.

All angles in radians; every function broadcasts over array inputs and keeps
the revolution count: an anomaly of nu + 2*pi*k maps to M + 2*pi*k, so the
conversions are continuous and exact inverses of each other.

Sources: Vallado, *Fundamentals of Astrodynamics and Applications* (4th ed.),
Sec. 2.2 (Algorithms 2 and 5, Eqs. 2-9 and 2-4); Curtis, *Orbital Mechanics
for Engineering Students*, Sec. 3.4 (Eqs. 3.10b and 3.14); the lecture's
tan(E/2) = sqrt((1-e)/(1+e)) tan(theta/2).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import finite_array

Angle = Any  # float or array of floats [rad]

_TWO_PI = 2.0 * np.pi
_KEPLER_MAX_ITER = 50


def _elliptic_e(e: Any) -> NDArray[np.float64]:
    ecc = finite_array("e", e)
    if np.any((ecc < 0.0) | (ecc >= 1.0)):
        raise ValueError(f"e: must satisfy 0 <= e < 1 (elliptic orbit), got {e!r}")
    return ecc


def _split_revolutions(angle: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """angle = wrapped + 2*pi*k with wrapped in [-pi, pi]."""
    k = np.round(angle / _TWO_PI)
    return angle - _TWO_PI * k, _TWO_PI * k


def _scalar_or_array(x: NDArray[np.float64]) -> Any:
    return x[()] if x.ndim == 0 else x


def true_to_eccentric(nu: Angle, e: Any) -> Angle:
    """Eccentric anomaly E [rad] from true anomaly `nu` [rad], 0 <= e < 1 (Vallado Eq. 2-9)."""
    ecc = _elliptic_e(e)
    w, k = _split_revolutions(finite_array("nu", nu))
    big_e = 2.0 * np.arctan2(np.sqrt(1.0 - ecc) * np.sin(0.5 * w), np.sqrt(1.0 + ecc) * np.cos(0.5 * w))
    return _scalar_or_array(big_e + k)


def eccentric_to_true(big_e: Angle, e: Any) -> Angle:
    """True anomaly nu [rad] from eccentric anomaly `big_e` [rad], 0 <= e < 1 (Vallado Eq. 2-9)."""
    ecc = _elliptic_e(e)
    w, k = _split_revolutions(finite_array("E", big_e))
    nu = 2.0 * np.arctan2(np.sqrt(1.0 + ecc) * np.sin(0.5 * w), np.sqrt(1.0 - ecc) * np.cos(0.5 * w))
    return _scalar_or_array(nu + k)


def eccentric_to_mean(big_e: Angle, e: Any) -> Angle:
    """Mean anomaly M = E - e sin E [rad] (Kepler's equation, Vallado Eq. 2-4)."""
    ecc = _elliptic_e(e)
    big_e = finite_array("E", big_e)
    return _scalar_or_array(big_e - ecc * np.sin(big_e))


def mean_to_eccentric(mean: Angle, e: Any) -> Angle:
    """Solve Kepler's equation M = E - e sin E for E [rad], 0 <= e < 1.

    Newton-Raphson from Danby's start E0 = M + 0.85 e sign(M) on M wrapped to
    [-pi, pi] (Vallado Algorithm 2; Danby, *Fundamentals of Celestial
    Mechanics*, Sec. 6.6), which converges for every e < 1; iterates until the
    correction is below 1e-15 rad (at most 50 iterations).
    """
    ecc = _elliptic_e(e)
    m, k = _split_revolutions(finite_array("M", mean))
    m, ecc = np.broadcast_arrays(m, ecc)
    big_e = m + 0.85 * ecc * np.sign(m)
    for _ in range(_KEPLER_MAX_ITER):
        step = (big_e - ecc * np.sin(big_e) - m) / (1.0 - ecc * np.cos(big_e))
        big_e = big_e - step
        if np.all(np.abs(step) <= 1e-15):
            break
    return _scalar_or_array(big_e + k)


def mean_to_true(mean: Angle, e: Any) -> Angle:
    """True anomaly nu [rad] from mean anomaly `mean` [rad] (elliptic orbits, 0 <= e < 1)."""
    return eccentric_to_true(mean_to_eccentric(mean, e), e)


def true_to_mean(nu: Angle, e: Any) -> Angle:
    """Mean anomaly M [rad] from true anomaly `nu` [rad] (elliptic orbits, 0 <= e < 1)."""
    return eccentric_to_mean(true_to_eccentric(nu, e), e)


__all__ = [
    "eccentric_to_mean",
    "eccentric_to_true",
    "mean_to_eccentric",
    "mean_to_true",
    "true_to_eccentric",
    "true_to_mean",
]
