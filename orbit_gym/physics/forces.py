"""Accelerations of the perturbed restricted two-body problem (numba kernels).

    r'' = -mu r / r^3 + a_J2 + a_drag + a_thrust        [m/s^2]

Kernels work on plain float64 arrays; `ForceModel` in `propagator.py` packs
its settings into the parameter vector `params` (indices `P_*` below):

- two-body: -mu r / |r|^3 (lecture Sec. 2, eq. R2B);
- J2 (Vallado Eq. 8-30; Curtis Eq. 12.30), with f = 3/2 J2 mu R^2 / r^5:
  a = f (x (5 z^2/r^2 - 1), y (5 z^2/r^2 - 1), z (5 z^2/r^2 - 3));
- drag (lecture Sec. 8; Vallado Eq. 8-29): -1/2 rho(h) B |v_rel| v_rel with
  B = C_D A / m [m^2/kg] and v_rel = v - omega_E x r (omega_E = 0 when the
  atmosphere does not rotate, the lecture's v_rel ~ v);
- thrust: a constant acceleration [m/s^2], in ECI or in RTN (R = r/|r|,
  N = h/|h|, T = N x R), the RTN direction following the orbit within a step.

`j2 = 0` or `ballistic_coefficient = 0` skip their terms.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .atmosphere import density_kernel

P_MU = 0
"""params[P_MU]: gravitational parameter [m^3/s^2]"""
P_RE = 1
"""params[P_RE]: body radius for J2 and altitude [m]"""
P_J2 = 2
"""params[P_J2]: J2 [-]"""
P_BC = 3
"""params[P_BC]: ballistic coefficient C_D A / m [m^2/kg]"""
P_OMEGA = 4
"""params[P_OMEGA]: atmosphere rotation rate about z [rad/s] (0: non-rotating)"""
N_PARAMS = 5


@njit(cache=True, error_model="numpy", inline="always")
def drag_terms(
    x: float,
    y: float,
    z: float,
    vx: float,
    vy: float,
    vz: float,
    r: float,
    re: float,
    bc: float,
    w: float,
    table: NDArray[np.float64],
    rho_scale: float,
) -> tuple[float, float, float, float]:
    """(c, v_rel) with the drag acceleration c * v_rel [m/s^2]: c = -1/2 rho B |v_rel| [1/s].

    v_rel = v - omega x r [m/s], omega = (0, 0, w) [rad/s]; rho at altitude r - re [m].
    """
    ux = vx + w * y
    uy = vy - w * x
    uz = vz
    c = -0.5 * rho_scale * density_kernel(r - re, table) * bc * math.sqrt(ux * ux + uy * uy + uz * uz)
    return c, ux, uy, uz


@njit(cache=True, error_model="numpy", inline="always")
def drag_along_velocity(
    y: NDArray[np.float64], re: float, bc: float, w: float, table: NDArray[np.float64], rho_scale: float
) -> float:
    """Drag deceleration along the velocity [m/s^2], -a_drag . v/|v| = 1/2 rho B |v_rel| (v_rel . v/|v|).

    The thrust along v that cancels drag's work on the orbit: its integral is
    the delta-v a perfect along-track station keeper must spend.
    """
    x, yy, z, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    r = math.sqrt(x * x + yy * yy + z * z)
    c, ux, uy, uz = drag_terms(x, yy, z, vx, vy, vz, r, re, bc, w, table, rho_scale)
    return -c * (ux * vx + uy * vy + uz * vz) / math.sqrt(vx * vx + vy * vy + vz * vz)


@njit(cache=True, error_model="numpy", inline="always")
def acceleration(
    x: float,
    y: float,
    z: float,
    vx: float,
    vy: float,
    vz: float,
    mu: float,
    c_j2: float,
    re: float,
    bc: float,
    w: float,
    table: NDArray[np.float64],
    rho_scale: float,
    t0: float,
    t1: float,
    t2: float,
    thrust_rtn: bool,
) -> tuple[float, float, float]:
    """Acceleration (ax, ay, az) [m/s^2] at ECI position (x, y, z) [m], velocity (vx, vy, vz) [m/s].

    Force model (see `unpack`): `mu` [m^3/s^2], `c_j2` = 3/2 J2 mu R^2 [m^5/s^2],
    `re` = R [m], `bc` = C_D A / m [m^2/kg], `w` the atmosphere's rotation
    rate [rad/s]; `table` an atmosphere layer table (rows h0 [m], rho0
    [kg/m^3], H [m]) and `rho_scale` its density factor [-]; (t0, t1, t2) the
    thrust acceleration [m/s^2] in ECI, or in RTN when `thrust_rtn`. Scalars
    in and out: the integrators keep the state in registers.
    """
    r2 = x * x + y * y + z * z
    r = math.sqrt(r2)
    inv_r = 1.0 / r  # the only division: a step's evaluations are chained, so latency counts
    inv_r2 = inv_r * inv_r
    inv_r3 = inv_r2 * inv_r
    k = -mu * inv_r3
    ax, ay, az = k * x, k * y, k * z

    if c_j2 != 0.0:
        f = c_j2 * inv_r3 * inv_r2  # 3/2 J2 mu R^2 / r^5
        q = 5.0 * z * z * inv_r2
        ax += f * x * (q - 1.0)
        ay += f * y * (q - 1.0)
        az += f * z * (q - 3.0)

    if bc > 0.0:
        c, ux, uy, uz = drag_terms(x, y, z, vx, vy, vz, r, re, bc, w, table, rho_scale)
        ax += c * ux
        ay += c * uy
        az += c * uz

    if t0 != 0.0 or t1 != 0.0 or t2 != 0.0:
        if thrust_rtn:
            hx = y * vz - z * vy
            hy = z * vx - x * vz
            hz = x * vy - y * vx
            inv_h = 1.0 / math.sqrt(hx * hx + hy * hy + hz * hz)
            rx, ry, rz = x * inv_r, y * inv_r, z * inv_r
            nx, ny, nz = hx * inv_h, hy * inv_h, hz * inv_h
            tx = ny * rz - nz * ry
            ty = nz * rx - nx * rz
            tz = nx * ry - ny * rx
            ax += t0 * rx + t1 * tx + t2 * nx
            ay += t0 * ry + t1 * ty + t2 * ny
            az += t0 * rz + t1 * tz + t2 * nz
        else:
            ax += t0
            ay += t1
            az += t2
    return ax, ay, az


@njit(cache=True, error_model="numpy", inline="always")
def unpack(params: NDArray[np.float64]) -> tuple[float, float, float, float, float]:
    """(mu, c_j2 = 3/2 J2 mu R^2, R, B, omega) from a packed parameter vector, for `acceleration`."""
    mu, re = params[P_MU], params[P_RE]
    return mu, 1.5 * params[P_J2] * mu * re * re, re, params[P_BC], params[P_OMEGA]


@njit(cache=True)
def accelerations(
    states: NDArray[np.float64],
    params: NDArray[np.float64],
    table: NDArray[np.float64],
    rho_scale: NDArray[np.float64],
    thrust: NDArray[np.float64],
    thrust_rtn: bool,
) -> NDArray[np.float64]:
    """Accelerations (N, 3) [m/s^2] of states (N, 6); `rho_scale` (N,), `thrust` (N, 3)."""
    n = states.shape[0]
    out = np.empty((n, 3))
    mu, c_j2, re, bc, w = unpack(params)
    for i in range(n):
        s = states[i]
        t = thrust[i]
        out[i, 0], out[i, 1], out[i, 2] = acceleration(
            s[0], s[1], s[2], s[3], s[4], s[5], mu, c_j2, re, bc, w, table, rho_scale[i], t[0], t[1], t[2], thrust_rtn
        )
    return out


@njit(cache=True, error_model="numpy", inline="always")
def j2_potential(x: float, y: float, z: float, mu: float, re: float, j2: float) -> float:
    """Gravitational potential energy per unit mass with J2 [m^2/s^2].

    U = -mu/r + mu J2 R^2 (3 z^2/r^2 - 1) / (2 r^3) (Vallado Eq. 8-18 truncated at J2).
    """
    r2 = x * x + y * y + z * z
    r = math.sqrt(r2)
    return -mu / r + mu * j2 * re * re * (3.0 * z * z / r2 - 1.0) / (2.0 * r2 * r)


@njit(cache=True, error_model="numpy", inline="always")
def j2_energy(y: NDArray[np.float64], mu: float, re: float, j2: float) -> float:
    """Specific energy v^2/2 + U_J2 [m^2/s^2] of state `y`, conserved under two-body + J2 (a static potential)."""
    return 0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]) + j2_potential(y[0], y[1], y[2], mu, re, j2)


@njit(cache=True, error_model="numpy", inline="always")
def energy_sma(y: NDArray[np.float64], mu: float, re: float, j2: float) -> float:
    """Energy-based semi-major axis a_E = -mu / (2 E_J2) [m] of state `y` (6,)."""
    return -mu / (2.0 * j2_energy(y, mu, re, j2))


@njit(cache=True)
def energy_sma_many(states: NDArray[np.float64], mu: float, re: float, j2: float) -> NDArray[np.float64]:
    """Energy-based semi-major axis a_E = -mu / (2 E_J2) [m] of states (N, 6)."""
    out = np.empty(states.shape[0])
    for i in range(states.shape[0]):
        out[i] = energy_sma(states[i], mu, re, j2)
    return out


__all__ = [
    "N_PARAMS",
    "P_BC",
    "P_J2",
    "P_MU",
    "P_OMEGA",
    "P_RE",
    "acceleration",
    "accelerations",
    "drag_along_velocity",
    "drag_terms",
    "energy_sma",
    "energy_sma_many",
    "j2_energy",
    "j2_potential",
    "unpack",
]
