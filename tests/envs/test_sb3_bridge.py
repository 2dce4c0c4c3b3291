"""The SB3 bridge gives what DummyVecEnv gives over single envs, and PPO trains on it."""

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
torch = pytest.importorskip("torch")

from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor, VecNormalize  # noqa: E402

from orbit_gym.sb3 import OrbitKeepSB3VecEnv, make_sb3_vec_env  # noqa: E402

N, HORIZON = 4, 30


def _actions(steps: int) -> np.ndarray:
    rng = np.random.default_rng(5)
    a = rng.uniform(-1, 1, (steps, N, 3)).astype(np.float32)
    a[:, 0] = [0.0, 1.0, 0.0]  # terminates by leaving the box
    a[:, 1] = 0.0  # truncates at the time limit
    return a


def test_bridge_matches_dummy_vec_env_step_for_step() -> None:
    bridge = OrbitKeepSB3VecEnv(N, max_episode_steps=HORIZON)
    dummy = DummyVecEnv([lambda: gym.make("OrbitKeep-v0", max_episode_steps=HORIZON) for _ in range(N)])
    bridge.seed(123)
    dummy.seed(123)
    assert np.array_equal(bridge.reset(), dummy.reset())
    assert bridge.reset_infos == dummy.reset_infos
    terminal, truncated = 0, 0
    for a in _actions(80):
        bridge.step_async(a)
        dummy.step_async(a)
        obs_b, rew_b, done_b, infos_b = bridge.step_wait()
        obs_d, rew_d, done_d, infos_d = dummy.step_wait()
        assert np.array_equal(obs_b, obs_d) and obs_b.dtype == obs_d.dtype
        assert np.array_equal(rew_b, rew_d) and rew_b.dtype == rew_d.dtype
        assert np.array_equal(done_b, done_d)
        for ib, idd in zip(infos_b, infos_d, strict=True):
            assert ib.keys() == idd.keys()
            assert ib["TimeLimit.truncated"] == idd["TimeLimit.truncated"]
            if "terminal_observation" in idd:
                assert np.array_equal(ib["terminal_observation"], idd["terminal_observation"])
                terminal += 1
                truncated += idd["TimeLimit.truncated"]
            assert {k: v for k, v in ib.items() if k != "terminal_observation"} == {
                k: v for k, v in idd.items() if k != "terminal_observation"
            }
        assert bridge.reset_infos == dummy.reset_infos
    assert terminal >= 5 and truncated >= 2


def test_set_options_pins_the_next_reset() -> None:
    bridge = OrbitKeepSB3VecEnv(2)
    bridge.set_options({"density_scale": 2.0, "sma_offset_m": 0.0})
    bridge.reset()
    assert [i["density_scale"] for i in bridge.reset_infos] == [2.0, 2.0]
    bridge.set_options([{"density_scale": 0.5}, {"density_scale": 1.5}])
    bridge.reset()
    assert [i["density_scale"] for i in bridge.reset_infos] == [0.5, 1.5]
    bridge.reset()  # options are used once
    assert [i["density_scale"] for i in bridge.reset_infos] != [0.5, 1.5]


def test_attributes_and_methods_as_sb3_expects() -> None:
    bridge = OrbitKeepSB3VecEnv(3)
    assert bridge.get_attr("band_m") == [500.0] * 3
    assert bridge.get_attr("render_mode", indices=[0]) == [None]
    assert bridge.env_is_wrapped(gym.Wrapper) == [False] * 3
    assert bridge.env_method("render", indices=[1, 2]) == [None, None]
    with pytest.raises(AttributeError, match="set_attr"):
        bridge.set_attr("band_m", 100.0)


def test_ppo_learns_on_the_bridge() -> None:
    torch.set_num_threads(1)
    venv = VecNormalize(make_sb3_vec_env(num_envs=4, seed=0))
    assert isinstance(venv.venv, VecMonitor)
    model = PPO("MlpPolicy", venv, n_steps=512, batch_size=256, n_epochs=2, seed=0, device="cpu")
    model.learn(2048)
    assert model.num_timesteps == 2048
    action, _ = model.predict(venv.reset(), deterministic=True)
    assert action.shape == (4, 3)
