"""The filter and the pulse modulator the memory-carrying laws share (`KalmanFeedback`, `MPC`).

Both work on a state array (n, k) whose first six columns are `FILTER_COLUMNS`:
the estimate of the sma error e [band] and of drag's change of it per step r
[band/step], their covariance P00, P01, P11, and the pulse accumulator.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FILTER_COLUMNS = 6
"""e, r, P00, P01, P11, pulse accumulator"""
RATE_PRIOR = 0.05
"""1-sigma of drag's per-step change at the start [band/step]: up to ~0.1 band a step is plausible"""


def filter_start(sma_error: NDArray[np.float32], sigma: float, n_columns: int) -> NDArray[np.float64]:
    """A fresh state (n, n_columns): the estimate starts at the first observation with the navigation variance."""
    s = np.zeros((sma_error.shape[0], n_columns))
    s[:, 0] = sma_error
    s[:, 2] = sigma**2 + 1e-6
    s[:, 4] = RATE_PRIOR**2
    return s


def filter_update(
    s: NDArray[np.float64],
    measured: NDArray[np.float32],
    thrust: NDArray[np.float32],
    band_per_step: float,
    sigma: float,
    rate_noise: float,
) -> None:
    """One Kalman step of the constant-rate model, in place on s[:, :5].

    Model (Kalman 1960; Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to Tracking and
    Navigation*, 2001, Sec. 6.3): e' = e + r + b u, r' = r + w, w ~ N(0, rate_noise^2), measured e + v,
    v ~ N(0, sigma^2); u is the along-track thrust the observation says was applied in the last step
    [fraction of the maximum], b = `band_per_step` [band per full-thrust step]. Units: band, steps.
    """
    e, r, p00, p01, p11 = s[:, 0], s[:, 1], s[:, 2], s[:, 3], s[:, 4]
    e = e + r + band_per_step * thrust
    p00, p01, p11 = p00 + 2.0 * p01 + p11, p01 + p11, p11 + rate_noise**2
    k0 = p00 / (p00 + sigma**2 + 1e-12)
    k1 = p01 / (p00 + sigma**2 + 1e-12)
    innovation = measured - e
    s[:, 0] = e + k0 * innovation
    s[:, 1] = r + k1 * innovation
    s[:, 2], s[:, 3], s[:, 4] = (1.0 - k0) * p00, (1.0 - k0) * p01, p11 - k1 * p01


def pulses(s: NDArray[np.float64], want: NDArray[np.float64], min_throttle: float) -> NDArray[np.float64]:
    """Along-track commands for a thruster that cannot run below `min_throttle` (error diffusion).

    The requested thrust `want` [fraction of the maximum, per step] accumulates in s[:, 5]; once it reaches
    the minimum throttle a pulse of max(want, min_throttle) fires and is taken off. Over many steps the
    pulses deliver what was asked (the delta-sigma modulation of power electronics). 0: continuous.
    """
    if min_throttle <= 0.0:
        return want
    s[:, 5] += want
    fire = s[:, 5] >= min_throttle
    along = np.where(fire, np.maximum(want, min_throttle), 0.0)
    s[:, 5] = np.where(fire, s[:, 5] - along, s[:, 5])
    return along


__all__ = ["FILTER_COLUMNS", "RATE_PRIOR", "filter_start", "filter_update", "pulses"]
