"""The classical controllers meet their documented performance on the default scenario."""

import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from orbit_gym.controllers import CONTROLLERS, Deadband, Feedback, KalmanFeedback, NoOp

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "agents"))
from evaluate import Policy, run_episodes

SEEDS = 20


@pytest.fixture(scope="module")
def results() -> dict[str, dict]:  # type: ignore[type-arg]
    laws = {name: cls for name, cls in CONTROLLERS.items() if "OrbitKeep-v0" in cls.tasks}
    return {name: run_episodes(Policy(name, cls()), SEEDS, 1000, {})["summary"] for name, cls in laws.items()}


@pytest.mark.parametrize("name", ["deadband", "feedback"])
def test_controllers_hold_the_band_efficiently(results: dict[str, dict], name: str) -> None:  # type: ignore[type-arg]
    s = results[name]
    assert s["time_in_band"] >= 0.99
    assert s["delta_v_efficiency"] >= 0.9
    assert s["episodes_ended_early"] == 0
    assert s["drag_delta_v_mps"] > 1.0  # ten days of drag across the solar-activity range


def test_noop_shows_that_control_is_needed(results: dict[str, dict]) -> None:  # type: ignore[type-arg]
    s = results["noop"]
    assert s["delta_v_mps"] == 0.0 and s["delta_v_efficiency"] is None
    assert s["time_in_band"] < 0.5 and s["episodes_ended_early"] == SEEDS
    assert s["return_mean"] < results["deadband"]["return_mean"]


def test_predict_follows_the_sb3_interface() -> None:
    obs = np.zeros(10, dtype=np.float32)
    obs[0] = -0.5  # below the band centre: burn
    for ctrl in (Deadband(), Feedback()):
        action, state = ctrl.predict(obs, state=None, episode_start=np.array([True]), deterministic=True)
        assert action.shape == (3,) and action.dtype == np.float32 and state is None
        assert action[1] > 0 and action[0] == 0 and action[2] == 0
        batch, _ = ctrl.predict(np.stack([obs, -obs]))
        assert batch.shape == (2, 3) and batch[0, 1] > 0 and batch[1, 1] == 0
    assert np.array_equal(NoOp().predict(obs)[0], np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match=r"observation: expected shape \(k,\) or \(n, k\) with k >= 10"):
        Deadband().predict(np.zeros(4))


def test_deadband_hysteresis_reads_the_last_thrust() -> None:
    ctrl = Deadband(low=-0.2, high=0.2, thrust=0.5)
    inside = np.zeros(10, dtype=np.float32)
    assert ctrl.predict(inside)[0][1] == 0.0  # inside the dead band, not burning: coast
    inside[8] = 0.5
    assert ctrl.predict(inside)[0][1] == 0.5  # inside, burning: keep burning up to `high`
    inside[0] = 0.3
    assert ctrl.predict(inside)[0][1] == 0.0  # above `high`: stop


def test_sb3_evaluate_policy_accepts_the_controllers() -> None:
    evaluation = pytest.importorskip("stable_baselines3.common.evaluation")
    from stable_baselines3.common.vec_env import DummyVecEnv

    env = DummyVecEnv([lambda: gym.make("OrbitKeep-v0", max_episode_steps=50)])
    mean, std = evaluation.evaluate_policy(Feedback(), env, n_eval_episodes=2, warn=False)
    assert 30.0 < mean <= 50.0 and std >= 0.0


def test_plotted_means_hold_ended_episodes_at_their_last_value() -> None:
    """Episodes that end early must not pull the plotted cumulative delta-v down (noop's drag line once fell)."""
    from evaluate import _held

    series = run_episodes(Policy("noop", NoOp()), 4, 1000, {})["series"]
    assert np.isnan(series["drag_dv"][-1]).any()  # some noop episodes end early
    mean = np.mean(_held(series["drag_dv"]), axis=1)
    assert np.all(np.diff(mean) >= 0.0)
    ended = np.isnan(series["drag_dv"][-1])
    assert np.isnan(series["thrust"][-1][ended]).all()  # an ended episode's thrust line stops instead of running at 0


@pytest.fixture(scope="module")
def realistic() -> dict[str, dict]:  # type: ignore[type-arg]
    laws = {"deadband": Deadband(), "kalman_feedback": KalmanFeedback(), "feedback": Feedback()}
    return {
        name: run_episodes(Policy(name, law), SEEDS, 0, {}, env_id="OrbitKeepRealistic-v0")["summary"]
        for name, law in laws.items()
    }


def test_kalman_feedback_holds_the_realistic_band_where_feedback_breaks(realistic: dict[str, dict]) -> None:  # type: ignore[type-arg]
    # 20 training seeds of OrbitKeepRealistic-v0 (an active Sun, navigation noise, 30 % minimum throttle)
    k, f = realistic["kalman_feedback"], realistic["feedback"]
    assert k["time_in_band"] >= 0.97 and k["delta_v_efficiency"] >= 0.97 and k["episodes_ended_early"] <= 1
    assert f["time_in_band"] < 0.2  # the raw law: commands under the minimum throttle, a rate lost in noise
    assert k["return_mean"] > realistic["deadband"]["return_mean"]


def test_the_kalman_filter_sees_through_the_navigation_noise() -> None:
    env = gym.make("OrbitKeepRealistic-v0")
    law = KalmanFeedback()
    band = env.unwrapped.config.band_m
    obs, info = env.reset(seed=3)
    state, start = None, np.array([True])
    raw, filtered = [], []
    for _ in range(300):
        action, state = law.predict(obs, state=state, episode_start=start)  # the estimate given this obs
        start = np.array([False])
        raw.append(obs[0] * band - info["sma_error_m"])
        filtered.append(state[0, 0] * band - info["sma_error_m"])
        obs, _, terminated, truncated, info = env.step(action)
        assert not terminated and not truncated
    rms_raw, rms_filtered = np.sqrt(np.mean(np.square(raw))), np.sqrt(np.mean(np.square(filtered[20:])))
    assert 150.0 < rms_raw < 200.0 and rms_filtered < 0.5 * rms_raw
