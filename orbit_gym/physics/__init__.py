"""orbit_gym.physics: LEO orbital mechanics in SI units (numpy + numba; no gym, no torch).

The public API: constants, rv <-> elements, anomalies,
frames, time (`gmst`), geodesy (`eci_to_ecef`, `geodetic`), the Sun and the
Moon, the Earth's shadow, the space-weather history, atmospheres (layer
tables and `NRLMSISTable`, NRLMSIS 2.1 at table cost),
J2's secular rates (`j2_secular_rates`, `sun_synchronous_inclination`),
`ForceModel` (J2..J6, drag, Sun, Moon, radiation pressure) and `propagate` (which raises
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
from .constants import G0, J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH, ZONALS_EGM96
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
    sma_from_period,
    specific_energy,
    vis_viva_speed,
)
from .ephemeris import AU, MU_MOON, MU_SUN, moon_position, sun_position
from .frames import local_orbital_matrix, lvlh_matrix, rot313, rtn_matrix
from .geodesy import ecef_to_eci, eci_to_ecef, geodetic
from .kepler import kepler_propagate
from .nrlmsis import NRLMSISTable
from .propagator import DEFAULT_STEPS, ForceModel, ReentryError, propagate
from .secular import CRITICAL_INCLINATION, TROPICAL_YEAR_S, j2_secular_rates, sun_synchronous_inclination
from .shadow import shadow_fraction
from .space_weather import space_weather
from .time import gmst, seconds_since_j2000

__all__ = [
    "AU",
    "CRITICAL_INCLINATION",
    "DEFAULT_STEPS",
    "G0",
    "J2_EARTH",
    "MU_EARTH",
    "MU_MOON",
    "MU_SUN",
    "OMEGA_EARTH",
    "R_EARTH",
    "TROPICAL_YEAR_S",
    "VALLADO_TABLE",
    "ZONALS_EGM96",
    "Atmosphere",
    "Exponential",
    "ForceModel",
    "NRLMSISTable",
    "OrbitalElements",
    "PiecewiseExponential",
    "ReentryError",
    "angular_momentum",
    "apoapsis_radius",
    "coe_to_rv",
    "eccentric_to_mean",
    "eccentric_to_true",
    "eccentricity_vector",
    "ecef_to_eci",
    "eci_to_ecef",
    "energy_from_sma",
    "escape_speed",
    "geodetic",
    "gmst",
    "inclination_type",
    "j2_secular_rates",
    "kepler_propagate",
    "local_orbital_matrix",
    "lvlh_matrix",
    "mean_to_eccentric",
    "mean_to_true",
    "moon_position",
    "orbit_type",
    "periapsis_radius",
    "perifocal_matrix",
    "period",
    "propagate",
    "rot313",
    "rtn_matrix",
    "rv_to_coe",
    "seconds_since_j2000",
    "semi_major_axis",
    "semi_minor_axis",
    "shadow_fraction",
    "sma_from_period",
    "space_weather",
    "specific_energy",
    "sun_position",
    "sun_synchronous_inclination",
    "true_to_eccentric",
    "true_to_mean",
    "vis_viva_speed",
]
