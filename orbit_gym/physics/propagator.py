"""`ForceModel` and `propagate()`: the public entry to the force and integrator kernels."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from orbit_gym._threading import PARALLEL_LOCK, run_parallel

from ._validation import finite_array, finite_scalar, nonnegative_scalar, positive_scalar
from .atmosphere import VALLADO_TABLE, Atmosphere, floored_table
from .constants import J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH, ZONALS_EGM96
from .ephemeris import MU_MOON, MU_SUN, moon_kernel, sun_kernel
from .forces import (
    EPH_ATM_COLUMN,
    N_PARAMS,
    NO_EPHEMERIS,
    P_ATM,
    P_BC,
    P_GEODETIC,
    P_J2,
    P_J3,
    P_MU,
    P_MU_MOON,
    P_MU_SUN,
    P_OMEGA,
    P_RE,
    P_SRP,
    P_SUN,
    P_ZONAL,
    accelerations,
    density_height,
    energy_sma_many,
)
from .geodesy import WGS84_A
from .integrators import EVALUATIONS_PER_STEP, METHODS, integrate_batch
from .limits import (
    DRAG_FLOOR_ALTITUDE,
    MAX_DRAG_STEP_RATE,
    MAX_STEPS,
    STEP_ANGLE,
    drag_step_rate,
    max_step,
    max_thrust_acceleration,
)
from .nrlmsis import ROW_LENGTH, NRLMSISTable
from .time import seconds_since_j2000

DEFAULT_STEPS: dict[str, float] = {"rk4": 10.0, "dop853": 180.0}
"""Default integrator step [s] per method: each keeps a 400 km orbit (two-body + J2)
within 1 m of the exact solution after one day (benchmarks/bench_propagator.py)."""

_EMPTY_TABLE = np.zeros((1, 3))
_EMPTY_TABLE[0, 1:] = 1.0
_EMPTY_TABLE.flags.writeable = False


EPHEMERIS_STEP = 3600.0
"""Spacing [s] of the Sun and Moon positions the kernels interpolate (cubic): the Moon to ~0.1 m."""

ZONAL_DEGREES = range(2, 7)
"""Zonal degrees a ForceModel can take (J2..J6)."""


@dataclass(frozen=True)
class ForceModel:
    """Forces acting on the satellite, in SI units.

    Two-body gravity of `mu` [m^3/s^2]; zonal harmonics J2 (`j2`) to J6 of a
    body of equatorial radius `r_earth` [m] up to `zonal_degree` (2..6; J3..J6
    are EGM96's, `constants.ZONALS_EGM96`; `j2=0` turns J2 off); drag from
    `atmosphere` with ballistic coefficient C_D A / m [m^2/kg]
    (`atmosphere=None` or 0 turns it off; an `NRLMSISTable` follows the
    epoch's space weather, day and night), the atmosphere co-rotating at
    `omega_earth` [rad/s] about z when `rotating_atmosphere`, its density
    taken at the height over the WGS-84 ellipsoid (`geodetic_height`, the
    default for the Earth, r_earth = 6378137 m: `geodesy.ellipsoid_height`,
    within 2.1 m of the geodetic height below 400 km; False: at |r| -
    r_earth; altitudes and the re-entry floor of `propagate` follow the same
    rule); the Sun's and the Moon's gravity (`sun`, `moon`); solar
    radiation pressure on a Sun-facing plate of area-to-mass ratio
    `srp_area_to_mass` [m^2/kg] with reflectivity coefficient `c_r` [-],
    in the Earth's conical shadow. The Sun, the Moon and radiation pressure
    need the `epoch` of t = 0 (datetime, ISO string or seconds since J2000
    UTC). Equations and sources: `orbit_gym.physics.forces`.
    """

    mu: float = MU_EARTH
    r_earth: float = R_EARTH
    j2: float = J2_EARTH
    atmosphere: Atmosphere | NRLMSISTable | None = None
    ballistic_coefficient: float = 0.0
    rotating_atmosphere: bool = True
    omega_earth: float = OMEGA_EARTH
    epoch: Any = None
    zonal_degree: int = 2
    sun: bool = False
    moon: bool = False
    srp_area_to_mass: float = 0.0
    c_r: float = 1.3
    geodetic_height: bool | None = None
    params: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    """packed kernel parameters (indices `forces.P_*`)"""
    epoch_s: float | None = field(init=False, repr=False, compare=False)
    """the epoch in seconds since J2000 UTC, or None"""

    def __post_init__(self) -> None:
        mu = positive_scalar("mu", self.mu, "m^3/s^2")
        r_earth = positive_scalar("r_earth", self.r_earth, "m")
        j2 = finite_scalar("j2", self.j2)
        bc = nonnegative_scalar("ballistic_coefficient", self.ballistic_coefficient, "m^2/kg")
        omega = finite_scalar("omega_earth", self.omega_earth, "rad/s")
        if self.atmosphere is not None and not isinstance(self.atmosphere, Atmosphere | NRLMSISTable):
            kinds = "None, an Atmosphere (Exponential, PiecewiseExponential) or an NRLMSISTable"
            raise ValueError(f"atmosphere: must be {kinds}, got {self.atmosphere!r}")
        msis = isinstance(self.atmosphere, NRLMSISTable)
        if isinstance(self.zonal_degree, bool) or self.zonal_degree not in ZONAL_DEGREES:
            raise ValueError(f"zonal_degree: must be an integer in [2, 6] (got {self.zonal_degree!r})")
        area = nonnegative_scalar("srp_area_to_mass", self.srp_area_to_mass, "m^2/kg")
        c_r = finite_scalar("c_r", self.c_r)
        if not 0.0 <= c_r <= 2.0:
            raise ValueError(f"c_r: must be in [0, 2] (1 absorbs, 2 reflects all light; got {self.c_r!r})")
        for name in ("sun", "moon", "rotating_atmosphere"):
            if not isinstance(getattr(self, name), bool | np.bool_):
                raise ValueError(f"{name}: must be True or False (got {getattr(self, name)!r})")
        geodetic_height = r_earth == WGS84_A if self.geodetic_height is None else self.geodetic_height
        if not isinstance(geodetic_height, bool | np.bool_):
            raise ValueError(f"geodetic_height: must be True, False or None (got {self.geodetic_height!r})")
        if geodetic_height and r_earth != WGS84_A:
            raise ValueError(
                f"geodetic_height: heights over WGS-84 need the Earth's r_earth = {WGS84_A} m (got {r_earth!r})"
            )
        epoch = None if self.epoch is None else seconds_since_j2000(self.epoch, "epoch")
        if epoch is None and (self.sun or self.moon or area > 0.0 or msis):
            raise ValueError(
                "epoch: the Sun, the Moon, radiation pressure and the NRLMSIS atmosphere need an epoch "
                "(a datetime or ISO date)"
            )
        if msis and not geodetic_height:
            raise ValueError("geodetic_height: the NRLMSIS atmosphere takes geodetic heights over WGS-84 (got False)")
        params = np.zeros(N_PARAMS)
        params[P_MU] = mu
        params[P_RE] = r_earth
        params[P_J2] = j2
        params[P_BC] = bc if self.atmosphere is not None else 0.0
        params[P_OMEGA] = omega if self.rotating_atmosphere else 0.0
        params[P_GEODETIC] = 1.0 if geodetic_height else 0.0
        params[P_ZONAL] = float(self.zonal_degree)
        params[P_J3 : P_J3 + 4] = ZONALS_EGM96[1:]
        params[P_MU_SUN] = MU_SUN if self.sun else 0.0
        params[P_MU_MOON] = MU_MOON if self.moon else 0.0
        params[P_SRP] = P_SUN * c_r * area
        params[P_ATM] = 1.0 if msis and params[P_BC] > 0.0 else 0.0
        params.flags.writeable = False
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "epoch_s", epoch)

    @property
    def table(self) -> NDArray[np.float64]:
        """The atmosphere's layer table (a harmless placeholder when drag is off). For NRLMSIS, which the
        kernels read from the time table, Vallado's table: it sizes the step limits at the floor (100 km, where
        both give ~5e-7 kg/m^3)."""
        if isinstance(self.atmosphere, NRLMSISTable):
            return VALLADO_TABLE
        return _EMPTY_TABLE if self.atmosphere is None else self.atmosphere.table

    @property
    def density_scale(self) -> float:
        """The atmosphere's density scale factor [-] (1 when drag is off)."""
        return 1.0 if self.atmosphere is None else float(self.atmosphere.scale)

    @property
    def needs_ephemeris(self) -> bool:
        """Whether the forces need the Sun's or the Moon's position."""
        p = self.params
        return bool(p[P_MU_SUN] != 0.0 or p[P_MU_MOON] != 0.0 or p[P_SRP] != 0.0 or p[P_ATM] != 0.0)

    def ephemeris(self, start: float, end: float) -> tuple[NDArray[np.float64], float, float]:
        """(table, t0, dt): the time table every `EPHEMERIS_STEP` s covering the times [s] from start to end.

        Columns 0-5: Sun and Moon positions [m] (zero when no force needs
        them); with the NRLMSIS atmosphere, then its coefficient rows
        (`NRLMSISTable.coefficient_rows`, from column `forces.EPH_ATM_COLUMN`).
        Times t are seconds after the epoch; the table has margins for the
        cubic interpolation of `forces.body_positions`.
        """
        if not self.needs_ephemeris or self.epoch_s is None:
            return NO_EPHEMERIS, 0.0, 1.0
        t0 = math.floor(start / EPHEMERIS_STEP) * EPHEMERIS_STEP - EPHEMERIS_STEP
        n = max(4, math.ceil((end - t0) / EPHEMERIS_STEP) + 3)
        p = self.params
        bodies = p[P_MU_SUN] != 0.0 or p[P_MU_MOON] != 0.0 or p[P_SRP] != 0.0
        if p[P_ATM] == 0.0:
            return _ephemeris_table(self.epoch_s + t0, EPHEMERIS_STEP, n), t0, EPHEMERIS_STEP
        assert isinstance(self.atmosphere, NRLMSISTable)
        table = np.zeros((n, EPH_ATM_COLUMN + ROW_LENGTH))
        if bodies:
            table[:, :EPH_ATM_COLUMN] = _ephemeris_table(self.epoch_s + t0, EPHEMERIS_STEP, n)
        times = self.epoch_s + t0 + EPHEMERIS_STEP * np.arange(n)
        table[:, EPH_ATM_COLUMN:] = self.atmosphere.coefficient_rows(times, before=True)
        return table, t0, EPHEMERIS_STEP

    def acceleration(
        self, state: Any, thrust: Any = None, *, thrust_frame: str = "eci", t: Any = 0.0
    ) -> NDArray[np.float64]:
        """Total acceleration [m/s^2], shape (..., 3), at states (..., 6) [m, m/s], `t` [s] after the epoch."""
        states, shape = _check_state(state)
        thrust_arr = _check_thrust(thrust, shape, thrust_frame)
        scale = np.full(states.shape[0], self.density_scale)
        times = np.ascontiguousarray(np.broadcast_to(finite_array("t", t), shape).reshape(-1))
        eph, e0, edt = self.ephemeris(float(times.min(initial=0.0)), float(times.max(initial=0.0)))
        acc = accelerations(
            states, times, self.params, self.table, scale, thrust_arr, thrust_frame == "rtn", eph, e0, edt
        )
        return acc.reshape((*shape, 3))

    def energy_sma(self, state: Any) -> Any:
        """Energy-based semi-major axis a_E = -mu / (2 E) [m], E including the zonal potential (J2..degree).

        Constant under gravity from zonal harmonics (unlike the osculating a,
        which swings by ~12 km twice an orbit at 400 km under J2); moves only
        under drag, thrust and the time-dependent forces (the energy integral
        of a static potential). States (..., 6) [m, m/s].
        """
        states, shape = _check_state(state)
        a = energy_sma_many(states, self.params).reshape(shape)
        return a[()] if a.ndim == 0 else a


@njit(cache=True)
def _ephemeris_table(t_first: float, dt: float, n: int) -> NDArray[np.float64]:
    """Sun and Moon positions (n, 6) [m], J2000 ECI, at t_first + k dt [s since J2000]."""
    out = np.empty((n, 6))
    for k in range(n):
        t = t_first + k * dt
        out[k, 0], out[k, 1], out[k, 2] = sun_kernel(t)
        out[k, 3], out[k, 4], out[k, 5] = moon_kernel(t)
    return out


@njit(cache=True)
def _state_problem(states: NDArray[np.float64]) -> int:
    """0 if every state (N, 6) is usable; 1 if one is not finite; 2 if one has r = 0 (one pass, no temporaries)."""
    for i in range(states.shape[0]):
        for j in range(6):
            if not math.isfinite(states[i, j]):
                return 1
        if states[i, 0] == 0.0 and states[i, 1] == 0.0 and states[i, 2] == 0.0:
            return 2
    return 0


def _check_state(state: Any) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    arr = np.asarray(state, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 6:
        raise ValueError(f"state: expected shape (..., 6), got {arr.shape}")
    shape = arr.shape[:-1]
    flat = np.ascontiguousarray(arr.reshape(-1, 6))
    problem = _state_problem(flat)
    if problem == 1:
        raise ValueError("state: must be finite (got NaN or inf)")
    if problem == 2:
        raise ValueError("state: position must be non-zero (|r| > 0 m)")
    return flat, shape


def _check_thrust(thrust: Any, shape: tuple[int, ...], frame: str) -> NDArray[np.float64]:
    if frame not in ("eci", "rtn"):
        raise ValueError(f"thrust_frame: must be 'eci' or 'rtn' (got {frame!r})")
    n = math.prod(shape)
    if thrust is None:
        return np.zeros((n, 3))
    arr = finite_array("thrust", thrust, last_dim=3)
    try:
        arr = np.broadcast_to(arr, (*shape, 3))
    except ValueError:
        raise ValueError(f"thrust: shape {arr.shape} does not broadcast to the states' {(*shape, 3)}") from None
    return np.ascontiguousarray(arr.reshape(n, 3))


class ReentryError(RuntimeError):
    """A propagated state fell below the floor (`min_altitude` of `propagate`).

    Attributes (leading shape of the states given to `propagate`): `stopped`,
    which states crossed the floor; `times` [s], how far each state was
    propagated (the crossing step's end for those that stopped); `states`
    (..., 6) [m, m/s], where each state was then. So a batch's re-entry times
    can be read from one call.
    """

    def __init__(
        self, message: str, stopped: NDArray[np.bool_], times: NDArray[np.float64], states: NDArray[np.float64]
    ) -> None:
        super().__init__(message)
        self.stopped = stopped
        self.times = times
        self.states = states


@njit(cache=True)
def _lowest_radii(states: NDArray[np.float64], mu: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(|r|, periapsis radius p / (1 + e)) [m] of states (N, 6); 0 for a rectilinear orbit."""
    n = states.shape[0]
    radius = np.empty(n)
    periapsis = np.empty(n)
    for i in range(n):
        x, y, z, vx, vy, vz = states[i, 0], states[i, 1], states[i, 2], states[i, 3], states[i, 4], states[i, 5]
        r = math.sqrt(x * x + y * y + z * z)
        hx, hy, hz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
        ex = (vy * hz - vz * hy) / mu - x / r
        ey = (vz * hx - vx * hz) / mu - y / r
        ez = (vx * hy - vy * hx) / mu - z / r
        radius[i] = r
        periapsis[i] = (hx * hx + hy * hy + hz * hz) / mu / (1.0 + math.sqrt(ex * ex + ey * ey + ez * ez))
    return radius, periapsis


_EVALS_PER_CALL = 2**24
"""Force evaluations per kernel call (~0.5 s): between calls Python sees Ctrl-C."""


def propagate(
    state: Any,
    duration: float,
    force_model: ForceModel | None = None,
    *,
    step: float | None = None,
    method: str = "rk4",
    thrust: Any = None,
    thrust_frame: str = "eci",
    density_scale: Any = None,
    min_altitude: float | None = None,
    epoch: Any = None,
) -> NDArray[np.float64]:
    """Final state (..., 6) [m, m/s] after `duration` [s] of motion under `force_model`.

    Cowell's method: fixed-step `method` ("rk4" or "dop853") with steps of at
    most `step` [s] (default `DEFAULT_STEPS[method]`: <= 1 m error after a day
    at 400 km); the duration is split into equal steps. `thrust` is a constant
    acceleration [m/s^2], shape broadcasting to (..., 3), in ECI (the default)
    or, with `thrust_frame="rtn"`, in the satellite's RTN frame.
    `density_scale` [-] (broadcasting to the states' leading shape) multiplies
    the atmosphere's own scale per satellite. States integrate independently:
    a batch gives bit for bit what its states give one at a time.

    Limits (`orbit_gym.physics.limits`), each a ValueError naming the input:
    a step may cover at most `STEP_ANGLE[method]` radians of a circular orbit
    at the lowest radius an orbit reaches (0.1 rad for RK4, 0.4 for DOP853);
    at most `MAX_STEPS` steps a call; every state must start at or above the
    floor, and with drag the step must resolve the drag there
    (h rho B v <= 1).

    Re-entry: a state whose altitude (geodetic over WGS-84 for the Earth, as
    the force model's density height) falls below `min_altitude` [m]
    (default: 100 km, the Karman line, with drag; 0, the surface, without)
    raises `ReentryError`, which holds how far every state got. Below
    ~100 km a fixed step cannot follow the dense air, so the propagation must
    stop there rather than return a diverged state.

    Time: the states are at the force model's epoch, or at `epoch` when given
    (datetime, ISO string or seconds since J2000 UTC), which the Sun, the Moon
    and radiation pressure follow.
    """
    fm = ForceModel() if force_model is None else force_model
    if not isinstance(fm, ForceModel):
        raise ValueError(f"force_model: must be a ForceModel, got {type(fm).__name__}")
    if epoch is not None:
        fm = dataclasses.replace(fm, epoch=epoch)
    if method not in METHODS:
        raise ValueError(f"method: must be one of {', '.join(repr(m) for m in METHODS)} (got {method!r})")
    h_max = DEFAULT_STEPS[method] if step is None else positive_scalar("step", step, "s")
    dur = nonnegative_scalar("duration", duration, "s")
    states, shape = _check_state(state)
    thrust_arr = _check_thrust(thrust, shape, thrust_frame)
    scale = np.full(states.shape[0], fm.density_scale)
    if density_scale is not None:
        ds = finite_array("density_scale", density_scale)
        if np.any(ds < 0.0):
            raise ValueError("density_scale: must be >= 0")
        try:
            scale = scale * np.broadcast_to(ds, shape).reshape(-1)
        except ValueError:
            raise ValueError(f"density_scale: shape {ds.shape} does not broadcast to {shape}") from None
    out = states.copy()
    if dur == 0.0:
        return out.reshape((*shape, 6))
    ratio = dur / h_max  # may overflow to inf
    if not ratio <= MAX_STEPS:
        raise ValueError(
            f"duration: {dur:g} s in steps of at most {h_max:g} s needs {ratio:.3g} steps; "
            f"one call takes at most {MAX_STEPS:.0e} (propagate in legs, or take a longer step)"
        )
    n_steps = max(1, math.ceil(ratio - 1e-9))
    h = dur / n_steps
    floor = _floor_altitude(fm, min_altitude)
    _check_limits(states, fm, method, h, floor, float(scale.max()))
    _check_thrust_limit(thrust_arr, fm.r_earth + floor, states, fm)
    # Below the floor (where the propagation stops) the air is held at its floor density, so that the
    # step crossing the floor stays finite (orbit_gym.physics.limits).
    table = floored_table(fm.table, floor) if fm.params[P_BC] > 0.0 else fm.table
    eph, eph_t0, eph_dt = fm.ephemeris(0.0, dur)
    done = np.zeros(states.shape[0], dtype=np.int64)
    taken = 0
    evals = EVALUATIONS_PER_STEP[method]
    per_call = max(1, _EVALS_PER_CALL // (evals * states.shape[0]))
    rtn = thrust_frame == "rtn"
    while taken < n_steps:
        chunk = min(per_call, n_steps - taken)
        parallel = run_parallel(states.shape[0], chunk * evals)
        with PARALLEL_LOCK:
            integrate_batch(
                out,
                chunk,
                h,
                METHODS[method],
                fm.params,
                table,
                scale,
                thrust_arr,
                rtn,
                floor,
                done,
                parallel,
                taken * h,
                eph,
                eph_t0,
                eph_dt,
            )
        if np.any(done < chunk):
            times = (taken + done).astype(np.float64) * h
            _raise_stopped(out, shape, times, done < chunk, floor)
        taken += chunk
    if _state_problem(out) != 0:
        raise FloatingPointError("propagate: the integration gave a non-finite state (r reached 0, or it diverged)")
    return out.reshape((*shape, 6))


def _floor_altitude(fm: ForceModel, min_altitude: float | None) -> float:
    """The floor [m]: min_altitude, by default 100 km with drag, else the surface."""
    if min_altitude is None:
        return DRAG_FLOOR_ALTITUDE if fm.params[P_BC] > 0.0 else 0.0
    alt = finite_scalar("min_altitude", min_altitude, "m")
    if alt < -fm.r_earth:
        raise ValueError(f"min_altitude: must be >= -r_earth = {-fm.r_earth:g} m (a floor radius >= 0; got {alt!r})")
    return alt


@njit(cache=True)
def _heights(states: NDArray[np.float64], re: float, geodetic: float) -> NDArray[np.float64]:
    out = np.empty(states.shape[0])
    for i in range(states.shape[0]):
        x, y, z = states[i, 0], states[i, 1], states[i, 2]
        r = math.sqrt(x * x + y * y + z * z)
        out[i] = density_height(x, y, z, r, 1.0 / r, re, geodetic)
    return out


def heights(states: NDArray[np.float64], fm: ForceModel) -> NDArray[np.float64]:
    """Altitudes [m] of states (N, 6) as the force model measures them (`forces.density_height`)."""
    return _heights(np.ascontiguousarray(states), fm.params[P_RE], fm.params[P_GEODETIC])


def _check_limits(
    states: NDArray[np.float64], fm: ForceModel, method: str, h: float, floor: float, scale: float
) -> None:
    """The limits of `orbit_gym.physics.limits` for states (N, 6) integrated with steps of h [s]."""
    mu, re = fm.params[P_MU], fm.params[P_RE]
    alt = heights(states, fm)
    low = int(np.argmin(alt))
    if alt[low] < floor:
        raise ValueError(
            f"state: state {low} is at altitude {alt[low]:.6g} m, below the floor of {floor:.6g} m (min_altitude)"
        )
    r_floor = re + floor
    _, periapsis = _lowest_radii(states, mu)
    lowest = np.maximum(periapsis, r_floor)
    k = int(np.argmin(lowest))
    limit = max_step(method, float(lowest[k]), mu)
    if h > limit:
        raise ValueError(
            f"step: {h:.6g} s covers more than {STEP_ANGLE[method]} rad of orbit at the lowest radius of state {k} "
            f"({lowest[k] - re:.6g} m altitude), where the most a {method!r} step may take is {limit:.6g} s: "
            "a longer fixed step no longer follows the orbit"
        )
    if fm.params[P_BC] > 0.0:
        rate = drag_step_rate(h, floor, fm.table, scale, fm.params[P_BC], re, mu)
        if rate > MAX_DRAG_STEP_RATE:
            raise ValueError(
                f"min_altitude: at {floor:.6g} m the drag slows the satellite with an e-folding time of "
                f"{2.0 * h / rate:.3g} s, shorter than twice the step ({h:.6g} s): a fixed step cannot follow "
                "it there; raise min_altitude or shorten the step"
            )


def _check_thrust_limit(
    thrust: NDArray[np.float64], r_floor: float, states: NDArray[np.float64], fm: ForceModel
) -> None:
    """Thrust no stronger than gravity at the floor (or the lowest start radius): ValueError otherwise."""
    if not np.any(thrust):
        return
    radius = r_floor if r_floor > 0.0 else float(np.sqrt(np.min(np.sum(states[:, :3] ** 2, axis=1))))
    limit = max_thrust_acceleration(radius, fm.params[P_MU])
    largest = float(np.sqrt(np.max(np.sum(thrust * thrust, axis=1))))
    if largest > limit:
        raise ValueError(
            f"thrust: {largest:.4g} m/s^2 is more than gravity at the floor ({limit:.4g} m/s^2): a thrust "
            "that strong is a launch, not an orbit, and a fixed step cannot follow it"
        )


def _raise_stopped(
    out: NDArray[np.float64],
    shape: tuple[int, ...],
    times: NDArray[np.float64],
    stopped: NDArray[np.bool_],
    floor: float,
) -> None:
    first = int(np.flatnonzero(stopped)[0])
    if not np.all(np.isfinite(out[first])):
        raise FloatingPointError("propagate: the integration gave a non-finite state (r reached 0, or it diverged)")
    raise ReentryError(
        f"propagate: state {first} fell below the floor ({floor:.6g} m altitude) after "
        f"{times[first]:.6g} s; {int(stopped.sum())} of {stopped.size} states re-entered",
        stopped.reshape(shape),
        times.reshape(shape),
        out.reshape((*shape, 6)).copy(),
    )


__all__ = ["DEFAULT_STEPS", "ForceModel", "ReentryError", "propagate"]
