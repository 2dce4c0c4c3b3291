"""OrbitKeepConfig: every physical and task parameter of OrbitKeep-v0, with its unit and default."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from orbit_gym.physics.integrators import METHODS

ATMOSPHERES = ("piecewise", "exponential")


@dataclass(frozen=True)
class OrbitKeepConfig:
    """Scenario of the station-keeping task. Units are in the names; angles in degrees where named `_deg`.

    Defaults: a 100 kg small satellite (5 kg of it propellant) with C_D A / m =
    2.2 x 1 m^2 / 100 kg = 0.022 m^2/kg and a 10 mN, 1500 s electric thruster,
    on a 350 km circular orbit at 51.6 deg, which drag lowers by ~0.9 km/day at
    nominal density (~2.8 km/day at solar maximum). The thruster's 1e-4 m/s^2
    is ~16x the nominal drag deceleration (~5x at the top of the density
    range), so a policy can always win, but only by thrusting a small, well
    timed fraction of the time. A +-500 m band is ~13 hours of uncontrolled
    decay at nominal density: the agent must act several times a day.
    """

    # force model
    j2: bool = True
    """include Earth's J2"""
    drag: bool = True
    """include atmospheric drag"""
    atmosphere: str = "piecewise"
    """'piecewise' (Vallado Table 8-4) or 'exponential' (the lecture's model fitted at the target altitude)"""
    rotating_atmosphere: bool = True
    """the air co-rotates with the Earth (v_rel = v - omega x r)"""

    # spacecraft
    wet_mass_kg: float = 100.0
    """mass at the start, propellant included [kg]"""
    propellant_kg: float = 5.0
    """propellant at the start [kg]"""
    drag_area_m2: float = 1.0
    """cross-section facing the flow [m^2]"""
    drag_coefficient: float = 2.2
    """C_D [-]"""
    max_thrust_n: float = 0.01
    """thrust at |action| = 1 [N]"""
    isp_s: float = 1500.0
    """specific impulse [s]"""

    # task
    target_altitude_km: float = 350.0
    """target semi-major axis minus R_EARTH [km]"""
    target_inclination_deg: float = 51.6
    """orbit inclination [deg]"""
    band_m: float = 500.0
    """half-width of the station-keeping band around the target semi-major axis [m]"""
    box_multiple: float = 3.0
    """the episode terminates when |sma error| exceeds box_multiple * band_m [-]"""
    reentry_altitude_km: float = 120.0
    """the episode terminates below this altitude [km]"""

    # time
    decision_interval_s: float = 600.0
    """simulated time between actions [s]"""
    integrator_step_s: float = 200.0
    """largest integrator step [s] (DOP853 at 200 s: ~4 mm a day at 350 km with J2 and drag)"""
    integrator: str = "dop853"
    """'dop853' or 'rk4'"""
    episode_days: float = 10.0
    """episode length behind the time-left observation [days] (10 days = the registered 1440 steps)"""

    # reward weights
    reward_in_band: float = 1.0
    """reward per step while the tracked semi-major axis is inside the band"""
    reward_tracking: float = 0.5
    """weight of -(sma error / band)^2 per step"""
    reward_propellant: float = 2.0
    """weight of -(delta-v this step / delta-v of one step at full thrust)"""
    terminal_penalty: float = 100.0
    """reward -terminal_penalty on the step that terminates the episode"""

    # randomisation per episode (from the env's np_random only)
    density_scale_range: tuple[float, float] = (0.3, 3.0)
    """log-uniform density scale factor (solar activity moves LEO density ~10x) [-]"""
    initial_offset_fraction: float = 0.5
    """initial sma error uniform in +-initial_offset_fraction * band_m [-]"""
    eccentricity_max: float = 5e-4
    """initial eccentricity uniform in [0, eccentricity_max] [-]"""
    randomize_phase: bool = True
    """draw the argument of latitude, RAAN and argument of perigee uniformly (else all 0)"""

    extra: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.extra:
            raise ValueError(f"unknown parameter(s) {sorted(self.extra)}; valid: {', '.join(parameter_names())}")
        for name in _POSITIVE:
            _require(name, getattr(self, name), lambda x: x > 0, "> 0")
        for name in _NON_NEGATIVE:
            _require(name, getattr(self, name), lambda x: x >= 0, ">= 0")
        for name in ("j2", "drag", "rotating_atmosphere", "randomize_phase"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name}: must be True or False (got {getattr(self, name)!r})")
        if self.atmosphere not in ATMOSPHERES:
            raise ValueError(f"atmosphere: must be one of {ATMOSPHERES} (got {self.atmosphere!r})")
        if self.integrator not in METHODS:
            raise ValueError(f"integrator: must be one of {tuple(METHODS)} (got {self.integrator!r})")
        if not self.propellant_kg < self.wet_mass_kg:
            raise ValueError(
                f"propellant_kg: must be in [0, wet_mass_kg = {self.wet_mass_kg}) kg (got {self.propellant_kg})"
            )
        _require("box_multiple", self.box_multiple, lambda x: x > 1, "> 1")
        _require("target_inclination_deg", self.target_inclination_deg, lambda x: 0 <= x <= 180, "in [0, 180] deg")
        _require("initial_offset_fraction", self.initial_offset_fraction, lambda x: x <= 1, "in [0, 1]")
        _require("eccentricity_max", self.eccentricity_max, lambda x: x < 0.05, "in [0, 0.05)")
        _require(
            "integrator_step_s",
            self.integrator_step_s,
            lambda x: x <= self.decision_interval_s,
            f"in (0, decision_interval_s = {self.decision_interval_s}] s",
        )
        lowest_km = self.target_altitude_km - self.box_multiple * self.band_m / 1e3
        if lowest_km <= self.reentry_altitude_km:
            raise ValueError(
                f"target_altitude_km: the outer box reaches down to {lowest_km:g} km; it must stay above "
                f"reentry_altitude_km = {self.reentry_altitude_km:g} km (target > reentry + box_multiple * band)"
            )
        lo, hi = _pair("density_scale_range", self.density_scale_range)
        if not 0 < lo <= hi:
            raise ValueError(f"density_scale_range: must satisfy 0 < low <= high (got {self.density_scale_range!r})")

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> OrbitKeepConfig:
        """Build from keyword arguments; unknown names raise ValueError listing the valid ones."""
        names = set(parameter_names())
        known = {k: v for k, v in kwargs.items() if k in names}
        unknown = {k: v for k, v in kwargs.items() if k not in names}
        return cls(**known, extra=unknown)


def parameter_names() -> list[str]:
    """Names of the scenario parameters (the env's keyword arguments)."""
    return [f.name for f in dataclasses.fields(OrbitKeepConfig) if f.name != "extra"]


_POSITIVE = (
    "wet_mass_kg",
    "drag_area_m2",
    "drag_coefficient",
    "max_thrust_n",
    "isp_s",
    "target_altitude_km",
    "band_m",
    "decision_interval_s",
    "integrator_step_s",
    "episode_days",
)
_NON_NEGATIVE = (
    "propellant_kg",
    "reentry_altitude_km",
    "reward_in_band",
    "reward_tracking",
    "reward_propellant",
    "terminal_penalty",
    "initial_offset_fraction",
    "eccentricity_max",
)


def _require(name: str, value: Any, ok: Any, valid: str) -> None:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a real number {valid} (got {value!r})") from None
    if not math.isfinite(x) or not ok(x):
        raise ValueError(f"{name}: must be {valid} (got {value!r})")


def _pair(name: str, value: Any) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a pair (low, high) (got {value!r})") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"{name}: must be finite (got {value!r})")
    return lo, hi
