"""`ForceModel` and `propagate()`: the public entry to the force and integrator kernels."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._validation import finite_array, finite_scalar, nonnegative_scalar, positive_scalar
from .atmosphere import Atmosphere
from .constants import J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH
from .forces import N_PARAMS, P_BC, P_J2, P_MU, P_OMEGA, P_RE, accelerations, energy_sma_many
from .integrators import METHODS, integrate_batch

DEFAULT_STEPS: dict[str, float] = {"rk4": 10.0, "dop853": 180.0}
"""Default integrator step [s] per method: each keeps a 400 km orbit (two-body + J2)
within 1 m of the exact solution after one day (benchmarks/bench_propagator.py)."""

_EMPTY_TABLE = np.zeros((1, 3))
_EMPTY_TABLE[0, 1:] = 1.0
_EMPTY_TABLE.flags.writeable = False


@dataclass(frozen=True)
class ForceModel:
    """Forces acting on the satellite, in SI units.

    Two-body gravity of `mu` [m^3/s^2]; J2 [-] of a body of equatorial radius
    `r_earth` [m] (`j2=0` turns it off); drag from `atmosphere` with ballistic
    coefficient C_D A / m [m^2/kg] (`atmosphere=None` or 0 turns it off), the
    atmosphere co-rotating at `omega_earth` [rad/s] about z when
    `rotating_atmosphere`. Altitude is |r| - r_earth. Equations and sources:
    `orbit_gym.physics.forces`.
    """

    mu: float = MU_EARTH
    r_earth: float = R_EARTH
    j2: float = J2_EARTH
    atmosphere: Atmosphere | None = None
    ballistic_coefficient: float = 0.0
    rotating_atmosphere: bool = True
    omega_earth: float = OMEGA_EARTH
    params: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    """packed kernel parameters (indices `forces.P_*`)"""

    def __post_init__(self) -> None:
        mu = positive_scalar("mu", self.mu, "m^3/s^2")
        r_earth = positive_scalar("r_earth", self.r_earth, "m")
        j2 = finite_scalar("j2", self.j2)
        bc = nonnegative_scalar("ballistic_coefficient", self.ballistic_coefficient, "m^2/kg")
        omega = finite_scalar("omega_earth", self.omega_earth, "rad/s")
        if self.atmosphere is not None and not isinstance(self.atmosphere, Atmosphere):
            kinds = "None or an Atmosphere (Exponential, PiecewiseExponential)"
            raise ValueError(f"atmosphere: must be {kinds}, got {self.atmosphere!r}")
        params = np.zeros(N_PARAMS)
        params[P_MU] = mu
        params[P_RE] = r_earth
        params[P_J2] = j2
        params[P_BC] = bc if self.atmosphere is not None else 0.0
        params[P_OMEGA] = omega if self.rotating_atmosphere else 0.0
        params.flags.writeable = False
        object.__setattr__(self, "params", params)

    @property
    def table(self) -> NDArray[np.float64]:
        """The atmosphere's layer table (a harmless placeholder when drag is off)."""
        return _EMPTY_TABLE if self.atmosphere is None else self.atmosphere.table

    @property
    def density_scale(self) -> float:
        """The atmosphere's density scale factor [-] (1 when drag is off)."""
        return 1.0 if self.atmosphere is None else float(self.atmosphere.scale)

    def acceleration(self, state: Any, thrust: Any = None, *, thrust_frame: str = "eci") -> NDArray[np.float64]:
        """Total acceleration [m/s^2], shape (..., 3), at states (..., 6) [m, m/s]."""
        states, shape = _check_state(state)
        thrust_arr = _check_thrust(thrust, shape, thrust_frame)
        scale = np.full(states.shape[0], self.density_scale)
        acc = accelerations(states, self.params, self.table, scale, thrust_arr, thrust_frame == "rtn")
        return acc.reshape((*shape, 3))

    def energy_sma(self, state: Any) -> Any:
        """Energy-based semi-major axis a_E = -mu / (2 E) [m], E including the J2 potential.

        Constant under two-body + J2 (unlike the osculating a, which swings by
        ~12 km twice an orbit at 400 km); moves only under drag and thrust
        (PHYSICS.md). States (..., 6) [m, m/s].
        """
        states, shape = _check_state(state)
        a = energy_sma_many(states, self.params[P_MU], self.params[P_RE], self.params[P_J2]).reshape(shape)
        return a[()] if a.ndim == 0 else a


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
    """
    fm = ForceModel() if force_model is None else force_model
    if not isinstance(fm, ForceModel):
        raise ValueError(f"force_model: must be a ForceModel, got {type(fm).__name__}")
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
    n_steps = max(1, math.ceil(dur / h_max - 1e-9))
    h = dur / n_steps
    integrate_batch(out, n_steps, h, METHODS[method], fm.params, fm.table, scale, thrust_arr, thrust_frame == "rtn")
    if _state_problem(out) != 0:
        raise FloatingPointError("propagate: the integration gave a non-finite state (r reached 0, or it diverged)")
    return out.reshape((*shape, 6))


__all__ = ["DEFAULT_STEPS", "ForceModel", "propagate"]
