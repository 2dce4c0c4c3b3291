"""Per-episode randomisation of OrbitKeep: drawn from a generator given by the env (its np_random)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics._validation import finite_scalar

from .config import OrbitKeepConfig
from .kernel import D_ARG_LAT, D_ARGP, D_ECC, D_OFFSET, D_RAAN, D_RHO, N_DRAWS

RESET_OPTIONS = {
    "density_scale": D_RHO,
    "sma_offset_m": D_OFFSET,
    "argument_of_latitude_rad": D_ARG_LAT,
    "raan_rad": D_RAAN,
    "eccentricity": D_ECC,
    "argp_rad": D_ARGP,
}
"""`reset(options=...)` keys that pin a scenario value (units in the names), and their slot."""


def draw_scenario(
    rng: np.random.Generator, config: OrbitKeepConfig, options: Mapping[str, Any] | None = None
) -> NDArray[np.float64]:
    """Scenario draws (indices `kernel.D_*`) for one episode.

    Every value is drawn, in a fixed order, even when `options` pins it, so
    pinning one value leaves the others as they would have been.
    """
    lo, hi = config.density_scale_range
    u = rng.random(N_DRAWS)  # one call: a reset costs microseconds, and each generator call ~1 us
    draws = np.empty(N_DRAWS)
    draws[D_RHO] = lo * (hi / lo) ** u[0]  # log-uniform in [lo, hi]
    draws[D_OFFSET] = (2.0 * u[1] - 1.0) * config.initial_offset_fraction * config.band_m
    draws[D_ECC] = u[2] * config.eccentricity_max
    phase = 2.0 * math.pi if config.randomize_phase else 0.0
    draws[D_ARG_LAT] = phase * u[3]
    draws[D_RAAN] = phase * u[4]
    draws[D_ARGP] = phase * u[5]
    for key, value in (options or {}).items():
        if key not in RESET_OPTIONS:
            raise ValueError(f"options: unknown key {key!r}; valid: {', '.join(RESET_OPTIONS)}")
        draws[RESET_OPTIONS[key]] = _check_option(key, value, config)
    return draws


def _check_option(key: str, value: Any, config: OrbitKeepConfig) -> float:
    x = finite_scalar(f"options[{key!r}]", value)
    if key == "density_scale" and x <= 0.0:
        raise ValueError(f"options['density_scale']: must be > 0 (got {value!r})")
    if key == "eccentricity" and not 0.0 <= x < 0.05:
        raise ValueError(f"options['eccentricity']: must be in [0, 0.05) (got {value!r})")
    box = config.box_multiple * config.band_m
    if key == "sma_offset_m" and abs(x) >= box:
        raise ValueError(f"options['sma_offset_m']: must be inside the outer box, |offset| < {box:g} m (got {value!r})")
    return x
