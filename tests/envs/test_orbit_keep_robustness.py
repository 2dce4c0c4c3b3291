"""OrbitKeep-v0 never hands an agent NaN or garbage: the numbered findings of issue "Robustness first".

Each test here failed on the code before the fix (the issue's reproductions).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest

from orbit_gym.envs import OrbitKeepVectorEnv
from orbit_gym.envs.kernel import step_one
from orbit_gym.envs.layout import I_TERMINATED, OK, S_DV, S_TIME
from orbit_gym.physics import R_EARTH, rtn_matrix, rv_to_coe

from .helpers import NOMINAL, ZERO, all_finite, make


def _dive(sim: np.ndarray, altitude_m: float, down_mps: float, along_mps: float) -> None:
    """Put a satellite at `altitude_m` moving `down_mps` toward the Earth and `along_mps` along track."""
    r = sim[0:3] / np.linalg.norm(sim[0:3]) * (R_EARTH + altitude_m)
    m = rtn_matrix(r, sim[3:6])
    sim[0:3] = r
    sim[3:6] = -down_mps * m[0] + along_mps * m[1]


# --- 1. a NaN state never terminates -------------------------------------------------------


def test_the_issues_nan_scenario_is_refused_at_reset_and_construction() -> None:
    env = make()
    with pytest.raises(ValueError, match=r"options\['eccentricity'\]: must be below 0.034"):
        env.reset(seed=211, options={"eccentricity": 0.049})
    with pytest.raises(ValueError, match=r"eccentricity_max: must be in \[0, 0.03397\)"):
        make(eccentricity_max=0.0499)


@pytest.mark.parametrize(
    ("down_mps", "along_mps"), [(300.0, 7000.0), (3000.0, 7800.0), (8000.0, 0.0)], ids=["reentry", "steep", "plunge"]
)
def test_a_satellite_diving_into_the_atmosphere_terminates_with_finite_values(
    down_mps: float, along_mps: float
) -> None:
    env = make()
    env.reset(seed=0)
    _dive(env.unwrapped._sim, 125e3, down_mps, along_mps)
    obs, reward, terminated, truncated, info = env.step(ZERO)
    assert terminated and not truncated
    assert all_finite(obs, reward, info) and env.observation_space.contains(obs)
    assert info["altitude_m"] < 120e3  # it ended at the floor, within the step it crossed it
    assert 0.0 < info["sim_time_s"] <= 600.0


def test_a_step_that_breaks_down_is_undone_and_terminates() -> None:
    # The config keeps every reachable step finite; the kernel's last safety net is checked with air of
    # 1e300 kg/m^3, in which the first substep overflows.
    env = make()
    env.reset(seed=0)
    u = env.unwrapped
    sim, obs, info = u._sim, u._obs, u._info
    before = sim.copy()
    absurd = np.array([[0.0, 1e300, 1e5]])
    p = u._packed
    args = (u._cfg, absurd, u._eph, p.w_by_time, p.ao_shape, p.daily, obs, info, p.full)
    assert step_one(sim, np.array([0.0, 1.0, 0.0]), *args) == OK
    assert info[I_TERMINATED] == 1.0 and np.all(np.isfinite(obs)) and np.all(np.isfinite(info))
    assert np.array_equal(sim[0:6], before[0:6]) and sim[S_TIME] == 0.0 and sim[S_DV] == 0.0
    assert u.observation_space.contains(obs)


def test_one_diving_satellite_does_not_poison_vecnormalize() -> None:
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecNormalize

    from orbit_gym.sb3 import make_sb3_vec_env

    venv = VecNormalize(make_sb3_vec_env(64, seed=0))
    venv.reset()
    _dive(venv.venv.venv.venv._sim[7], 125e3, 8000.0, 0.0)  # VecNormalize > VecMonitor > bridge > vector env
    obs, rewards, dones, infos = venv.step(np.zeros((64, 3), dtype=np.float32))
    assert dones[7] and np.all(np.isfinite(obs)) and np.all(np.isfinite(rewards))
    assert np.all(np.isfinite(infos[7]["terminal_observation"]))


# --- 2. blow-ups looked like normal terminations --------------------------------------------


def test_no_reset_starts_below_the_floor_or_with_its_perigee_there() -> None:
    env = make(eccentricity_max=0.0339, initial_offset_fraction=1.0)  # just inside the perigee limit
    floor = R_EARTH + 120e3
    for seed in range(300):
        _, info = env.reset(seed=seed)
        s = env.unwrapped._sim
        el = rv_to_coe(s[0:3], s[3:6])
        assert info["altitude_m"] > 120e3 and el.p / (1.0 + el.e) > floor - 5e3  # J2 moves the osculating perigee


def test_integrator_steps_that_cannot_follow_the_orbit_are_refused() -> None:
    with pytest.raises(ValueError, match=r"integrator_step_s: must be <= 349.\d s for 'dop853' here"):
        make(integrator_step_s=5400, decision_interval_s=5400)
    with pytest.raises(ValueError, match=r"integrator_step_s: must be <= 87.\d+ s for 'rk4' here"):
        make(integrator="rk4", integrator_step_s=100)


def test_a_satellite_thrown_out_of_the_box_gets_a_bounded_terminal_reward() -> None:
    env = make(max_thrust_n=800.0)  # ~8 m/s^2: allowed (less than gravity at the floor on the dry mass)
    env.reset(seed=0, options=NOMINAL)
    obs, reward, terminated, _, info = env.step(np.array([1.0, 0.0, 0.0], dtype=np.float32))
    assert terminated and abs(info["sma_error_m"]) > 1500.0 and all_finite(obs, reward, info)
    assert info["reward_tracking"] == -0.5 * 3.0**2  # saturated at the box
    assert reward >= -(0.5 * 9.0 + 2.0 * 100.0 / 95.0 + 100.0)


def test_too_strong_a_thruster_is_refused() -> None:
    with pytest.raises(ValueError, match=r"max_thrust_n: must be <= 89\d.\d N here"):
        make(max_thrust_n=1000.0)


# --- 5. hangs and overflows on valid inputs ------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"integrator_step_s": 1e-6}, r"integrator_step_s: must be in \[1, 86400\] s \(got 1e-06\)"),
        ({"decision_interval_s": 1e9}, r"decision_interval_s: must be in \[1, 86400\] s \(got 1000000000.0\)"),
        ({"episode_days": 1e300}, r"episode_days: must be in \(0, 3650\] days"),
        ({"decision_interval_s": 600, "episode_days": 1e-3}, r"episode_days: must cover at least one"),
    ],
)
def test_step_counts_are_bounded(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(**kwargs)


# --- 6. non-finite rewards from extreme valid values ---------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"band_m": 5e-324}, r"band_m: must be in \[1, 100000\] m"),
        ({"max_thrust_n": 5e-324}, r"max_thrust_n: must be in \[1e-06, 10000\] N"),
        ({"density_scale_range": (1e300, 1e300)}, r"density_scale_range\[0\]: must be in \[0.01, 100\]"),
        ({"reward_tracking": 1e308}, r"reward_tracking: must be in \[0, 1e\+06\]"),
    ],
)
def test_extreme_values_are_refused(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(**kwargs)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"band_m": 1.0, "max_thrust_n": 1e-6},
        {"density_scale_range": (100.0, 100.0), "reward_tracking": 1e6, "terminal_penalty": 1e6},
        {"wet_mass_kg": 0.1, "propellant_kg": 0.0999, "drag_area_m2": 1e-4, "max_thrust_n": 9e-4, "isp_s": 1e5},
        {"target_altitude_km": 2000.0, "band_m": 1e5, "decision_interval_s": 86400.0, "integrator_step_s": 400.0},
    ],
    ids=["tiny-band-and-thrust", "dense-air-heavy-weights", "featherweight", "high-and-slow"],
)
def test_the_edges_of_the_valid_ranges_stay_finite(kwargs: dict[str, object]) -> None:
    env = make(**kwargs)
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1.5, 1.5, 3).astype(np.float32))
        assert all_finite(obs, reward, info) and env.observation_space.contains(obs)
        if terminated or truncated:
            env.reset()


# --- 7. render_mode="human" leaked a pyplot figure per env ---------------------------------


def test_human_rendering_releases_its_figures() -> None:
    pytest.importorskip("matplotlib")
    code = (
        "import gc, numpy as np, gymnasium as gym, orbit_gym, matplotlib.pyplot as plt\n"
        "for _ in range(60):\n"
        "    env = gym.make('OrbitKeep-v0', render_mode='human'); env.reset(seed=0); env.close()\n"
        "closed = len(plt.get_fignums())\n"
        "env = gym.make('OrbitKeep-v0', render_mode='human'); env.reset(seed=0); del env; gc.collect()\n"
        "print(closed, len(plt.get_fignums()))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"}
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["0", "0"]


# --- 8. inputs that passed validation and failed later, or failed unclearly ----------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"band_m": "500"}, r"band_m: must be a real number in \[1, 100000\] m \(got '500' of type str\)"),
        ({"band_m": True}, r"band_m: must be a real number .* \(got True of type bool\)"),
        ({"band_m": np.bool_(True)}, r"band_m: must be a real number"),
        ({"band_m": [500.0]}, r"band_m: must be a real number"),
        ({"target_altitude_km": 1e300}, r"target_altitude_km: must be in \(0, 2000\] km"),
        ({"j2": 1}, r"j2: must be True or False \(got 1\)"),
        ({"atmosphere": 0}, r"atmosphere: must be one of \('piecewise', 'exponential', 'nrlmsis'\)"),
        ({"density_scale_range": 2.0}, r"density_scale_range: must be a pair"),
        ({"density_scale_range": ("1", "2")}, r"density_scale_range\[0\]: must be a real number"),
    ],
)
def test_kwargs_of_the_wrong_type_fail_at_make(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(**kwargs)


def test_numpy_numbers_are_accepted_and_stored_as_floats() -> None:
    config = make(band_m=np.float32(300.0), wet_mass_kg=np.int64(120), j2=np.bool_(True)).unwrapped.config
    assert type(config.band_m) is float and config.band_m == 300.0 and type(config.wet_mass_kg) is float
    assert config.j2 is True


@pytest.mark.parametrize("options", [[("eccentricity", 0.01)], "density_scale=2", 3])
def test_reset_options_must_be_a_dict(options: object) -> None:
    with pytest.raises(ValueError, match=r"options: must be a dict or None"):
        make().reset(options=options)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"options: must be a dict or None"):
        OrbitKeepVectorEnv(2).reset(options=options)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("option", "message"),
    [
        ({"density_scale": "2"}, r"options\['density_scale'\]: must be a real number \(got '2' of type str\)"),
        ({"eccentricity": True}, r"options\['eccentricity'\]: must be a real number"),
        ({"raan_rad": 1e300}, r"options\['raan_rad'\]: must be an angle in \[-1e6, 1e6\] rad"),
        ({"sma_offset_m": math.nan}, r"options\['sma_offset_m'\]: must be a finite real number"),
    ],
)
def test_reset_option_values_are_checked(option: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make().reset(options=option)


BAD_ACTIONS = [
    ("abc", r"action: must be an array of real numbers of shape \(3,\) \(got 'abc', dtype <U3\)"),
    ({"a": 1}, r"action: must be an array of real numbers of shape \(3,\) \(got \{'a': 1\}, dtype object\)"),
    (np.array([1j, 0, 0]), r"action: must be an array of real numbers .*dtype complex128"),
    ([0.1 + 0.5j, 0, 0], r"action: must be an array of real numbers .*dtype complex128"),
    (np.array([True, False, True]), r"action: must be an array of real numbers .*dtype bool"),
    ([[0.1], [0.2, 0.3]], r"action: must be an array of real numbers"),
]


@pytest.mark.parametrize(
    ("action", "message"), BAD_ACTIONS, ids=["str", "dict", "complex", "complex-list", "bool", "ragged"]
)
def test_actions_that_are_not_real_arrays_raise_and_leave_the_state(action: object, message: str) -> None:
    env = make()
    env.reset(seed=0)
    before = env.unwrapped._sim.copy()
    with pytest.raises(ValueError, match=message):
        env.step(action)
    assert np.array_equal(env.unwrapped._sim, before)


def test_the_vector_env_refuses_the_same_actions() -> None:
    env = OrbitKeepVectorEnv(3)
    env.reset(seed=0)
    before = env._sim.copy()
    for action in ("abc", np.zeros((3, 3), dtype=complex), np.zeros((3, 3), dtype=bool), np.full((3, 3), np.nan)):
        with pytest.raises(ValueError, match=r"actions: must be"):
            env.step(action)
    assert np.array_equal(env._sim, before)
    env.step(np.zeros((3, 3), dtype=np.int64))  # integers are real numbers


# --- 9. a failed reset consumed the random stream ------------------------------------------


@pytest.mark.parametrize("seed", [None, 4])
def test_a_rejected_reset_leaves_the_single_env_as_it_was(seed: int | None) -> None:
    env, twin = make(), make()
    env.reset(seed=3)
    twin.reset(seed=3)
    for bad in ({"eccentricity": 0.9}, {"solar_flux": 1.0}, [1, 2]):
        with pytest.raises(ValueError):
            env.reset(seed=seed, options=bad)  # type: ignore[arg-type]
    assert np.array_equal(env.reset()[0], twin.reset()[0])
    assert np.array_equal(env.step(ZERO)[0], twin.step(ZERO)[0])


def test_a_rejected_reset_leaves_the_vector_env_as_it_was() -> None:
    env, twin = OrbitKeepVectorEnv(4), OrbitKeepVectorEnv(4)
    env.reset(seed=3)
    twin.reset(seed=3)
    for seed, options in [
        (7, {"eccentricity": 0.9}),
        (7, {"reset_mask": np.ones(3, dtype=bool)}),
        ([1, 2, 3], None),
        ([1, 2, 3, -1], None),
        ("abc", None),
    ]:
        with pytest.raises((ValueError, gym.error.Error)):
            env.reset(seed=seed, options=options)  # type: ignore[arg-type]
    assert np.array_equal(env.reset()[0], twin.reset()[0])
