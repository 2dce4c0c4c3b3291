"""The ideal task's kernels (`kernel.machinery` None: numba drops the realistic machinery before typing) fly
exactly what the full kernels fly on the same scenario, single and vector env, through episode ends."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import orbit_gym  # noqa: F401  (registers the tasks)
from orbit_gym.envs.kernel import machinery
from orbit_gym.envs.layout import C_EPHEMERIS, C_FORECAST, C_OBSERVE_SPACECRAFT, C_OUT_RATE, C_SOLAR_W, C_TASK


def test_only_a_scenario_without_the_realistic_machinery_gets_the_ideal_kernels() -> None:
    ideal = gym.make("OrbitKeep-v0").unwrapped._packed  # type: ignore[attr-defined]
    assert ideal.full is None and machinery(ideal.cfg) is None
    for env_id in ("OrbitKeepRealistic-v0", "SlotKeep-v0", "OrbitKeepRealistic-v1", "SlotKeep-v1"):
        assert gym.make(env_id).unwrapped._packed.full is True, env_id  # type: ignore[attr-defined]
    for k in (C_EPHEMERIS, C_OBSERVE_SPACECRAFT, C_FORECAST, C_SOLAR_W, C_OUT_RATE, C_TASK):
        cfg = ideal.cfg.copy()
        cfg[k] = 1.0
        assert machinery(cfg) is True, k


def _fly(env: gym.Env, steps: int) -> list[np.ndarray]:  # type: ignore[type-arg]
    rng = np.random.default_rng(1)
    obs, info = env.reset(seed=7)
    seen = [obs, np.array(list(info.values()), dtype=np.float64)]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1.0, 1.0, 3).astype(np.float32))
        seen += [obs, np.array([reward, *info.values()], dtype=np.float64)]
        if terminated or truncated:
            obs, info = env.reset()
            seen += [obs]
    return seen


@pytest.mark.parametrize("kwargs", [{}, {"zonal_degree": 4, "decision_interval_s": 1800.0}, {"band_m": 100.0}])
def test_the_ideal_kernels_fly_what_the_full_kernels_fly(kwargs: dict[str, float]) -> None:
    ideal = gym.make("OrbitKeep-v0", **kwargs)
    full = gym.make("OrbitKeep-v0", **kwargs)
    assert ideal.unwrapped._packed.full is None  # type: ignore[attr-defined]
    full.unwrapped._packed = dataclasses.replace(full.unwrapped._packed, full=True)  # type: ignore[attr-defined]
    for a, b in zip(_fly(ideal, 400), _fly(full, 400), strict=True):
        assert np.array_equal(a, b)


def test_the_vector_env_on_the_ideal_kernels_flies_what_it_flies_on_the_full_ones() -> None:
    ideal = gym.make_vec("OrbitKeep-v0", num_envs=5, band_m=150.0)
    full = gym.make_vec("OrbitKeep-v0", num_envs=5, band_m=150.0)
    full._packed = dataclasses.replace(full._packed, full=True)  # type: ignore[attr-defined]
    rng = np.random.default_rng(2)
    for venv in (ideal, full):
        venv.reset(seed=3)
    ended = 0
    for _ in range(300):
        actions = rng.uniform(-1.0, 1.0, (5, 3)).astype(np.float32)
        a, b = ideal.step(actions), full.step(actions)
        for x, y in zip(a[:4], b[:4], strict=True):
            assert np.array_equal(x, y)
        assert all(np.array_equal(a[4][k], b[4][k]) for k in a[4])
        ended += int(np.sum(a[2] | a[3]))
    assert ended > 0  # autoresets were part of it
