"""Packing a validated scenario into the float vector the kernels read (layout.C_*)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics import G0, J2_EARTH, MU_EARTH, R_EARTH, ForceModel, NRLMSISTable, PiecewiseExponential
from orbit_gym.physics.atmosphere import floored_table
from orbit_gym.physics.forces import P_J2, P_OMEGA
from orbit_gym.physics.integrators import METHODS
from orbit_gym.physics.model_error import hourly_correlation
from orbit_gym.physics.nrlmsis import MODES, daily_indices
from orbit_gym.physics.space_weather import history

from .config import OrbitKeepConfig, SlotKeepConfig
from .layout import (
    C_A_TARGET,
    C_ATM_MODE,
    C_BAND,
    C_BATTERY_J,
    C_BATTERY_MIN_J,
    C_BOX,
    C_BUS_W,
    C_CDA,
    C_CHARGE_W,
    C_DRY,
    C_DT,
    C_DV_SCALE,
    C_E_SCALE,
    C_EPHEMERIS,
    C_ERR_BIAS,
    C_ERR_PHI,
    C_ERR_QUIET,
    C_ERR_STORM,
    C_FIRST_DAY,
    C_FMAX,
    C_FORECAST,
    C_GEODETIC,
    C_HORIZON,
    C_INC,
    C_J2,
    C_METHOD,
    C_MIN_THROTTLE,
    C_MU,
    C_NAV_R,
    C_NAV_V,
    C_NSUB,
    C_OBSERVE_SPACECRAFT,
    C_OMEGA,
    C_OUT_MAX,
    C_OUT_MIN,
    C_OUT_RATE,
    C_PARAMS,
    C_POINTING,
    C_PROP0,
    C_R_FLOOR,
    C_RATE_SCALE,
    C_RE,
    C_SLOT_RATE_SCALE,
    C_SMA_OBS_MAX,
    C_SOLAR_W,
    C_TASK,
    C_THRUSTER_W,
    C_VE,
    C_W_IN,
    C_W_PROP,
    C_W_TERM,
    C_W_TRACK,
    C_WET,
    C_WINDOW,
    C_WINDOW_BOX,
    ECC_SCALE,
    N_CFG,
    TASK_SLOT,
)

WH = 3600.0
"""joules in a watt-hour"""


def force_model(config: OrbitKeepConfig) -> ForceModel:
    """The ForceModel of a scenario (the epoch is a placeholder: each episode's dates fill the time window)."""
    calendar = config.start_date_range is not None
    if config.atmosphere == "nrlmsis":
        atmosphere: object = NRLMSISTable(mode=config.atmosphere_mode)
    else:
        atmosphere = PiecewiseExponential()  # the kernels read the scenario's own (floored) table
    dry = config.wet_mass_kg - config.propellant_kg
    return ForceModel(
        j2=J2_EARTH if config.j2 else 0.0,
        atmosphere=atmosphere if config.drag else None,  # type: ignore[arg-type]
        ballistic_coefficient=config.drag_coefficient * config.drag_area_m2 / dry if config.drag else 0.0,
        rotating_atmosphere=config.rotating_atmosphere,
        epoch=history().first_day.isoformat() if calendar else None,
        zonal_degree=config.zonal_degree if config.j2 else 2,
        sun=config.third_bodies,
        moon=config.third_bodies,
        srp_area_to_mass=config.srp_area_m2 / dry,
        geodetic_height=config.geodetic_height,
    )


def pack_config(
    config: OrbitKeepConfig, task: int, observe_spacecraft: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(cfg, atmosphere table, daily space-weather indices) for the kernels, from a validated config."""
    a_target = R_EARTH + config.target_altitude_km * 1e3
    # Below the re-entry floor (where the episode ends) the air is held at its floor density, so the
    # substep that crosses the floor stays finite (orbit_gym.physics.limits).
    table = floored_table(config.density_table(), config.reentry_altitude_km * 1e3)
    f_max, wet = config.max_thrust_n, config.wet_mass_kg
    dt = config.decision_interval_s
    fm = force_model(config)
    cfg = np.zeros(N_CFG)
    cfg[C_PARAMS:] = fm.params
    cfg[C_MU] = MU_EARTH
    cfg[C_RE] = R_EARTH
    cfg[C_J2] = fm.params[P_J2]
    cfg[C_OMEGA] = fm.params[P_OMEGA]
    cfg[C_CDA] = config.drag_coefficient * config.drag_area_m2 if config.drag else 0.0
    cfg[C_DRY] = wet - config.propellant_kg
    cfg[C_PROP0] = config.propellant_kg
    cfg[C_GEODETIC] = 1.0 if config.geodetic_height else 0.0
    cfg[C_FMAX] = f_max
    cfg[C_VE] = config.isp_s * G0
    cfg[C_WET] = wet
    cfg[C_A_TARGET] = a_target
    cfg[C_INC] = math.radians(config.target_inclination_deg)
    cfg[C_BAND] = config.band_m
    cfg[C_BOX] = config.box_multiple * config.band_m
    cfg[C_R_FLOOR] = R_EARTH + config.reentry_altitude_km * 1e3
    cfg[C_DT] = dt
    cfg[C_NSUB] = config.substeps
    cfg[C_METHOD] = METHODS[config.integrator]
    cfg[C_HORIZON] = horizon_steps(config) * dt
    cfg[C_W_IN] = config.reward_in_band
    cfg[C_W_TRACK] = config.reward_tracking
    cfg[C_W_PROP] = config.reward_propellant
    cfg[C_W_TERM] = config.terminal_penalty
    cfg[C_DV_SCALE] = f_max / wet * dt  # delta-v of one step at full thrust [m/s]
    # sma change of one step at full along-track thrust, Gauss: da/dt = 2 a^2 v T / mu [m]
    cfg[C_RATE_SCALE] = 2.0 * (f_max / wet) * math.sqrt(a_target**3 / MU_EARTH) * dt
    cfg[C_E_SCALE] = ECC_SCALE
    cfg[C_SMA_OBS_MAX] = config.box_multiple + 1.0
    cfg[C_TASK] = task
    cfg[C_EPHEMERIS] = 1.0 if config.start_date_range is not None else 0.0
    cfg[C_FIRST_DAY] = history().first_day_s
    cfg[C_NAV_R] = config.nav_position_sigma_m
    cfg[C_NAV_V] = config.nav_velocity_sigma_mps
    cfg[C_POINTING] = math.radians(config.pointing_sigma_deg)
    cfg[C_MIN_THROTTLE] = config.min_throttle
    cfg[C_SOLAR_W] = config.solar_power_w
    cfg[C_BUS_W] = config.bus_power_w
    cfg[C_THRUSTER_W] = thruster_power_w(config)
    cfg[C_BATTERY_J] = config.battery_capacity_wh * WH
    cfg[C_BATTERY_MIN_J] = config.battery_reserve_fraction * config.battery_capacity_wh * WH
    cfg[C_CHARGE_W] = config.battery_charge_w
    cfg[C_OUT_RATE] = config.outage_rate_per_day / 86400.0
    cfg[C_OUT_MIN] = config.outage_hours[0] * 3600.0
    cfg[C_OUT_MAX] = config.outage_hours[1] * 3600.0
    cfg[C_OBSERVE_SPACECRAFT] = 1.0 if observe_spacecraft else 0.0
    cfg[C_ATM_MODE] = MODES[config.atmosphere_mode]
    cfg[C_ERR_QUIET] = config.density_error_quiet
    cfg[C_ERR_STORM] = config.density_error_storm
    cfg[C_ERR_BIAS] = config.density_error_storm_bias
    cfg[C_ERR_PHI] = hourly_correlation(config.density_error_hours)
    if config.forecast and not observe_spacecraft:
        raise ValueError("forecast: the forecast entries follow the spacecraft's own; this task does not observe them")
    cfg[C_FORECAST] = 1.0 if config.forecast else 0.0
    if isinstance(config, SlotKeepConfig):
        cfg[C_WINDOW] = config.window_m
        cfg[C_WINDOW_BOX] = config.window_box_multiple * config.window_m
        cfg[C_SLOT_RATE_SCALE] = 1.5 * math.sqrt(MU_EARTH / a_target**3) * config.band_m * dt
    elif task == TASK_SLOT:
        raise ValueError("the slot task needs a SlotKeepConfig")
    return cfg, table, daily_indices()


def thruster_power_w(config: OrbitKeepConfig) -> float:
    """Thruster input power at full thrust [W]: jet power F v_e / 2 over the efficiency."""
    return config.max_thrust_n * config.isp_s * G0 / 2.0 / config.thruster_efficiency


def horizon_steps(config: OrbitKeepConfig) -> int:
    """Decision steps of an episode: episode_days of decision_interval_s, the one source of the horizon."""
    return max(1, round(config.episode_days * 86400.0 / config.decision_interval_s))
