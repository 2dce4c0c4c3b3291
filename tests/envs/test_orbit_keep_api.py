"""OrbitKeep-v0 against the Gymnasium and SB3 API: checkers, seeding, pickling, spaces, bad input."""

import math
import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orbit_gym.envs import OrbitKeepEnv, parameter_names

from .helpers import CONTRACT_INFO_KEYS, NOMINAL, make, rollout


def test_gymnasium_check_env_passes_without_warnings() -> None:
    for render_mode in (None, "rgb_array"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            # check_env also makes the env in "human" mode; this machine has no display, which that mode
            # rightly warns about (tests/envs/test_orbit_keep_render.py). Every other warning is an error.
            warnings.filterwarnings("ignore", message="render_mode='human': matplotlib's backend")
            check_env(make(render_mode=render_mode).unwrapped)


def test_sb3_check_env_passes_without_warnings() -> None:
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_checker.check_env(make().unwrapped, warn=True)


def test_spaces_and_registration() -> None:
    env = make()
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    assert env.observation_space.dtype == np.float32
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))
    # the env truncates itself at episode_days (one source of the horizon): no TimeLimit in the registry
    assert env.spec is not None and env.spec.max_episode_steps is None
    assert isinstance(env.unwrapped, OrbitKeepEnv) and env.unwrapped.max_episode_steps == 1440


def test_make_with_module_prefix_works_without_prior_import() -> None:
    code = (
        "import gymnasium as gym\n"
        "env = gym.make('orbit_gym:OrbitKeep-v0')\n"
        "obs, info = env.reset(seed=0)\n"
        "print(type(env.unwrapped).__name__, obs.shape)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["OrbitKeepEnv", "(10,)"]


def test_import_orbit_gym_before_gymnasium_registers() -> None:
    code = (
        "import sys, orbit_gym\n"
        "assert 'gymnasium' not in sys.modules\n"
        "import gymnasium as gym\n"
        "print(*sorted(i for i in gym.registry if i in orbit_gym.ENV_IDS))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == [
        "OrbitKeep-v0",
        "OrbitKeepRealistic-v0",
        "OrbitKeepRealistic-v1",
        "SlotKeep-v0",
        "SlotKeep-v1",
    ]


def test_same_seed_is_bit_identical_over_1000_steps_and_seeds_differ() -> None:
    actions = np.random.default_rng(3).uniform(-1, 1, (1000, 3)).astype(np.float32)
    obs_a, rew_a, info_a = rollout(make(), actions, seed=11)
    obs_b, rew_b, info_b = rollout(make(), actions, seed=11)
    assert np.array_equal(obs_a, obs_b) and np.array_equal(rew_a, rew_b)
    assert info_a == info_b
    obs_c, _, _ = rollout(make(), actions[:10], seed=12)
    assert not np.array_equal(obs_a[0], obs_c[0])


def test_reset_without_seed_continues_the_random_stream() -> None:
    env = make()
    first, _ = env.reset(seed=5)
    second, _ = env.reset()
    assert not np.array_equal(first, second)
    again, _ = env.reset(seed=5)
    assert np.array_equal(first, again)


def test_pickled_env_continues_identically() -> None:
    env = make()
    env.reset(seed=2)
    for _ in range(5):
        env.step(np.array([0.0, 0.3, 0.0], dtype=np.float32))
    clone = pickle.loads(pickle.dumps(env))
    for _ in range(20):
        a = np.array([0.1, 0.5, -0.2], dtype=np.float32)
        o1, r1, *_ = env.step(a)
        o2, r2, *_ = clone.step(a)
        assert np.array_equal(o1, o2) and r1 == r2


def test_info_holds_the_contract_keys_and_reward_terms_sum_to_the_reward() -> None:
    env = make()
    _, info = env.reset(seed=0)
    assert set(CONTRACT_INFO_KEYS) <= set(info)
    rng = np.random.default_rng(0)
    for _ in range(300):
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        assert set(CONTRACT_INFO_KEYS) <= set(info)
        assert isinstance(info["in_band"], bool)
        terms = info["reward_in_band"] + info["reward_tracking"] + info["reward_propellant"] + info["reward_terminal"]
        assert reward == pytest.approx(terms, abs=1e-12)
        if terminated or truncated:
            env.reset()


def test_reset_options_pin_the_scenario() -> None:
    env = make()
    pinned = {**NOMINAL, "argument_of_latitude_rad": 1.0, "raan_rad": 0.5, "argp_rad": 0.0}
    obs_a, info_a = env.reset(seed=1, options=pinned)
    obs_b, info_b = env.reset(seed=99, options=pinned)
    assert np.array_equal(obs_a, obs_b) and info_a == info_b  # every draw pinned: the seed no longer matters
    assert info_a["density_scale"] == 1.0 and abs(info_a["sma_error_m"]) < 1e-6
    assert math.atan2(obs_a[3], obs_a[4]) == pytest.approx(1.0, abs=1e-6)
    with pytest.raises(ValueError, match="options: unknown key 'solar_flux'"):
        env.reset(options={"solar_flux": 150})
    with pytest.raises(ValueError, match=r"options\['density_scale'\]: must be in \[0.01, 100\]"):
        env.reset(options={"density_scale": -1.0})


def test_randomised_scenarios_cover_their_ranges() -> None:
    env = make()
    scales, offsets = [], []
    for seed in range(200):
        _, info = env.reset(seed=seed)
        scales.append(info["density_scale"])
        offsets.append(info["sma_error_m"])
    assert 0.3 <= min(scales) < 0.45 and 2.2 < max(scales) <= 3.0  # log-uniform in [0.3, 3]
    assert max(np.abs(offsets)) <= 250.0 + 1e-6 and np.std(offsets) > 100.0  # uniform in +-0.5 band


@pytest.mark.parametrize(
    "bad",
    [np.array([np.nan, 0, 0]), np.array([0, np.inf, 0]), [0.0, -np.inf, 1.0]],
    ids=["nan", "inf", "list-inf"],
)
def test_non_finite_action_raises_and_leaves_the_state(bad: object) -> None:
    env = make()
    env.reset(seed=0)
    before = env.unwrapped._sim.copy()
    with pytest.raises(ValueError, match="action: must be finite"):
        env.step(bad)
    assert np.array_equal(env.unwrapped._sim, before)


@pytest.mark.parametrize("bad", [np.zeros(2), np.zeros((1, 3)), np.zeros(4), 0.5])
def test_wrongly_shaped_action_raises(bad: object) -> None:
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action: expected shape \(3,\)"):
        env.step(bad)


def test_out_of_range_actions_are_clipped_then_norm_limited() -> None:
    results = {}
    for name, action in {
        "clipped": [5.0, 0.0, 0.0],
        "unit": [1.0, 0.0, 0.0],
        "diagonal": [3.0, 3.0, 0.0],
        "normalised": [math.sqrt(0.5), math.sqrt(0.5), 0.0],
    }.items():
        env = make()
        env.reset(seed=4)
        results[name] = env.step(np.array(action, dtype=np.float64))
    assert np.array_equal(results["clipped"][0], results["unit"][0])
    np.testing.assert_allclose(results["diagonal"][0], results["normalised"][0], atol=1e-6)
    np.testing.assert_allclose(results["diagonal"][0][7:], [math.sqrt(0.5), math.sqrt(0.5), 0.0], atol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"wet_mass_kg": -100.0}, r"wet_mass_kg: must be in \[0.1, 1e\+06\] kg \(got -100.0\)"),
        ({"target_altitude_km": 100.0}, r"target_altitude_km: the outer box reaches down to .* reentry_altitude_km"),
        ({"band_m": 0.0}, r"band_m: must be in \[1, 100000\] m"),
        ({"band_m": -5.0}, r"band_m: must be in \[1, 100000\] m"),
        ({"propellant_kg": 200.0}, r"propellant_kg: must be in \[0, wet_mass_kg = 100.0\)"),
        ({"integrator_step_s": 900.0}, r"integrator_step_s: must be in \[1, decision_interval_s = 600\] s"),
        ({"integrator": "euler"}, r"integrator: must be one of \('rk4', 'dop853'\)"),
        ({"density_scale_range": (2.0, 1.0)}, r"density_scale_range: must satisfy low <= high"),
        ({"max_thrust_n": math.nan}, r"max_thrust_n: must be in \[1e-06, 10000\] N \(got nan\)"),
        ({"thrust_newtons": 1.0}, r"unknown parameter\(s\) \['thrust_newtons'\]; valid: j2, drag"),
        ({"render_mode": "ansi"}, r"render_mode: must be None or one of"),
    ],
)
@pytest.mark.filterwarnings("ignore:.*render_mode='ansi'")
def test_invalid_kwargs_fail_at_make(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(**kwargs)


def test_parameter_names_are_the_documented_arguments() -> None:
    doc = OrbitKeepEnv.__doc__ or ""
    for name in parameter_names():
        assert name in doc, name


@st.composite
def env_kwargs(draw: st.DrawFn) -> dict[str, object]:
    band = draw(st.floats(50.0, 5000.0))
    return {
        "target_altitude_km": draw(st.floats(250.0, 800.0)),
        "target_inclination_deg": draw(st.floats(0.0, 180.0)),
        "band_m": band,
        "box_multiple": draw(st.floats(1.5, 6.0)),
        "wet_mass_kg": draw(st.floats(5.0, 1000.0)),
        "propellant_kg": draw(st.floats(0.0, 4.0)),
        "max_thrust_n": draw(st.floats(1e-4, 1.0)),
        "isp_s": draw(st.floats(200.0, 4000.0)),
        "drag_area_m2": draw(st.floats(0.01, 20.0)),
        "decision_interval_s": draw(st.sampled_from([60.0, 300.0, 600.0, 1200.0])),
        "j2": draw(st.booleans()),
        "drag": draw(st.booleans()),
        "rotating_atmosphere": draw(st.booleans()),
        "atmosphere": draw(st.sampled_from(["piecewise", "exponential"])),
        "integrator": draw(st.sampled_from(["dop853", "rk4"])),
        "integrator_step_s": 60.0,
        "density_scale_range": draw(st.sampled_from([(0.3, 3.0), (1.0, 1.0), (0.1, 10.0)])),
        "eccentricity_max": draw(st.floats(0.0, 0.01)),
    }


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kwargs=env_kwargs(), seed=st.integers(0, 2**31 - 1))
def test_random_kwargs_and_actions_keep_observations_in_their_space(kwargs: dict[str, object], seed: int) -> None:
    # 20 examples x 500 steps: 10,000 random steps over randomly drawn valid kwargs.
    env = make(**kwargs)
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    for _ in range(500):
        action = env.action_space.sample() * 1.5  # beyond the bounds too: clipped
        obs, reward, terminated, truncated, info = env.step(action)
        assert env.observation_space.contains(obs), obs
        assert math.isfinite(reward)
        assert all(math.isfinite(float(v)) for v in info.values())
        if terminated or truncated:
            obs, _ = env.reset()


def test_the_docstring_lists_every_info_key() -> None:
    from orbit_gym.envs import OrbitKeepEnv
    from orbit_gym.envs.spec import ORBIT_KEEP

    INFO_KEYS = ORBIT_KEEP.info_keys

    doc = OrbitKeepEnv.__doc__ or ""
    section = doc.split("## Info", 1)[1].split("## Arguments", 1)[0]
    for key in INFO_KEYS:
        assert key in section, key
