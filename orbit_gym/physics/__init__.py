"""orbit_gym.physics: LEO orbital mechanics in SI units (numpy + numba; no gym, no torch).

The public API: constants, rv <-> elements, anomalies,
frames, atmospheres, `ForceModel` and `propagate` (which raises
`ReentryError` below its floor; `limits` holds where a fixed step stops
describing the physics).
"""

from __future__ import annotations

from .anomalies import (
    eccentric_to_mean,
    eccentric_to_true,
    mean_to_eccentric,
    mean_to_true,
    true_to_eccentric,
    true_to_mean,
)
from .atmosphere import VALLADO_TABLE, Atmosphere, Exponential, PiecewiseExponential
from .constants import G0, J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH
from .elements import (
    OrbitalElements,
    angular_momentum,
    apoapsis_radius,
    coe_to_rv,
    eccentricity_vector,
    energy_from_sma,
    escape_speed,
    inclination_type,
    orbit_type,
    periapsis_radius,
    perifocal_matrix,
    period,
    rv_to_coe,
    semi_major_axis,
    semi_minor_axis,
    specific_energy,
    vis_viva_speed,
)
from .frames import local_orbital_matrix, lvlh_matrix, rot313, rtn_matrix
from .kepler import kepler_propagate
from .propagator import DEFAULT_STEPS, ForceModel, ReentryError, propagate

__all__ = [
    "DEFAULT_STEPS",
    "G0",
    "J2_EARTH",
    "MU_EARTH",
    "OMEGA_EARTH",
    "R_EARTH",
    "VALLADO_TABLE",
    "Atmosphere",
    "Exponential",
    "ForceModel",
    "OrbitalElements",
    "PiecewiseExponential",
    "ReentryError",
    "angular_momentum",
    "apoapsis_radius",
    "coe_to_rv",
    "eccentric_to_mean",
    "eccentric_to_true",
    "eccentricity_vector",
    "energy_from_sma",
    "escape_speed",
    "inclination_type",
    "kepler_propagate",
    "local_orbital_matrix",
    "lvlh_matrix",
    "mean_to_eccentric",
    "mean_to_true",
    "orbit_type",
    "periapsis_radius",
    "perifocal_matrix",
    "period",
    "propagate",
    "rot313",
    "rtn_matrix",
    "rv_to_coe",
    "semi_major_axis",
    "semi_minor_axis",
    "specific_energy",
    "true_to_eccentric",
    "true_to_mean",
    "vis_viva_speed",
]
