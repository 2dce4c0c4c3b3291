"""OrbitKeepConfig: every physical and task parameter of OrbitKeep-v0, with its unit and default."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics import MU_EARTH, R_EARTH, Exponential, PiecewiseExponential
from orbit_gym.physics.integrators import METHODS
from orbit_gym.physics.limits import (
    MAX_DRAG_STEP_RATE,
    STEP_ANGLE,
    drag_step_rate,
    max_step,
    max_thrust_acceleration,
)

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

    Every number has a physically meaningful range (`RANGES`, quoted in the
    error messages), and together they must describe a scenario the fixed-step
    propagation can follow (`orbit_gym.physics.limits`): the integrator step
    resolves the lowest orbit the box allows and the drag at the re-entry
    floor, and every start orbit's perigee lies above that floor. Invalid
    values raise ValueError naming the parameter and its valid range.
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
    geodetic_height: bool = True
    """density, altitude and the re-entry floor at the height over the WGS-84 ellipsoid (within 2.1 m of the
    geodetic height below 400 km; False: |r| - R_EARTH, as
    before; over a 51.6 deg orbit that is 0-13 km lower, +13.5 % density on average)"""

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
    """the episode terminates below this altitude [km], checked after every integrator step (the air below
    it is held at its density there, so the step that crosses it stays finite)"""

    # time
    decision_interval_s: float = 600.0
    """simulated time between actions [s]"""
    integrator_step_s: float = 200.0
    """largest integrator step [s] (DOP853 at 200 s: ~4 mm a day at 350 km with J2 and drag); at most 0.4 rad
    (DOP853) or 0.1 rad (RK4) of the lowest orbit the box allows: 349 s / 87 s at the defaults"""
    integrator: str = "dop853"
    """'dop853' or 'rk4'"""
    episode_days: float = 10.0
    """episode length behind the time-left observation [days] (10 days = the registered 1440 steps)"""

    # reward weights
    reward_in_band: float = 1.0
    """reward per step while the tracked semi-major axis is inside the band"""
    reward_tracking: float = 0.5
    """weight of -(sma error / band)^2 per step, the error saturating at the box (where the episode ends)"""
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
        for name in FLAGS:
            value = getattr(self, name)
            if not isinstance(value, bool | np.bool_):
                raise ValueError(f"{name}: must be True or False (got {value!r})")
            object.__setattr__(self, name, bool(value))
        for name, choices in (("atmosphere", ATMOSPHERES), ("integrator", tuple(METHODS))):
            if not isinstance(getattr(self, name), str) or getattr(self, name) not in choices:
                raise ValueError(f"{name}: must be one of {choices} (got {getattr(self, name)!r})")
        for name, bounds in RANGES.items():
            object.__setattr__(self, name, bounds.check(name, getattr(self, name)))
        object.__setattr__(self, "density_scale_range", _scale_range(self.density_scale_range))
        self._check_combination()

    def _check_combination(self) -> None:
        """Cross-parameter limits: mass, the box above the floor, perigee, step and drag resolution."""
        if not self.propellant_kg < self.wet_mass_kg:
            raise ValueError(
                f"propellant_kg: must be in [0, wet_mass_kg = {self.wet_mass_kg}) kg (got {self.propellant_kg})"
            )
        lowest_km = self.target_altitude_km - self.box_multiple * self.band_m / 1e3
        if lowest_km <= self.reentry_altitude_km:
            raise ValueError(
                f"target_altitude_km: the outer box reaches down to {lowest_km:g} km; it must stay above "
                f"reentry_altitude_km = {self.reentry_altitude_km:g} km (target > reentry + box_multiple * band)"
            )
        r_floor = R_EARTH + self.reentry_altitude_km * 1e3
        a_low = R_EARTH + lowest_km * 1e3
        e_limit = min(ECCENTRICITY_LIMIT, 1.0 - r_floor / a_low)
        if not self.eccentricity_max < e_limit:
            raise ValueError(
                f"eccentricity_max: must be in [0, {e_limit:.4g}) (got {self.eccentricity_max!r}): below "
                f"{ECCENTRICITY_LIMIT} and low enough that the perigee of the lowest orbit in the box, "
                "a (1 - e), stays above reentry_altitude_km"
            )
        dry = self.wet_mass_kg - self.propellant_kg
        thrust_limit = max_thrust_acceleration(r_floor, MU_EARTH) * dry
        if self.max_thrust_n > thrust_limit:
            raise ValueError(
                f"max_thrust_n: must be <= {thrust_limit:.4g} N here (got {self.max_thrust_n:g}): at most gravity's "
                "pull at the re-entry floor on the dry mass (~1 g); stronger thrust is a launch, not station keeping"
            )
        if self.integrator_step_s > self.decision_interval_s:
            raise ValueError(
                f"integrator_step_s: must be in [1, decision_interval_s = {self.decision_interval_s:g}] s "
                f"(got {self.integrator_step_s:g})"
            )
        step_limit = max_step(self.integrator, self.lowest_radius_m, MU_EARTH)
        if self.integrator_step_s > step_limit:
            raise ValueError(
                f"integrator_step_s: must be <= {step_limit:.4g} s for {self.integrator!r} here "
                f"({STEP_ANGLE[self.integrator]} rad of the lowest orbit the box and eccentricity_max allow; "
                f"a longer fixed step no longer follows the orbit), got {self.integrator_step_s:g}"
            )
        if self.episode_days * 86400.0 < self.decision_interval_s:
            raise ValueError(
                f"episode_days: must cover at least one decision_interval_s = {self.decision_interval_s:g} s "
                f"(got {self.episode_days:g} days)"
            )
        if self.drag:
            h = self.decision_interval_s / self.substeps
            bc = self.drag_coefficient * self.drag_area_m2 / dry
            floor = self.reentry_altitude_km * 1e3
            rate = drag_step_rate(h, floor, self.density_table(), self.density_scale_range[1], bc, R_EARTH, MU_EARTH)
            if rate > MAX_DRAG_STEP_RATE:
                raise ValueError(
                    f"reentry_altitude_km: at {self.reentry_altitude_km:g} km and density scale "
                    f"{self.density_scale_range[1]:g}, drag (C_D A / dry mass = {bc:.4g} m^2/kg) slows the "
                    f"satellite with an e-folding time of {2.0 * h / rate:.3g} s, shorter than twice the "
                    f"integrator step ({h:.4g} s): raise reentry_altitude_km, lower the ballistic coefficient "
                    "or density_scale_range, or shorten integrator_step_s"
                )

    @property
    def substeps(self) -> int:
        """Integrator steps per decision interval."""
        return max(1, math.ceil(self.decision_interval_s / self.integrator_step_s - 1e-9))

    @property
    def lowest_radius_m(self) -> float:
        """Radius [m] of the lowest perigee an episode can start from: the box bottom times (1 - eccentricity_max)."""
        a_low = R_EARTH + self.target_altitude_km * 1e3 - self.box_multiple * self.band_m
        return a_low * (1.0 - self.eccentricity_max)

    def density_table(self) -> NDArray[np.float64]:
        """The atmosphere's layer table (rows h0 [m], rho0 [kg/m^3], H [m])."""
        if self.atmosphere == "piecewise":
            return PiecewiseExponential().table
        # The lecture's single exponential, fitted at the target altitude to Vallado's row there.
        h0 = self.target_altitude_km * 1e3
        table = PiecewiseExponential().table
        row = max(int(np.searchsorted(table[:, 0], h0, side="right")) - 1, 0)
        return Exponential(float(PiecewiseExponential().density(h0)), h0, float(table[row, 2])).table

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


@dataclass(frozen=True)
class Range:
    """A closed (or half-open) interval of real numbers, with its unit, for a parameter's error message."""

    low: float
    high: float
    unit: str = ""
    low_open: bool = False

    def check(self, name: str, value: Any) -> float:
        """`value` as a float; ValueError naming `name` and the range unless a real number inside it."""
        x = real_number(name, value, self.text())
        if not (self.low < x if self.low_open else self.low <= x) or not x <= self.high:
            raise ValueError(f"{name}: must be in {self.text()} (got {value!r})")
        return x

    def text(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}]{unit}"


def real_number(name: str, value: Any, valid: str = "") -> float:
    """`value` as a finite float; a bool, a string or anything but an int or float is a ValueError.

    `valid` (a range, e.g. "[1, 100] m") goes into the messages.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.integer | np.floating):
        where = f" in {valid}" if valid else ""
        raise ValueError(f"{name}: must be a real number{where} (got {value!r} of type {type(value).__name__})")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name}: must be {'in ' + valid if valid else 'a finite real number'} (got {value!r})")
    return x


ECCENTRICITY_LIMIT = 0.05
"""Largest initial eccentricity [-]: the task is near-circular station keeping."""

SCALE_RANGE = Range(0.01, 100.0)
"""Density scale factors [-] a scenario may draw (solar activity moves LEO density ~0.2-4x the table)."""

RANGES: dict[str, Range] = {
    "wet_mass_kg": Range(0.1, 1e6, "kg"),
    "propellant_kg": Range(0.0, 1e6, "kg"),
    "drag_area_m2": Range(1e-4, 1e4, "m^2"),
    "drag_coefficient": Range(0.1, 10.0),
    "max_thrust_n": Range(1e-6, 1e4, "N"),
    "isp_s": Range(1.0, 1e5, "s"),
    "target_altitude_km": Range(0.0, 2000.0, "km", low_open=True),  # LEO's upper edge
    "target_inclination_deg": Range(0.0, 180.0, "deg"),
    "band_m": Range(1.0, 1e5, "m"),
    "box_multiple": Range(1.0, 100.0, low_open=True),
    "reentry_altitude_km": Range(0.0, 2000.0, "km"),
    "decision_interval_s": Range(1.0, 86400.0, "s"),
    "integrator_step_s": Range(1.0, 86400.0, "s"),  # below 1 s round-off outgrows the truncation error
    "episode_days": Range(0.0, 3650.0, "days", low_open=True),
    "reward_in_band": Range(0.0, 1e6),
    "reward_tracking": Range(0.0, 1e6),
    "reward_propellant": Range(0.0, 1e6),
    "terminal_penalty": Range(0.0, 1e6),
    "initial_offset_fraction": Range(0.0, 1.0),
    "eccentricity_max": Range(0.0, ECCENTRICITY_LIMIT),
}
"""Valid range of every numeric parameter (the cross-parameter limits are checked after these)."""

FLAGS = ("j2", "drag", "rotating_atmosphere", "randomize_phase", "geodetic_height")


def _scale_range(value: Any) -> tuple[float, float]:
    name = "density_scale_range"
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a pair (low, high) (got {value!r})") from None
    lo, hi = SCALE_RANGE.check(f"{name}[0]", lo), SCALE_RANGE.check(f"{name}[1]", hi)
    if not lo <= hi:
        raise ValueError(f"{name}: must satisfy low <= high, both in {SCALE_RANGE.text()} (got {value!r})")
    return lo, hi
