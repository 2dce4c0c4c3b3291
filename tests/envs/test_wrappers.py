"""orbit_gym.wrappers: the same inputs through every path, the law as the residual's floor, nothing but the
observation read."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import orbit_gym  # noqa: F401
from orbit_gym.controllers import MPC, SlotMPC
from orbit_gym.envs import vector_env_class
from orbit_gym.wrappers import AugmentVector, History, KalmanEstimate, Residual, augmenter, uses, wrap

pytest.importorskip("stable_baselines3")
from orbit_gym.sb3 import make_sb3_vec_env

EVERY = {
    "OrbitKeepRealistic-v0": [{"name": "residual", "law": "mpc"}, {"name": "kalman"}, {"name": "history", "k": 3}],
    "SlotKeep-v0": [{"name": "residual", "law": "slot_mpc"}, {"name": "kalman"}, {"name": "history", "k": 3}],
}
N, HORIZON = 3, 40


def _actions(steps: int, dim: int) -> np.ndarray:
    a = np.random.default_rng(7).uniform(-1, 1, (steps, N, dim)).astype(np.float32)
    a[:, 0] = 1.0  # full correction: climbs out of the box (a termination)
    return a


@pytest.mark.parametrize("env_id", list(EVERY))
def test_single_wrapper_and_sb3_bridge_agree_step_for_step(env_id: str) -> None:
    specs = EVERY[env_id]
    bridge = make_sb3_vec_env(env_id, N, seed=5, wrappers=specs, max_episode_steps=HORIZON)
    singles = [wrap(gym.make(env_id, max_episode_steps=HORIZON), specs) for _ in range(N)]
    obs = bridge.reset()
    assert np.array_equal(np.stack([e.reset(seed=5 + i)[0] for i, e in enumerate(singles)]), obs)
    ends = 0
    for a in _actions(100, 1):
        obs, rewards, _, infos = bridge.step(a)
        for i, env in enumerate(singles):
            o, r, terminated, truncated, _ = env.step(a[i])
            assert np.float32(r) == rewards[i]
            if terminated or truncated:
                ends += 1
                assert np.array_equal(o, infos[i]["terminal_observation"])
                o, _ = env.reset()
            assert np.array_equal(o, obs[i]), (i, o - obs[i])
    assert ends >= N + 1  # through episode ends (terminations and truncations)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_vector_wrapper_agrees_with_single_wrappers_in_both_autoreset_modes(mode: AutoresetMode) -> None:
    env_id, specs = "SlotKeep-v0", EVERY["SlotKeep-v0"]
    venv = AugmentVector(vector_env_class(env_id)(N, max_episode_steps=HORIZON, autoreset_mode=mode), specs)
    singles = [wrap(gym.make(env_id, max_episode_steps=HORIZON), specs) for _ in range(N)]
    obs, _ = venv.reset(seed=11)
    assert venv.observation_space.shape == (N, *singles[0].observation_space.shape)
    assert np.array_equal(np.stack([e.reset(seed=11 + i)[0] for i, e in enumerate(singles)]), obs)
    restart = np.zeros(N, dtype=bool)
    for a in _actions(90, 1):
        obs, _, terminated, truncated, info = venv.step(a)
        for i, env in enumerate(singles):
            if restart[i]:  # NEXT_STEP: this step resets sub-env i
                o, _ = env.reset()
            else:
                o, _, te, tr, _ = env.step(a[i])
                if (te or tr) and mode == AutoresetMode.SAME_STEP:
                    assert np.array_equal(o, info["final_obs"][i])
                    o, _ = env.reset()
            assert np.array_equal(o, obs[i])
        restart = (terminated | truncated) if mode == AutoresetMode.NEXT_STEP else restart


@pytest.mark.parametrize(("env_id", "law"), [("OrbitKeepRealistic-v0", MPC), ("SlotKeep-v0", SlotMPC)])
def test_a_zero_residual_flies_the_law_exactly(env_id: str, law: type[MPC]) -> None:
    base = vector_env_class(env_id)(4)
    name = "mpc" if law is MPC else "slot_mpc"
    wrapped = AugmentVector(vector_env_class(env_id)(4), [{"name": "residual", "law": name}])
    o1, _ = base.reset(seed=1)
    o2, _ = wrapped.reset(seed=1)
    controller, state, starts = law(), None, np.ones(4, dtype=bool)
    thrust, k = 0.0, o1.shape[1]
    for _ in range(150):
        a, state = controller.predict(o1, state, starts)
        starts[:] = False
        assert np.array_equal(o2[:, k], a[:, 1])  # the policy sees the command the law gives
        thrust += float(np.abs(a).sum())
        o1, r1, *_ = base.step(a)
        o2, r2, *_ = wrapped.step(np.zeros((4, 1), dtype=np.float32))
        assert np.array_equal(r1, r2)
        assert np.array_equal(o1, o2[:, :k])
    assert thrust > 0.0  # the law did fly


def test_the_filter_estimate_is_the_planners_own() -> None:
    env = vector_env_class("OrbitKeepRealistic-v0")(4)
    obs, _ = env.reset(seed=3)
    aug = augmenter([{"name": "kalman"}], env.single_observation_space, "OrbitKeepRealistic-v0")  # type: ignore[arg-type]
    planner, state, starts = MPC(), None, np.ones(4, dtype=bool)
    for _ in range(60):
        out = aug.step(obs, starts)
        a, state = planner.predict(obs, state, starts)
        starts[:] = False
        k = obs.shape[1]
        assert np.allclose(out[:, k], state[:, 0], rtol=1e-6, atol=1e-6)  # e [band]
        assert np.allclose(out[:, k + 1] / 10.0, state[:, 1], rtol=1e-5, atol=1e-6)  # r [band/step]
        assert np.allclose(out[:, k + 2] ** 2, state[:, 2], rtol=1e-5, atol=1e-9)  # P00
        obs, *_ = env.step(a)


@pytest.mark.parametrize("env_id", list(EVERY))
def test_the_wrappers_read_nothing_but_the_observation(env_id: str) -> None:
    """Replaying the observations alone (no env behind them) into a fresh augmenter gives the same policy
    inputs and the same env actions: no truth from info, no hidden scenario value reaches the policy."""
    specs = EVERY[env_id]
    env = vector_env_class(env_id)(N, max_episode_steps=HORIZON)  # NEXT_STEP autoresets
    live = AugmentVector(env, specs)
    obs, _ = live.reset(seed=21)
    recorded, policy_inputs, actions_out = [obs_raw := env._obs.copy()], [obs], []
    starts = [np.ones(N, dtype=bool)]
    restart = np.zeros(N, dtype=bool)
    for a in _actions(70, 1):
        actions_out.append(live.aug.action(a))
        obs, _, terminated, truncated, _ = live.step(a)
        recorded.append(env._obs.copy())
        policy_inputs.append(obs)
        starts.append(restart.copy())
        restart = terminated | truncated
    assert obs_raw.shape == (N, env.single_observation_space.shape[0])
    replay = augmenter(specs, env.single_observation_space, env_id)  # type: ignore[arg-type]
    for t, raw in enumerate(recorded):
        assert np.array_equal(replay.step(raw, starts[t]), policy_inputs[t])
        if t < len(actions_out):
            assert np.array_equal(replay.action(_actions(70, 1)[t]), actions_out[t])


def test_history_is_newest_first_and_a_new_episode_repeats_its_first() -> None:
    env = History(gym.make("OrbitKeepRealistic-v0"), k=3)
    first, _ = env.reset(seed=0)
    k = first.shape[0] // 3
    assert np.array_equal(first[:k], first[k : 2 * k]) and np.array_equal(first[:k], first[2 * k :])
    second, *_ = env.step(np.zeros(3, dtype=np.float32))
    assert np.array_equal(second[k : 2 * k], first[:k]) and np.array_equal(second[2 * k :], first[:k])
    third, *_ = env.step(np.zeros(3, dtype=np.float32))
    assert np.array_equal(third[k : 2 * k], second[:k]) and np.array_equal(third[2 * k :], second[k : 2 * k])


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped version")  # it is wrapped: that is the test
@pytest.mark.parametrize(
    "make",
    [
        lambda: History(gym.make("SlotKeep-v0"), k=4),
        lambda: KalmanEstimate(gym.make("OrbitKeepRealistic-v0")),
        lambda: Residual(gym.make("SlotKeep-v0"), law="slot_mpc"),
    ],
)
def test_wrapped_envs_pass_gymnasiums_checker_and_stay_finite(make) -> None:  # type: ignore[no-untyped-def]
    env = make()
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=4)
    for _ in range(200):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs)) and np.isfinite(reward) and env.observation_space.contains(obs)
        if terminated or truncated:
            obs, _ = env.reset()


def test_bad_wrapper_input_names_the_parameter() -> None:
    space = vector_env_class("SlotKeep-v0")(1).single_observation_space
    cases = [
        ([{"name": "history", "k": 0}], "k: must be an integer in"),
        ([{"name": "residual", "law": "mpc"}], "law: mpc reads the observation of"),
        ([{"name": "residual", "law": "nope"}], "law: must be one of"),
        ([{"name": "residual", "law": "slot_mpc", "scale": 5}], "scale: must be in"),
        ([{"name": "telepathy"}], "wrappers: each entry needs a name"),
        ([{"name": "kalman", "gain": 1}], "wrappers: kalman:"),
    ]
    for specs, message in cases:
        with pytest.raises(ValueError, match=message):
            augmenter(specs, space, "SlotKeep-v0")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="wrappers"):
        make_sb3_vec_env("SlotKeep-v0", 2, wrappers=[{"name": "telepathy"}])


def test_uses_labels() -> None:
    assert uses(EVERY["SlotKeep-v0"]) == ["planner", "filter", "history"]
    assert uses([{"name": "history", "k": 2}, {"name": "history", "k": 4}]) == ["history"]


def test_along_track_commands_one_entry_and_carries_no_label() -> None:
    """along_track: the policy's one entry is the env's along-track command (clipped), radial and normal 0;
    the wrapped env equals the bare env fed [0, a, 0], step for step."""
    wrapped = wrap(gym.make("OrbitKeep-v0"), [{"name": "along_track"}])
    bare = gym.make("OrbitKeep-v0")
    assert wrapped.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    check_env(wrapped, skip_render_check=True)
    o1, _ = wrapped.reset(seed=3)
    o2, _ = bare.reset(seed=3)
    assert np.array_equal(o1, o2)
    for a in np.random.default_rng(1).uniform(-1.5, 1.5, (60, 1)).astype(np.float32):
        o1, r1, *_ = wrapped.step(a)
        o2, r2, *_ = bare.step(np.array([0.0, np.clip(a[0], -1, 1), 0.0], dtype=np.float32))
        assert np.array_equal(o1, o2) and r1 == r2
    assert uses([{"name": "along_track"}]) == [] and uses([{"name": "along_track"}, {"name": "kalman"}]) == ["filter"]


def test_pulse_fires_its_levels_or_nothing_and_carries_no_label() -> None:
    """pulse: an action at or below 0 is no burn, above 0 a burn at the first of `levels` up to 1/L, the second
    up to 2/L, ...; the wrapped env equals the bare env fed [0, that level, 0], step for step; bad levels are
    a one-line error."""
    from orbit_gym.wrappers import Pulse, PulseAugmenter

    two = PulseAugmenter(gym.spaces.Box(-1, 1, (3,)), levels=[0.4, 1.0])
    a = np.array([[-1.0], [0.0], [1e-6], [0.5], [0.5001], [1.0], [3.0]], dtype=np.float32)
    assert np.array_equal(two.action(a)[:, 1], np.float32([0, 0, 0.4, 0.4, 1.0, 1.0, 1.0]))
    assert not two.action(a)[:, [0, 2]].any()
    wrapped = Pulse(gym.make("OrbitKeepRealistic-v1", episode_days=0.5), levels=[0.6])
    bare = gym.make("OrbitKeepRealistic-v1", episode_days=0.5)
    assert wrapped.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    check_env(wrapped, skip_render_check=True)
    o1, _ = wrapped.reset(seed=4)
    o2, _ = bare.reset(seed=4)
    assert np.array_equal(o1, o2)
    fired = 0
    for act in np.random.default_rng(2).uniform(-1.5, 1.5, (40, 1)).astype(np.float32):
        o1, r1, *_ = wrapped.step(act)
        along = np.float32(0.6) if act[0] > 0 else np.float32(0.0)
        fired += int(along > 0)
        o2, r2, *_ = bare.step(np.array([0.0, along, 0.0], dtype=np.float32))
        assert np.array_equal(o1, o2) and r1 == r2
    assert 0 < fired < 40
    assert uses([{"name": "pulse"}, {"name": "history", "k": 2}]) == ["history"]
    for levels in ([], [0.0], [1.5], [0.8, 0.5], [True], "half", 0.5):
        with pytest.raises(ValueError, match=r"levels: must be rising fractions of the maximum thrust in \(0, 1\]"):
            wrap(gym.make("OrbitKeep-v0"), [{"name": "pulse", "levels": levels}])


def test_rl_zoo_env_wrapper_names_the_same_wrappers() -> None:
    from orbit_gym.wrappers import specs_from_env_wrapper

    assert specs_from_env_wrapper("orbit_gym.wrappers.AlongTrack") == [{"name": "along_track"}]
    assert specs_from_env_wrapper([{"orbit_gym.wrappers.History": {"k": 8}}, "orbit_gym.wrappers.KalmanEstimate"]) == [
        {"name": "history", "k": 8},
        {"name": "kalman"},
    ]
    for bad in ("gymnasium.wrappers.FrameStack", {"orbit_gym.wrappers.History": 8}, [{}]):
        with pytest.raises(ValueError, match="env_wrapper: each entry must be one of"):
            specs_from_env_wrapper(bad)


FLOCK = {"n_satellites": 4, "episode_days": 12}


@pytest.mark.parametrize("law", ["phase_pd", "phase_lp_mpc"])
def test_a_zero_residual_flies_the_flocks_law_exactly(law: str) -> None:
    """On PhaseDrag-v0 the residual corrects every satellite's duty action; with a zero correction the env
    flies the law (memoryless `phase_pd`, and `phase_lp_mpc`, whose episode memory the wrapper keeps), the
    policy sees the law's N actions after the observation, and a replay of the observations alone gives the
    same policy inputs (the wrapper reads nothing else)."""
    pytest.importorskip("scipy")
    from orbit_gym.controllers import CONTROLLERS

    bare = gym.make("PhaseDrag-v0", **FLOCK)
    wrapped = Residual(gym.make("PhaseDrag-v0", **FLOCK), law=law, scale=0.5)
    assert wrapped.action_space == gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
    assert wrapped.observation_space.shape == (4 * 4 + 1 + 4,)
    o1, _ = bare.reset(seed=5)
    o2, _ = wrapped.reset(seed=5)
    controller, state, start = CONTROLLERS[law](), None, np.ones(1, dtype=bool)
    seen, done = [o1], False
    while not done:
        a, state = controller.predict(o1[None], state, start)
        start[:] = False
        assert np.array_equal(o2[:17], o1) and np.array_equal(o2[17:], a[0])
        o1, r1, terminated, truncated, _ = bare.step(a[0])
        o2, r2, *_ = wrapped.step(np.zeros(4, dtype=np.float32))
        assert r1 == r2
        seen.append(o1)
        done = terminated or truncated
    spec = [{"name": "residual", "law": law, "scale": 0.5}]
    replay = augmenter(spec, bare.observation_space, "PhaseDrag-v0")  # type: ignore[arg-type]
    inputs = [replay.step(o[None], np.array([t == 0]))[0] for t, o in enumerate(seen)]
    assert np.array_equal(inputs[-1], o2)
    # a correction adds scale x action to the law's duty action, clipped to [-1, 1]
    corrected = replay.action(np.full((1, 4), 0.4, np.float32))[0]
    assert np.allclose(corrected, np.clip(inputs[-1][17:] + 0.2, -1.0, 1.0))


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped version")  # it is wrapped: that is the test
def test_the_flocks_residual_passes_gymnasiums_checker() -> None:
    env = Residual(gym.make("PhaseDrag-v0", **FLOCK), law="phase_pd")
    check_env(env, skip_render_check=True)
    slot_space = vector_env_class("SlotKeep-v0")(1).single_observation_space
    with pytest.raises(ValueError, match="law: phase_pd reads the observation of PhaseDrag-v0"):
        augmenter([{"name": "residual", "law": "phase_pd"}], slot_space, "SlotKeep-v0")  # type: ignore[arg-type]
