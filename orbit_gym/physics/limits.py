"""Where a fixed-step propagation stops describing the physics: step limits and the re-entry floor.

One set of rules for `propagate` and for every environment, so that neither
hands back a state that merely looks like data.

- **Orbit.** A fixed step may cover at most `STEP_ANGLE[method]` radians of
  a circular orbit at the lowest radius the orbit reaches (periapsis, or the
  floor), i.e. h <= angle * sqrt(r^3 / mu). Measured over 10 days at 350 km
  with J2 (`benchmarks/bench_propagator.py`): RK4 at 0.1 rad (86 s) is off
  by ~1,300 km along track but keeps its altitude to 1 km, at 0.2 rad it
  spuriously loses 56 km of altitude and at 0.4 rad it escapes; DOP853 at
  0.4 rad (343 s) is off by 343 m, at 0.8 rad by 168 km, and diverges at 1.6.
- **Drag.** Where drag slows a satellite with an e-folding time of its
  speed 2 / (rho B v) shorter than twice the step (h rho B v > 1), an
  explicit fixed step no longer follows it (and soon diverges: RK4's
  stability ends at h rho B v ~ 2.8). This happens only deep in the
  atmosphere, where a satellite has re-entered: the propagation must stop
  above it.
- **Thrust.** At most gravity's pull at the floor (~1 g): stronger thrust is
  a launch, not station keeping, and could throw a satellite from the floor
  through the Earth's centre within one step.
- **Floor.** With drag, the default floor is the Karman line, 100 km (the
  FAI's edge of space; a satellite there is minutes from impact); without
  drag, the surface.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .atmosphere import density_kernel

STEP_ANGLE: dict[str, float] = {"rk4": 0.1, "dop853": 0.4}
"""Largest orbital angle per fixed step [rad] of a circular orbit at the lowest radius, per method."""

MAX_DRAG_STEP_RATE = 1.0
"""Largest h * rho * B * v [-] (the step over half the drag e-folding time of the speed)."""

DRAG_FLOOR_ALTITUDE = 100e3
"""Default floor [m] of a propagation with drag: the Karman line."""

MAX_STEPS = 10**9
"""Most fixed steps one `propagate` call takes (~317 years of RK4 at 10 s)."""


def max_step(method: str, lowest_radius: float, mu: float) -> float:
    """Largest fixed step [s] of `method` for an orbit reaching down to `lowest_radius` [m]; mu [m^3/s^2]."""
    return STEP_ANGLE[method] * math.sqrt(lowest_radius**3 / mu)


def max_thrust_acceleration(radius: float, mu: float) -> float:
    """Largest thrust acceleration [m/s^2]: gravity mu / r^2 at `radius` [m] (~1 g at the surface)."""
    return mu / (radius * radius)


def drag_step_rate(
    step: float, altitude: float, table: NDArray[np.float64], density_scale: float, bc: float, r_earth: float, mu: float
) -> float:
    """h rho B v [-] of a circular orbit at `altitude` [m]: step h [s], B [m^2/kg], r_earth [m], mu [m^3/s^2].

    Drag decelerates the speed v by 1/2 rho B v^2 (Vallado Eq. 8-29), so a
    speed error decays at the rate rho B v [1/s]; the fixed step resolves it
    while h rho B v <= `MAX_DRAG_STEP_RATE`.
    """
    rho = density_scale * density_kernel(altitude, table)
    return step * rho * bc * math.sqrt(mu / (r_earth + altitude))


__all__ = [
    "DRAG_FLOOR_ALTITUDE",
    "MAX_DRAG_STEP_RATE",
    "MAX_STEPS",
    "STEP_ANGLE",
    "drag_step_rate",
    "max_step",
    "max_thrust_acceleration",
]
