"""Exact two-body (Keplerian) propagation of elliptic orbits: the reference for the integrators."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import finite_scalar
from .anomalies import mean_to_true, true_to_mean
from .constants import MU_EARTH
from .elements import coe_to_rv, rv_to_coe

MIN_ONE_MINUS_E = 1e-6
"""Smallest 1 - e [-] that kepler_propagate accepts (see its docstring for the accuracy near e = 1)."""


def kepler_propagate(state: Any, dt: Any, mu: float = MU_EARTH) -> NDArray[np.float64]:
    """State (..., 6) [m, m/s] after `dt` [s] on its unperturbed elliptic orbit.

    Advances the mean anomaly by n dt, n = sqrt(mu / a^3) (Kepler's equation,
    Vallado Algorithm 6 in classical elements). `dt` broadcasts against the
    states' leading shape. Raises ValueError for open orbits and for ellipses
    closer to a parabola than e = 1 - `MIN_ONE_MINUS_E`: there the elements
    lose the digits 1 - e is made of (measured against a DOP853 integration
    over an hour from near periapsis: 3e-6 m off at 1 - e = 1e-2, 0.1 m at
    1e-5, 0.7 m at 1e-6, 43 m at 1e-7, 2,600 km at 1e-10; at 1 - e <= 1e-12,
    a = inf and the orbit would not move at all).
    """
    s = np.asarray(state, dtype=np.float64)
    el = rv_to_coe(s[..., :3], s[..., 3:], mu)
    if np.any(1.0 - np.asarray(el.e) < MIN_ONE_MINUS_E):
        raise ValueError(
            f"state: kepler_propagate needs an elliptic orbit with e < 1 - {MIN_ONE_MINUS_E:g} "
            f"(got e = {float(np.max(el.e))!r}); propagate() integrates any conic"
        )
    mu = finite_scalar("mu", mu)
    n = np.sqrt(mu / np.asarray(el.a) ** 3)
    m = true_to_mean(el.nu, el.e) + n * np.asarray(dt, dtype=np.float64)
    r, v = coe_to_rv(el.p, el.e, el.i, el.raan, el.argp, mean_to_true(m, el.e), mu)
    return np.concatenate([r, v], axis=-1)


__all__ = ["MIN_ONE_MINUS_E", "kepler_propagate"]
