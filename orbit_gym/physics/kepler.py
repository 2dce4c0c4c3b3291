"""Exact two-body (Keplerian) propagation of elliptic orbits: the reference for the integrators."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import finite_scalar
from .anomalies import mean_to_true, true_to_mean
from .constants import MU_EARTH
from .elements import coe_to_rv, rv_to_coe


def kepler_propagate(state: Any, dt: Any, mu: float = MU_EARTH) -> NDArray[np.float64]:
    """State (..., 6) [m, m/s] after `dt` [s] on its unperturbed elliptic orbit.

    Advances the mean anomaly by n dt, n = sqrt(mu / a^3) (Kepler's equation,
    Vallado Algorithm 6 in classical elements). `dt` broadcasts against the
    states' leading shape. Raises ValueError for open orbits (e >= 1).
    """
    s = np.asarray(state, dtype=np.float64)
    el = rv_to_coe(s[..., :3], s[..., 3:], mu)
    if np.any(np.asarray(el.e) >= 1.0):
        raise ValueError("state: kepler_propagate needs an elliptic orbit (e < 1)")
    mu = finite_scalar("mu", mu)
    n = np.sqrt(mu / np.asarray(el.a) ** 3)
    m = true_to_mean(el.nu, el.e) + n * np.asarray(dt, dtype=np.float64)
    r, v = coe_to_rv(el.p, el.e, el.i, el.raan, el.argp, mean_to_true(m, el.e), mu)
    return np.concatenate([r, v], axis=-1)


__all__ = ["kepler_propagate"]
