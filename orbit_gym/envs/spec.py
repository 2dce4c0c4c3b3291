"""What the env classes need to know of a task: its config, kernel task, observation and info keys."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics.nrlmsis import fit_arrays

from . import sensors
from .config import OrbitKeepConfig, RealisticConfig, RealisticV1Config, SlotKeepConfig, SlotKeepV1Config
from .kernel import machinery
from .layout import (
    I_ALT,
    I_AVAILABLE,
    I_BATTERY,
    I_DENSITY,
    I_DRAG_DV,
    I_DV,
    I_ECC,
    I_IN_BAND,
    I_IN_WINDOW,
    I_MODEL_ERROR,
    I_PROP,
    I_R_IN,
    I_R_PROP,
    I_R_TERM,
    I_R_TRACK,
    I_RHO,
    I_SLOT,
    I_SMA,
    I_STEP_DV,
    I_SUNLIT,
    I_TIME,
    TASK_BAND,
    TASK_SLOT,
)
from .pack import horizon_steps, pack_config
from .spacecraft import window_shape
from .tasks import band, slot

CONTRACT = (
    ("sma_error_m", I_SMA),
    ("altitude_m", I_ALT),
    ("in_band", I_IN_BAND),
    ("delta_v_mps", I_DV),
    ("drag_delta_v_mps", I_DRAG_DV),
    ("propellant_kg", I_PROP),
    ("sim_time_s", I_TIME),
)
COMMON = (("step_delta_v_mps", I_STEP_DV), ("density_scale", I_RHO), ("eccentricity", I_ECC))
SPACECRAFT = (
    ("sunlit", I_SUNLIT),
    ("density_kg_m3", I_DENSITY),
    ("battery_wh", I_BATTERY),
    ("thruster_available", I_AVAILABLE),
)
BAND_REWARDS = (
    ("reward_in_band", I_R_IN),
    ("reward_tracking", I_R_TRACK),
    ("reward_propellant", I_R_PROP),
    ("reward_terminal", I_R_TERM),
)
SLOT_REWARDS = (
    ("reward_in_window", I_R_IN),
    ("reward_tracking", I_R_TRACK),
    ("reward_propellant", I_R_PROP),
    ("reward_terminal", I_R_TERM),
)
BOOL_KEYS = frozenset({"in_band", "in_window"})


@dataclass(frozen=True)
class TaskSpec:
    """One task: its id, scenario class, kernel task, whether it observes the spacecraft, its info keys."""

    env_id: str
    config_class: type[OrbitKeepConfig]
    task: int
    observe_spacecraft: bool
    info: tuple[tuple[str, int], ...]

    @property
    def info_keys(self) -> tuple[str, ...]:
        return tuple(k for k, _ in self.info)

    @property
    def reward_keys(self) -> tuple[str, ...]:
        return tuple(k for k in self.info_keys if k.startswith("reward_"))

    @property
    def info_index(self) -> NDArray[np.int64] | slice:
        """Where the info keys sit in the kernel's info row: a slice when they are contiguous (a cheap read)."""
        index = [i for _, i in self.info]
        if index == list(range(index[0], index[0] + len(index))):
            return slice(index[0], index[0] + len(index))
        return np.array(index, dtype=np.int64)

    def pack(self, config: OrbitKeepConfig) -> Packed:
        cfg, table, daily = pack_config(config, self.task, self.observe_spacecraft)
        w_by_time, ao_shape = fit_arrays(config.atmosphere_mode)
        low, high = (band.bounds if self.task == TASK_BAND else slot.bounds)(cfg)
        if self.observe_spacecraft:
            low, high = low + list(sensors.SPACECRAFT_LOW), high + list(sensors.SPACECRAFT_HIGH)
        if config.forecast:
            low, high = low + list(sensors.FORECAST_LOW), high + list(sensors.FORECAST_HIGH)
        msis = config.atmosphere == "nrlmsis"
        return Packed(
            cfg,
            table,
            daily,
            w_by_time,
            ao_shape,
            window_shape(config.start_date_range is not None, msis),
            np.array(low, dtype=np.float32),
            np.array(high, dtype=np.float32),
            horizon_steps(config),
            machinery(cfg),
        )


@dataclass(frozen=True)
class Packed:
    """A scenario packed for the kernels: cfg, layer table, space weather, NRLMSIS fit, window and obs shapes."""

    cfg: NDArray[np.float64]
    table: NDArray[np.float64]
    daily: NDArray[np.float64]
    w_by_time: NDArray[np.float64]
    ao_shape: NDArray[np.float64]
    window: tuple[int, int]
    obs_low: NDArray[np.float32]
    obs_high: NDArray[np.float32]
    horizon: int
    """episode length in decision steps: the env truncates there"""
    full: bool | None
    """the kernels' last argument, `kernel.machinery(cfg)`: None compiles the ideal task without the rest"""

    @property
    def n_obs(self) -> int:
        return int(self.obs_low.size)


ORBIT_KEEP = TaskSpec("OrbitKeep-v0", OrbitKeepConfig, TASK_BAND, False, CONTRACT + BAND_REWARDS + COMMON)
ORBIT_KEEP_REALISTIC = TaskSpec(
    "OrbitKeepRealistic-v0", RealisticConfig, TASK_BAND, True, CONTRACT + BAND_REWARDS + COMMON + SPACECRAFT
)
SLOT_KEEP = TaskSpec(
    "SlotKeep-v0",
    SlotKeepConfig,
    TASK_SLOT,
    True,
    (*CONTRACT, *SLOT_REWARDS, *COMMON, *SPACECRAFT, ("slot_error_m", I_SLOT), ("in_window", I_IN_WINDOW)),
)
STORMS = (("density_model_error", I_MODEL_ERROR),)
"""the -v1 tasks' extra info key: truth density / NRLMSIS density at the spacecraft"""
ORBIT_KEEP_REALISTIC_V1 = TaskSpec(
    "OrbitKeepRealistic-v1", RealisticV1Config, TASK_BAND, True, ORBIT_KEEP_REALISTIC.info + STORMS
)
SLOT_KEEP_V1 = TaskSpec("SlotKeep-v1", SlotKeepV1Config, TASK_SLOT, True, SLOT_KEEP.info + STORMS)
