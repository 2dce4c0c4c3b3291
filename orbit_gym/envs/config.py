"""OrbitKeepConfig: every physical and task parameter of OrbitKeep-v0, with its unit and default."""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from datetime import date, datetime, timedelta, timezone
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
from orbit_gym.physics.model_error import BIAS_STORM, SIGMA_QUIET, SIGMA_STORM, TAU_HOURS
from orbit_gym.physics.nrlmsis import MODES as ATMOSPHERE_MODES

ATMOSPHERES = ("piecewise", "exponential", "nrlmsis")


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
    """'piecewise' (Vallado Table 8-4), 'exponential' (the lecture's model fitted at the target altitude) or
    'nrlmsis' (NRLMSIS 2.1 at table cost, following the space weather of the episode's dates: needs
    start_date_range)"""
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
    """episode length [days]: the env truncates after it (10 days = 1440 steps of 10 minutes)"""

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
    """initial eccentricity [-], uniform in [0, eccentricity_max]"""
    randomize_phase: bool = True
    """draw the argument of latitude, RAAN and argument of perigee uniformly (else all 0)"""

    # space environment (the realistic tasks); every default here is the ideal OrbitKeep-v0
    start_date_range: tuple[str, str] | None = None
    """first and last start date (ISO, UTC midnight) an episode may draw, uniformly by day, from the
    space-weather history; None: no calendar (the Sun, the Moon, radiation pressure and NRLMSIS need one)"""
    start_f107a_min_sfu: float = 0.0
    """draw only start days whose 81-day mean F10.7 is at least this [sfu] (0: every day of the range)"""
    zonal_degree: int = 2
    """highest zonal harmonic of the gravity field, 2..6 (J3..J6: EGM96) when j2"""
    third_bodies: bool = False
    """the Sun's and the Moon's gravity"""
    srp_area_m2: float = 0.0
    """Sun-facing area for solar radiation pressure [m^2] (C_R 1.3), in the Earth's conical shadow"""
    atmosphere_mode: str = "interpolated"
    """how the history drives NRLMSIS (`physics.NRLMSISTable.mode`): "storm", "daily" or "interpolated"
    (the -v0 tasks: daily values interpolated between noons, which looks up to half a day ahead)"""
    density_error_quiet: float = 0.0
    """the density model error process (`physics.model_error`): std of ln(truth / NRLMSIS) when quiet [-]"""
    density_error_storm: float = 0.0
    """... its std at storm activity (ap >= 200) [-]"""
    density_error_storm_bias: float = 0.0
    """... its mean at storm activity (ap >= 200): the model's under-response [-]"""
    density_error_hours: float = 12.0
    """... its correlation time [h]"""
    forecast: bool = False
    """the observation ends with a 3-day daily-Ap forecast and a storm watch (`physics.forecast`)"""

    # navigation
    nav_position_sigma_m: float = 0.0
    """error of the onboard position estimate, 1 sigma per axis, fresh each decision [m]"""
    nav_velocity_sigma_mps: float = 0.0
    """error of the onboard velocity estimate, 1 sigma per axis, fresh each decision [m/s]"""

    # thruster
    thrust_scale_sigma: float = 0.0
    """hidden thrust calibration error of the episode, 1 sigma, as a fraction of the thrust [-]"""
    pointing_sigma_deg: float = 0.0
    """thrust pointing error, 1 sigma per axis, fresh each decision [deg]"""
    min_throttle: float = 0.0
    """smallest thrust fraction the thruster runs at; a smaller command (or what the power allows) is off [-]"""
    outage_rate_per_day: float = 0.0
    """mean number of thruster outages a day (scheduled, known in advance: the observation shows the next)"""
    outage_hours: tuple[float, float] = (2.0, 8.0)
    """shortest and longest outage, drawn uniformly [h]"""

    # power (solar_power_w = 0: unlimited power)
    solar_power_w: float = 0.0
    """solar-array power in full Sun [W]; 0: the thruster never waits for power"""
    bus_power_w: float = 0.0
    """the platform's continuous load [W]"""
    thruster_efficiency: float = 0.45
    """thruster input power = jet power F v_e / 2 / efficiency [-]"""
    battery_capacity_wh: float = 100.0
    """battery capacity [Wh]"""
    battery_reserve_fraction: float = 0.0
    """charge the thruster may not use, kept for the platform [-]"""
    battery_charge_w: float = 1e6
    """largest charging power [W]"""
    initial_charge_range: tuple[float, float] = (1.0, 1.0)
    """battery charge at reset, uniform in this range, as a fraction of the capacity [-]"""

    extra: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.extra:
            raise ValueError(f"unknown parameter(s) {sorted(self.extra)}; valid: {', '.join(parameter_names())}")
        for name in FLAGS:
            value = getattr(self, name)
            if not isinstance(value, bool | np.bool_):
                raise ValueError(f"{name}: must be True or False (got {value!r})")
            object.__setattr__(self, name, bool(value))
        for name, choices in (
            ("atmosphere", ATMOSPHERES),
            ("integrator", tuple(METHODS)),
            ("atmosphere_mode", tuple(ATMOSPHERE_MODES)),
        ):
            if not isinstance(getattr(self, name), str) or getattr(self, name) not in choices:
                raise ValueError(f"{name}: must be one of {choices} (got {getattr(self, name)!r})")
        for name, bounds in RANGES.items():
            object.__setattr__(self, name, bounds.check(name, getattr(self, name)))
        object.__setattr__(
            self, "density_scale_range", _pair("density_scale_range", self.density_scale_range, SCALE_RANGE)
        )
        degree = self.zonal_degree
        if isinstance(degree, bool) or not isinstance(degree, int | np.integer) or not 2 <= degree <= 6:
            raise ValueError(f"zonal_degree: must be an integer in [2, 6] (got {degree!r})")
        object.__setattr__(self, "zonal_degree", int(self.zonal_degree))
        object.__setattr__(self, "outage_hours", _pair("outage_hours", self.outage_hours, Range(0.01, 240.0, "h")))
        object.__setattr__(
            self, "initial_charge_range", _pair("initial_charge_range", self.initial_charge_range, Range(0.0, 1.0))
        )
        object.__setattr__(self, "start_date_range", _date_range(self.start_date_range, self.episode_days))
        self._check_combination()
        self._check_space_environment()

    def _check_space_environment(self) -> None:
        """The calendar the Sun, the Moon and NRLMSIS need, and a battery the thruster can use."""
        needs = [
            name
            for name, on in (
                ("atmosphere='nrlmsis'", self.atmosphere == "nrlmsis"),
                ("third_bodies", self.third_bodies),
                ("srp_area_m2 > 0", self.srp_area_m2 > 0.0),
            )
            if on
        ]
        if needs and self.start_date_range is None:
            raise ValueError(
                f"start_date_range: {', '.join(needs)} need(s) a calendar: give (first, last) ISO start dates"
            )
        if self.atmosphere == "nrlmsis" and not self.geodetic_height:
            raise ValueError("geodetic_height: the NRLMSIS atmosphere takes geodetic heights over WGS-84 (got False)")
        if self.start_f107a_min_sfu > 0.0:
            if self.start_date_range is None:
                raise ValueError("start_f107a_min_sfu: selects start days by solar activity; it needs start_date_range")
            if start_days(self.start_date_range, self.start_f107a_min_sfu).size == 0:
                raise ValueError(
                    f"start_f107a_min_sfu: no day in start_date_range {self.start_date_range} has an 81-day mean "
                    f"F10.7 of at least {self.start_f107a_min_sfu:g} sfu"
                )
        if not self.battery_reserve_fraction < 1.0:
            raise ValueError(f"battery_reserve_fraction: must be in [0, 1) (got {self.battery_reserve_fraction!r})")
        storms = [
            name
            for name, on in (
                ("density_error_quiet > 0", self.density_error_quiet > 0.0),
                ("density_error_storm > 0", self.density_error_storm > 0.0),
                ("density_error_storm_bias != 0", self.density_error_storm_bias != 0.0),
                ("atmosphere_mode != 'interpolated'", self.atmosphere_mode != "interpolated"),
            )
            if on
        ]
        if storms and self.atmosphere != "nrlmsis":
            raise ValueError(f"atmosphere: {', '.join(storms)} act(s) on NRLMSIS: set atmosphere='nrlmsis'")
        if self.forecast and self.start_date_range is None:
            raise ValueError("forecast: the Ap forecast follows the space-weather history; it needs start_date_range")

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
        if self.atmosphere in ("piecewise", "nrlmsis"):  # NRLMSIS: Vallado's table sizes the limits at the floor
            return PiecewiseExponential().table
        # The lecture's single exponential, fitted at the target altitude to Vallado's row there.
        h0 = self.target_altitude_km * 1e3
        table = PiecewiseExponential().table
        row = max(int(np.searchsorted(table[:, 0], h0, side="right")) - 1, 0)
        return Exponential(float(PiecewiseExponential().density(h0)), h0, float(table[row, 2])).table

    @property
    def stochastic_spacecraft(self) -> bool:
        """Whether a reset draws more than the ideal task's six numbers (a calendar, noise, thruster errors,
        outages or a battery): the ideal task's random stream stays what it always was."""
        return bool(
            self.start_date_range is not None
            or self.nav_position_sigma_m > 0.0
            or self.nav_velocity_sigma_mps > 0.0
            or self.thrust_scale_sigma > 0.0
            or self.pointing_sigma_deg > 0.0
            or self.outage_rate_per_day > 0.0
            or self.solar_power_w > 0.0
        )

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> OrbitKeepConfig:
        """Build from keyword arguments; unknown names raise ValueError listing the valid ones."""
        names = set(parameter_names(cls))
        known = {k: v for k, v in kwargs.items() if k in names}
        unknown = {k: v for k, v in kwargs.items() if k not in names}
        return cls(**known, extra=unknown)


def parameter_names(config_class: type[OrbitKeepConfig] | None = None) -> list[str]:
    """Names of the scenario parameters (the env's keyword arguments) of `config_class` (OrbitKeepConfig)."""
    return [f.name for f in dataclasses.fields(config_class or OrbitKeepConfig) if f.name != "extra"]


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
    "srp_area_m2": Range(0.0, 1e4, "m^2"),
    "start_f107a_min_sfu": Range(0.0, 300.0, "sfu"),
    "nav_position_sigma_m": Range(0.0, 1e3, "m"),
    "nav_velocity_sigma_mps": Range(0.0, 10.0, "m/s"),
    "thrust_scale_sigma": Range(0.0, 0.2),
    "pointing_sigma_deg": Range(0.0, 10.0, "deg"),
    "min_throttle": Range(0.0, 1.0),
    "outage_rate_per_day": Range(0.0, 24.0, "1/day"),
    "solar_power_w": Range(0.0, 1e6, "W"),
    "bus_power_w": Range(0.0, 1e6, "W"),
    "thruster_efficiency": Range(0.01, 1.0),
    "battery_capacity_wh": Range(0.001, 1e6, "Wh"),
    "battery_reserve_fraction": Range(0.0, 1.0),
    "battery_charge_w": Range(0.0, 1e9, "W"),
    "density_error_quiet": Range(0.0, 2.0),
    "density_error_storm": Range(0.0, 2.0),
    "density_error_storm_bias": Range(-2.0, 2.0),
    "density_error_hours": Range(0.1, 1000.0, "h"),
}
"""Valid range of every numeric parameter (the cross-parameter limits are checked after these)."""

PAIRS = ("density_scale_range", "outage_hours", "initial_charge_range", "start_date_range")
"""parameters that are pairs (low, high) or (first, last)"""

FLAGS = ("j2", "drag", "rotating_atmosphere", "randomize_phase", "geodetic_height", "third_bodies", "forecast")


def _pair(name: str, value: Any, bounds: Range) -> tuple[float, float]:
    """A (low, high) pair of numbers in `bounds` with low <= high."""
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a pair (low, high) (got {value!r})") from None
    lo, hi = bounds.check(f"{name}[0]", lo), bounds.check(f"{name}[1]", hi)
    if not lo <= hi:
        raise ValueError(f"{name}: must satisfy low <= high, both in {bounds.text()} (got {value!r})")
    return lo, hi


@functools.cache
def start_days(date_range: tuple[str, str], f107a_min: float) -> NDArray[np.float64]:
    """The start days [s since J2000, UTC midnight] of `date_range` whose 81-day mean F10.7 >= `f107a_min`."""
    from orbit_gym.physics.space_weather import history
    from orbit_gym.physics.time import seconds_since_j2000

    h = history()
    first, last = (seconds_since_j2000(d) for d in date_range)
    k0, k1 = round((first - h.first_day_s) / 86400.0), round((last - h.first_day_s) / 86400.0)
    k = np.arange(k0, k1 + 1)
    chosen = k[h.f107a[k] >= f107a_min]
    out = h.first_day_s + 86400.0 * chosen.astype(np.float64)
    out.flags.writeable = False
    return out


def start_date_bounds(episode_days: float) -> tuple[date, date]:
    """First and last start date whose episode lies inside the space-weather history."""
    from orbit_gym.physics.space_weather import history

    h = history()
    return h.first_day + timedelta(days=1), h.last_day - timedelta(days=math.ceil(episode_days))


def check_start_date(name: str, value: Any, episode_days: float) -> date:
    """`value` (ISO string, date or datetime; naive means UTC) as a UTC date whose episode the history covers."""
    if isinstance(value, datetime):
        day = (value.astimezone(timezone.utc) if value.tzinfo else value).date()
    elif isinstance(value, date):
        day = value
    elif isinstance(value, str):
        try:
            parsed = datetime.fromisoformat(value)
        except ValueError:
            raise ValueError(f"{name}: must be an ISO 8601 date such as '2024-05-10' (got {value!r})") from None
        day = (parsed.astimezone(timezone.utc) if parsed.tzinfo else parsed).date()
    else:
        raise ValueError(f"{name}: must be an ISO 8601 date string, a date or a datetime (got {value!r})")
    first, last = start_date_bounds(episode_days)
    if not first <= day <= last:
        raise ValueError(
            f"{name}: {day.isoformat()} is outside the dates the space-weather history covers for an episode of "
            f"{episode_days:g} days: {first.isoformat()} to {last.isoformat()}"
        )
    return day


def _date_range(value: Any, episode_days: float) -> tuple[str, str] | None:
    name = "start_date_range"
    if value is None:
        return None
    if isinstance(value, str | bytes):
        raise ValueError(f"{name}: must be None or a pair (first, last) of ISO dates (got {value!r})")
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be None or a pair (first, last) of ISO dates (got {value!r})") from None
    first = check_start_date(f"{name}[0]", a, episode_days)
    last = check_start_date(f"{name}[1]", b, episode_days)
    if not first <= last:
        raise ValueError(f"{name}: the first date must not be after the last (got {value!r})")
    return first.isoformat(), last.isoformat()


@dataclass(frozen=True)
class RealisticConfig(OrbitKeepConfig):
    """OrbitKeepRealistic-v0's scenario: OrbitKeep-v0's fields with the realism on. Defaults and sources:

    - DOP853 at 300 s (two substeps a decision; 0.4 rad of the lowest orbit is 345 s);
    - 300 km, where a 10 mN thruster is ~5x the drag of the NRLMSIS density at
      moderate activity but only ~1-2x at storm and solar-maximum density;
    - `atmosphere="nrlmsis"` following the real F10.7 and Ap of the episode's
      dates (2000-2024: solar cycles 23-25, with their storms), drawn among
      the days of an active Sun (81-day mean F10.7 >= 150 sfu, 22 % of those
      years: the conditions where the margin is small; with every day, a
      filtered feedback law came within 0.9 % of the optimum, at low activity
      within 0.5 %), density scale
      (0.8, 1.25): NRLMSIS's own error against measured densities, ~15-20 %
      (Emmert 2015, Adv. Space Res. 56:773);
    - J2..J6 (EGM96), Sun and Moon, radiation pressure on 1 m^2;
    - navigation 10 m / 0.1 m/s per axis: real-time GNSS fixes without an
      orbit filter (Montenbruck & Ramos-Bosch 2008, GPS Solutions 12:187);
    - thrust calibration 3 % (1 sigma, hidden), pointing 1 deg: Hall thrusters'
      thrust uncertainty of a few % and small-satellite attitude control;
      minimum throttle 30 % (Hall thrusters of this class throttle over
      roughly 30-100 % of nominal power); the minimum firing time is the
      decision interval (a command holds for 10 minutes unless power or an
      outage stops it);
    - power: thruster input = jet power / 0.45 (163 W at 10 mN, 1500 s; the
      BHT-200 Hall thruster: 13 mN, 1390 s at 200 W, efficiency ~0.44), a
      180 W array, 40 W bus load, a 150 Wh battery whose lowest 70 % the
      thruster may not use (LEO batteries cycle at <= 30 % depth of discharge
      for cycle life: Wertz et al., Space Mission Engineering: The New SMAD,
      Sec. 21.2), charged at <= 75 W (C/2): thrust in shadow, up to ~40 % of a
      300 km orbit, is possible but short and must be planned;
    - outages 0.2 a day, 2-8 hours (scheduled operations; a scenario choice,
      no public statistics), known in advance through the observation.
    """

    target_altitude_km: float = 300.0
    integrator_step_s: float = 300.0
    atmosphere: str = "nrlmsis"
    density_scale_range: tuple[float, float] = (0.8, 1.25)
    start_date_range: tuple[str, str] | None = ("2000-01-01", "2024-12-31")
    start_f107a_min_sfu: float = 150.0
    zonal_degree: int = 6
    third_bodies: bool = True
    srp_area_m2: float = 1.0
    nav_position_sigma_m: float = 10.0
    nav_velocity_sigma_mps: float = 0.1
    thrust_scale_sigma: float = 0.03
    pointing_sigma_deg: float = 1.0
    min_throttle: float = 0.3
    outage_rate_per_day: float = 0.2
    solar_power_w: float = 180.0
    bus_power_w: float = 40.0
    battery_capacity_wh: float = 150.0
    battery_reserve_fraction: float = 0.7
    battery_charge_w: float = 75.0
    initial_charge_range: tuple[float, float] = (0.7, 1.0)


@dataclass(frozen=True)
class SlotKeepConfig(RealisticConfig):
    """SlotKeep-v0's scenario: the realistic spacecraft, kept within an along-track window of its slot.

    The window of +-10 km is a constellation slot's scale (Starlink-type
    slots are tens of km along track; Sentinel-1 keeps a 50 m tube, far
    tighter); the sma band is +-1 km (its box, 3 km, ends the episode).
    Start eccentricity at most 1e-5: an eccentricity e makes the along-track
    position librate by +-2 a e about its mean once an orbit (6.7 km at
    OrbitKeep-v0's 5e-4, 0.13 km here); slot-kept orbits control it.
    """

    band_m: float = 1000.0
    eccentricity_max: float = 1e-5
    window_m: float = 10000.0
    """half-width of the along-track window around the slot [m]"""
    window_box_multiple: float = 3.0
    """the episode terminates when |slot error| exceeds window_box_multiple * window_m [-]"""
    initial_slot_offset_fraction: float = 0.5
    """initial slot error uniform in +-initial_slot_offset_fraction * window_m [-]"""

    def __post_init__(self) -> None:
        super().__post_init__()
        for name, bounds in (
            ("window_m", Range(1.0, 1e7, "m")),
            ("window_box_multiple", Range(1.0, 100.0, low_open=True)),
            ("initial_slot_offset_fraction", Range(0.0, 1.0)),
        ):
            object.__setattr__(self, name, bounds.check(name, getattr(self, name)))
        a = R_EARTH + self.target_altitude_km * 1e3
        if self.window_box_multiple * self.window_m > math.pi * a:
            raise ValueError(
                f"window_m: the window box (window_box_multiple * window_m) must be under half an orbit, "
                f"{math.pi * a:.4g} m (got {self.window_box_multiple * self.window_m:g} m)"
            )


@dataclass(frozen=True)
class RealisticV1Config(RealisticConfig):
    """OrbitKeepRealistic-v1's scenario: -v0's, with storms as they happen.

    - `atmosphere_mode="storm"`: NRLMSIS 2.1's storm-time mode, driven by the
      3-hourly ap history as it happened, every index step-wise and never
      ahead of its time (`physics.NRLMSISTable`);
    - the density model's error as a process (`physics.model_error`): ln(truth
      / NRLMSIS) with std 0.10 when quiet and 0.35 at ap >= 200, a storm-time
      under-response of +0.7 (mean) and a correlation time of 12 h, on top of
      -v0's hidden per-episode scale (0.8-1.25);
    - `forecast=True`: the observation ends with the 3-day daily-Ap forecast
      an operator gets at 00 UT and a storm watch (`physics.forecast`).
    """

    atmosphere_mode: str = "storm"
    density_error_quiet: float = SIGMA_QUIET
    density_error_storm: float = SIGMA_STORM
    density_error_storm_bias: float = BIAS_STORM
    density_error_hours: float = TAU_HOURS
    forecast: bool = True


@dataclass(frozen=True)
class SlotKeepV1Config(SlotKeepConfig):
    """SlotKeep-v1's scenario: SlotKeep-v0's, with -v1's storms (`RealisticV1Config`)."""

    atmosphere_mode: str = RealisticV1Config.atmosphere_mode
    density_error_quiet: float = RealisticV1Config.density_error_quiet
    density_error_storm: float = RealisticV1Config.density_error_storm
    density_error_storm_bias: float = RealisticV1Config.density_error_storm_bias
    density_error_hours: float = RealisticV1Config.density_error_hours
    forecast: bool = RealisticV1Config.forecast
