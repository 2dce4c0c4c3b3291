"""PhaseDrag-v0: checkers, determinism and pickling, the fleet's time-dependent rows computed once, reward terms,
bad inputs, the PettingZoo view (API and seed tests, lock-step with the centralised env), the phasing law."""

from __future__ import annotations

import itertools
import pickle
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import orbit_gym
from orbit_gym.controllers import CONTROLLERS
from orbit_gym.envs import PhaseDragEnv
from orbit_gym.envs.phase_drag import SIN2017, slot_errors_deg, slot_offsets_deg
from orbit_gym.physics import NRLMSISTable

SHORT = {"episode_days": 6}


def test_registered_and_checkers_pass_without_warnings() -> None:
    assert "PhaseDrag-v0" in orbit_gym.FLOCK_IDS and "PhaseDrag-v0" not in orbit_gym.ENV_IDS
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    env = gym.make("PhaseDrag-v0", **SHORT)
    assert type(env.unwrapped) is PhaseDragEnv
    assert env.action_space.shape == (12,) and env.observation_space.shape == (49,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make("PhaseDrag-v0", **SHORT).unwrapped)
        sb3_checker.check_env(gym.make("PhaseDrag-v0", **SHORT).unwrapped, warn=True)


def _run(env: gym.Env, actions: np.ndarray) -> list[Any]:
    out = []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs.tobytes(), r, term, trunc, {k: np.asarray(v).tobytes() for k, v in info.items()}))
        if term or trunc:
            env.reset()
    return out


def test_same_seed_is_bit_identical_and_pickles_continue() -> None:
    actions = np.random.default_rng(3).uniform(-1, 1, (10, 4)).astype(np.float32)
    a, b = gym.make("PhaseDrag-v0", n_satellites=4, **SHORT), gym.make("PhaseDrag-v0", n_satellites=4, **SHORT)
    oa, _ = a.reset(seed=7)
    ob, _ = b.reset(seed=7)
    assert np.array_equal(oa, ob)
    assert _run(a, actions[:4]) == _run(b, actions[:4])
    clone = pickle.loads(pickle.dumps(a))
    assert _run(a, actions[4:]) == _run(clone, actions[4:])
    o8, _ = b.reset(seed=8)
    assert not np.array_equal(oa, o8)


def test_the_flocks_rows_are_computed_once_per_episode_whatever_its_size(monkeypatch: pytest.MonkeyPatch) -> None:
    """The NRLMSIS coefficient rows depend only on time: one call at reset covers the whole episode for every
    satellite, and the steps compute none."""
    calls: list[int] = []
    real = NRLMSISTable.coefficient_rows

    def counting(self: NRLMSISTable, t: Any, *args: Any, **kwargs: Any) -> Any:
        calls.append(np.size(t))
        return real(self, t, *args, **kwargs)

    monkeypatch.setattr(NRLMSISTable, "coefficient_rows", counting)
    sizes = []
    for n in (2, 30):
        calls.clear()
        env = gym.make("PhaseDrag-v0", n_satellites=n, **SHORT)
        env.reset(seed=0)
        for _ in range(3):
            env.step(np.zeros(n, np.float32))
        assert len(calls) == 1
        sizes.append(calls[0])
    hours = (SHORT["episode_days"] + 1) * 24
    assert sizes[0] == sizes[1] and hours <= sizes[0] <= hours + 4


def test_info_keys_reward_terms_and_slots() -> None:
    env = gym.make("PhaseDrag-v0", **SHORT)
    obs, info = env.reset(seed=1, options={"start_date": "2014-03-01"})
    assert set(info) >= {"phase_error_deg", "phased", "days_elapsed", "altitude_loss_m"}
    # released together a day ago: the errors are minus the centred slot offsets (and a day of drift)
    offsets = slot_offsets_deg(12)
    np.testing.assert_allclose(np.sort(info["phase_error_deg"]), np.sort(-offsets), atol=5.0)
    for _ in range(3):
        obs, r, _, _, info = env.step(env.action_space.sample())
        assert r == pytest.approx(info["reward_progress"] + info["reward_altitude"] + info["reward_success"])
        assert info["reward_progress"] == pytest.approx(info["progress_deg"].mean())
        assert info["reward_altitude"] == pytest.approx(-info["altitude_loss_day_m"].mean() / 1e3)
        assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs)
    assert info["days_elapsed"] == 3.0 and info["altitude_loss_m"] > 0.0
    err = slot_errors_deg(np.radians(offsets + 17.0), offsets)
    np.testing.assert_allclose(err, 0.0, atol=1e-9)  # a flock on its slots, wherever it is


def test_truncates_at_the_horizon() -> None:
    env = gym.make("PhaseDrag-v0", n_satellites=3, episode_days=2)
    env.reset(seed=0)
    assert env.step(np.zeros(3, np.float32))[3] is False
    assert env.step(np.zeros(3, np.float32))[3] is True


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_satellites": 1}, "n_satellites: must be an integer in"),
        ({"n_satellites": 2.5}, "n_satellites: must be an integer in"),
        ({"altitude_km": 100.0}, "altitude_km: must be in"),
        ({"area_high_m2": 0.01}, "area_high_m2: must exceed area_low_m2"),
        ({"authority_error_range": (0.5, 0.1)}, "authority_error_range: must satisfy low <= high"),
        ({"episode_days": 2.5}, "episode_days: must be a whole number"),
        ({"start_f107a_min_sfu": 249.0}, "start_f107a_min_sfu: no day"),
        ({"start_date_range": ("1900-01-01", "1901-01-01")}, "start_date_range\\[0\\]: 1900-01-01 is outside"),
        ({"substeps_per_day": 5}, "substeps_per_day: must be an integer in"),
        ({"wet_mass_kg": 5.0}, "wet_mass_kg: not a parameter of PhaseDrag-v0"),
    ],
)
def test_bad_kwargs_name_the_parameter_and_range(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        gym.make("PhaseDrag-v0", **kwargs)


def test_bad_actions_and_options_fail_and_change_nothing() -> None:
    env = gym.make("PhaseDrag-v0", n_satellites=3, **SHORT)
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match="options\\['start_date'\\]"):
        env.reset(options={"start_date": "1900-01-01"})
    with pytest.raises(ValueError, match="options\\['bogus'\\]"):
        env.reset(options={"bogus": 1})
    env.reset(seed=0)
    before = pickle.dumps(env.unwrapped._states)
    for bad in (np.full(3, np.nan, np.float32), np.zeros(4, np.float32), {"thrust": 1}, "abc"):
        with pytest.raises(ValueError, match="action: must be 3 finite numbers"):
            env.step(bad)
    assert pickle.dumps(env.unwrapped._states) == before


def test_parallel_env_passes_pettingzoo_tests_and_steps_the_centralised_env_bit_for_bit() -> None:
    pz = pytest.importorskip("pettingzoo.test")
    from orbit_gym.multiagent import phase_drag_v0

    pz.parallel_api_test(phase_drag_v0.parallel_env(n_satellites=4, **SHORT), num_cycles=8)
    pz.parallel_seed_test(lambda: phase_drag_v0.parallel_env(n_satellites=4, **SHORT))
    par = phase_drag_v0.parallel_env(n_satellites=5, reward="individual", **SHORT)
    central = gym.make("PhaseDrag-v0", n_satellites=5, **SHORT)
    obs, _ = par.reset(seed=4)
    cobs, _ = central.reset(seed=4)
    assert np.array_equal(par.state(), cobs)
    rng = np.random.default_rng(0)
    for _ in range(SHORT["episode_days"]):
        a = rng.uniform(-1, 1, 5).astype(np.float32)
        obs, rewards, terms, truncs, infos = par.step({f"sat_{k}": a[k : k + 1] for k in range(5)})
        cobs, r, term, trunc, info = central.step(a)
        assert np.array_equal(par.state(), cobs)
        for k in range(5):
            assert np.array_equal(obs[f"sat_{k}"][:4], cobs[4 * k : 4 * k + 4])
            assert infos[f"sat_{k}"]["phase_error_deg"] == info["phase_error_deg"][k]
        assert np.mean(list(rewards.values())) == pytest.approx(r)
        assert all(v == term for v in terms.values()) and all(v == trunc for v in truncs.values())
    assert par.agents == []
    with pytest.raises(ValueError, match="reward: must be one of"):
        phase_drag_v0.parallel_env(reward="greedy")


def test_ring_neighbours_are_the_adjacent_slots() -> None:
    pytest.importorskip("pettingzoo")
    from orbit_gym.multiagent import phase_drag_v0

    par = phase_drag_v0.parallel_env(n_satellites=6, **SHORT)
    obs, _ = par.reset(seed=2)
    central = par.env
    slots = central.slots
    sat_of = np.argsort(slots)
    f = central.last_observation[:-1].reshape(6, 4)
    for k in range(6):
        ahead, behind = sat_of[(slots[k] - 1) % 6], sat_of[(slots[k] + 1) % 6]
        assert np.array_equal(
            obs[f"sat_{k}"], np.concatenate([f[k], f[ahead], f[behind], central.last_observation[-1:]])
        )


def test_phase_pd_reads_the_flock_and_commands_shares() -> None:
    law = CONTROLLERS["phase_pd"]()
    env = gym.make("PhaseDrag-v0", **SHORT)
    obs, _ = env.reset(seed=0)
    action, _ = law.predict(obs)
    assert action.shape == (12,) and env.action_space.contains(action)
    assert action.min() == -1.0  # the satellite that needs drag least flies low drag
    batch, _ = law.predict(np.stack([obs, obs]))
    assert batch.shape == (2, 12) and np.array_equal(batch[0], action)


def test_lp_mpc_phases_a_flock_released_together_and_its_horizon_shrinks() -> None:
    env = gym.make("PhaseDrag-v0", n_satellites=3, episode_days=120, **SIN2017)
    law = CONTROLLERS["phase_lp_mpc"](altitude_km=475.0, preempt_duty=0.0, expected_free=1.0, prior_c1_m=100.0)
    obs, info = env.reset(seed=0, options={"start_date": "2001-11-01"})  # solar maximum: strong authority
    state, start, horizons = None, True, []
    while True:
        action, state = law.predict(obs, state, np.array([start]))
        start = False
        horizons.append(state[0].horizon)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert terminated and info["phased"] and info["days_elapsed"] < 60  # 36 days measured
    assert np.abs(info["phase_error_deg"]).max() <= 0.1
    # the first plan (prior decay) is long; then, with the decay fitted, the horizon shrinks towards the end
    # ([90, 29, 29, 28, 27, 24, ..., 12, 11, 13, 13, 8, ..., 2, 1] measured)
    assert horizons[-1] <= 2 and sum(b > a for a, b in itertools.pairwise(horizons[1:])) <= 3


def test_lp_mpc_plans_are_feasible_only_from_a_long_enough_horizon() -> None:
    law = CONTROLLERS["phase_lp_mpc"]()
    err, drift = np.array([-20.0, 20.0]), np.zeros(2)
    lo, hi = np.zeros(2), np.ones(2)
    assert law._lp(err, drift, 0.05, lo, hi, 5, soft=False) is None  # 40 deg apart cannot close in 5 days
    plan = law._lp(err, drift, 0.05, lo, hi, 80, soft=False)
    assert plan is not None and plan[0] > plan[1]  # the one behind its slot flies more drag (lower, faster)
    soft = law._lp(err, drift, 0.05, lo, hi, 5, soft=True)
    assert soft is not None and soft[0] == pytest.approx(1.0) and soft[1] == pytest.approx(0.0)


def test_laws_reset_their_memory_at_episode_starts_and_batch() -> None:
    env = gym.make("PhaseDrag-v0", n_satellites=4, **SHORT)
    obs, _ = env.reset(seed=0)
    law = CONTROLLERS["phase_lp_mpc"]()
    one, state = law.predict(obs, None, np.array([True]))
    batch, states = law.predict(np.stack([obs, obs]), None, np.array([True, True]))
    assert np.array_equal(batch[0], one) and np.array_equal(batch[1], one) and len(states) == 2
    again, _ = law.predict(obs, state, np.array([True]))  # a new episode: the same first plan
    assert np.array_equal(again, one) and env.action_space.contains(one)


def test_make_vec_syncs_copies_and_sb3_ppo_learns_on_it() -> None:
    ppo = pytest.importorskip("stable_baselines3").PPO
    venv = gym.make_vec("PhaseDrag-v0", num_envs=2, n_satellites=3, episode_days=4)
    obs, _ = venv.reset(seed=0)
    assert type(venv).__name__ == "SyncVectorEnv" and obs.shape == (2, 13)
    model = ppo("MlpPolicy", gym.make("PhaseDrag-v0", n_satellites=3, episode_days=8), n_steps=64, batch_size=32,
                n_epochs=1, seed=0, device="cpu")  # fmt: skip
    model.learn(128)
    action, _ = model.predict(obs[0], deterministic=True)
    assert action.shape == (3,)


def test_shared_policy_vec_env_is_the_parallel_env_agent_by_agent_and_resets_whole_flocks() -> None:
    """Sub-env e * N + k is agent k of copy e: its observation, reward and info, step for step; a flock whose
    episode ends is reset at once with its last observation in `terminal_observation`; seeds as SB3's."""
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("pettingzoo")
    from orbit_gym.multiagent import phase_drag_v0
    from orbit_gym.sb3 import SharedPolicyVecEnv

    kwargs = {"n_satellites": 3, "episode_days": 3, "reward": "individual"}
    venv = SharedPolicyVecEnv(lambda: phase_drag_v0.parallel_env(**kwargs), 2)
    copies = [phase_drag_v0.parallel_env(**kwargs) for _ in range(2)]
    assert venv.num_envs == 6 and venv.observation_space.shape == (13,) and venv.action_space.shape == (1,)
    venv.seed(7)
    obs = venv.reset()
    direct = [c.reset(seed=7 + 3 * e)[0] for e, c in enumerate(copies)]
    assert np.array_equal(obs, np.stack([d[f"sat_{k}"] for d in direct for k in range(3)]))
    rng = np.random.default_rng(1)
    for t in range(4):
        a = rng.uniform(-1, 1, (6, 1)).astype(np.float32)
        obs, rewards, dones, infos = venv.step(a)
        for e, c in enumerate(copies):
            o, r, _, _, info = c.step({f"sat_{k}": a[3 * e + k] for k in range(3)})
            for k in range(3):
                i = 3 * e + k
                assert rewards[i] == np.float32(r[f"sat_{k}"]) and dones[i] == (t == 2)
                assert infos[i]["phase_error_deg"] == info[f"sat_{k}"]["phase_error_deg"]
                if t == 2:  # the horizon: truncated, the flock reset (unseeded) in the same step
                    assert np.array_equal(infos[i]["terminal_observation"], o[f"sat_{k}"])
                    assert infos[i]["TimeLimit.truncated"]
                else:
                    assert np.array_equal(obs[i], o[f"sat_{k}"])
            if t == 2:
                c.reset()
    assert venv.get_attr("reward_mode") == ["individual"] * 6
    with pytest.raises(ValueError, match="n_envs: must be at least 1"):
        SharedPolicyVecEnv(lambda: phase_drag_v0.parallel_env(**kwargs), 0)


def test_ppo_learns_with_one_policy_shared_by_the_flock() -> None:
    ppo = pytest.importorskip("stable_baselines3").PPO
    pytest.importorskip("pettingzoo")
    from orbit_gym.multiagent import phase_drag_v0
    from orbit_gym.sb3 import SharedPolicyVecEnv

    venv = SharedPolicyVecEnv(lambda: phase_drag_v0.parallel_env(n_satellites=4, episode_days=5), 1)
    model = ppo("MlpPolicy", venv, n_steps=16, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(128)
    assert model.num_timesteps == 128
    action, _ = model.predict(venv.reset(), deterministic=True)
    assert action.shape == (4, 1) and np.all(np.abs(action) <= 1.0)


def test_rgb_array_frames_draw_the_flock_and_its_errors_so_far() -> None:
    pytest.importorskip("matplotlib")
    env = gym.make("PhaseDrag-v0", n_satellites=4, render_mode="rgb_array", **SHORT)
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.render()
    env.reset(seed=3)
    first = env.render()
    assert first.shape == (288, 640, 3) and first.dtype == np.uint8
    for _ in range(3):
        env.step(np.ones(4, dtype=np.float32))
    later = env.render()
    assert later.shape == first.shape and not np.array_equal(later, first)
    assert np.array_equal(pickle.loads(pickle.dumps(env.unwrapped)).render(), later)  # no figure in the pickle
    assert gym.make("PhaseDrag-v0", **SHORT).unwrapped.render() is None
    with pytest.raises(ValueError, match="render_mode: must be None or 'rgb_array'"):
        PhaseDragEnv(render_mode="ansi")


def test_a_flock_driven_into_the_air_ends_with_bounded_rewards() -> None:
    """Full drag on a 1 m^2, 5 kg CubeSat from 320 km at solar maximum: it re-enters on the first day. The
    episode terminates and the day's altitude loss counts the orbit down to the floor, not the blown-up state
    beneath it (which once gave a reward of -2,229 and went on flying)."""
    env = gym.make("PhaseDrag-v0", n_satellites=3, altitude_km=320, area_high_m2=1.0,
                   start_date_range=("2001-11-01", "2001-12-31"))  # fmt: skip
    env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(np.ones(3, dtype=np.float32))
    assert terminated and not truncated and np.all(np.isfinite(obs))
    assert np.all(info["altitude_loss_day_m"] <= 120e3 + 1.0)  # 320 km down to the 200 km floor at most
    assert -120.0 <= reward < 0.0
