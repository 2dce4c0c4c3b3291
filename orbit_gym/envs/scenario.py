"""Per-episode randomisation of OrbitKeep: drawn from a generator given by the env (its np_random).

`check_options` validates `reset(options=...)` completely before anything is
drawn or re-seeded, so a rejected reset leaves the env (and its random
stream) exactly as it was.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics import R_EARTH
from orbit_gym.physics.time import seconds_since_j2000

from .config import (
    ECCENTRICITY_LIMIT,
    SCALE_RANGE,
    OrbitKeepConfig,
    SlotKeepConfig,
    check_start_date,
    real_number,
    start_days,
)
from .layout import (
    D_ARG_LAT,
    D_ARGP,
    D_CHARGE,
    D_ECC,
    D_EPOCH,
    D_KEY,
    D_OFFSET,
    D_RAAN,
    D_RHO,
    D_SLOT,
    D_THRUST_SCALE,
    N_DRAWS,
)
from .noise import KEY_LIMIT

N_BASE_DRAWS = 6
"""the ideal task's draws of a reset (density scale, offset, eccentricity, three phases)"""

THRUST_SCALE_LIMIT = 0.25
"""the hidden thrust calibration factor is drawn within 1 +- this (a 3-sigma bound at the largest sigma)"""

RESET_OPTIONS = {
    "density_scale": D_RHO,
    "sma_offset_m": D_OFFSET,
    "argument_of_latitude_rad": D_ARG_LAT,
    "raan_rad": D_RAAN,
    "eccentricity": D_ECC,
    "argp_rad": D_ARGP,
    "start_date": D_EPOCH,
    "thrust_scale": D_THRUST_SCALE,
    "battery_charge_fraction": D_CHARGE,
    "slot_offset_m": D_SLOT,
}
"""`reset(options=...)` keys that pin a scenario value (units in the names), and their slot."""

Pinned = dict[int, float]
"""Validated reset options: draw slot -> value."""


def check_options(config: OrbitKeepConfig, options: Any, ignore: tuple[str, ...] = ()) -> Pinned:
    """The scenario values `options` pins, checked; ValueError naming the option otherwise.

    `options` is None or a mapping of `RESET_OPTIONS` keys (keys in `ignore`
    are left to the caller, e.g. the vector env's "reset_mask").
    """
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(f"options: must be a dict or None (got {type(options).__name__})")
    pinned: Pinned = {}
    for key, value in options.items():
        if key in ignore:
            continue
        valid = valid_options(config)
        if key not in valid:
            raise ValueError(f"options: unknown key {key!r}; valid here: {', '.join(valid)}")
        pinned[RESET_OPTIONS[key]] = _check_option(key, value, config)
    if D_ECC in pinned:
        # Perigee above the floor: against the pinned offset, or the lowest one a reset can draw.
        offset = pinned.get(D_OFFSET, -config.initial_offset_fraction * config.band_m)
        a = R_EARTH + config.target_altitude_km * 1e3 + offset
        e_limit = 1.0 - (R_EARTH + config.reentry_altitude_km * 1e3) / a
        if not pinned[D_ECC] < e_limit:
            raise ValueError(
                f"options['eccentricity']: must be below {e_limit:.6g} here, where the perigee a (1 - e) of "
                f"the start orbit reaches reentry_altitude_km (got {pinned[D_ECC]!r})"
            )
    return pinned


def valid_options(config: OrbitKeepConfig) -> list[str]:
    """The `reset(options=...)` keys a scenario takes (a calendar, a battery, a slot add their own)."""
    keys = list(RESET_OPTIONS)[:6]
    if config.start_date_range is not None:
        keys.append("start_date")
    keys.append("thrust_scale")
    if config.solar_power_w > 0.0:
        keys.append("battery_charge_fraction")
    if isinstance(config, SlotKeepConfig):
        keys.append("slot_offset_m")
    return keys


def draw_scenario(rng: np.random.Generator, config: OrbitKeepConfig, pinned: Pinned) -> NDArray[np.float64]:
    """Scenario draws (indices `kernel.D_*`) for one episode, with the `pinned` values of `check_options`.

    Every value is drawn, in a fixed order, even when pinned, so pinning one
    value leaves the others as they would have been.
    """
    lo, hi = config.density_scale_range
    u = rng.random(N_BASE_DRAWS)  # one call: a reset costs microseconds, and each generator call ~1 us
    draws = np.empty(N_DRAWS)
    draws[D_RHO] = lo * (hi / lo) ** u[0]  # log-uniform in [lo, hi]
    draws[D_OFFSET] = (2.0 * u[1] - 1.0) * config.initial_offset_fraction * config.band_m
    draws[D_ECC] = u[2] * config.eccentricity_max
    phase = 2.0 * math.pi if config.randomize_phase else 0.0
    draws[D_ARG_LAT] = phase * u[3]
    draws[D_RAAN] = phase * u[4]
    draws[D_ARGP] = phase * u[5]
    draws[D_EPOCH] = 0.0
    draws[D_THRUST_SCALE] = 1.0
    draws[D_KEY] = 0.0
    draws[D_SLOT] = 0.0
    draws[D_CHARGE] = 1.0
    if config.stochastic_spacecraft:  # the ideal task's stream stays its six numbers a reset
        v = rng.random(3)
        if config.start_date_range is not None:
            days = start_days(config.start_date_range, config.start_f107a_min_sfu)
            draws[D_EPOCH] = days[min(int(v[0] * days.size), days.size - 1)]
        lo, hi = config.initial_charge_range
        draws[D_CHARGE] = lo + (hi - lo) * v[1]
        if isinstance(config, SlotKeepConfig):
            draws[D_SLOT] = (2.0 * v[2] - 1.0) * config.initial_slot_offset_fraction * config.window_m
        bias = config.thrust_scale_sigma * float(rng.standard_normal())
        draws[D_THRUST_SCALE] = 1.0 + min(max(bias, -THRUST_SCALE_LIMIT), THRUST_SCALE_LIMIT)
        draws[D_KEY] = float(rng.integers(0, KEY_LIMIT))
    for slot, value in pinned.items():
        draws[slot] = value
    return draws


def _check_option(key: str, value: Any, config: OrbitKeepConfig) -> float:
    name = f"options[{key!r}]"
    if key == "start_date":
        return seconds_since_j2000(check_start_date(name, value, config.episode_days).isoformat())
    x = real_number(name, value)
    if key == "thrust_scale" and not 1.0 - THRUST_SCALE_LIMIT <= x <= 1.0 + THRUST_SCALE_LIMIT:
        raise ValueError(f"{name}: must be in [{1 - THRUST_SCALE_LIMIT:g}, {1 + THRUST_SCALE_LIMIT:g}] (got {value!r})")
    if key == "battery_charge_fraction" and not 0.0 <= x <= 1.0:
        raise ValueError(f"{name}: must be in [0, 1] (got {value!r})")
    if key == "slot_offset_m" and isinstance(config, SlotKeepConfig):
        wbox = config.window_box_multiple * config.window_m
        if abs(x) >= wbox:
            raise ValueError(f"{name}: must be inside the window box, |offset| < {wbox:g} m (got {value!r})")
    if key == "density_scale" and not SCALE_RANGE.low <= x <= SCALE_RANGE.high:
        raise ValueError(f"{name}: must be in {SCALE_RANGE.text()} (got {value!r})")
    if key == "eccentricity" and not 0.0 <= x < ECCENTRICITY_LIMIT:
        raise ValueError(f"{name}: must be in [0, {ECCENTRICITY_LIMIT}) (got {value!r})")
    box = config.box_multiple * config.band_m
    if key == "sma_offset_m" and abs(x) >= box:
        raise ValueError(f"{name}: must be inside the outer box, |offset| < {box:g} m (got {value!r})")
    if key.endswith("_rad") and abs(x) > 1e6:
        raise ValueError(f"{name}: must be an angle in [-1e6, 1e6] rad (got {value!r})")
    return x
