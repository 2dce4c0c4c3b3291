"""Every task id: Gymnasium's and SB3's checkers, determinism, pickling, lock-step single / vector / SB3
bridge through episode ends, one horizon whatever the constructor, the shared bad-input errors."""

from __future__ import annotations

import pickle
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import orbit_gym
from orbit_gym.envs import ENVS, VECTOR_ENVS

from .helpers import CONTRACT_INFO_KEYS, all_finite, lock_step_actions

IDS = orbit_gym.ENV_IDS
REALISTIC = ("OrbitKeepRealistic-v0", "SlotKeep-v0")
N, HORIZON = 4, 50


def _actions(steps: int, n: int = N) -> np.ndarray:
    return lock_step_actions(steps, n)


@pytest.mark.parametrize("env_id", IDS)
def test_registered_with_both_entry_points(env_id: str) -> None:
    env = gym.make(env_id)
    assert type(env.unwrapped) is ENVS[env_id]
    assert gym.make(f"orbit_gym:{env_id}").unwrapped.observation_space == env.observation_space
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    assert type(venv.unwrapped) is VECTOR_ENVS[env_id]
    assert venv.single_observation_space == env.observation_space


@pytest.mark.parametrize("env_id", IDS)
def test_checkers_pass_without_warnings(env_id: str) -> None:
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message="render_mode='human': matplotlib's backend")
        # Gymnasium's own notice on the -v0 ids, kept for reproducibility now that -v1 exists
        warnings.filterwarnings(
            "ignore", message=".*is out of date. You should consider upgrading", category=DeprecationWarning
        )
        check_env(gym.make(env_id).unwrapped)
        sb3_checker.check_env(gym.make(env_id).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_is_bit_identical_and_pickles_continue(env_id: str) -> None:
    actions = np.random.default_rng(3).uniform(-1, 1, (200, 3)).astype(np.float32)

    def run(env: gym.Env, acts: np.ndarray) -> list[Any]:
        out = []
        for a in acts:
            obs, r, term, trunc, info = env.step(a)
            out.append((obs.tobytes(), r, term, trunc, sorted(info.items())))
            if term or trunc:
                env.reset()
        return out

    a, b = gym.make(env_id), gym.make(env_id)
    a.reset(seed=7)
    b.reset(seed=7)
    assert run(a, actions[:100]) == run(b, actions[:100])
    clone = pickle.loads(pickle.dumps(a))
    assert run(a, actions[100:]) == run(clone, actions[100:])
    first = gym.make(env_id)
    o7, _ = first.reset(seed=7)
    o8, _ = first.reset(seed=8)
    assert not np.array_equal(o7, o8)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_lock_step_native_vs_sync_through_episode_ends(env_id: str, mode: AutoresetMode) -> None:
    kw: dict[str, Any] = {"max_episode_steps": HORIZON}
    native = gym.make_vec(env_id, num_envs=N, vectorization_mode="vector_entry_point", autoreset_mode=mode, **kw)
    reference = gym.make_vec(
        env_id, num_envs=N, vectorization_mode="sync", vector_kwargs={"autoreset_mode": mode}, **kw
    )
    obs_n, info_n = native.reset(seed=42)
    obs_r, info_r = reference.reset(seed=42)
    assert np.array_equal(obs_n, obs_r)
    for key in info_r:
        assert np.array_equal(info_n[key], info_r[key]), key
    ends = {"terminated": 0, "truncated": 0}
    for a in _actions(150):
        out_n, out_r = native.step(a), reference.step(a)
        for got, want in zip(out_n[:4], out_r[:4], strict=True):
            assert got.dtype == want.dtype and np.array_equal(got, want)
        assert set(out_n[4]) == set(out_r[4])
        for key, want in out_r[4].items():
            if key in ("final_obs", "final_info"):
                continue
            assert np.array_equal(out_n[4][key], want), key
        ends["terminated"] += int(out_r[2].sum())
        ends["truncated"] += int(out_r[3].sum())
    assert ends["terminated"] >= 2 and ends["truncated"] >= 2, ends


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_bridge_matches_dummy_vec_env(env_id: str) -> None:
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import DummyVecEnv

    from orbit_gym.sb3 import OrbitKeepSB3VecEnv

    bridge = OrbitKeepSB3VecEnv(N, env_id=env_id, max_episode_steps=HORIZON)
    dummy = DummyVecEnv([lambda: gym.make(env_id, max_episode_steps=HORIZON) for _ in range(N)])
    bridge.seed(123)
    dummy.seed(123)
    assert np.array_equal(bridge.reset(), dummy.reset())
    ends = 0
    for a in _actions(120):
        bridge.step_async(a)
        dummy.step_async(a)
        obs_b, rew_b, done_b, infos_b = bridge.step_wait()
        obs_d, rew_d, done_d, infos_d = dummy.step_wait()
        assert np.array_equal(obs_b, obs_d) and np.array_equal(rew_b, rew_d) and np.array_equal(done_b, done_d)
        for ib, idd in zip(infos_b, infos_d, strict=True):
            assert ib.keys() == idd.keys()
            if "terminal_observation" in idd:
                assert np.array_equal(ib["terminal_observation"], idd["terminal_observation"])
                ends += 1
            assert {k: v for k, v in ib.items() if k != "terminal_observation"} == {
                k: v for k, v in idd.items() if k != "terminal_observation"
            }
    assert ends >= 3


@pytest.mark.parametrize("env_id", IDS)
def test_the_horizon_is_the_same_whichever_way_the_env_is_built(env_id: str) -> None:
    pytest.importorskip("stable_baselines3")
    from orbit_gym.sb3 import make_sb3_vec_env

    kw = {"decision_interval_s": 300.0, "integrator_step_s": 150.0, "episode_days": 0.25, "drag": False}
    want = 72  # a quarter day of 5-minute decisions
    env = gym.make(env_id, **kw)
    env.reset(seed=0)
    zero = np.zeros(3, dtype=np.float32)
    for k in range(1, want + 1):
        obs, _, term, trunc, _ = env.step(zero)
        assert not term and trunc == (k == want), k
    assert obs[band_time_left_index(env_id)] == 0.0  # the time-left entry counts down to the same horizon
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", **kw)
    venv.reset(seed=0)
    for k in range(1, want + 1):
        _, _, term, trunc, _ = venv.step(np.zeros((2, 3), dtype=np.float32))
        assert not term.any() and bool(trunc.all()) == (k == want) and bool(trunc.any()) == (k == want)
    bridge = make_sb3_vec_env(env_id, 2, seed=0, **kw)
    bridge.reset()
    for k in range(1, want + 1):
        _, _, done, infos = bridge.step(np.zeros((2, 3), dtype=np.float32))
        assert bool(done.all()) == (k == want) and bool(done.any()) == (k == want)
    assert infos[0]["TimeLimit.truncated"] and infos[0]["episode"]["l"] == want


def band_time_left_index(env_id: str) -> int:
    return 8 if env_id.startswith("SlotKeep") else 6


@pytest.mark.parametrize("env_id", IDS)
def test_info_keys_and_reward_terms_sum_to_the_reward(env_id: str) -> None:
    env = gym.make(env_id)
    spec = env.unwrapped.task
    _, info = env.reset(seed=1)
    assert set(CONTRACT_INFO_KEYS) <= set(info) and tuple(info) == spec.info_keys
    if env_id in REALISTIC:
        assert {"sunlit", "density_kg_m3"} <= set(info)
        assert info["sunlit"] in (0.0, 1.0) and 1e-13 < info["density_kg_m3"] < 1e-9
    if env_id == "SlotKeep-v0":
        assert {"slot_error_m", "in_window"} <= set(info)
    rng = np.random.default_rng(0)
    for _ in range(300):
        obs, reward, term, trunc, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        assert all_finite(obs, reward, info) and env.observation_space.contains(obs)
        assert reward == pytest.approx(sum(info[k] for k in spec.reward_keys), abs=1e-12)
        if term or trunc:
            env.reset()
    assert spec.env_id == env_id
    doc = type(env.unwrapped).__doc__ or ""
    for key in spec.info_keys:
        assert key in doc or env_id == "OrbitKeep-v0" or key in (ENVS["OrbitKeep-v0"].__doc__ or ""), key


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"band_m": -1.0}, r"band_m: must be in \[1, 100000\] m"),
        ({"decision_interval_s": float("nan")}, r"decision_interval_s: must be in"),
        ({"no_such_kwarg": 1}, r"unknown parameter\(s\) \['no_such_kwarg'\]"),
        ({"min_throttle": 2.0}, r"min_throttle: must be in \[0, 1\]"),
        ({"zonal_degree": 7}, r"zonal_degree: must be an integer in \[2, 6\]"),
    ],
)
def test_bad_kwargs_fail_with_the_same_errors_for_every_task(env_id: str, kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        gym.make(env_id, **kwargs)
    with pytest.raises(ValueError, match=message):
        VECTOR_ENVS[env_id](2, **kwargs)


@pytest.mark.parametrize("env_id", IDS)
def test_bad_actions_and_options_fail_and_change_nothing(env_id: str) -> None:
    env = gym.make(env_id)
    env.reset(seed=0)
    state = env.unwrapped._sim.copy()
    with pytest.raises(ValueError, match="action: must be finite"):
        env.step(np.array([np.nan, 0.0, 0.0], dtype=np.float32))
    with pytest.raises(ValueError, match="options: unknown key 'solar_flux'"):
        env.reset(options={"solar_flux": 1.0})
    assert np.array_equal(env.unwrapped._sim, state)


@pytest.mark.parametrize("env_id", REALISTIC)
def test_start_dates_outside_the_history_name_the_covered_range(env_id: str) -> None:
    env = gym.make(env_id)
    covered = r"1957-10-02 to 2025-07-\d\d"
    with pytest.raises(ValueError, match=rf"options\['start_date'\]: 1950-01-01 is outside .* covers .*: {covered}"):
        env.reset(options={"start_date": "1950-01-01"})
    with pytest.raises(ValueError, match=rf"start_date_range\[1\]: 2031-01-01 is outside .*{covered}"):
        gym.make(env_id, start_date_range=("2000-01-01", "2031-01-01"))
    with pytest.raises(ValueError, match=r"options\['start_date'\]: must be an ISO 8601 date"):
        env.reset(options={"start_date": "yesterday"})
    with pytest.raises(ValueError, match=r"start_date_range: atmosphere='nrlmsis'"):
        gym.make(env_id, start_date_range=None)
    with pytest.raises(ValueError, match="options: unknown key 'start_date'; valid here"):
        gym.make("OrbitKeep-v0").reset(options={"start_date": "2024-05-10"})


def test_ideal_task_draws_keep_their_old_stream() -> None:
    # OrbitKeep-v0 draws six numbers a reset, as before the realistic tasks: its scenarios did not move
    env = gym.make("OrbitKeep-v0")
    env.reset(seed=5)
    state = env.unwrapped.np_random.bit_generator.state
    rng = np.random.default_rng(5)
    rng.random(6)
    assert state == rng.bit_generator.state


def test_slot_keep_renders_the_slot_error_against_its_window() -> None:
    pytest.importorskip("matplotlib")
    env = gym.make("SlotKeep-v0", render_mode="rgb_array")
    env.reset(seed=0, options={"slot_offset_m": 4000.0})
    for _ in range(20):
        env.step(np.zeros(3, dtype=np.float32))
    frame = env.render()
    renderer = env.unwrapped._renderer
    assert frame.shape == (256, 1000, 3) and renderer._band == 10_000.0 and renderer._box == 30_000.0
    assert renderer._error_title.startswith("slot error")
    history = np.asarray(env.unwrapped._history)
    assert history[-1, 1] == pytest.approx(env.unwrapped._info[18])  # the slot error is what it draws
    venv = gym.make_vec("SlotKeep-v0", num_envs=2, vectorization_mode="vector_entry_point", render_mode="rgb_array")
    venv.reset(seed=0)
    venv.step(np.zeros((2, 3), dtype=np.float32))
    assert all(f.shape == (256, 1000, 3) for f in venv.render())
