"""The fuzzing contract of OrbitKeep-v0, shared by tests/envs/test_fuzz.py and benchmarks/fuzz_env.py.

Strategies draw kwargs over every documented range (`orbit_gym.envs.config.RANGES`;
hypothesis favours the ends of each range), mostly in combinations that can
be valid (a target above the floor, an integrator step within the decision
interval, propellant below the mass), now and then one invalid value, and
reset options inside and outside their ranges. `fuzz` runs one case: every
observation, reward and info value must be finite and every observation
inside its space, and the only exceptions allowed are ValueErrors whose
message starts with the name of the input they refuse.
"""

from __future__ import annotations

import math
from collections import Counter
from datetime import date, timedelta
from typing import Any

import numpy as np
from hypothesis import strategies as st

from orbit_gym.envs import RESET_OPTIONS, OrbitKeepVectorEnv, SlotKeepConfig, parameter_names
from orbit_gym.envs.config import ATMOSPHERES, FLAGS, PAIRS, RANGES, SCALE_RANGE

INVALID: tuple[Any, ...] = (math.nan, -math.inf, -1.0, 1e300, 5e-324, "500", True, None, (1.0,))
NAMES = (*parameter_names(SlotKeepConfig), "options", "unknown parameter", "action")


def inside(name: str) -> st.SearchStrategy[float]:
    bounds = RANGES[name]
    return st.floats(bounds.low, bounds.high, exclude_min=bounds.low_open)


@st.composite
def env_kwargs(draw: st.DrawFn) -> dict[str, Any]:
    """Env kwargs: each parameter at its default or drawn over its documented range."""
    kwargs: dict[str, Any] = {}
    for name in RANGES:
        if draw(st.booleans()):
            kwargs[name] = draw(inside(name))
    # Mostly combinations that can be valid; the raw draws above keep the rest of the space covered.
    # (Hypothesis shrinks integers toward 0: 0 picks the likely-valid branch.)
    if draw(st.integers(0, 3)) < 3:  # a floor the air can be followed at, a box that fits above it
        if "reentry_altitude_km" in kwargs:
            kwargs["reentry_altitude_km"] = draw(st.floats(80.0, 1000.0))
        floor = kwargs.get("reentry_altitude_km", 120.0)
        multiple = kwargs.get("box_multiple", 3.0)
        kwargs["band_m"] = min(kwargs.get("band_m", 500.0), (1990.0 - floor) * 1e3 / (2.0 * multiple))
        box_km = multiple * kwargs["band_m"] / 1e3
        kwargs["target_altitude_km"] = draw(st.floats(floor + box_km + 0.01 * (2000.0 - floor - box_km), 2000.0))
    wet = kwargs.get("wet_mass_kg", 100.0)
    if "propellant_kg" in kwargs or wet <= 5.0:
        kwargs["propellant_kg"] = wet * draw(st.floats(0.0, 0.999999))
    if "max_thrust_n" in kwargs and draw(st.integers(0, 3)) < 3:  # up to ~1 g on the dry mass
        dry = wet - kwargs.get("propellant_kg", min(5.0, 0.05 * wet))
        kwargs["max_thrust_n"] = min(max(dry * draw(st.floats(1e-7, 9.0)), 1e-6), 1e4)
    if "eccentricity_max" in kwargs and draw(st.integers(0, 3)) < 3:
        kwargs["eccentricity_max"] = draw(st.floats(0.0, 0.03))
    kwargs["integrator"] = draw(st.sampled_from(["dop853", "rk4"]))
    decision = kwargs.get("decision_interval_s", 600.0)
    if draw(st.integers(0, 3)) < 3:
        longest = 80.0 if kwargs["integrator"] == "rk4" else 340.0  # within the step limit of a low orbit
        kwargs["integrator_step_s"] = min(decision, draw(st.floats(1.0, longest)))
    if "episode_days" in kwargs and draw(st.integers(0, 3)) < 3:
        kwargs["episode_days"] = draw(st.floats(decision / 86400.0, 3650.0))
    for name in FLAGS:
        kwargs[name] = draw(st.booleans())
    kwargs["atmosphere"] = draw(st.sampled_from(ATMOSPHERES))
    if draw(st.integers(0, 3)) < 3 and (kwargs["atmosphere"] == "nrlmsis" or kwargs["third_bodies"]):
        days = math.ceil(kwargs.get("episode_days", 10.0)) + 60
        latest = max(date(2025, 7, 1) - timedelta(days=min(days, 30_000)), date(1957, 10, 2))
        first = draw(st.dates(date(1957, 10, 2), latest))  # a calendar the episodes fit in (else refused)
        kwargs["start_date_range"] = (first.isoformat(), (first + timedelta(days=draw(st.integers(0, 60)))).isoformat())
        if kwargs["atmosphere"] == "nrlmsis":
            kwargs["geodetic_height"] = True
    if draw(st.integers(0, 9)) < 9:  # the storm fields act on NRLMSIS (and the forecast on spacecraft entries)
        if kwargs["atmosphere"] == "nrlmsis":
            kwargs["atmosphere_mode"] = draw(st.sampled_from(["storm", "daily", "interpolated"]))
        else:
            for name in ("density_error_quiet", "density_error_storm", "density_error_storm_bias"):
                kwargs.pop(name, None)
        kwargs["forecast"] = False  # OrbitKeep-v0 and the vector env of the fuzz have no spacecraft entries
    if draw(st.booleans()):
        kwargs["zonal_degree"] = draw(st.integers(2, 6))
    if draw(st.booleans()):
        lo = draw(st.floats(0.01, 240.0))
        kwargs["outage_hours"] = (lo, draw(st.floats(lo, 240.0)))
    if draw(st.booleans()):
        lo = draw(st.floats(0.0, 1.0))
        kwargs["initial_charge_range"] = (lo, draw(st.floats(lo, 1.0)))
    if draw(st.booleans()):
        lo = draw(st.floats(SCALE_RANGE.low, SCALE_RANGE.high))
        kwargs["density_scale_range"] = (lo, draw(st.floats(lo, SCALE_RANGE.high)))
    if draw(st.integers(0, 9)) == 9:  # now and then one invalid value
        name = draw(st.sampled_from([*RANGES, *FLAGS, *PAIRS, "integrator", "zonal_degree", "no_such_kwarg"]))
        kwargs[name] = draw(st.sampled_from(INVALID))
    return kwargs


@st.composite
def reset_options(draw: st.DrawFn) -> dict[str, Any] | None:
    """None, or some scenario values pinned inside (and around) their ranges; now and then a bad one."""
    if draw(st.booleans()):
        return None
    options: dict[str, Any] = {}
    for key in RESET_OPTIONS:
        if draw(st.integers(0, 2)) == 2:
            if key == "sma_offset_m":
                options[key] = draw(st.floats(-3000.0, 3000.0))
            elif key == "density_scale":
                options[key] = draw(st.floats(SCALE_RANGE.low, SCALE_RANGE.high))
            elif key == "eccentricity":
                options[key] = draw(st.floats(0.0, 0.05))
            elif key == "start_date":
                options[key] = draw(st.dates(date(1950, 1, 1), date(2030, 1, 1))).isoformat()
            elif key in ("thrust_scale", "battery_charge_fraction"):
                options[key] = draw(st.floats(-0.5, 1.5))
            else:
                options[key] = draw(st.floats(-10.0, 10.0))
    if draw(st.integers(0, 9)) == 9:
        options[draw(st.sampled_from([*RESET_OPTIONS, "solar_flux"]))] = draw(st.sampled_from(INVALID))
    return options


SINGLE = {"single": "OrbitKeep-v0", "realistic": "OrbitKeepRealistic-v0", "slot": "SlotKeep-v0"}
"""fuzz kinds that run one env through gym.make, and their task"""


def refused_with_a_name(exc: ValueError) -> bool:
    return str(exc).startswith(NAMES)


def check(space: Any, obs: Any, reward: Any, info: dict[str, Any]) -> None:
    """AssertionError unless everything is finite and every observation is inside `space`."""
    for name, value in [("observation", obs), ("reward", reward), *info.items()]:
        if name.startswith("_") or name in ("final_obs", "final_info"):
            continue
        assert np.all(np.isfinite(np.asarray(value, dtype=np.float64))), f"non-finite {name}: {value}"
    for o in np.reshape(obs, (-1, space.shape[0])):
        assert space.contains(o), f"observation outside its space: {o}"


def _actions(rng: np.random.Generator, shape: tuple[int, ...], k: int, invalid: bool) -> Any:
    if invalid and k % 53 == 11:
        return (np.full(shape, np.nan), "abc", np.zeros(shape, dtype=complex), {"thrust": 1})[k % 4]
    if k % 7 == 3:
        return rng.uniform(-1e6, 1e6, shape)  # far outside [-1, 1]: clipped
    if k % 11 == 5:
        a = np.zeros(shape, dtype=np.float32)
        a[..., 1] = 1.0  # full prograde
        return a
    return rng.uniform(-1.5, 1.5, shape).astype(np.float32)


def fuzz(
    kind: str,
    kwargs: dict[str, Any],
    options: dict[str, Any] | None,
    seed: int,
    step_budget: int,
    counts: Counter[str] | None = None,
    invalid_actions: bool = False,
) -> int:
    """One case: "single" (gym.make), "vector3" / "vector64" (the native env, 64 on the parallel kernel), or
    "realistic" / "slot" (gym.make of OrbitKeepRealistic-v0 / SlotKeep-v0, the kwargs over their defaults).

    Returns the steps taken (at most `step_budget` satellite-substeps' worth of work); tallies into `counts`.
    """
    counts = Counter() if counts is None else counts
    try:
        if kind in SINGLE:
            import gymnasium as gym

            env: Any = gym.make(SINGLE[kind], disable_env_checker=True, **kwargs)
            space, shape, config = env.observation_space, (3,), env.unwrapped.config
        else:
            n = int(kind.removeprefix("vector"))
            env = OrbitKeepVectorEnv(n, max_episode_steps=40, **kwargs)
            env._parallel = n >= 64  # the parallel kernel too, whatever the batch's size
            space, shape, config = env.single_observation_space, (n, 3), env.config
    except ValueError as exc:
        assert refused_with_a_name(exc), exc
        counts["configurations refused"] += 1
        counts[f"refused: {str(exc).split(':')[0][:40]}"] += 1
        return 0
    counts[f"configurations run ({kind})"] += 1
    rows = 1 if kind in SINGLE else shape[0]
    steps = max(3, step_budget // (config.substeps * rows))
    rng = np.random.default_rng(seed)
    try:
        obs, info = env.reset(seed=seed, options=options)
    except ValueError as exc:
        assert refused_with_a_name(exc), exc
        counts["resets refused"] += 1
        obs, info = env.reset(seed=seed)
    check(space, obs, 0.0, info)
    taken = 0
    for k in range(steps):
        try:
            obs, reward, terminated, truncated, info = env.step(_actions(rng, shape, k, invalid_actions))
        except ValueError as exc:
            assert refused_with_a_name(exc), exc
            counts["actions refused"] += 1
            continue
        taken += 1
        check(space, obs, reward, info)
        counts["terminations"] += int(np.sum(terminated))
        counts["satellite-steps"] += rows
        if kind in SINGLE and (terminated or truncated):
            obs, info = env.reset()
            check(space, obs, 0.0, info)
    env.close()
    counts["steps"] += taken
    return taken


# --- the flock (PhaseDrag-v0) -------------------------------------------------------------------------------
@st.composite
def flock_kwargs(draw: st.DrawFn) -> dict[str, Any]:
    """PhaseDrag-v0 kwargs: each parameter at its default or drawn over its documented range; small flocks
    and few substeps (the contract, not the cost, is under test); now and then one invalid value."""
    from orbit_gym.envs.phase_drag import PAIR_RANGES
    from orbit_gym.envs.phase_drag import RANGES as FLOCK_RANGES

    kwargs: dict[str, Any] = {}
    for name, bounds in FLOCK_RANGES.items():
        if name != "episode_days" and draw(st.booleans()):
            kwargs[name] = draw(st.floats(bounds.low, bounds.high, exclude_min=bounds.low_open))
    for name, bounds in PAIR_RANGES.items():
        if draw(st.booleans()):
            lo = draw(st.floats(bounds.low, bounds.high))
            kwargs[name] = (lo, draw(st.floats(lo, bounds.high)))
    if "start_f107a_min_sfu" in kwargs:
        kwargs["start_f107a_min_sfu"] = min(kwargs["start_f107a_min_sfu"], 200.0)
    kwargs["n_satellites"] = draw(st.integers(2, 5))
    kwargs["substeps_per_day"] = draw(st.integers(144, 200))
    kwargs["episode_days"] = float(draw(st.integers(1, 12)))
    if draw(st.booleans()):
        kwargs["inclination_deg"] = draw(st.floats(0.0, 180.0))
    if draw(st.integers(0, 9)) == 9:
        name = draw(st.sampled_from([*FLOCK_RANGES, *PAIR_RANGES, "n_satellites", "inclination_deg", "no_such"]))
        kwargs[name] = draw(st.sampled_from(INVALID))
    return kwargs


FLOCK_NAMES = ("n_satellites", "substeps_per_day", "inclination_deg", "start_date_range", "options", "action")


def fuzz_flock(
    kwargs: dict[str, Any], start: str | None, seed: int, steps: int, counts: Counter[str] | None = None
) -> int:
    """One PhaseDrag-v0 case through gym.make: finite observations, rewards and infos inside the space, or a
    ValueError naming its input. Returns the steps taken; tallies into `counts`."""
    import gymnasium as gym

    from orbit_gym.envs.phase_drag import PAIR_RANGES
    from orbit_gym.envs.phase_drag import RANGES as FLOCK_RANGES

    names = (*FLOCK_NAMES, *FLOCK_RANGES, *PAIR_RANGES, "no_such")
    counts = Counter() if counts is None else counts
    try:
        env = gym.make("PhaseDrag-v0", disable_env_checker=True, **kwargs)
    except ValueError as exc:
        assert str(exc).startswith(names), exc
        counts["flock configurations refused"] += 1
        return 0
    counts["flock configurations run"] += 1
    space, n = env.observation_space, env.unwrapped.n_satellites
    rng = np.random.default_rng(seed)
    try:
        obs, info = env.reset(seed=seed, options=None if start is None else {"start_date": start})
    except ValueError as exc:
        assert str(exc).startswith(names), exc
        counts["flock resets refused"] += 1
        obs, info = env.reset(seed=seed)
    check(space, obs, 0.0, info)
    taken = 0
    for k in range(steps):
        action = _actions(rng, (n,), k, True)
        try:
            obs, reward, terminated, truncated, info = env.step(action)
        except ValueError as exc:
            assert str(exc).startswith(names), exc
            counts["flock actions refused"] += 1
            continue
        taken += 1
        check(space, obs, reward, info)
        counts["flock satellite-days"] += n
        if terminated or truncated:
            counts["flock terminations"] += int(terminated)
            obs, info = env.reset()
            check(space, obs, 0.0, info)
    counts["flock steps"] += taken
    return taken
