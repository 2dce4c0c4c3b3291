"""Position/velocity <-> classical orbital elements, and conic geometry.

Units: metres, seconds, radians; `mu` [m^3/s^2]. Arrays broadcast over
leading dimensions (r and v have shape (..., 3)).

Sources: the lecture (Sec. 3, 4, 7); Vallado, *Fundamentals of Astrodynamics
and Applications* (4th ed.), Algorithms 9 (RV2COE) and 10 (COE2RV);
Curtis, *Orbital Mechanics for Engineering Students* (3rd ed.), Algorithms
4.2 and 4.5.

Convention where an angle is undefined (Vallado Sec. 2.5's special cases):

========================  =========  ============================  ================================
orbit                     raan       argp                          nu
========================  =========  ============================  ================================
inclined, elliptic        defined    defined                       defined
inclined, circular        defined    0                             argument of latitude u
equatorial, elliptic      0          longitude of periapsis        defined
equatorial, circular      0          0                             true longitude
========================  =========  ============================  ================================

"Circular" means e <= `ECC_TOL`, "equatorial" sin(i) <= `INC_TOL`. All
angles are measured in the direction of motion (about h), so
`coe_to_rv(*rv_to_coe(r, v))` returns (r, v) in every case and no element is
ever NaN. For a parabola (|1 - e| <= `PARABOLIC_TOL`) a = inf.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ._validation import finite_array, finite_rv, positive_scalar
from .constants import MU_EARTH
from .element_kernels import (
    ECC_TOL,
    INC_TOL,
    PARABOLIC_TOL,
    RECTILINEAR,
    ZERO_RADIUS,
    coe2rv_many,
    rv2coe_many,
)
from .frames import rot313

_TWO_PI = 2.0 * np.pi


class OrbitalElements(NamedTuple):
    """Classical orbital elements (floats, or arrays of the input's leading shape)."""

    p: Any
    """semi-latus rectum [m]"""
    a: Any
    """semi-major axis [m] (inf for a parabola, < 0 for a hyperbola)"""
    e: Any
    """eccentricity [-]"""
    i: Any
    """inclination [rad], 0..pi"""
    raan: Any
    """right ascension of the ascending node [rad], 0..2*pi"""
    argp: Any
    """argument of periapsis [rad], 0..2*pi"""
    nu: Any
    """true anomaly [rad], 0..2*pi"""


def _out(x: NDArray[np.float64]) -> Any:
    return x[()] if x.ndim == 0 else x


def _dot(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.einsum("...k,...k->...", a, b)


def _mu(mu: Any) -> float:
    return positive_scalar("mu", mu, "m^3/s^2")


def angular_momentum(r: Any, v: Any) -> NDArray[np.float64]:
    """Specific angular momentum h = r x v [m^2/s] (lecture Sec. 3)."""
    r_arr, v_arr = finite_rv(r, v)
    return np.cross(r_arr, v_arr)


def eccentricity_vector(r: Any, v: Any, mu: float = MU_EARTH) -> NDArray[np.float64]:
    """Eccentricity vector e = (v x h)/mu - r/|r| [-] (lecture Sec. 3)."""
    r_arr, v_arr = finite_rv(r, v)
    h = np.cross(r_arr, v_arr)
    return np.cross(v_arr, h) / _mu(mu) - r_arr / np.linalg.norm(r_arr, axis=-1, keepdims=True)


def specific_energy(r: Any, v: Any, mu: float = MU_EARTH) -> Any:
    """Specific mechanical energy v^2/2 - mu/|r| [m^2/s^2] (lecture Sec. 3)."""
    r_arr, v_arr = finite_rv(r, v)
    return _out(0.5 * _dot(v_arr, v_arr) - _mu(mu) / np.linalg.norm(r_arr, axis=-1))


def rv_to_coe(r: Any, v: Any, mu: float = MU_EARTH) -> OrbitalElements:
    """Classical elements from ECI position r [m] and velocity v [m/s] (Vallado Alg. 9).

    Works for every conic; undefined angles follow the module's convention.
    Raises ValueError for non-finite input, r = 0, or a rectilinear orbit
    (h = r x v = 0), which has no orbital plane.
    """
    mu = _mu(mu)
    r_arr, v_arr = finite_rv(r, v)
    shape = r_arr.shape[:-1]
    states = np.concatenate([r_arr, v_arr], axis=-1).reshape(-1, 6)
    out = np.empty((states.shape[0], 7))
    status = rv2coe_many(states, mu, out)
    if status == ZERO_RADIUS:
        raise ValueError("r: position must be non-zero (|r| > 0 m)")
    if status == RECTILINEAR:
        raise ValueError("r, v: rectilinear orbit (h = r x v = 0) has no orbital elements; need |r x v| > 0")
    return OrbitalElements(*(_out(out[:, k].reshape(shape)) for k in range(7)))


def coe_to_rv(
    p: Any, e: Any, i: Any, raan: Any, argp: Any, nu: Any, mu: float = MU_EARTH
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """ECI position r [m] and velocity v [m/s], shape (..., 3), from classical elements.

    Takes the semi-latus rectum p [m] (defined for every conic, unlike a);
    angles [rad]. Lecture Sec. 7: r_pf = r (cos nu, sin nu, 0),
    v_pf = sqrt(mu/p) (-sin nu, e + cos nu, 0), rotated by rot313(raan, i, argp).
    For e >= 1, nu must lie between the asymptotes (1 + e cos nu > 0).
    """
    mu = _mu(mu)
    p_a = finite_array("p", p)
    e_a = finite_array("e", e)
    if np.any(p_a <= 0.0):
        raise ValueError(f"p: semi-latus rectum must be > 0 m (got {p!r})")
    if np.any(e_a < 0.0):
        raise ValueError(f"e: eccentricity must be >= 0 (got {e!r})")
    nu_a = finite_array("nu", nu)
    denom = 1.0 + e_a * np.cos(nu_a)
    if np.any(denom <= 0.0):
        raise ValueError("nu: for e >= 1 the true anomaly must satisfy 1 + e cos(nu) > 0 (inside the asymptotes)")
    angles = (finite_array("i", i), finite_array("raan", raan), finite_array("argp", argp))
    elements = np.broadcast_arrays(p_a, e_a, *angles, nu_a)
    shape = elements[0].shape
    packed = np.stack([np.ravel(x) for x in elements], axis=-1)
    out = np.empty((packed.shape[0], 6))
    coe2rv_many(packed, mu, out)
    out = out.reshape((*shape, 6))
    return out[..., :3], out[..., 3:]


def perifocal_matrix(r: Any, v: Any, mu: float = MU_EARTH) -> NDArray[np.float64]:
    """Rows p1 (toward periapsis), p2, p3 (along h) of the perifocal frame, shape (..., 3, 3).

    For circular or equatorial orbits, p1 follows the module's convention
    (node line, or the x axis), consistent with `rv_to_coe`.
    """
    el = rv_to_coe(r, v, mu)
    return np.swapaxes(rot313(el.raan, el.i, el.argp), -1, -2)


# --- conic geometry (lecture Sec. 4) -----------------------------------------


def semi_major_axis(p: Any, e: Any) -> Any:
    """a = p / (1 - e^2) [m]; inf for a parabola, negative for a hyperbola."""
    p_a, e_a = np.broadcast_arrays(finite_array("p", p), finite_array("e", e))
    parabolic = np.abs(1.0 - e_a) <= PARABOLIC_TOL
    return _out(np.where(parabolic, np.inf, p_a / np.where(parabolic, 1.0, 1.0 - e_a**2)))


def semi_minor_axis(p: Any, e: Any) -> Any:
    """Semi-minor axis b [m]: a sqrt(1 - e^2) = p / sqrt(1 - e^2) for an ellipse.

    p / sqrt(e^2 - 1) (the conjugate semi-axis) for a hyperbola; inf for a parabola.
    """
    p_a, e_a = np.broadcast_arrays(finite_array("p", p), finite_array("e", e))
    s = np.sqrt(np.abs(1.0 - e_a**2))
    with np.errstate(divide="ignore"):
        return _out(np.where(np.abs(1.0 - e_a) <= PARABOLIC_TOL, np.inf, p_a / s))


def periapsis_radius(p: Any, e: Any) -> Any:
    """r_p = p / (1 + e) [m]."""
    return _out(finite_array("p", p) / (1.0 + finite_array("e", e)))


def apoapsis_radius(p: Any, e: Any) -> Any:
    """r_a = p / (1 - e) [m] for an ellipse; inf for open orbits (e >= 1)."""
    p_a, e_a = np.broadcast_arrays(finite_array("p", p), finite_array("e", e))
    with np.errstate(divide="ignore"):
        return _out(np.where(e_a < 1.0, p_a / np.where(e_a < 1.0, 1.0 - e_a, 1.0), np.inf))


def period(a: Any, mu: float = MU_EARTH) -> Any:
    """Orbital period 2 pi sqrt(a^3 / mu) [s] (Kepler's third law); inf for open orbits (a <= 0 or inf)."""
    mu = _mu(mu)
    a_a = np.asarray(a, dtype=np.float64)
    if np.any(np.isnan(a_a)):
        raise ValueError("a: must not be NaN")
    closed = np.isfinite(a_a) & (a_a > 0.0)
    safe = np.where(closed, a_a, 1.0)
    return _out(np.where(closed, _TWO_PI * np.sqrt(safe**3 / mu), np.inf))


def sma_from_period(period_s: Any, mu: float = MU_EARTH) -> Any:
    """Semi-major axis (mu (T / 2 pi)^2)^(1/3) [m] of the orbit of period `period_s` [s] (Kepler's third law)."""
    mu = _mu(mu)
    t = np.asarray(period_s, dtype=np.float64)
    if np.any(~np.isfinite(t)) or np.any(t <= 0.0):
        raise ValueError(f"period_s: must be finite and > 0 s (got {period_s!r})")
    return _out(np.cbrt(mu * (t / _TWO_PI) ** 2))


def energy_from_sma(a: Any, mu: float = MU_EARTH) -> Any:
    """Specific energy -mu / (2a) [m^2/s^2]; 0 for a parabola (a = inf)."""
    mu = _mu(mu)
    return _out(-mu / (2.0 * np.asarray(a, dtype=np.float64)))


def vis_viva_speed(r: Any, a: Any, mu: float = MU_EARTH) -> Any:
    """Speed at radius r [m] on an orbit of semi-major axis a [m]: sqrt(mu (2/r - 1/a)) [m/s] (vis-viva)."""
    mu = _mu(mu)
    r_a = finite_array("r", r)
    if np.any(r_a <= 0.0):
        raise ValueError("r: radius must be > 0 m")
    sq = mu * (2.0 / r_a - 1.0 / np.asarray(a, dtype=np.float64))
    if np.any(sq < 0.0):
        raise ValueError("r: radius lies beyond apoapsis (r > 2a) on this ellipse")
    return _out(np.sqrt(sq))


def escape_speed(r: Any, mu: float = MU_EARTH) -> Any:
    """Escape speed sqrt(2 mu / r) [m/s] at radius r [m] (lecture Sec. 4, parabola)."""
    mu = _mu(mu)
    r_a = finite_array("r", r)
    if np.any(r_a <= 0.0):
        raise ValueError("r: radius must be > 0 m")
    return _out(np.sqrt(2.0 * mu / r_a))


def orbit_type(e: Any) -> Any:
    """Conic by eccentricity: 'circular' (e <= ECC_TOL), 'elliptic', 'parabolic' or 'hyperbolic' (lecture Sec. 4)."""
    e_a = finite_array("e", e)
    if np.any(e_a < 0.0):
        raise ValueError("e: eccentricity must be >= 0")
    kind = np.select(
        [e_a <= ECC_TOL, np.abs(1.0 - e_a) <= PARABOLIC_TOL, e_a < 1.0],
        ["circular", "parabolic", "elliptic"],
        "hyperbolic",
    )
    return kind[()] if kind.ndim == 0 else kind


def inclination_type(i: Any) -> Any:
    """Orbit by inclination i [rad]: 'equatorial' (0 or pi), 'polar' (pi/2), 'prograde' or 'retrograde'.

    The lecture's Classification I; 'equatorial' and 'polar' within INC_TOL rad.
    """
    i_a = finite_array("i", i)
    if np.any((i_a < 0.0) | (i_a > np.pi)):
        raise ValueError("i: inclination must be in [0, pi] rad")
    kind = np.select(
        [(i_a <= INC_TOL) | (i_a >= np.pi - INC_TOL), np.abs(i_a - 0.5 * np.pi) <= INC_TOL, i_a < 0.5 * np.pi],
        ["equatorial", "polar", "prograde"],
        "retrograde",
    )
    return kind[()] if kind.ndim == 0 else kind


__all__ = [
    "ECC_TOL",
    "INC_TOL",
    "PARABOLIC_TOL",
    "OrbitalElements",
    "angular_momentum",
    "apoapsis_radius",
    "coe_to_rv",
    "eccentricity_vector",
    "energy_from_sma",
    "escape_speed",
    "inclination_type",
    "orbit_type",
    "periapsis_radius",
    "perifocal_matrix",
    "period",
    "rv_to_coe",
    "semi_major_axis",
    "semi_minor_axis",
    "sma_from_period",
    "specific_energy",
    "vis_viva_speed",
]
