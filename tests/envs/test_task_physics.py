"""The realistic tasks' physics through the env: space weather, navigation error, shadow and power, the slot."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import orbit_gym  # noqa: F401
from orbit_gym.envs.pack import WH, thruster_power_w
from orbit_gym.envs.sensors import sma_sigma
from orbit_gym.physics import MU_EARTH, R_EARTH, NRLMSISTable, sun_position
from orbit_gym.physics.time import seconds_since_j2000

ZERO = np.zeros(3, dtype=np.float32)
CALM = {"outage_rate_per_day": 0.0, "thrust_scale_sigma": 0.0, "pointing_sigma_deg": 0.0}
PINNED = {"sma_offset_m": 0.0, "eccentricity": 0.0, "density_scale": 1.0}


def _run(env: gym.Env, action: np.ndarray, steps: int) -> list[dict[str, Any]]:
    infos = []
    for _ in range(steps):
        _, _, term, trunc, info = env.step(action)
        infos.append(info)
        if term or trunc:
            break
    return infos


@pytest.mark.parametrize("decision_s", [600.0, 7200.0])  # a decision longer than the rows' hour, too
def test_density_is_nrlmsis_at_the_spacecraft_for_the_episode_dates(decision_s: float) -> None:
    env = gym.make("OrbitKeepRealistic-v0", **CALM, decision_interval_s=decision_s, band_m=2000.0)
    env.reset(seed=3, options={**PINNED, "start_date": "2024-05-10"})
    msis = NRLMSISTable(mode="interpolated")  # -v0's
    epoch = seconds_since_j2000("2024-05-10")
    for _ in range(6):
        info = _run(env, ZERO, 7 if decision_s < 1000 else 1)[-1]
        r = env.unwrapped._sim[0:3].copy()
        # the env's density at its end state, against the atmosphere evaluated at that place and time
        want = float(msis.density_at(epoch + info["sim_time_s"], r)) * info["density_scale"]
        assert info["density_kg_m3"] == pytest.approx(want, rel=5e-3)  # hourly rows vs exact rows


@pytest.mark.parametrize(("storm", "quiet"), [("2003-10-29", "2003-10-20"), ("2024-05-10", "2024-05-01")])
def test_a_storm_day_decays_faster_by_the_ratio_of_the_densities(storm: str, quiet: str) -> None:
    def day(date: str) -> tuple[float, float]:
        env = gym.make("OrbitKeepRealistic-v0", **CALM, nav_position_sigma_m=0.0, nav_velocity_sigma_mps=0.0)
        _, info0 = env.reset(seed=11, options={**PINNED, "start_date": date})
        infos = _run(env, ZERO, 48)  # 8 hours (the +-1.5 km box ends a free fall within a day in a storm)
        assert len(infos) == 48
        decay = info0["sma_error_m"] - infos[-1]["sma_error_m"]
        return decay, float(np.mean([i["density_kg_m3"] for i in infos]))

    (d_storm, rho_storm), (d_quiet, rho_quiet) = day(storm), day(quiet)
    assert rho_storm > 1.3 * rho_quiet  # the storm is there, in the atmosphere of those days (at 300 km)
    assert d_storm / d_quiet == pytest.approx(rho_storm / rho_quiet, rel=0.02)


def test_navigation_error_of_the_observed_sma_has_the_documented_sigma_and_no_bias() -> None:
    env = gym.make("OrbitKeepRealistic-v0", **CALM, drag=False)
    env.reset(seed=4)
    band = env.unwrapped.config.band_m
    sigma_r, sigma_v = 10.0, 0.1
    errors, sigmas = [], []
    for _ in range(10_000):
        obs, _, term, trunc, info = env.step(ZERO)
        errors.append(obs[0] * band - info["sma_error_m"])
        s = env.unwrapped._sim
        r, v = float(np.linalg.norm(s[0:3])), float(np.linalg.norm(s[3:6]))
        sigmas.append(sma_sigma(info["sma_error_m"] + R_EARTH + 300e3, r, v, sigma_r, sigma_v))
        if term or trunc:
            env.reset()
    e = np.array(errors)
    expected = math.sqrt(np.mean(np.square(sigmas)))
    assert 170.0 < expected < 180.0  # ~174 m at 300 km for 10 m / 0.1 m/s
    assert e.std() == pytest.approx(expected, rel=0.10)
    assert abs(e.mean()) < 3.0 * expected / math.sqrt(e.size)


def test_with_an_empty_battery_no_delta_v_is_delivered_in_shadow() -> None:
    env = gym.make("OrbitKeepRealistic-v0", **CALM, drag=False)
    _, info = env.reset(seed=2, options={**PINNED, "start_date": "2021-03-20", "battery_charge_fraction": 0.0})
    sunlit_before = info["sunlit"]
    dark_steps = 0
    for info in _run(env, np.array([0.0, 0.0, 1.0], dtype=np.float32), 300):
        if sunlit_before == 0.0 and info["sunlit"] == 0.0:
            assert info["step_delta_v_mps"] == 0.0
            dark_steps += 1
        sunlit_before = info["sunlit"]
    assert dark_steps >= 30


def test_the_battery_follows_its_charge_and_draw_rates() -> None:
    env = gym.make("OrbitKeepRealistic-v0", **CALM, drag=False)
    _, info = env.reset(seed=2, options={**PINNED, "start_date": "2021-03-20", "battery_charge_fraction": 0.7})
    cfg = env.unwrapped.config
    dt = cfg.decision_interval_s
    charge = min(cfg.solar_power_w - cfg.bus_power_w, cfg.battery_charge_w) * dt / WH  # [Wh] a sunlit step
    drain = cfg.bus_power_w * dt / WH  # [Wh] a dark step
    full = cfg.battery_capacity_wh
    seen = {"sun": 0, "dark": 0}
    previous = info
    # No thrust: the array charges, the bus draws. A step whose start and end are both lit (or dark) is so
    # throughout: the shadow lasts ~35 min, the step 10 (this seed's steps miss the ~10 s penumbra).
    for info in _run(env, ZERO, 200):
        if previous["sunlit"] == info["sunlit"] == 1.0:
            assert info["battery_wh"] == pytest.approx(min(previous["battery_wh"] + charge, full), abs=1e-9)
            seen["sun"] += 1
        if previous["sunlit"] == info["sunlit"] == 0.0:
            assert info["battery_wh"] == pytest.approx(previous["battery_wh"] - drain, abs=1e-9)
            seen["dark"] += 1
        previous = info
    assert seen["sun"] >= 20 and seen["dark"] >= 10
    # with full thrust the thruster draws its documented power on top: 163 W at 10 mN and 1500 s
    assert thruster_power_w(cfg) == pytest.approx(0.01 * 1500 * 9.80665 / 2 / 0.45)


def test_the_sunlit_fraction_matches_the_shadow_geometry_of_the_date() -> None:
    env = gym.make("OrbitKeepRealistic-v0", **CALM, drag=False, episode_days=3.0)
    env.reset(seed=6, options={**PINNED, "start_date": "2021-03-20"})
    lit, expected = [], []
    for info in _run(env, ZERO, 432):
        s = env.unwrapped._sim
        r, v = s[0:3], s[3:6]
        h = np.cross(r, v)
        when = seconds_since_j2000("2021-03-20") + info["sim_time_s"]
        sun = sun_position(when)  # seconds since J2000
        beta = math.asin(float(np.dot(h / np.linalg.norm(h), sun / np.linalg.norm(sun))))
        a = float(np.linalg.norm(r))
        c = math.sqrt(1.0 - (R_EARTH / a) ** 2) / math.cos(beta)
        expected.append(0.0 if c >= 1.0 else math.acos(c) / math.pi)  # shadow fraction of a circular orbit
        lit.append(info["sunlit"])
    assert 1.0 - np.mean(lit) == pytest.approx(np.mean(expected), abs=0.03)
    assert 0.25 < np.mean(expected) < 0.42  # a real shadow season (beta small at the equinox)


def test_full_thrust_for_two_days_delivers_less_than_the_unconstrained_delta_v() -> None:
    kw = {**CALM, "drag": False, "min_throttle": 0.0, "episode_days": 2.0}
    options = {**PINNED, "start_date": "2021-03-20", "thrust_scale": 1.0}
    normal = np.array([0.0, 0.0, 1.0], dtype=np.float32)  # out of plane: the sma stays in its band
    dv = {}
    for power in (180.0, 0.0):
        env = gym.make("OrbitKeepRealistic-v0", **kw, solar_power_w=power)
        env.reset(seed=1, options=options)
        dv[power] = _run(env, normal, 288)[-1]["delta_v_mps"]
    cfg = env.unwrapped.config
    dry, wet = cfg.wet_mass_kg - cfg.propellant_kg, cfg.wet_mass_kg
    t = 2 * 86400.0
    unconstrained = cfg.isp_s * 9.80665 * math.log(wet / (wet - cfg.max_thrust_n * t / (cfg.isp_s * 9.80665)))
    assert dry > 0 and dv[0.0] == pytest.approx(unconstrained, rel=1e-9)
    assert 0.3 * unconstrained < dv[180.0] < 0.9 * unconstrained


def test_slot_error_grows_as_the_double_integral_of_the_drag_decay() -> None:
    env = gym.make("SlotKeep-v0", **CALM, nav_position_sigma_m=0.0, nav_velocity_sigma_mps=0.0)
    _, info0 = env.reset(seed=5, options={**PINNED, "start_date": "2019-06-01", "slot_offset_m": 0.0})
    assert abs(info0["slot_error_m"]) < 1e-6
    infos = _run(env, ZERO, 120)
    assert len(infos) == 120
    t = np.array([0.0] + [i["sim_time_s"] for i in infos])
    da = np.array([0.0] + [i["sma_error_m"] for i in infos])
    slot = np.array([0.0] + [i["slot_error_m"] for i in infos])
    n = math.sqrt(MU_EARTH / (R_EARTH + 300e3) ** 3)
    predicted = -1.5 * n * np.concatenate([[0.0], np.cumsum(0.5 * (da[1:] + da[:-1]) * np.diff(t))])
    assert slot[-1] > 20e3  # drag lowered the orbit: the satellite ran ahead, tens of km in 20 hours
    assert slot[-1] == pytest.approx(predicted[-1], rel=0.10)
    # quadratic in time: half the time, a quarter of the error (within the day's changing density)
    assert slot[60] / slot[-1] == pytest.approx(0.25, abs=0.06)


def test_a_constant_drag_equal_thrust_from_a_centred_start_keeps_the_slot_for_a_day() -> None:
    kw = {**CALM, "min_throttle": 0.0, "nav_position_sigma_m": 0.0, "nav_velocity_sigma_mps": 0.0}
    options = {**PINNED, "start_date": "2019-06-01", "slot_offset_m": 0.0, "thrust_scale": 1.0}
    env = gym.make("SlotKeep-v0", **kw)
    env.reset(seed=5, options=options)
    drag = _run(env, ZERO, 144)  # the uncontrolled day (the sma box may end it early): drag's mean
    mean_drag = drag[-1]["drag_delta_v_mps"] / drag[-1]["sim_time_s"]  # [m/s^2]
    cfg = env.unwrapped.config
    command = np.array([0.0, mean_drag / (cfg.max_thrust_n / cfg.wet_mass_kg), 0.0], dtype=np.float32)
    env.reset(seed=5, options=options)
    infos = _run(env, command, 144)
    assert len(infos) == 144 and all(i["in_window"] for i in infos)
    assert infos[-1]["delta_v_mps"] == pytest.approx(
        drag[-1]["drag_delta_v_mps"] * 144 * 600 / drag[-1]["sim_time_s"], rel=0.05
    )
