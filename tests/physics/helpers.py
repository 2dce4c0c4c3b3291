"""Shared builders for the physics tests."""

from __future__ import annotations

import numpy as np

from orbit_gym.physics import MU_EARTH, R_EARTH, coe_to_rv


def state_from_elements(
    a: float, e: float, i: float, raan: float = 0.0, argp: float = 0.0, nu: float = 0.0, mu: float = MU_EARTH
) -> np.ndarray:
    """ECI state (6,) [m, m/s] of an elliptic orbit given by a [m] and angles [rad]."""
    r, v = coe_to_rv(a * (1.0 - e * e), e, i, raan, argp, nu, mu)
    return np.concatenate([r, v])


def leo_state(altitude_m: float = 400e3, inclination_deg: float = 51.6, e: float = 0.0, **angles: float) -> np.ndarray:
    """A LEO state at the given altitude above R_EARTH (semi-major axis R_EARTH + altitude)."""
    return state_from_elements(R_EARTH + altitude_m, e, np.radians(inclination_deg), **angles)


def quiet_after(sw: np.ndarray, t: float, value: float = 7.0) -> np.ndarray:
    """The space-weather table `sw` (`nrlmsis.daily_indices`) with every 3-hourly ap from the interval holding
    `t` [s since J2000] onward replaced by a quiet `value`: the history as it would be without the storm."""
    from orbit_gym.physics.nrlmsis import THREE_HOURS
    from orbit_gym.physics.space_weather import history

    quiet = sw.copy()
    first = int((t - history().first_day_s) // THREE_HOURS)
    flat = quiet[3:11].T.reshape(-1)
    flat[first:] = value
    quiet[3:11] = flat.reshape(-1, 8).T
    return quiet
