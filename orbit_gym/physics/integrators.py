"""Fixed-step Runge-Kutta integrators over one state or a batch (numba kernels).

- "rk4": the classical 4th-order Runge-Kutta method (Butcher, *Numerical
  Methods for Ordinary Differential Equations*, Sec. 32; 4 evaluations a step).
- "dop853": the 8th-order solution of Dormand-Prince 8(5,3) (Hairer, Norsett &
  Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Sec. II.10,
  code DOP853; 12 evaluations a step), used with a fixed step and no error
  control. Coefficients as transcribed in SciPy's
  `scipy/integrate/_ivp/dop853_coefficients.py` (BSD-3).

A batch is a loop over `integrate_one`, so a satellite integrates bit for bit
the same alone or in a batch, and (each row independent) whatever the number
of threads of the parallel batch loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from .forces import above_floor, acceleration, unpack

RK4 = 0
DOP853 = 1
METHODS: dict[str, int] = {"rk4": RK4, "dop853": DOP853}
"""method name -> kernel id"""
ORDER: dict[str, int] = {"rk4": 4, "dop853": 8}
"""theoretical convergence order of each method"""

_DOP_A = np.array(
    (
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (
            0.03709200011850479,
            0.0,
            0.0,
            0.17038392571223998,
            0.10726203044637328,
            -0.015319437748624402,
            0.008273789163814023,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ),
        (
            0.6241109587160757,
            0.0,
            0.0,
            -3.3608926294469414,
            -0.868219346841726,
            27.59209969944671,
            20.154067550477894,
            -43.48988418106996,
            0.0,
            0.0,
            0.0,
            0.0,
        ),
        (
            0.47766253643826434,
            0.0,
            0.0,
            -2.4881146199716677,
            -0.590290826836843,
            21.230051448181193,
            15.279233632882423,
            -33.28821096898486,
            -0.020331201708508627,
            0.0,
            0.0,
            0.0,
        ),
        (
            -0.9371424300859873,
            0.0,
            0.0,
            5.186372428844064,
            1.0914373489967295,
            -8.149787010746927,
            -18.52006565999696,
            22.739487099350505,
            2.4936055526796523,
            -3.0467644718982196,
            0.0,
            0.0,
        ),
        (
            2.273310147516538,
            0.0,
            0.0,
            -10.53449546673725,
            -2.0008720582248625,
            -17.9589318631188,
            27.94888452941996,
            -2.8589982771350235,
            -8.87285693353063,
            12.360567175794303,
            0.6433927460157636,
            0.0,
        ),
    )
)
_DOP_B = np.array(
    (
        0.054293734116568765,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        0.3111643669578199,
        -0.1521609496625161,
        0.20136540080403034,
        0.04471061572777259,
    )
)
_DOP_STAGES = 12
_DOP_AB = np.vstack([_DOP_A, _DOP_B])  # the Butcher tableau's A with b as its last row


_DOP_C = np.array(
    (
        0.0,
        0.0526001519587677318785587544488,
        0.0789002279381515978178381316732,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        0.333333333333333333333333333333,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
    )
)
"""The stage nodes c of DOP853 (SciPy's C), for time-dependent forces."""


@njit(cache=True, error_model="numpy")
def _rk4(y, n_steps, h, t, fm, table, rho_scale, t0, t1, t2, rtn, floor, eph):  # type: ignore[no-untyped-def]
    x, yy, z, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    hh = 0.5 * h
    h6 = h / 6.0
    done = n_steps
    for k in range(n_steps):
        tk = t + k * h
        a1x, a1y, a1z = acceleration(x, yy, z, vx, vy, vz, tk, fm, table, rho_scale, t0, t1, t2, rtn, eph)
        x2, y2, z2 = x + hh * vx, yy + hh * vy, z + hh * vz
        u2, v2, w2 = vx + hh * a1x, vy + hh * a1y, vz + hh * a1z
        a2x, a2y, a2z = acceleration(x2, y2, z2, u2, v2, w2, tk + hh, fm, table, rho_scale, t0, t1, t2, rtn, eph)
        x3, y3, z3 = x + hh * u2, yy + hh * v2, z + hh * w2
        u3, v3, w3 = vx + hh * a2x, vy + hh * a2y, vz + hh * a2z
        a3x, a3y, a3z = acceleration(x3, y3, z3, u3, v3, w3, tk + hh, fm, table, rho_scale, t0, t1, t2, rtn, eph)
        x4, y4, z4 = x + h * u3, yy + h * v3, z + h * w3
        u4, v4, w4 = vx + h * a3x, vy + h * a3y, vz + h * a3z
        a4x, a4y, a4z = acceleration(x4, y4, z4, u4, v4, w4, tk + h, fm, table, rho_scale, t0, t1, t2, rtn, eph)
        x += h6 * (vx + 2.0 * (u2 + u3) + u4)
        yy += h6 * (vy + 2.0 * (v2 + v3) + v4)
        z += h6 * (vz + 2.0 * (w2 + w3) + w4)
        vx += h6 * (a1x + 2.0 * (a2x + a3x) + a4x)
        vy += h6 * (a1y + 2.0 * (a2y + a3y) + a4y)
        vz += h6 * (a1z + 2.0 * (a2z + a3z) + a4z)
        if not above_floor(x, yy, z, fm, floor):  # below the floor, or NaN
            done = k + 1
            break
    y[0], y[1], y[2], y[3], y[4], y[5] = x, yy, z, vx, vy, vz
    return done


@njit(cache=True, error_model="numpy")
def _dop853(y, n_steps, h, t, fm, table, rho_scale, t0, t1, t2, rtn, floor, eph):  # type: ignore[no-untyped-def]
    k = np.empty((_DOP_STAGES, 6))  # stage derivatives (velocity, acceleration)
    x, yy, z, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    done = n_steps
    for n in range(n_steps):
        tn = t + n * h
        ax, ay, az = acceleration(x, yy, z, vx, vy, vz, tn, fm, table, rho_scale, t0, t1, t2, rtn, eph)
        k[0, 0], k[0, 1], k[0, 2], k[0, 3], k[0, 4], k[0, 5] = vx, vy, vz, ax, ay, az
        # Rows 1..11 of _DOP_AB build the stages; row 12 (the weights b) the 8th-order solution.
        for s in range(1, _DOP_STAGES + 1):
            d0 = d1 = d2 = d3 = d4 = d5 = 0.0
            for m in range(s):
                a = _DOP_AB[s, m]
                d0 += a * k[m, 0]
                d1 += a * k[m, 1]
                d2 += a * k[m, 2]
                d3 += a * k[m, 3]
                d4 += a * k[m, 4]
                d5 += a * k[m, 5]
            sx, sy, sz = x + h * d0, yy + h * d1, z + h * d2
            su, sv, sw = vx + h * d3, vy + h * d4, vz + h * d5
            if s == _DOP_STAGES:
                x, yy, z, vx, vy, vz = sx, sy, sz, su, sv, sw
            else:
                ts = tn + _DOP_C[s] * h
                ax, ay, az = acceleration(sx, sy, sz, su, sv, sw, ts, fm, table, rho_scale, t0, t1, t2, rtn, eph)
                k[s, 0], k[s, 1], k[s, 2], k[s, 3], k[s, 4], k[s, 5] = su, sv, sw, ax, ay, az
        if not above_floor(x, yy, z, fm, floor):  # below the floor, or NaN
            done = n + 1
            break
    y[0], y[1], y[2], y[3], y[4], y[5] = x, yy, z, vx, vy, vz
    return done


@njit(cache=True, error_model="numpy")
def integrate(
    y: NDArray[np.float64],
    n_steps: int,
    h: float,
    method: int,
    fm: tuple[float, ...],
    table: NDArray[np.float64],
    rho_scale: float,
    t0: float,
    t1: float,
    t2: float,
    thrust_rtn: bool,
    floor: float,
    t: float,
    eph: NDArray[np.float64],
) -> int:
    """Advance state `y` (6,) [m, m/s] in place by up to `n_steps` steps of `h` [s] from time `t` [s]; returns the steps taken.

    `fm` is the force-model tuple of `forces.unpack`; thrust (t0, t1, t2) [m/s^2]; `eph` the Sun and Moon
    table of `forces.body_positions`. Stops after the first step that ends below the altitude `floor` [m]
    (`forces.above_floor`) or at a NaN position; `floor` = -R disables the floor, not the NaN check.
    """
    # numba types a constant argument as a literal and compiles a specialisation per literal: pass the
    # integrators plain types, so a call with n_steps=1 and one with a variable share one compiled method
    n = np.int64(n_steps)
    rtn = np.bool_(thrust_rtn)
    if method == RK4:
        return _rk4(y, n, h, t, fm, table, rho_scale, t0, t1, t2, rtn, floor, eph)
    return _dop853(y, n, h, t, fm, table, rho_scale, t0, t1, t2, rtn, floor, eph)


@njit(cache=True, error_model="numpy")
def integrate_one(
    y: NDArray[np.float64],
    n_steps: int,
    h: float,
    method: int,
    params: NDArray[np.float64],
    table: NDArray[np.float64],
    rho_scale: float,
    thrust: NDArray[np.float64],
    thrust_rtn: bool,
    floor: float,
    t: float,
    eph: NDArray[np.float64],
    eph_t0: float,
    eph_dt: float,
) -> int:
    """`integrate` with a packed parameter vector (`forces.P_*`) and a thrust array (3,)."""
    fm = unpack(params, eph_t0, eph_dt)
    return integrate(
        y, n_steps, h, method, fm, table, rho_scale, thrust[0], thrust[1], thrust[2], thrust_rtn, floor, t, eph
    )


@njit(cache=True, parallel=True)
def integrate_batch(
    states: NDArray[np.float64],
    n_steps: int,
    h: float,
    method: int,
    params: NDArray[np.float64],
    table: NDArray[np.float64],
    rho_scale: NDArray[np.float64],
    thrust: NDArray[np.float64],
    thrust_rtn: bool,
    floor: float,
    done: NDArray[np.int64],
    parallel: bool,
    t: float,
    eph: NDArray[np.float64],
    eph_t0: float,
    eph_dt: float,
) -> None:
    """Advance `states` (N, 6) in place from time `t` [s]; `rho_scale` (N,), `thrust` (N, 3); steps taken into `done`.

    Each row is `integrate_one` (stopping below the altitude `floor` [m]), so
    results depend neither on N, nor on `parallel` (rows over numba's
    threads; callers decide with `orbit_gym._threading.run_parallel` and hold
    its `PARALLEL_LOCK`), nor on the number of threads.
    """
    n = states.shape[0]
    fm = unpack(params, eph_t0, eph_dt)
    if parallel:
        for i in prange(n):
            done[i] = _row(states, i, n_steps, h, method, fm, table, rho_scale, thrust, thrust_rtn, floor, t, eph)
    else:
        for i in range(n):
            done[i] = _row(states, i, n_steps, h, method, fm, table, rho_scale, thrust, thrust_rtn, floor, t, eph)


@njit(cache=True, error_model="numpy", inline="always")
def _row(states, i, n_steps, h, method, fm, table, rho_scale, thrust, rtn, floor, t, eph):  # type: ignore[no-untyped-def]
    """Row i of `integrate_batch`."""
    tr = thrust[i]
    return integrate(states[i], n_steps, h, method, fm, table, rho_scale[i], tr[0], tr[1], tr[2], rtn, floor, t, eph)


EVALUATIONS_PER_STEP: dict[str, int] = {"rk4": 4, "dop853": 12}
"""force evaluations per step of each method"""


__all__ = [
    "DOP853",
    "EVALUATIONS_PER_STEP",
    "METHODS",
    "ORDER",
    "RK4",
    "integrate",
    "integrate_batch",
    "integrate_one",
]
