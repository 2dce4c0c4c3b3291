"""Accelerations of the perturbed restricted two-body problem (numba kernels).

    r'' = -mu r / r^3 + a_zonal + a_drag + a_sun + a_moon + a_srp + a_thrust        [m/s^2]

Kernels work on plain float64 values; `ForceModel` in `propagator.py` packs
its settings into a parameter vector (indices `P_*`), and `unpack` turns that
into the tuple `fm` (indices `F_*`) the integrators pass to `acceleration`:

- two-body: -mu r / |r|^3 (lecture Sec. 2, eq. R2B);
- zonal harmonics (lecture Sec. 8; Vallado Eq. 8-19 differentiated;
  Montenbruck & Gill Sec. 3.2): the potential U = -mu/r [1 - sum_n J_n
  (R/r)^n P_n(z/r)] gives a_n = mu J_n R^n / r^(n+2) [P'_(n+1)(u) r^ -
  P'_n(u) z^], u = z/r. J2 in its closed form (Vallado Eq. 8-30; Curtis
  Eq. 12.30): f = 3/2 J2 mu R^2 / r^5, a = f (x (5u^2 - 1), y (5u^2 - 1),
  z (5u^2 - 3)); J3..J6 by the Legendre recurrences;
- drag (lecture Sec. 8; Vallado Eq. 8-29): -1/2 rho(h) B |v_rel| v_rel with
  B = C_D A / m [m^2/kg], v_rel = v - omega_E x r, rho at the height over
  WGS-84 (`geodesy.ellipsoid_height`, within 2.1 m of the geodetic height
  below 400 km) or at |r| - R;
- third bodies, with the indirect term (Montenbruck & Gill Eq. 3.37):
  mu_b [(s - r)/|s - r|^3 - s/|s|^3], s the body's geocentric position,
  interpolated (cubic Lagrange) in a table of positions sampled in time
  (`ephemeris` at the sample times);
- solar radiation pressure (Montenbruck & Gill Eq. 3.75, flat plate facing
  the Sun): P_sun C_R (A/m) (AU / |s - r|)^2 nu (r - s)/|r - s|, nu the
  visible fraction of the Sun (`shadow.shadow_kernel`);
- thrust: a constant acceleration [m/s^2], in ECI or in RTN (R = r/|r|,
  N = h/|h|, T = N x R), the RTN direction following the orbit within a step.

A term whose parameter is 0 is skipped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .atmosphere import density_kernel
from .geodesy import WGS84_A, ellipsoid_height, ellipsoid_radius
from .nrlmsis import msis_density
from .shadow import shadow_kernel

# --- packed parameter vector (ForceModel.params) -------------------------------------------
P_MU = 0
"""params[P_MU]: gravitational parameter [m^3/s^2]"""
P_RE = 1
"""params[P_RE]: body radius for the zonal harmonics and the spherical altitude [m]"""
P_J2 = 2
"""params[P_J2]: J2 [-]"""
P_BC = 3
"""params[P_BC]: ballistic coefficient C_D A / m [m^2/kg]"""
P_OMEGA = 4
"""params[P_OMEGA]: atmosphere rotation rate about z [rad/s] (0: non-rotating)"""
P_GEODETIC = 5
"""params[P_GEODETIC]: 1 to take density at the height over the WGS-84 ellipsoid, 0 at |r| - R"""
P_ZONAL = 6
"""params[P_ZONAL]: highest zonal degree (2..6)"""
P_J3 = 7
"""params[P_J3 + k]: J(3 + k) [-], k = 0..3"""
P_MU_SUN = 11
"""params[P_MU_SUN]: the Sun's gravitational parameter [m^3/s^2] (0: no solar gravity)"""
P_MU_MOON = 12
"""params[P_MU_MOON]: the Moon's gravitational parameter [m^3/s^2] (0: no lunar gravity)"""
P_SRP = 13
"""params[P_SRP]: P_sun C_R A/m, the radiation-pressure acceleration at 1 AU in full Sun [m/s^2] (0: none)"""
P_ATM = 14
"""params[P_ATM]: 1: density from the NRLMSIS coefficient rows of the time table (`nrlmsis`); 0: from `table`"""
N_PARAMS = 15

# --- unpacked tuple `fm` passed to `acceleration` ------------------------------------------
F_MU, F_CJ2, F_RE, F_BC, F_W, F_GEO, F_ZONAL, F_J3 = 0, 1, 2, 3, 4, 5, 6, 7
F_MU_SUN, F_MU_MOON, F_SRP, F_EPH_T0, F_EPH_DT, F_ATM = 11, 12, 13, 14, 15, 16
N_FM = 17
EPH_ATM_COLUMN = 6
"""first column of the NRLMSIS coefficient rows in the time table (after the Sun and the Moon)"""

AU = 1.495978707e11
"""Astronomical unit [m] (IAU 2012), the distance of P_SUN."""
P_SUN = 4.56e-6
"""Solar radiation pressure at 1 AU [N/m^2] (Montenbruck & Gill Sec. 3.4: 4.560e-6)."""

NO_EPHEMERIS = np.zeros((4, 6))
"""A placeholder ephemeris table for force models without Sun or Moon."""
NO_EPHEMERIS.flags.writeable = False


@njit(cache=True, error_model="numpy", inline="always")
def unpack(params: NDArray[np.float64], eph_t0: float = 0.0, eph_dt: float = 1.0) -> tuple[float, ...]:
    """The tuple `fm` (indices F_*) of a packed parameter vector; `eph_t0`, `eph_dt` [s] place its ephemeris."""
    return model_tuple(params, params[P_BC], eph_t0, eph_dt)


@njit(cache=True, error_model="numpy", inline="always")
def model_tuple(params: NDArray[np.float64], bc: float, eph_t0: float, eph_dt: float) -> tuple[float, ...]:
    """`unpack` with the ballistic coefficient `bc` [m^2/kg] in place of params[P_BC] (a spacecraft whose mass
    changes as it burns propellant)."""
    mu, re = params[P_MU], params[P_RE]
    return (
        mu,
        1.5 * params[P_J2] * mu * re * re,
        re,
        bc,
        params[P_OMEGA],
        params[P_GEODETIC],
        params[P_ZONAL],
        params[P_J3],
        params[P_J3 + 1],
        params[P_J3 + 2],
        params[P_J3 + 3],
        params[P_MU_SUN],
        params[P_MU_MOON],
        params[P_SRP],
        eph_t0,
        eph_dt,
        params[P_ATM],
    )


@njit(cache=True, error_model="numpy", inline="always")
def zonal_gravity_model(params: NDArray[np.float64]) -> tuple[float, ...]:
    """The tuple `fm` of the zonal gravity of `params` alone: no drag, Sun, Moon or radiation pressure."""
    mu, re = params[P_MU], params[P_RE]
    return (
        mu,
        1.5 * params[P_J2] * mu * re * re,
        re,
        0.0,
        0.0,
        params[P_GEODETIC],
        params[P_ZONAL],
        params[P_J3],
        params[P_J3 + 1],
        params[P_J3 + 2],
        params[P_J3 + 3],
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
    )


@njit(cache=True, error_model="numpy", inline="always")
def j2_drag_model(mu: float, re: float, j2: float, bc: float, w: float, geodetic: float) -> tuple[float, ...]:
    """The tuple `fm` of a two-body + J2 + drag model (no higher zonals, no Sun, Moon or radiation pressure)."""
    return (mu, 1.5 * j2 * mu * re * re, re, bc, w, geodetic, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def density_height(x: float, y: float, z: float, r: float, inv_r: float, re: float, geodetic: float) -> float:
    """Height [m] at which the density is taken: over WGS-84 when `geodetic` (`geodesy.ellipsoid_height`,
    within 2.1 m of the geodetic height below 400 km), else |r| - re. `r` = |(x, y, z)| [m], `inv_r` = 1/r."""
    if geodetic != 0.0:
        zr = z * inv_r
        return r - ellipsoid_radius(1.0 - zr * zr)
    return r - re


@njit(cache=True, error_model="numpy", inline="always")
def above_floor(x: float, y: float, z: float, fm: tuple[float, ...], floor: float) -> bool:
    """Whether (x, y, z) [m] is at or above the altitude `floor` [m] (`density_height`'s); False for a NaN
    position. Over WGS-84 the height is computed only within `floor` of the equatorial radius (it is never
    below |r| - a)."""
    r2 = x * x + y * y + z * z
    if fm[F_GEO] != 0.0:
        top = WGS84_A + floor
        if r2 >= top * top:
            return True
        return ellipsoid_height(x, y, z) >= floor
    rf = fm[F_RE] + floor
    return r2 >= rf * rf


@njit(cache=True, error_model="numpy", inline="always")
def model_density(
    x: float,
    y: float,
    z: float,
    r: float,
    inv_r: float,
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    t: float,
    eph: NDArray[np.float64],
) -> float:
    """Density [kg/m^3] (scale 1) at (x, y, z) [m], `r` = |(x, y, z)|, `inv_r` = 1/r: from the layer `table` at
    `density_height`, or, when fm[F_ATM] is set, NRLMSIS at time `t` [s] from the rows of the time table `eph`."""
    if fm[F_ATM] != 0.0:
        return msis_density(x, y, z, t, fm[F_EPH_T0], fm[F_EPH_DT], eph, EPH_ATM_COLUMN)
    return density_kernel(density_height(x, y, z, r, inv_r, fm[F_RE], fm[F_GEO]), table)


@njit(cache=True, error_model="numpy", inline="always")
def drag_terms(
    x: float,
    y: float,
    z: float,
    vx: float,
    vy: float,
    vz: float,
    r: float,
    inv_r: float,
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    rho_scale: float,
    t: float,
    eph: NDArray[np.float64],
) -> tuple[float, float, float, float]:
    """(c, v_rel) with the drag acceleration c * v_rel [m/s^2]: c = -1/2 rho B |v_rel| [1/s].

    v_rel = v - omega x r [m/s], omega = (0, 0, fm[F_W]) [rad/s]; rho from the
    layer `table` at `density_height`, or, when fm[F_ATM] is set, NRLMSIS at
    time `t` [s] from the coefficient rows of the time table `eph`.
    """
    w = fm[F_W]
    ux = vx + w * y
    uy = vy - w * x
    uz = vz
    rho = model_density(x, y, z, r, inv_r, fm, table, t, eph)
    c = -0.5 * rho_scale * rho * fm[F_BC] * math.sqrt(ux * ux + uy * uy + uz * uz)
    return c, ux, uy, uz


@njit(cache=True, error_model="numpy", inline="always")
def drag_along_velocity(
    y: NDArray[np.float64],
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    rho_scale: float,
    t: float,
    eph: NDArray[np.float64],
) -> float:
    """Drag deceleration along the velocity [m/s^2], -a_drag . v/|v| = 1/2 rho B |v_rel| (v_rel . v/|v|).

    The thrust along v that cancels drag's work on the orbit: its integral is
    the delta-v a perfect along-track station keeper must spend.
    """
    x, yy, z, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    r = math.sqrt(x * x + yy * yy + z * z)
    c, ux, uy, uz = drag_terms(x, yy, z, vx, vy, vz, r, 1.0 / r, fm, table, rho_scale, t, eph)
    return -c * (ux * vx + uy * vy + uz * vz) / math.sqrt(vx * vx + vy * vy + vz * vz)


@njit(cache=True, error_model="numpy", inline="always")
def body_positions(
    t: float, fm: tuple[float, ...], eph: NDArray[np.float64]
) -> tuple[float, float, float, float, float, float]:
    """Sun and Moon (x, y, z) [m] at time `t` [s], cubic Lagrange in the table `eph` (rows every F_EPH_DT s)."""
    u = (t - fm[F_EPH_T0]) / fm[F_EPH_DT]
    k = math.floor(u)
    k = max(1, min(k, eph.shape[0] - 3))
    s = u - k
    # Lagrange weights of the nodes k-1, k, k+1, k+2 (at s = -1, 0, 1, 2)
    wm = -s * (s - 1.0) * (s - 2.0) / 6.0
    w0 = (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0
    w1 = -(s + 1.0) * s * (s - 2.0) / 2.0
    w2 = (s + 1.0) * s * (s - 1.0) / 6.0
    a, b, c, d = eph[k - 1], eph[k], eph[k + 1], eph[k + 2]
    return (
        wm * a[0] + w0 * b[0] + w1 * c[0] + w2 * d[0],
        wm * a[1] + w0 * b[1] + w1 * c[1] + w2 * d[1],
        wm * a[2] + w0 * b[2] + w1 * c[2] + w2 * d[2],
        wm * a[3] + w0 * b[3] + w1 * c[3] + w2 * d[3],
        wm * a[4] + w0 * b[4] + w1 * c[4] + w2 * d[4],
        wm * a[5] + w0 * b[5] + w1 * c[5] + w2 * d[5],
    )


@njit(cache=True, error_model="numpy", inline="always")
def _third_body(
    x: float, y: float, z: float, sx: float, sy: float, sz: float, mu_b: float
) -> tuple[float, float, float]:
    dx, dy, dz = sx - x, sy - y, sz - z
    d2 = dx * dx + dy * dy + dz * dz
    d3 = d2 * math.sqrt(d2)
    s2 = sx * sx + sy * sy + sz * sz
    s3 = s2 * math.sqrt(s2)
    return mu_b * (dx / d3 - sx / s3), mu_b * (dy / d3 - sy / s3), mu_b * (dz / d3 - sz / s3)


@njit(cache=True, error_model="numpy")  # not inlined: see `third_bodies_and_radiation`
def _higher_zonals(x: float, y: float, z: float, inv_r: float, fm: tuple[float, ...]) -> tuple[float, float, float]:
    """J3..J(degree) accelerations [m/s^2] by the Legendre recurrences (module docstring)."""
    u = z * inv_r
    mu, re = fm[F_MU], fm[F_RE]
    degree = int(fm[F_ZONAL])
    p_prev, p = 1.0, u  # P_0, P_1
    dp = 1.0  # P'_1
    ax = ay = az = 0.0
    scale = mu * inv_r * inv_r  # mu R^n / r^(n+2) at n = 0, times R/r per degree
    for n in range(1, degree + 1):
        p_next = ((2 * n + 1) * u * p - n * p_prev) / (n + 1)  # P_(n+1)
        dp_next = u * dp + (n + 1) * p  # P'_(n+1)
        scale *= re * inv_r
        if n >= 3:
            jn = fm[F_J3 + n - 3]
            radial = jn * scale * dp_next * inv_r  # times r -> r^
            ax += radial * x
            ay += radial * y
            az += radial * z - jn * scale * dp
        p_prev, p = p, p_next
        dp = dp_next
    return ax, ay, az


@njit(cache=True, error_model="numpy")
def third_bodies_and_radiation(
    x: float,
    y: float,
    z: float,
    ax: float,
    ay: float,
    az: float,
    t: float,
    fm: tuple[float, ...],
    eph: NDArray[np.float64],
) -> tuple[float, float, float]:
    """(ax, ay, az) [m/s^2] plus the Sun's and the Moon's attraction and radiation pressure at ECI (x, y, z) [m],
    time `t` [s] (`acceleration` documents the models), added in `acceleration`'s order.

    A function of its own, like `_higher_zonals`: compiled once and called only by a force model that has
    these forces, so the two-body + J2 + drag path of `acceleration` that every task takes stays small.
    """
    sx, sy, sz, mx, my, mz = body_positions(t, fm, eph)
    if fm[F_MU_SUN] != 0.0:
        bx, by, bz = _third_body(x, y, z, sx, sy, sz, fm[F_MU_SUN])
        ax += bx
        ay += by
        az += bz
    if fm[F_MU_MOON] != 0.0:
        bx, by, bz = _third_body(x, y, z, mx, my, mz, fm[F_MU_MOON])
        ax += bx
        ay += by
        az += bz
    if fm[F_SRP] != 0.0:
        nu = shadow_kernel(x, y, z, sx, sy, sz)
        if nu > 0.0:
            dx, dy, dz = x - sx, y - sy, z - sz
            d2 = dx * dx + dy * dy + dz * dz
            g = fm[F_SRP] * nu * AU * AU / (d2 * math.sqrt(d2))
            ax += g * dx
            ay += g * dy
            az += g * dz
    return ax, ay, az


@njit(cache=True, error_model="numpy")
def acceleration(
    x: float,
    y: float,
    z: float,
    vx: float,
    vy: float,
    vz: float,
    t: float,
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    rho_scale: float,
    t0: float,
    t1: float,
    t2: float,
    thrust_rtn: bool,
    eph: NDArray[np.float64],
) -> tuple[float, float, float]:
    """Acceleration (ax, ay, az) [m/s^2] at ECI position (x, y, z) [m], velocity (vx, vy, vz) [m/s], time t [s].

    `fm`: the force model (`unpack`; indices F_*); `table` an atmosphere layer
    table (rows h0 [m], rho0 [kg/m^3], H [m]) and `rho_scale` its density
    factor [-]; (t0, t1, t2) the thrust acceleration [m/s^2] in ECI, or in
    RTN when `thrust_rtn`; `eph` the Sun and Moon table of `body_positions`
    (read only when the force model has a third body or SRP). Scalars in and
    out: the integrators keep the state in registers.
    """
    r2 = x * x + y * y + z * z
    r = math.sqrt(r2)
    inv_r = 1.0 / r  # one division: a step's evaluations are chained, so latency counts
    inv_r2 = inv_r * inv_r
    inv_r3 = inv_r2 * inv_r
    k = -fm[F_MU] * inv_r3
    ax, ay, az = k * x, k * y, k * z

    c_j2 = fm[F_CJ2]
    if c_j2 != 0.0:
        f = c_j2 * inv_r3 * inv_r2  # 3/2 J2 mu R^2 / r^5
        q = 5.0 * z * z * inv_r2
        ax += f * x * (q - 1.0)
        ay += f * y * (q - 1.0)
        az += f * z * (q - 3.0)
    if fm[F_ZONAL] > 2.0:
        bx, by, bz = _higher_zonals(x, y, z, inv_r, fm)
        ax += bx
        ay += by
        az += bz

    if fm[F_BC] > 0.0:
        c, ux, uy, uz = drag_terms(x, y, z, vx, vy, vz, r, inv_r, fm, table, rho_scale, t, eph)
        ax += c * ux
        ay += c * uy
        az += c * uz

    if fm[F_MU_SUN] != 0.0 or fm[F_MU_MOON] != 0.0 or fm[F_SRP] != 0.0:
        ax, ay, az = third_bodies_and_radiation(x, y, z, ax, ay, az, t, fm, eph)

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


@njit(cache=True)
def accelerations(
    states: NDArray[np.float64],
    times: NDArray[np.float64],
    params: NDArray[np.float64],
    table: NDArray[np.float64],
    rho_scale: NDArray[np.float64],
    thrust: NDArray[np.float64],
    thrust_rtn: bool,
    eph: NDArray[np.float64],
    eph_t0: float,
    eph_dt: float,
) -> NDArray[np.float64]:
    """Accelerations (N, 3) [m/s^2] of states (N, 6) at `times` (N,) [s]; `rho_scale` (N,), `thrust` (N, 3)."""
    n = states.shape[0]
    out = np.empty((n, 3))
    fm = unpack(params, eph_t0, eph_dt)
    for i in range(n):
        s = states[i]
        tr = thrust[i]
        out[i, 0], out[i, 1], out[i, 2] = acceleration(
            s[0], s[1], s[2], s[3], s[4], s[5], times[i], fm, table, rho_scale[i], tr[0], tr[1], tr[2], thrust_rtn, eph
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
def zonal_potential(x: float, y: float, z: float, params: NDArray[np.float64]) -> float:
    """Potential energy per unit mass [m^2/s^2] with the zonal harmonics of `params` to its degree.

    U = -mu/r [1 - sum_n J_n (R/r)^n P_n(z/r)] (Vallado Eq. 8-19, zonal terms).
    """
    mu, re = params[P_MU], params[P_RE]
    u = j2_potential(x, y, z, mu, re, params[P_J2])
    degree = int(params[P_ZONAL])
    if degree > 2:
        r = math.sqrt(x * x + y * y + z * z)
        c = z / r
        p_prev, p = 1.0, c
        ratio = re / r
        rn = ratio
        for n in range(1, degree):
            p_prev, p = p, ((2 * n + 1) * c * p - n * p_prev) / (n + 1)  # P_(n+1)
            rn *= ratio
            if n + 1 >= 3:
                u += mu / r * params[P_J3 + n - 2] * rn * p
    return u


@njit(cache=True, error_model="numpy", inline="always")
def j2_energy(y: NDArray[np.float64], mu: float, re: float, j2: float) -> float:
    """Specific energy v^2/2 + U_J2 [m^2/s^2] of state `y`, conserved under two-body + J2 (a static potential)."""
    return 0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]) + j2_potential(y[0], y[1], y[2], mu, re, j2)


@njit(cache=True, error_model="numpy", inline="always")
def energy_sma(y: NDArray[np.float64], mu: float, re: float, j2: float) -> float:
    """Energy-based semi-major axis a_E = -mu / (2 E_J2) [m] of state `y` (6,)."""
    return -mu / (2.0 * j2_energy(y, mu, re, j2))


@njit(cache=True, error_model="numpy", inline="always")
def zonal_energy_sma(y: NDArray[np.float64], params: NDArray[np.float64]) -> float:
    """Energy-based semi-major axis a_E = -mu / (2 E) [m] of state `y` (6,), E with the zonal potential of `params`."""
    e = 0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]) + zonal_potential(y[0], y[1], y[2], params)
    return -params[P_MU] / (2.0 * e)


@njit(cache=True)
def energy_sma_many(states: NDArray[np.float64], params: NDArray[np.float64]) -> NDArray[np.float64]:
    """`zonal_energy_sma` of states (N, 6)."""
    out = np.empty(states.shape[0])
    for i in range(states.shape[0]):
        out[i] = zonal_energy_sma(states[i], params)
    return out


__all__ = [
    "AU",
    "NO_EPHEMERIS",
    "N_FM",
    "N_PARAMS",
    "P_BC",
    "P_GEODETIC",
    "P_J2",
    "P_J3",
    "P_MU",
    "P_MU_MOON",
    "P_MU_SUN",
    "P_OMEGA",
    "P_RE",
    "P_SRP",
    "P_SUN",
    "P_ZONAL",
    "above_floor",
    "acceleration",
    "accelerations",
    "body_positions",
    "density_height",
    "drag_along_velocity",
    "drag_terms",
    "energy_sma",
    "energy_sma_many",
    "j2_drag_model",
    "j2_energy",
    "j2_potential",
    "model_density",
    "model_tuple",
    "unpack",
    "zonal_energy_sma",
    "zonal_gravity_model",
    "zonal_potential",
]
