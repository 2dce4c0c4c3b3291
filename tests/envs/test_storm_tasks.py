"""OrbitKeepRealistic-v1 and SlotKeep-v1: storm-time NRLMSIS without look-ahead, the density model's error
process, the forecast in the observation; -v0's dynamics when the storm fields take -v0's values."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import orbit_gym  # noqa: F401
from orbit_gym.envs import pack, spacecraft
from orbit_gym.envs.layout import (
    C_ERR_BIAS,
    C_ERR_PHI,
    C_ERR_QUIET,
    C_ERR_STORM,
    N_CFG,
    N_SIM,
    S_ERR_K,
    S_KEY,
)
from orbit_gym.physics.model_error import BIAS_STORM, SIGMA_QUIET, SIGMA_STORM, error_moments
from orbit_gym.physics.nrlmsis import daily_indices
from orbit_gym.physics.time import seconds_since_j2000
from tests.physics.helpers import quiet_after

V0_STORM_FIELDS = {
    "atmosphere_mode": "interpolated",
    "density_error_quiet": 0.0,
    "density_error_storm": 0.0,
    "density_error_storm_bias": 0.0,
    "forecast": False,
}


WIDE = {"band_m": 10000.0}
"""a band that two storm days of free fall stay in"""


def _fly(env: gym.Env, steps: int, seed: int, date: str) -> tuple[np.ndarray, list[dict]]:
    """Random small along-track commands from `date`; the observations and infos."""
    obs, info = env.reset(seed=seed, options={"start_date": date})
    rng = np.random.default_rng(seed)
    observations, infos = [obs], [info]
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(np.array([0.0, rng.uniform(0.0, 0.3), 0.0], dtype=np.float32))
        observations.append(obs)
        infos.append(info)
        if term or trunc:
            break
    return np.array(observations), infos


@pytest.mark.parametrize(
    ("v0", "v1"), [("OrbitKeepRealistic-v0", "OrbitKeepRealistic-v1"), ("SlotKeep-v0", "SlotKeep-v1")]
)
def test_v1_with_v0_values_of_the_storm_fields_is_v0_bit_for_bit(v0: str, v1: str) -> None:
    obs0, info0 = _fly(gym.make(v0), 150, 3, "2024-05-09")
    obs1, info1 = _fly(gym.make(v1, **V0_STORM_FIELDS), 150, 3, "2024-05-09")
    np.testing.assert_array_equal(obs0, obs1)
    assert [i["density_kg_m3"] for i in info0] == [i["density_kg_m3"] for i in info1]
    assert all(i["density_model_error"] == i["density_scale"] for i in info1)


@pytest.mark.parametrize("env_id", ["OrbitKeepRealistic-v1", "SlotKeep-v1"])
def test_v1_observes_the_forecast_issued_at_midnight_and_reports_the_model_error(env_id: str) -> None:
    slot = {} if env_id.startswith("OrbitKeep") else {"window_m": 1e6, "initial_offset_fraction": 0.0}
    env = gym.make(env_id, **WIDE, **slot)
    n0 = 18 if env_id.startswith("OrbitKeep") else 20
    assert env.observation_space.shape == (n0 + 4,)
    obs, infos = _fly(env, 300, 5, "2024-05-09")  # through the storm of 10 May
    forecast = obs[:, n0 : n0 + 3]
    steps_a_day = 144
    for day in range(len(obs) // steps_a_day):
        block = forecast[day * steps_a_day : (day + 1) * steps_a_day]
        assert np.all(block == block[0])  # one issue a day, at 00 UT
    assert np.any(forecast[steps_a_day] != forecast[0])
    assert len(obs) == 301 and all(env.observation_space.contains(o) for o in obs)
    watch = obs[:, n0 + 3]
    np.testing.assert_array_equal(watch, (forecast.max(1) >= 0.3).astype(np.float32))
    errors = np.array([i["density_model_error"] / i["density_scale"] for i in infos])
    assert np.all(np.isfinite(errors)) and np.all(errors > 0.0)
    assert errors.std() > 0.01  # a process, not a constant


def test_no_look_ahead_the_v1_spacecraft_meets_the_storm_when_it_comes(monkeypatch: pytest.MonkeyPatch) -> None:
    """From 2024-05-09 00 UT, the same episode in the real history and in one whose 3-hourly ap stays quiet from
    the storm's first interval (10 May 15 UT) on: density, observation and model error are identical, bit for
    bit, until that interval has begun, and differ from the hour after it."""
    steps = 252  # 42 h
    real_obs, real = _fly(gym.make("OrbitKeepRealistic-v1", **WIDE), steps, 7, "2024-05-09")
    onset = seconds_since_j2000("2024-05-10T15:00") - seconds_since_j2000("2024-05-09")
    quiet = quiet_after(daily_indices(), seconds_since_j2000("2024-05-10T15:00"))
    monkeypatch.setattr(pack, "daily_indices", lambda: quiet)
    calm_obs, calm = _fly(gym.make("OrbitKeepRealistic-v1", **WIDE), steps, 7, "2024-05-09")
    assert len(real) == len(calm) == steps + 1
    t = np.array([i["sim_time_s"] for i in real])
    same = np.array([a["density_kg_m3"] == b["density_kg_m3"] for a, b in zip(real, calm, strict=True)])
    assert np.all(same[t <= onset])
    np.testing.assert_array_equal(real_obs[t <= onset], calm_obs[t <= onset])
    assert not np.any(same[t > onset + 3600.0])


def test_the_kernels_error_process_has_its_documented_spread_per_activity_class() -> None:
    """The env's own process (keyed draws, hourly rows): mean and std of ln(truth / NRLMSIS) per activity class
    over 40,000 hours match `physics.model_error`'s parameters."""
    cfg = np.zeros(N_CFG)
    cfg[C_ERR_QUIET], cfg[C_ERR_STORM], cfg[C_ERR_BIAS] = SIGMA_QUIET, SIGMA_STORM, BIAS_STORM
    cfg[C_ERR_PHI] = math.exp(-1.0 / 12.0)
    for activity in (4.0, 100.0, 300.0):
        sim = np.zeros(N_SIM)
        sim[S_KEY], sim[S_ERR_K] = 12345.0, spacecraft.NO_WINDOW
        x = np.array([spacecraft._density_error(sim, cfg, float(k), activity) for k in range(-1, 40_000)])
        mean, sd = error_moments(activity, SIGMA_QUIET, SIGMA_STORM, BIAS_STORM)
        assert x.mean() == pytest.approx(mean, abs=0.1 * sd)
        assert x.std() == pytest.approx(sd, rel=0.1)
        assert np.corrcoef(x[:-12], x[12:])[0, 1] == pytest.approx(math.exp(-1.0), abs=0.08)


@pytest.mark.parametrize(
    ("env_id", "kwargs", "message"),
    [
        ("OrbitKeepRealistic-v1", {"atmosphere_mode": "hourly"}, "atmosphere_mode: must be one of"),
        ("OrbitKeep-v0", {"density_error_storm": 0.3}, "atmosphere: density_error_storm > 0 act"),
        ("OrbitKeepRealistic-v1", {"density_error_quiet": -0.1}, "density_error_quiet: must be in"),
        ("OrbitKeepRealistic-v1", {"density_error_hours": 0.0}, "density_error_hours: must be in"),
        ("OrbitKeep-v0", {"forecast": True}, "forecast: the Ap forecast follows the space-weather history"),
        ("OrbitKeepRealistic-v1", {"forecast": 1}, "forecast: must be True or False"),
    ],
)
def test_bad_storm_fields_are_refused_naming_the_parameter(env_id: str, kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        gym.make(env_id, **kwargs)
