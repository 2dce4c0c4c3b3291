"""orbit_gym as an RLlib env on a local Ray (2 CPUs): the env runner's env is the native vector env with the
given config, RLlib's episode bookkeeping is the env's, and a checkpoint restores the policy that trained."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

pytest.importorskip("ray.rllib")

import ray
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.callbacks.callbacks import RLlibCallback
from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
from ray.rllib.env.env_context import EnvContext

from orbit_gym.envs import TaskVectorEnv, env_class
from orbit_gym.rllib import OrbitMetrics, RLlibPolicy, make_env, register_rllib_envs, runtime_env

KWARGS = {"band_m": 300.0, "episode_days": 0.25}  # 36-step episodes: several finish in every iteration
SEED = 7
N_ENVS = 4


class Recorder(OrbitMetrics):
    """OrbitMetrics, and every finished episode's sub-env, return, length and actions (local env runner only)."""

    finished: list[dict[str, Any]] = []  # noqa: RUF012

    def on_episode_step(self, *, episode: Any, **kwargs: Any) -> None:
        super().on_episode_step(episode=episode, **kwargs)
        data = episode.custom_data  # survives RLlib's cuts of the episode between samples; get_return() does not
        data.setdefault("actions", []).append(np.asarray(episode.get_actions(-1)).copy())
        data["rllib_return"] = data.get("rllib_return", 0.0) + float(episode.get_rewards(-1))

    def on_episode_end(self, *, episode: Any, env_index: int, metrics_logger: Any = None, **kwargs: Any) -> None:
        super().on_episode_end(episode=episode, metrics_logger=metrics_logger, **kwargs)
        data = episode.custom_data
        Recorder.finished.append(
            {"env_index": env_index, "return": float(data["env_return"]), "rllib_return": data["rllib_return"],
             "length": len(data["actions"]), "actions": np.array(data["actions"]),
             "terminated": bool(episode.is_terminated)}
        )  # fmt: skip


def ppo_config(num_env_runners: int, callbacks: type[RLlibCallback] = OrbitMetrics) -> PPOConfig:
    return (
        PPOConfig()
        .environment("OrbitKeep-v0", env_config=dict(KWARGS))
        .env_runners(
            num_env_runners=num_env_runners,
            num_envs_per_env_runner=N_ENVS,
            gym_env_vectorize_mode="vector_entry_point",
            rollout_fragment_length=64,
        )
        .training(train_batch_size_per_learner=256 * max(1, num_env_runners), minibatch_size=128, num_epochs=2)
        .rl_module(model_config=DefaultModelConfig(fcnet_hiddens=[16, 16]))
        .callbacks(callbacks)
        .debugging(seed=SEED, log_level="ERROR")
    )


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    ray.init(address="local", num_cpus=2, include_dashboard=False, runtime_env=runtime_env(), logging_level="ERROR")
    register_rllib_envs()
    yield
    ray.shutdown()


def test_creator_builds_the_native_vector_env_with_spread_seeds() -> None:
    """Sub-env i of env runner w is the single env seeded seed + w * num_envs + i (RLlib resets with seed + w)."""
    worker = 2
    venv = make_env("SlotKeep-v0", EnvContext({**KWARGS, "num_envs": 3}, worker_index=worker))
    assert isinstance(venv.unwrapped, TaskVectorEnv) and venv.num_envs == 3
    assert venv.unwrapped.config.band_m == 300.0
    obs, _ = venv.reset(seed=SEED + worker)  # what RLlib passes
    for i in range(3):
        single, _ = env_class("SlotKeep-v0")(**KWARGS).reset(seed=SEED + worker * 3 + i)
        np.testing.assert_array_equal(obs[i], single)
    sync = make_env("SlotKeep-v0", EnvContext(dict(KWARGS), worker_index=1))
    assert type(sync) is env_class("SlotKeep-v0")  # "sync": one satellite per env
    with pytest.raises(ValueError, match="band_m"):
        make_env("OrbitKeep-v0", EnvContext({"band_m": -1.0, "num_envs": 2}, worker_index=0))


def test_runtime_env_sets_numba_threads_and_keeps_the_users() -> None:
    env = runtime_env(base={"env_vars": {"NUMBA_NUM_THREADS": "2", "FOO": "1"}})
    assert env["env_vars"] == {"NUMBA_NUM_THREADS": "2", "NUMBA_THREADING_LAYER": "workqueue", "FOO": "1"}
    assert runtime_env()["env_vars"]["NUMBA_NUM_THREADS"] == "1"
    shipped = runtime_env(ship_package=True)["py_modules"]
    assert len(shipped) == 1 and shipped[0].endswith("orbit_gym")


@pytest.mark.slow
def test_remote_runner_samples_the_configured_native_env(local_ray: None) -> None:
    algo = ppo_config(num_env_runners=1).build_algo()
    try:
        for _ in range(3):
            result = algo.train()
        probe = algo.env_runner_group.foreach_env_runner(
            lambda r: (type(r.env.unwrapped).__name__, r.env.unwrapped.config.band_m, r.num_envs,
                       __import__("numba").config.NUMBA_NUM_THREADS),
            local_env_runner=False,
        )  # fmt: skip
        assert probe == [("OrbitKeepVectorEnv", 300.0, N_ENVS, 1)]  # the native env, the given band, one thread
        orbit = result["env_runners"]["orbit"]
        assert 0.0 <= orbit["time_in_band"] <= 1.0 and orbit["delta_v_mps"] >= 0.0
        assert orbit["env_return"] == pytest.approx(result["env_runners"]["episode_return_mean"], rel=1e-9)
        assert result["num_env_steps_sampled_lifetime"] >= 3 * 256
        assert np.isfinite(result["learners"]["default_policy"]["total_loss"])
    finally:
        algo.stop()


@pytest.mark.slow
def test_rllib_episodes_are_the_envs_episodes(local_ray: None, tmp_path: Any) -> None:
    """Every episode RLlib finished returns what the env's own reward terms sum to; the first episode of each
    sub-env, replayed action by action in a fresh single env with its seed, gives the same return and length;
    and the checkpoint's policy acts exactly as the trained module."""
    Recorder.finished.clear()
    algo = ppo_config(num_env_runners=0, callbacks=Recorder).build_algo()  # sample here: the callback is ours
    try:
        algo.train()
        first = list(Recorder.finished)
        Recorder.finished.clear()
        result = algo.train()
        last = Recorder.finished  # the episodes that finished in the iteration of `result`
        assert len(last) >= N_ENVS
        for ep in first + last:  # the rewards RLlib stored are the env's reward terms, step by step summed
            assert ep["rllib_return"] == pytest.approx(ep["return"], rel=1e-6, abs=1e-6)
        reported = result["env_runners"]
        assert reported["episode_return_mean"] == pytest.approx(np.mean([e["return"] for e in last]), rel=1e-9)
        # RLlib 2.61 counts an episode cut between two sample() calls one step long (the same with "sync"):
        # its lengths are the env's or one more
        steps = np.mean([e["length"] for e in last])
        assert steps <= reported["episode_len_mean"] <= steps + 1
        assert reported["episode_len_max"] <= max(e["length"] for e in last) + 1
        assert reported["orbit"]["env_return"] == pytest.approx(reported["episode_return_mean"], rel=1e-9)
        finished = first + last
        for i in range(N_ENVS):
            ep = next(e for e in finished if e["env_index"] == i)
            env = env_class("OrbitKeep-v0")(**KWARGS)
            env.reset(seed=SEED + i)  # the local runner is worker 0
            total, steps, terminated = 0.0, 0, False
            for action in ep["actions"]:
                _, reward, terminated, truncated, _ = env.step(np.clip(action, -1.0, 1.0))
                total, steps = total + reward, steps + 1
                if terminated or truncated:
                    break
            assert (steps, terminated) == (ep["length"], ep["terminated"])
            assert total == pytest.approx(ep["rllib_return"], rel=1e-6, abs=1e-6)

        path = tmp_path / "checkpoint"
        algo.save_to_path(str(path))
        policy = RLlibPolicy.load(path)
        obs, _ = env_class("OrbitKeep-v0")(**KWARGS).reset(seed=123)
        batch = np.stack([obs, obs * 0.5, -obs]).astype(np.float32)
        action, _ = policy.predict(batch, deterministic=True)
        module = algo.get_module()
        import torch

        with torch.no_grad():
            out = module.forward_inference({"obs": torch.from_numpy(batch)})
        mean = out["action_dist_inputs"][:, :3].numpy()
        np.testing.assert_allclose(action, np.clip(mean, -1.0, 1.0), rtol=0, atol=1e-6)
    finally:
        algo.stop()


@pytest.mark.slow
def test_native_and_sync_vectorisation_give_rllib_the_same_results(local_ray: None) -> None:
    """Through RLlib's env runner, the native vector env and Gymnasium's SyncVectorEnv of single envs sample
    the same episodes: the same returns, lengths and station keeping in every iteration."""
    reported = {}
    for mode in ("vector_entry_point", "sync"):
        algo = ppo_config(num_env_runners=0).env_runners(gym_env_vectorize_mode=mode).build_algo()
        try:
            results = [algo.train()["env_runners"] for _ in range(3)]
        finally:
            algo.stop()
        keys = ("episode_return_mean", "episode_len_mean", "num_episodes")
        reported[mode] = [(*(r[k] for k in keys), *(r["orbit"][k] for k in sorted(r["orbit"]))) for r in results]
    assert reported["vector_entry_point"] == reported["sync"]


@pytest.mark.slow
def test_initial_log_std_reaches_the_learner_and_the_env_runners(local_ray: None) -> None:
    """train_rllib's initial_log_std (SB3's log_std_init) becomes the log-std bias of the policy head on the learner
    and on the remote env runner, which then give the same log stds, near the value (the head's weights are
    small at the start)."""
    import sys
    from pathlib import Path

    import torch

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "agents"))
    from train_rllib import set_initial_log_std

    algo = ppo_config(num_env_runners=1).build_algo()
    try:
        set_initial_log_std(algo, -1.5)
        obs = np.random.default_rng(0).uniform(-1, 1, (8, 10)).astype(np.float32)

        def head(module: Any) -> tuple[np.ndarray, np.ndarray]:
            bias = module.pi.net.mlp[-1].bias.detach().numpy().copy()
            with torch.no_grad():
                out = module.forward_inference({"obs": torch.from_numpy(obs)})["action_dist_inputs"]
            return bias, out[:, 3:].numpy()

        bias, learner = head(algo.get_module())
        ((runner_bias, runner),) = algo.env_runner_group.foreach_env_runner(lambda r: head(r.module),
                                                                              local_env_runner=False)  # fmt: skip
        np.testing.assert_array_equal(bias[3:], np.full(3, -1.5, dtype=np.float32))  # means' bias untouched
        np.testing.assert_array_equal(runner_bias, bias)
        np.testing.assert_array_equal(runner, learner)
        assert abs(float(learner.mean()) + 1.5) < 0.2 and float(np.abs(learner + 1.5).max()) < 0.5
    finally:
        algo.stop()
