"""The native vector env in lock-step with Gymnasium's SyncVectorEnv over single envs, and its API."""

from typing import Any

import gymnasium as gym
import numba
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from gymnasium.wrappers.vector import RecordEpisodeStatistics

from orbit_gym.envs import OrbitKeepVectorEnv

from .helpers import lock_step_actions

N, HORIZON = 4, 30


def _actions(steps: int, n: int = N) -> np.ndarray:
    return lock_step_actions(steps, n)


def _assert_infos_equal(native: dict[str, Any], reference: dict[str, Any]) -> None:
    assert set(native) == set(reference)
    for key, value in reference.items():
        if key == "final_obs":
            for got, want in zip(native[key], value, strict=True):
                assert (got is None and want is None) or np.array_equal(got, want)
        elif isinstance(value, dict):
            _assert_infos_equal(native[key], value)
        else:
            assert native[key].dtype == value.dtype, key
            assert np.array_equal(native[key], value), key


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_lock_step_with_sync_vector_env_through_episode_ends(mode: AutoresetMode) -> None:
    native = gym.make_vec(
        "OrbitKeep-v0",
        num_envs=N,
        vectorization_mode="vector_entry_point",
        max_episode_steps=HORIZON,
        autoreset_mode=mode,
    )
    reference = gym.make_vec(
        "OrbitKeep-v0",
        num_envs=N,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": mode},
        max_episode_steps=HORIZON,
    )
    assert isinstance(native.unwrapped, OrbitKeepVectorEnv)
    obs_n, info_n = native.reset(seed=42)
    obs_r, info_r = reference.reset(seed=42)
    assert np.array_equal(obs_n, obs_r)
    _assert_infos_equal(info_n, info_r)
    ends = {"terminated": 0, "truncated": 0}
    for a in _actions(100):
        out_n = native.step(a)
        out_r = reference.step(a)
        for got, want in zip(out_n[:4], out_r[:4], strict=True):
            assert got.dtype == want.dtype and np.array_equal(got, want)
        _assert_infos_equal(out_n[4], out_r[4])
        ends["terminated"] += int(out_r[2].sum())
        ends["truncated"] += int(out_r[3].sum())
    assert ends["terminated"] >= 6 and ends["truncated"] >= 3  # the run crossed several episode ends of both kinds


def test_reset_seeds_sub_env_i_with_seed_plus_i() -> None:
    native = OrbitKeepVectorEnv(3)
    obs, _ = native.reset(seed=7)
    for i in range(3):
        single, _ = gym.make("OrbitKeep-v0").reset(seed=7 + i)
        assert np.array_equal(obs[i], single)
    obs_list, _ = native.reset(seed=[9, None, 11])
    assert np.array_equal(obs_list[0], gym.make("OrbitKeep-v0").reset(seed=9)[0])
    assert np.array_equal(obs_list[2], gym.make("OrbitKeep-v0").reset(seed=11)[0])


def test_reset_mask_resets_only_the_selected_sub_envs() -> None:
    native = OrbitKeepVectorEnv(3)
    native.reset(seed=0)
    moved, *_ = native.step(np.full((3, 3), 0.5, dtype=np.float32))
    obs, info = native.reset(seed=100, options={"reset_mask": np.array([False, True, False])})
    assert np.array_equal(obs[[0, 2]], moved[[0, 2]])
    assert np.array_equal(obs[1], gym.make("OrbitKeep-v0").reset(seed=101)[0])
    assert list(info["_sma_error_m"]) == [False, True, False]


def test_make_vec_modes_give_the_same_spaces() -> None:
    envs = {
        mode: gym.make_vec("OrbitKeep-v0", num_envs=2, vectorization_mode=mode)
        for mode in ("sync", "async", "vector_entry_point")
    }
    default = gym.make_vec("OrbitKeep-v0", num_envs=2)
    assert isinstance(default.unwrapped, OrbitKeepVectorEnv)
    native = envs["vector_entry_point"]
    for env in envs.values():
        assert env.observation_space == native.observation_space
        assert env.action_space == native.action_space
        assert env.single_observation_space == native.single_observation_space
        assert env.single_action_space == native.single_action_space
    for env in envs.values():
        env.close()


def test_record_episode_statistics_works_on_the_native_env() -> None:
    env = RecordEpisodeStatistics(OrbitKeepVectorEnv(2, max_episode_steps=10))
    env.reset(seed=0)
    returns = np.zeros(2)
    for _ in range(10):
        _, rewards, _, truncated, infos = env.step(np.zeros((2, 3), dtype=np.float32))
        returns += rewards
    assert truncated.all() and "episode" in infos
    np.testing.assert_allclose(infos["episode"]["r"], returns)
    assert list(infos["episode"]["l"]) == [10, 10]


def test_results_do_not_depend_on_the_parallel_path_or_the_thread_count() -> None:
    n = 64
    actions = np.random.default_rng(0).uniform(-1, 1, (5, n, 3))
    runs = []
    previous = numba.get_num_threads()
    try:
        for parallel, threads in [(False, previous), *((True, t) for t in sorted({1, numba.config.NUMBA_NUM_THREADS}))]:
            numba.set_num_threads(threads)
            env = OrbitKeepVectorEnv(n)
            env._parallel = parallel  # small batches run serially by default (orbit_gym._threading)
            env.reset(seed=3)
            runs.append([env.step(a)[0] for a in actions])
    finally:
        numba.set_num_threads(previous)
    assert all(np.array_equal(x, y) for run in runs[1:] for x, y in zip(run, runs[0], strict=True))
    single = gym.make("OrbitKeep-v0")
    single.reset(seed=3 + n - 1)
    for k, a in enumerate(actions):
        assert np.array_equal(single.step(a[-1])[0], runs[0][k][-1])


def test_large_batches_go_parallel_small_ones_do_not() -> None:
    assert not OrbitKeepVectorEnv(256)._parallel
    assert OrbitKeepVectorEnv(4096)._parallel
    assert OrbitKeepVectorEnv(512, integrator="rk4", integrator_step_s=10.0)._parallel  # 60 RK4 substeps a row


def test_render_returns_one_frame_per_sub_env() -> None:
    pytest.importorskip("matplotlib")
    env = OrbitKeepVectorEnv(2, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.zeros((2, 3), dtype=np.float32))
    frames = env.render()
    assert len(frames) == 2 and all(f.dtype == np.uint8 and f.ndim == 3 for f in frames)
    env.close()


@pytest.mark.parametrize(
    "bad",
    [np.zeros((N, 2)), np.zeros(3), np.zeros((N + 1, 3)), np.zeros((N, 3, 1))],
    ids=["(N,2)", "(3,)", "(N+1,3)", "(N,3,1)"],
)
def test_wrongly_shaped_actions_raise(bad: np.ndarray) -> None:
    env = OrbitKeepVectorEnv(N)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=rf"actions: expected shape \({N}, 3\)"):
        env.step(bad)


def test_non_finite_actions_raise_and_leave_the_state() -> None:
    env = OrbitKeepVectorEnv(N)
    env.reset(seed=0)
    before = env._sim.copy()
    bad = np.zeros((N, 3))
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="actions: must be finite"):
        env.step(bad)
    assert np.array_equal(env._sim, before)


@pytest.mark.parametrize("n", [0, -3, 2.5, True])
def test_num_envs_below_one_fails_at_construction(n: object) -> None:
    with pytest.raises(ValueError, match="num_envs: must be an integer >= 1"):
        OrbitKeepVectorEnv(n)  # type: ignore[arg-type]


def test_bad_vector_arguments_fail() -> None:
    with pytest.raises(
        ValueError, match=r"autoreset_mode: must be AutoresetMode\.NEXT_STEP or AutoresetMode\.SAME_STEP"
    ):
        OrbitKeepVectorEnv(2, autoreset_mode="disabled")
    with pytest.raises(ValueError, match="max_episode_steps: must be None or an integer >= 1"):
        OrbitKeepVectorEnv(2, max_episode_steps=0)
    with pytest.raises(ValueError, match=r"band_m: must be in \[1, 100000\] m"):
        gym.make_vec("OrbitKeep-v0", num_envs=2, band_m=-1.0)


def test_a_refused_construction_leaves_nothing_to_fail_on_collection(monkeypatch: pytest.MonkeyPatch) -> None:
    """gymnasium 1.2's VectorEnv.__del__ closes even an env whose __init__ raised: that close must not fail
    (it did, as an 'exception ignored in __del__' for every env an RLlib runner was refused)."""
    import gc
    import sys

    raised: list[object] = []
    monkeypatch.setattr(sys, "unraisablehook", raised.append)
    for kwargs in ({"band_m": -1.0}, {"autoreset_mode": "disabled"}, {"max_episode_steps": 0}):
        with pytest.raises(ValueError) as info:
            OrbitKeepVectorEnv(2, **kwargs)
        del info  # its traceback holds the half-built env
        gc.collect()
    assert raised == []
