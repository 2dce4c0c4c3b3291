"""Drag decay of a circular orbit: its rate and the lifetime it adds up to.

A circular orbit of semi-major axis a in air of density rho loses energy to
drag at the rate v * (1/2 rho B v^2); with E = -mu / (2a) that is

    da/dt = -rho B sqrt(mu a)                                              [m/s]

(Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
Sec. 9.6; King-Hele, *Satellite Orbits in an Atmosphere*, 1987), for
B = C_D A / m [m^2/kg], air at rest (a co-rotating atmosphere lowers the
relative speed by ~(1 - omega r cos i / v), a few per cent in LEO). The
lifetime from altitude h0 down to a floor is the integral of
da / |da/dt| over the atmosphere's density profile; the orbit stays
near-circular as it spirals in, which holds until ~150 km.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .atmosphere import Atmosphere
from .constants import MU_EARTH, R_EARTH


def circular_decay_rate(a: Any, density: Any, ballistic_coefficient: float, mu: float = MU_EARTH) -> Any:
    """da/dt [m/s] (negative) of a circular orbit of semi-major axis `a` [m] in air of `density` [kg/m^3]
    for B = C_D A / m `ballistic_coefficient` [m^2/kg] (the module's equation; arrays broadcast)."""
    return -np.asarray(density, dtype=float) * ballistic_coefficient * np.sqrt(mu * np.asarray(a, dtype=float))


def circular_lifetime(
    altitude: float,
    atmosphere: Atmosphere,
    ballistic_coefficient: float,
    floor: float = 100e3,
    mu: float = MU_EARTH,
    r_earth: float = R_EARTH,
    points: int = 4000,
) -> float:
    """Seconds for a circular orbit at `altitude` [m] to decay to `floor` [m] in `atmosphere` (a density
    profile against altitude; B = C_D A / m `ballistic_coefficient` [m^2/kg]): the integral of
    da / |da/dt| (trapezoid in ln-spaced steps of the height above the floor)."""
    if not floor < altitude:
        raise ValueError(f"altitude: must be above the floor {floor} m (got {altitude!r})")
    if not ballistic_coefficient > 0:
        raise ValueError(f"ballistic_coefficient: must be > 0 m^2/kg (got {ballistic_coefficient!r})")
    heights = floor + np.geomspace(1.0, altitude - floor, points)
    heights = np.concatenate([[floor], heights])
    rate = -circular_decay_rate(r_earth + heights, atmosphere.density(heights), ballistic_coefficient, mu)
    return float(np.trapezoid(1.0 / rate, heights))


__all__ = ["circular_decay_rate", "circular_lifetime"]
