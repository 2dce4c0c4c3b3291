"""The density model's error as a process: truth = NRLMSIS x exp(x(t)), time-correlated, wider in storms.

An empirical model misses the measured thermosphere by a factor that is
correlated over hours to days and grows with geomagnetic activity:

- quiet times: ~10-20 % (1 sigma) for NRLMSIS-class models against
  accelerometer-derived densities (Emmert 2015, "Thermospheric mass density:
  A review", Adv. Space Res. 56:773-824, Sec. 6; Bruinsma et al. 2018, DTM2013
  and NRLMSISE-00 against CHAMP/GRACE/GOCE, Space Weather 16);
- storms: the models under-respond. Measured against GRACE-FO-A
  accelerometer densities at 480-505 km through the May 2024 superstorm (this
  project's check, in the docs' "Storms" page), the density rose ~8x from the
  quiet baseline to the peak while NRLMSIS 2.1 rose ~2.5-3x: the ratio
  truth / model grew by ~2.8x (ln 2.8 = 1.03) at the peak (3-hourly ap 400).

The process (one per episode, hourly, `error_step`): a unit
Ornstein-Uhlenbeck variable z with correlation time tau (z_k = phi z_{k-1} +
sqrt(1 - phi^2) eps_k, phi = exp(-1 h / tau)), scaled by the activity a (the
storm-time weighted ap, `nrlmsis.storm_activity`):

    x = mu(a) + sigma(a) z,   w = min(a / AP_STORM, 1),
    sigma(a) = sigma_quiet + (sigma_storm - sigma_quiet) w,   mu(a) = bias_storm w,

so that at a fixed activity x is normal with mean mu(a) and standard
deviation sigma(a) (the test measures it). The tasks keep their hidden
per-episode scale (`density_scale_range`) on top: the model's bias over an
episode, against this process's hours-to-days variation.
"""

from __future__ import annotations

import math

from numba import njit

AP_STORM = 200.0
"""activity [ap] at and above which the storm-time spread and bias apply in full"""
SIGMA_QUIET = 0.10
"""standard deviation of ln(truth / model) at quiet activity [-], hours to days (the per-episode scale carries
the slower part; together ~0.16, Emmert 2015's 10-20 %)"""
SIGMA_STORM = 0.35
"""standard deviation of ln(truth / model) at AP_STORM and above [-]"""
BIAS_STORM = 0.7
"""mean of ln(truth / model) at AP_STORM and above [-]: the models' under-response (ln 2.8 = 1.03 at the May 2024
peak, ap 400; a moderate share of it at ap 200, where the storm-time density is itself ~2x quiet)"""
TAU_HOURS = 12.0
"""correlation time of the error [h]: storms' errors last hours, quiet-time ones days"""


@njit(cache=True, error_model="numpy", inline="always")
def error_moments(activity: float, sigma_quiet: float, sigma_storm: float, bias_storm: float) -> tuple[float, float]:
    """(mean, standard deviation) of ln(truth / model) at activity `activity` [ap]."""
    w = min(max(activity / AP_STORM, 0.0), 1.0)
    return bias_storm * w, sigma_quiet + (sigma_storm - sigma_quiet) * w


@njit(cache=True, error_model="numpy", inline="always")
def error_step(z_prev: float, eps: float, phi: float, fresh: bool) -> float:
    """The next unit OU value from `z_prev` and a standard normal `eps`; `fresh`: a stationary start (z = eps)."""
    if fresh:
        return eps
    return phi * z_prev + math.sqrt(1.0 - phi * phi) * eps


def hourly_correlation(tau_hours: float) -> float:
    """phi of hourly samples for correlation time `tau_hours` [h] (0: no correlation)."""
    return math.exp(-1.0 / tau_hours) if tau_hours > 0.0 else 0.0


__all__ = [
    "AP_STORM",
    "BIAS_STORM",
    "SIGMA_QUIET",
    "SIGMA_STORM",
    "TAU_HOURS",
    "error_moments",
    "error_step",
    "hourly_correlation",
]
