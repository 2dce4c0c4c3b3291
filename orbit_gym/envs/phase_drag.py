"""PhaseDrag-v0: a CubeSat flock phased into evenly spaced slots by differential drag, every satellite in one
kernel call (`orbit_gym.physics.phasing.advance_fleet`)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from orbit_gym._cache import announce_module_compile
from orbit_gym._threading import PARALLEL_LOCK, run_parallel
from orbit_gym.physics import MU_EARTH, R_EARTH, ForceModel, NRLMSISTable, coe_to_rv
from orbit_gym.physics.integrators import EVALUATIONS_PER_STEP
from orbit_gym.physics.phasing import (
    DAY_S,
    F_PHASE,
    F_RATE,
    F_SMA,
    F_STEPS,
    N_FLEET_OUT,
    advance_fleet,
    sun_synchronous_inclination,
)
from orbit_gym.physics.time import seconds_since_j2000

from .config import Range, _date_range, _pair, check_start_date, start_days

N_FEATURES = 4
"""Observation entries per satellite: phase error, relative drift, altitude change, free share of the day."""
O_PHASE, O_DRIFT, O_ALTITUDE, O_FREE = range(N_FEATURES)
PHASE_SCALE_DEG = 180.0
DRIFT_SCALE_DEG_PER_DAY = 1.0
ALTITUDE_SCALE_M = 10e3
FEATURE_LIMIT = 10.0
"""|scaled drift| and |scaled altitude change| are clipped here (a drift of 10 deg/day, 100 km lost)."""

RANGES: dict[str, Range] = {
    "altitude_km": Range(300.0, 800.0, "km"),
    "mass_kg": Range(0.1, 1000.0, "kg"),
    "area_low_m2": Range(1e-4, 100.0, "m^2"),
    "area_high_m2": Range(1e-4, 100.0, "m^2"),
    "drag_coefficient": Range(0.1, 10.0),
    "ballistic_sigma": Range(0.0, 0.3),
    "preempt_probability": Range(0.0, 1.0),
    "preempt_duty": Range(0.0, 1.0),
    "deploy_dv_mps": Range(0.0, 10.0, "m/s"),
    "deploy_jitter_mps": Range(0.0, 1.0, "m/s"),
    "nav_along_track_m": Range(0.0, 1e4, "m"),
    "nav_sma_m": Range(0.0, 1e3, "m"),
    "episode_days": Range(1.0, 3650.0, "days"),
    "phase_tolerance_deg": Range(1e-4, 10.0, "deg"),
    "drift_tolerance_deg_per_day": Range(1e-5, 1.0, "deg/day"),
    "floor_altitude_km": Range(100.0, 300.0, "km"),
    "start_f107a_min_sfu": Range(0.0, 250.0, "sfu"),
    "reward_progress": Range(0.0, 1e6),
    "reward_altitude": Range(0.0, 1e6),
    "reward_success": Range(0.0, 1e6),
}
PAIR_RANGES: dict[str, Range] = {
    "authority_error_range": Range(-0.9, 1.0),
    "preempt_fraction_range": Range(0.0, 1.0),
}
MAX_SATELLITES = 1000

SIN2017: dict[str, Any] = {
    "altitude_km": 475.0,
    "inclination_deg": 90.0,
    "mass_kg": 4.9,
    "drag_coefficient": 2.2,
    "area_low_m2": 0.0371,
    "area_high_m2": 0.225,
    "ballistic_sigma": 0.0,
    "authority_error_range": (0.0, 0.0),
    "preempt_probability": 0.0,
    "deploy_dv_mps": 0.0,
    "deploy_jitter_mps": 0.0,
    "nav_along_track_m": 0.0,
    "nav_sma_m": 0.0,
    "start_f107a_min_sfu": 0.0,
}
"""The kwargs of Sin, Arcak & Packard's scenario (arXiv 1710.00104, Sec. V): a flock released together (one
state) at 475 km, inclination 90 deg, 4.9 kg, C_D 2.2, areas 0.0371 / 0.225 m^2, every state known exactly,
no hidden error or pre-emption (`benchmarks/phase_sin2017.py` adds their 105 satellites)."""
SUBSTEPS_RANGE = (144, 2880)
"""Integration steps a day: at most 600 s (0.66 rad of the lowest orbit, where DOP853 still errs by only
~4 m/day in semi-major axis), at least 30 s."""


@dataclass(frozen=True)
class PhaseDragConfig:
    """PhaseDrag-v0's scenario. Defaults and their sources:

    - a flock of 12 3U CubeSats (Flock 2p: Foster et al., J. Spacecraft and Rockets 55(2):473, 2018), 5 kg,
      C_D 2.2, low-drag area 0.034 m^2 and high-drag 0.1 m^2 (the attitude modes of Foster et al.: an
      effective ratio near 3), circular at 500 km (Flock 2p flew at ~505 km), sun-synchronous unless
      `inclination_deg` is given;
    - hidden per-satellite errors: the low-drag C_D A / m off by `ballistic_sigma` (5 %, 1 sigma), the
      control authority (high minus low) off by a uniform draw in `authority_error_range` (-50 %..+10 %: in
      flight the authority was at times ~50 % below prediction, Foster et al.);
    - pre-emption: each satellite-day, with `preempt_probability` (0.3), imaging and downlink take the
      attitude for a share of the day drawn in `preempt_fraction_range` (0.1-0.5), flown at the high-drag
      share `preempt_duty` (0.3, a nadir-pointing attitude between the modes); scheduled, so the share
      is known (observed) before the day's decision;
    - deployment as a train of releases, satellite k with the along-track velocity difference
      `deploy_dv_mps` (2k/(N-1) - 1) + N(0, `deploy_jitter_mps`^2) (0.5 m/s, 0.05 m/s), then one commissioning
      day in the low-drag attitude before the first decision (the first orbit determination);
    - navigation: daily orbit determination with errors of `nav_along_track_m` (100 m) in along-track
      position and `nav_sma_m` (5 m) in semi-major axis (1 sigma), TLE-free GNSS-based OD;
    - daily decisions, as Sin, Arcak & Packard (arXiv 1710.00104) solve their LP once a day; a horizon of
      `episode_days` (365) decisions; done when every satellite is within `phase_tolerance_deg` (0.1 deg,
      Sin et al.'s tolerance) of its slot with its relative drift under `drift_tolerance_deg_per_day`
      (0.01 deg/day: the slot then holds ten days); a satellite below `floor_altitude_km` (200) ends it;
    - real space weather through NRLMSIS 2.1 (storm-time mode), start dates drawn among the days of
      `start_date_range` (2000-2022) whose 81-day mean F10.7 is at least `start_f107a_min_sfu` (100 sfu)
      (the authority of a full differential, one satellite high and one low, measured at 500 km is ~0.007
      deg/day^2 at solar minimum (2008, 2019), 0.05-0.1 at moderate activity, 0.3 at maximum (2001): so
      at solar minimum a flock of 12 cannot phase within a year from this altitude), unless
      `reset(options={"start_date": ...})` pins one; J2 gravity; DOP853 at
      86400 / `substeps_per_day` s (432 s: the integrator's error then costs ~0.3 m/day of semi-major axis,
      alike for every satellite).
    """

    n_satellites: int = 12
    altitude_km: float = 500.0
    inclination_deg: float | None = None
    mass_kg: float = 5.0
    area_low_m2: float = 0.034
    area_high_m2: float = 0.1
    drag_coefficient: float = 2.2
    ballistic_sigma: float = 0.05
    authority_error_range: tuple[float, float] = (-0.5, 0.1)
    preempt_probability: float = 0.3
    preempt_fraction_range: tuple[float, float] = (0.1, 0.5)
    preempt_duty: float = 0.3
    deploy_dv_mps: float = 0.5
    deploy_jitter_mps: float = 0.05
    nav_along_track_m: float = 100.0
    nav_sma_m: float = 5.0
    episode_days: float = 365.0
    phase_tolerance_deg: float = 0.1
    drift_tolerance_deg_per_day: float = 0.01
    floor_altitude_km: float = 200.0
    reward_progress: float = 1.0
    reward_altitude: float = 1.0
    reward_success: float = 100.0
    start_date_range: tuple[str, str] | None = ("2000-01-02", "2022-12-31")
    start_f107a_min_sfu: float = 100.0
    substeps_per_day: int = 200

    def __post_init__(self) -> None:
        n = self.n_satellites
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 2 <= n <= MAX_SATELLITES:
            raise ValueError(f"n_satellites: must be an integer in [2, {MAX_SATELLITES}] (got {n!r})")
        object.__setattr__(self, "n_satellites", int(n))
        s = self.substeps_per_day
        lo, hi = SUBSTEPS_RANGE
        if isinstance(s, bool) or not isinstance(s, int | np.integer) or not lo <= s <= hi:
            raise ValueError(f"substeps_per_day: must be an integer in [{lo}, {hi}] (got {s!r})")
        object.__setattr__(self, "substeps_per_day", int(s))
        for name, bounds in RANGES.items():
            object.__setattr__(self, name, bounds.check(name, getattr(self, name)))
        for name, bounds in PAIR_RANGES.items():
            object.__setattr__(self, name, _pair(name, getattr(self, name), bounds))
        if self.inclination_deg is not None:
            object.__setattr__(
                self, "inclination_deg", Range(0.0, 180.0, "deg").check("inclination_deg", self.inclination_deg)
            )
        if not self.area_high_m2 > self.area_low_m2:
            raise ValueError(
                f"area_high_m2: must exceed area_low_m2 = {self.area_low_m2:g} m^2 (got {self.area_high_m2!r})"
            )
        if not float(self.episode_days).is_integer():
            raise ValueError(f"episode_days: must be a whole number of daily decisions (got {self.episode_days!r})")
        if self.start_date_range is None:
            raise ValueError("start_date_range: the flock flies real space weather; give (first, last) ISO dates")
        object.__setattr__(self, "start_date_range", _date_range(self.start_date_range, self.episode_days + 1.0))
        if start_days(self.start_date_range, self.start_f107a_min_sfu).size == 0:
            raise ValueError(
                f"start_f107a_min_sfu: no day of start_date_range {self.start_date_range} has an 81-day mean F10.7 "
                f">= {self.start_f107a_min_sfu:g} sfu"
            )

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> PhaseDragConfig:
        """The config of `gym.make("PhaseDrag-v0", **kwargs)`; ValueError naming an unknown parameter."""
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(kwargs) - set(names))
        if unknown:
            raise ValueError(f"{unknown[0]}: not a parameter of PhaseDrag-v0; its parameters are {', '.join(names)}")
        return cls(**kwargs)

    @property
    def ballistic_low(self) -> float:
        """Nominal C_D A / m of the low-drag attitude [m^2/kg]."""
        return self.drag_coefficient * self.area_low_m2 / self.mass_kg

    @property
    def ballistic_high(self) -> float:
        """Nominal C_D A / m of the high-drag attitude [m^2/kg]."""
        return self.drag_coefficient * self.area_high_m2 / self.mass_kg


def slot_offsets_deg(n: int) -> NDArray[np.float64]:
    """Slot k's offset [deg] in the flock's frame: (N-1)/2 * 360/N - k * 360/N, evenly spaced and centred, so
    that a flock released together spreads both ways from its centre."""
    spacing = 360.0 / n
    return np.asarray((n - 1) / 2.0 * spacing - spacing * np.arange(n), dtype=np.float64)


def slot_errors_deg(phase_rad: NDArray[np.float64], offsets_deg: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each satellite's error [deg, (-180, 180]] to its slot: u_k - offset_k - (their circular mean)."""
    rel = phase_rad - np.radians(offsets_deg)
    centre = math.atan2(float(np.sin(rel).sum()), float(np.cos(rel).sum()))
    err = np.degrees(rel - centre)
    return np.asarray(180.0 - np.mod(180.0 - err, 360.0), dtype=np.float64)


class PhaseDragEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """Phase a CubeSat flock into evenly spaced slots on its orbit with differential drag alone.

    ## Description

    N satellites are released together on one circular sun-synchronous orbit (Planet's Flock 2p: Foster et
    al. 2018). None has a thruster: each switches its attitude between a low-drag and a high-drag
    cross-section, and the decay that the high-drag share buys lowers its orbit, so it drifts ahead
    (d(du)/dt = -(3/2) n da / a). The flock must spread into N slots 360/N deg apart in mean argument of
    latitude and stop there, with matched drift, giving up as little altitude (lifetime) as it can. Every
    satellite flies J2 gravity and NRLMSIS 2.1 drag of the real space weather (`PhaseDragConfig`); the fleet
    steps in one kernel call, the hourly NRLMSIS rows computed once for the whole flock.

    ## Action Space

    `Box(-1, 1, (N,), float32)`: satellite k flies the high-drag attitude for the share (a_k + 1) / 2 of
    the coming day (of the part not pre-empted).

    ## Observation Space

    `Box((4N + 1,), float32)`: for satellite k at entries 4k..4k+3, from the day's orbit determination:

    | entry | observation | scale | unit |
    |---|---|---|---|
    | 4k | phase error to its slot, in (-180, 180] | / 180 | deg |
    | 4k+1 | drift relative to the flock's mean, clipped to +-10 | / 1 | deg/day |
    | 4k+2 | semi-major axis change since deployment, clipped to +-10 | / 10 | km |
    | 4k+3 | share of the coming day free of pre-emption | 1 | - |
    | 4N | days elapsed / episode_days | 1 | - |

    The slots: the flock keeps its deployment order, the satellite released slowest (lowest, drifting
    ahead) taking the slot farthest ahead (`slot_offsets_deg`); errors are in the flock's frame (the
    circular mean of the satellites' offsets from their slots), so no satellite is the reference.

    ## Rewards

    A sum of named terms (in `info`): `reward_progress` x the day's fall of the mean |phase error| [deg]
    (truth), minus `reward_altitude` x the day's mean altitude loss [km] (a satellite that re-entered counts
    its orbit down to the floor), plus `reward_success` once the flock is phased.

    ## Starting State

    A start date drawn from `start_date_range`, the orbit's node and the release point uniform, the
    release velocities and hidden errors of `PhaseDragConfig`; one commissioning day in the low-drag
    attitude before the first observation.

    ## Episode End

    Terminated when phased (every satellite within `phase_tolerance_deg` of its slot, relative drift
    under `drift_tolerance_deg_per_day`, truth) or when a satellite falls below `floor_altitude_km`;
    truncated after `episode_days` decisions.

    ## Arguments

    `gym.make("PhaseDrag-v0", n_satellites=12, render_mode=None, **kwargs)`: the fields of `PhaseDragConfig`;
    `render_mode="rgb_array"` makes `render()` return a frame of the flock on its ring (slots as ticks) and
    every satellite's slot error so far (`orbit_gym.render_flock`).
    `reset(options={"start_date": "2016-03-01"})` pins the start date.

    ## Info

    `phase_error_deg` (N,), `drift_deg_per_day` (N,), `phased`, `days_elapsed`, `altitude_loss_m` (mean over
    the flock), `free_share` (N,), the reward terms `reward_progress`, `reward_altitude`, `reward_success`,
    and per satellite `progress_deg` (N,) and `altitude_loss_day_m` (N,), which the multi-agent env's
    individual rewards use.

    ## Version History

    - v0: first version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}  # noqa: RUF012 (gymnasium's convention)

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: must be None or 'rgb_array' (got {render_mode!r})")
        self.render_mode = render_mode
        self._errors: list[NDArray[np.float64]] = []
        self._renderer: Any = None
        self.config = c = PhaseDragConfig.from_kwargs(**kwargs)
        n = c.n_satellites
        self.n_satellites = n
        announce_module_compile("physics/phasing.py", "advance_fleet", "the flock's kernel", 15)
        self.action_space = spaces.Box(-1.0, 1.0, (n,), np.float32)
        low = np.tile(np.array([-1.0, -FEATURE_LIMIT, -FEATURE_LIMIT, 0.0], np.float32), n)
        high = np.tile(np.array([1.0, FEATURE_LIMIT, FEATURE_LIMIT, 1.0], np.float32), n)
        self.observation_space = spaces.Box(
            np.append(low, np.float32(0.0)), np.append(high, np.float32(1.0)), dtype=np.float32
        )
        self.max_episode_steps = int(c.episode_days)
        self.offsets_deg = slot_offsets_deg(n)
        self._a0 = R_EARTH + c.altitude_km * 1e3
        self._inclination = (
            float(sun_synchronous_inclination(self._a0))
            if c.inclination_deg is None
            else math.radians(c.inclination_deg)
        )
        self._h = DAY_S / c.substeps_per_day
        # an NRLMSIS force evaluation costs ~10 of the evaluations run_parallel counts (a density 250-300 ns and
        # the rest of the step, against 30 ns)
        self._parallel = run_parallel(n, c.substeps_per_day * EVALUATIONS_PER_STEP["dop853"] * 10.0)
        self._floor = c.floor_altitude_km * 1e3
        self._states = np.zeros((n, 6))
        self._out = np.zeros((n, N_FLEET_OUT))
        self.last_observation = np.zeros(self.observation_space.shape, np.float32)
        self._has_reset = False

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None  # a matplotlib figure: drawn again after unpickling
        return state

    # --- reset and step ---------------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        start = self._start_option(options)  # before seeding: a rejected reset changes nothing
        super().reset(seed=seed)
        c, rng, n = self.config, self.np_random, self.n_satellites
        if start is None:
            days = start_days(c.start_date_range, c.start_f107a_min_sfu)
            start = float(days[int(rng.integers(days.size))])
        self._epoch = start
        raan, u0 = rng.uniform(0.0, 2.0 * math.pi, 2)
        dv = c.deploy_dv_mps * (2.0 * np.arange(n) / (n - 1) - 1.0) + c.deploy_jitter_mps * rng.standard_normal(n)
        # hidden truth: per-satellite C_D A / m of the low-drag mode and authority (high minus low)
        b_low = c.ballistic_low * (1.0 + np.clip(c.ballistic_sigma * rng.standard_normal(n), -0.5, 0.5))
        lo, hi = c.authority_error_range
        authority = (c.ballistic_high - c.ballistic_low) * (1.0 + rng.uniform(lo, hi, n))
        self._b_low, self._authority = b_low, authority
        inc = self._inclination
        r, v = coe_to_rv(self._a0, 0.0, inc, raan, 0.0, u0)
        speed = float(np.linalg.norm(v))
        self._states[:, :3] = r
        self._states[:, 3:] = v[None, :] * (1.0 + dv[:, None] / speed)
        # slot order: the smallest release velocity (lowest orbit, drifting ahead) takes the slot farthest ahead
        self._slot_of = np.empty(n, dtype=np.int64)
        self._slot_of[np.argsort(dv, kind="stable")] = np.arange(n)
        self._force = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=c.ballistic_low, epoch=self._epoch)
        self._eph = self._force.ephemeris(0.0, (c.episode_days + 1.0) * DAY_S)  # every hour of the episode, once
        self._sma0 = self._advance(np.zeros(n), 0)  # commissioning day, low drag
        self._sma_prev = self._sma0.copy()
        self._days = 0
        self._free = self._draw_free()
        err = slot_errors_deg(self._out[:, F_PHASE], self.offsets_deg[self._slot_of])
        self._err_prev = err
        self._errors = [err]
        self._renderer = None
        self._has_reset = True
        obs = self._observe()
        return obs, self._info(err, self._drift_deg_per_day(), np.zeros(n), np.zeros(n), (0.0, 0.0, 0.0), False)

    def step(self, action: Any) -> tuple[NDArray[np.float32], SupportsFloat, bool, bool, dict[str, Any]]:
        if not self._has_reset:
            raise gym.error.ResetNeeded("Call reset() before step().")
        n, c = self.n_satellites, self.config
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            a = np.full(0, np.nan)
        if a.shape != (n,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action: must be {n} finite numbers in [-1, 1] (got {action!r}); the state is unchanged")
        duty = (np.clip(a, -1.0, 1.0) + 1.0) / 2.0
        share = self._free * duty + (1.0 - self._free) * c.preempt_duty
        sma = self._advance(share, self._days + 1)
        self._days += 1
        err = slot_errors_deg(self._out[:, F_PHASE], self.offsets_deg[self._slot_of])
        progress = np.abs(self._err_prev) - np.abs(err)
        loss_day = self._sma_prev - sma
        self._err_prev, self._sma_prev = err, sma
        if self.render_mode is not None:
            self._errors.append(err)
        drift = self._drift_deg_per_day()
        phased = self._phased(err, drift)
        low = bool(np.any(self._out[:, F_STEPS] < c.substeps_per_day))
        terms = (
            c.reward_progress * float(progress.mean()),
            -c.reward_altitude * float(loss_day.mean()) / 1e3,
            c.reward_success if phased else 0.0,
        )
        self._free = self._draw_free()
        truncated = self._days >= self.max_episode_steps
        info = self._info(err, drift, progress, loss_day, terms, phased)
        return self._observe(), float(sum(terms)), phased or low, truncated and not (phased or low), info

    def render(self) -> NDArray[np.uint8] | None:  # type: ignore[override]
        """render_mode "rgb_array": a frame of the flock on its ring and the slot errors so far (else None)."""
        if self.render_mode is None:
            return None
        if not self._has_reset:
            raise gym.error.ResetNeeded("Call reset() before render().")
        if self._renderer is None:
            from orbit_gym.render_flock import FlockRenderer  # matplotlib is imported only here

            self._renderer = FlockRenderer(self.offsets_deg[self._slot_of], self.config.episode_days)
        return self._renderer.draw(np.array(self._errors))

    @property
    def slots(self) -> NDArray[np.int64]:
        """Each satellite's slot index (0: farthest ahead) for this episode."""
        return self._slot_of.copy()

    # --- pieces -------------------------------------------------------------------------------------------
    def _advance(self, share: NDArray[np.float64], day: int) -> NDArray[np.float64]:
        """Fly day `day` (0: commissioning) with high-drag shares `share` (N,); the energy semi-major axes [m]."""
        scale = (self._b_low + share * self._authority) / self.config.ballistic_low
        eph, e0, edt = self._eph
        with PARALLEL_LOCK:
            advance_fleet(
                self._states,
                self.config.substeps_per_day,
                self._h,
                self._force.params,
                self._force.table,
                scale,
                self._floor,
                day * DAY_S,
                eph,
                e0,
                edt,
                self._parallel,
                self._out,
            )
        # a satellite that ended its day below the floor has given up the orbit down to the floor; where its last
        # step ended beneath that (inside the Earth, at absurd drag) says nothing more
        return np.maximum(self._out[:, F_SMA], R_EARTH + self._floor)

    def _draw_free(self) -> NDArray[np.float64]:
        """The coming day's share free of pre-emption, per satellite (scheduled: known before the decision)."""
        c, rng, n = self.config, self.np_random, self.n_satellites
        hit = rng.random(n) < c.preempt_probability
        lo, hi = c.preempt_fraction_range
        taken = rng.uniform(lo, hi, n)
        return np.where(hit, 1.0 - taken, 1.0)

    def _drift_deg_per_day(self) -> NDArray[np.float64]:
        rate = self._out[:, F_RATE]
        return np.degrees(rate - rate.mean()) * DAY_S

    def _phased(self, err: NDArray[np.float64], drift: NDArray[np.float64]) -> bool:
        c = self.config
        return bool(
            np.all(np.abs(err) <= c.phase_tolerance_deg) and np.all(np.abs(drift) <= c.drift_tolerance_deg_per_day)
        )

    def _observe(self) -> NDArray[np.float32]:
        """The day's orbit determination: truth plus along-track and semi-major-axis errors."""
        c, rng, n = self.config, self.np_random, self.n_satellites
        a = np.maximum(self._out[:, F_SMA], R_EARTH + self._floor)  # as `_advance`: no orbit below the floor
        nav_sma = a + c.nav_sma_m * rng.standard_normal(n)
        nav_u = self._out[:, F_PHASE] + c.nav_along_track_m / a * rng.standard_normal(n)
        mean_motion = np.sqrt(MU_EARTH / a**3)
        nav_rate = self._out[:, F_RATE] - 1.5 * mean_motion * (nav_sma - a) / a
        err = slot_errors_deg(nav_u, self.offsets_deg[self._slot_of])
        drift = np.degrees(nav_rate - nav_rate.mean()) * DAY_S
        obs = np.empty(N_FEATURES * n + 1)
        f = obs[:-1].reshape(n, N_FEATURES)
        f[:, O_PHASE] = err / PHASE_SCALE_DEG
        f[:, O_DRIFT] = np.clip(drift / DRIFT_SCALE_DEG_PER_DAY, -FEATURE_LIMIT, FEATURE_LIMIT)
        f[:, O_ALTITUDE] = np.clip((nav_sma - self._sma0) / ALTITUDE_SCALE_M, -FEATURE_LIMIT, FEATURE_LIMIT)
        f[:, O_FREE] = self._free
        obs[-1] = min(self._days / c.episode_days, 1.0)
        self.last_observation = obs.astype(np.float32)
        return self.last_observation.copy()

    def _info(
        self,
        err: NDArray[np.float64],
        drift: NDArray[np.float64],
        progress: NDArray[np.float64],
        loss_day: NDArray[np.float64],
        terms: tuple[float, float, float],
        phased: bool,
    ) -> dict[str, Any]:
        return {
            "phase_error_deg": err.copy(),
            "drift_deg_per_day": drift,
            "phased": phased,
            "days_elapsed": float(self._days),
            "altitude_loss_m": float((self._sma0 - self._sma_prev).mean()),
            "free_share": self._free.copy(),
            "progress_deg": progress,
            "altitude_loss_day_m": loss_day,
            "reward_progress": terms[0],
            "reward_altitude": terms[1],
            "reward_success": terms[2],
        }

    def _start_option(self, options: dict[str, Any] | None) -> float | None:
        if options is None:
            return None
        unknown = sorted(set(options) - {"start_date"})
        if unknown:
            raise ValueError(f"options[{unknown[0]!r}]: not an option of PhaseDrag-v0; its options are 'start_date'")
        if "start_date" not in options:
            return None
        day = check_start_date("options['start_date']", options["start_date"], self.config.episode_days + 1.0)
        return seconds_since_j2000(day.isoformat())


__all__ = ["SIN2017", "PhaseDragConfig", "PhaseDragEnv", "slot_errors_deg", "slot_offsets_deg"]
