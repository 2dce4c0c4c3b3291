"""Scalar numba kernels of the element conversions: one implementation for the numpy API and the env kernels.

Equations and the circular / equatorial conventions are documented in
`orbit_gym.physics.elements`; sources: the lecture (Sec. 7), Vallado,
*Fundamentals of Astrodynamics and Applications* (4th ed.), Algorithms 9
(RV2COE) and 10 (COE2RV), Eq. 2-98 for the 3-1-3 rotation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

ECC_TOL = 1e-10
"""Eccentricity at or below which an orbit counts as circular [-]."""
INC_TOL = 1e-10
"""sin(i) at or below which an orbit counts as equatorial [-]."""
PARABOLIC_TOL = 1e-12
"""|1 - e| at or below which an orbit counts as parabolic (a = inf) [-]."""
RECTILINEAR_TOL = 1e-12
"""|r x v| <= RECTILINEAR_TOL |r| |v| counts as rectilinear (no orbital plane) [-]."""

_TWO_PI = 2.0 * math.pi

OK = 0
ZERO_RADIUS = 1
RECTILINEAR = 2


@njit(cache=True, error_model="numpy", inline="always")
def wrap_angle(angle: float) -> float:
    """Angle in [0, 2*pi) [rad] (a tiny negative angle modulo 2*pi rounds to 2*pi itself)."""
    w = angle % _TWO_PI
    return 0.0 if w >= _TWO_PI else w


@njit(cache=True, error_model="numpy", inline="always")
def _angle_about(ax, ay, az, bx, by, bz, nx, ny, nz):  # type: ignore[no-untyped-def]
    """Angle from a to b, positive about the unit vector n, in [0, 2*pi)."""
    cx = ay * bz - az * by
    cy = az * bx - ax * bz
    cz = ax * by - ay * bx
    return wrap_angle(math.atan2(cx * nx + cy * ny + cz * nz, ax * bx + ay * by + az * bz))


@njit(cache=True, error_model="numpy")
def rv2coe(
    x: float, y: float, z: float, vx: float, vy: float, vz: float, mu: float
) -> tuple[float, float, float, float, float, float, float]:
    """(p [m], a [m], e, i, raan, argp, nu [rad]) of an ECI state; r and h = r x v must be non-zero."""
    r = math.sqrt(x * x + y * y + z * z)
    hx = y * vz - z * vy
    hy = z * vx - x * vz
    hz = x * vy - y * vx
    hmag = math.sqrt(hx * hx + hy * hy + hz * hz)
    nhx, nhy, nhz = hx / hmag, hy / hmag, hz / hmag
    # e = (v x h) / mu - r / |r|
    ex = (vy * hz - vz * hy) / mu - x / r
    ey = (vz * hx - vx * hz) / mu - y / r
    ez = (vx * hy - vy * hx) / mu - z / r
    e = math.sqrt(ex * ex + ey * ey + ez * ez)
    p = hmag * hmag / mu
    a = math.inf if abs(1.0 - e) <= PARABOLIC_TOL else p / (1.0 - e * e)
    hxy = math.sqrt(hx * hx + hy * hy)
    i = math.atan2(hxy, hz)
    # Node line n = K x h; the x axis stands in for it on equatorial orbits, the node for periapsis on circular ones.
    if hxy <= INC_TOL * hmag:
        raan = 0.0
        nx, ny = 1.0, 0.0
    else:
        nx, ny = -hy, hx
        raan = wrap_angle(math.atan2(ny, nx))
    if e <= ECC_TOL:
        argp = 0.0
        px, py, pz = nx, ny, 0.0
    else:
        argp = _angle_about(nx, ny, 0.0, ex, ey, ez, nhx, nhy, nhz)
        px, py, pz = ex, ey, ez
    nu = _angle_about(px, py, pz, x, y, z, nhx, nhy, nhz)
    return p, a, e, i, raan, argp, nu


@njit(cache=True, error_model="numpy", inline="always")
def rot313_entries(raan: float, i: float, argp: float):  # type: ignore[no-untyped-def]
    """Row-major entries of R3(-raan) R1(-i) R3(-argp), perifocal -> geocentric equatorial."""
    co, so = math.cos(raan), math.sin(raan)
    ci, si = math.cos(i), math.sin(i)
    cw, sw = math.cos(argp), math.sin(argp)
    return (
        co * cw - so * sw * ci,
        -co * sw - so * cw * ci,
        so * si,
        so * cw + co * sw * ci,
        -so * sw + co * cw * ci,
        -co * si,
        sw * si,
        cw * si,
        ci,
    )


@njit(cache=True, error_model="numpy")
def coe2rv(
    p: float, e: float, i: float, raan: float, argp: float, nu: float, mu: float
) -> tuple[float, float, float, float, float, float]:
    """ECI state (x, y, z [m], vx, vy, vz [m/s]) of classical elements; needs 1 + e cos(nu) > 0, p > 0."""
    cn, sn = math.cos(nu), math.sin(nu)
    r = p / (1.0 + e * cn)
    k = math.sqrt(mu / p)
    rp, rq = r * cn, r * sn  # perifocal position
    vp, vq = -k * sn, k * (e + cn)  # perifocal velocity
    m00, m01, _, m10, m11, _, m20, m21, _ = rot313_entries(raan, i, argp)
    return (
        m00 * rp + m01 * rq,
        m10 * rp + m11 * rq,
        m20 * rp + m21 * rq,
        m00 * vp + m01 * vq,
        m10 * vp + m11 * vq,
        m20 * vp + m21 * vq,
    )


@njit(cache=True)
def rv2coe_many(states: NDArray[np.float64], mu: float, out: NDArray[np.float64]) -> int:
    """Elements of states (N, 6) into out (N, 7); returns OK, or ZERO_RADIUS / RECTILINEAR at the first bad row."""
    for k in range(states.shape[0]):
        x, y, z, vx, vy, vz = states[k, 0], states[k, 1], states[k, 2], states[k, 3], states[k, 4], states[k, 5]
        r = math.sqrt(x * x + y * y + z * z)
        if r == 0.0:
            return ZERO_RADIUS
        hx = y * vz - z * vy
        hy = z * vx - x * vz
        hz = x * vy - y * vx
        h = math.sqrt(hx * hx + hy * hy + hz * hz)
        if h == 0.0 or h <= RECTILINEAR_TOL * r * math.sqrt(vx * vx + vy * vy + vz * vz):
            return RECTILINEAR
        out[k, 0], out[k, 1], out[k, 2], out[k, 3], out[k, 4], out[k, 5], out[k, 6] = rv2coe(x, y, z, vx, vy, vz, mu)
    return OK


@njit(cache=True)
def coe2rv_many(elements: NDArray[np.float64], mu: float, out: NDArray[np.float64]) -> None:
    """States (N, 6) of elements (N, 6) = (p, e, i, raan, argp, nu), checked by the caller."""
    for k in range(elements.shape[0]):
        el = elements[k]
        out[k, 0], out[k, 1], out[k, 2], out[k, 3], out[k, 4], out[k, 5] = coe2rv(
            el[0], el[1], el[2], el[3], el[4], el[5], mu
        )


@njit(cache=True)
def rot313_many(angles: NDArray[np.float64], out: NDArray[np.float64]) -> None:
    """Matrices (N, 3, 3) of angles (N, 3) = (raan, i, argp)."""
    for k in range(angles.shape[0]):
        m = rot313_entries(angles[k, 0], angles[k, 1], angles[k, 2])
        for j in range(9):
            out[k, j // 3, j % 3] = m[j]
