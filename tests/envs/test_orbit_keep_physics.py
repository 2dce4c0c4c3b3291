"""Physics through OrbitKeep-v0: analytic decay, a drag-cancelling thrust, drag delta-v, the rocket equation."""

import math

import numpy as np
import pytest

from orbit_gym.physics import G0, MU_EARTH, R_EARTH, PiecewiseExponential, geodetic

from .helpers import NOMINAL, ZERO, make

STEPS = 1440


def _run(env, action_fn, options=None, steps=STEPS, seed=0):  # type: ignore[no-untyped-def]
    obs, info = env.reset(seed=seed, options=options)
    infos = [info]
    for k in range(steps):
        obs, _, terminated, truncated, info = env.step(action_fn(obs, info))
        infos.append(info)
        if terminated or truncated:
            return infos, terminated, truncated, k + 1
    return infos, False, False, steps


def _decay_rate(env) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """(measured d a_E / dt, analytic -rho B sqrt(mu a)) [m/s] over 12 coasting hours at nominal density."""
    infos, *_ = _run(env, lambda o, i: ZERO, options=NOMINAL, steps=72)
    sma = np.array([i["sma_error_m"] for i in infos]) + R_EARTH + 350e3
    t = np.array([i["sim_time_s"] for i in infos])
    bc = 2.2 * 1.0 / 100.0
    a = sma.mean()
    # The density averaged over the circular orbit at the geodetic height the env uses.
    u = np.linspace(0.0, 2.0 * np.pi, 720, endpoint=False)
    i = math.radians(51.6)
    ring = a * np.stack([np.cos(u), np.sin(u) * math.cos(i), np.sin(u) * math.sin(i)], axis=1)
    rho = float(np.mean(PiecewiseExponential().density(geodetic(ring)[2])))
    analytic = -rho * bc * math.sqrt(MU_EARTH * a)
    return float(np.polyfit(t, sma, 1)[0]), float(analytic)


def test_uncontrolled_decay_matches_the_analytic_rate_and_leaves_the_band() -> None:
    # da/dt = -rho B sqrt(mu a) (Gauss's da/dt = 2 a^2 v T / mu with T = -rho B v^2 / 2) assumes still air:
    # there the env agrees to < 1 %.
    measured, analytic = _decay_rate(make(rotating_atmosphere=False))
    assert measured == pytest.approx(analytic, rel=0.02)
    # The default co-rotating air blows along with a prograde orbit and slows the decay by ~7 % at 51.6 deg.
    measured, analytic = _decay_rate(make())
    assert measured == pytest.approx(analytic, rel=0.10)
    assert measured > analytic
    # Left alone, the orbit leaves the band long before the 10-day limit: control is needed.
    env = make()
    infos, terminated, truncated, steps = _run(env, lambda o, i: ZERO, options=NOMINAL)
    first_exit = next(k for k, i in enumerate(infos) if not i["in_band"])
    assert first_exit * 600 < 86400  # within a day at nominal density
    assert terminated and not truncated and steps < STEPS
    assert infos[-1]["reward_terminal"] == -100.0


def _drag_holding_fraction(env) -> float:  # type: ignore[no-untyped-def]
    """Along-track thrust fraction equal to the drag, from an orbit's worth of coasting steps.

    (The geodetic height, hence the density, changes by ~13 km around a 51.6 deg orbit.)
    """
    env.reset(seed=0, options=NOMINAL)
    for _ in range(9):  # 5400 s, ~one period at 350 km
        _, _, _, _, info = env.step(ZERO)
    drag_accel = info["drag_delta_v_mps"] / info["sim_time_s"]
    return drag_accel * 100.0 / 0.01  # m F_max^-1


def test_constant_thrust_equal_to_drag_holds_the_band_for_the_whole_episode() -> None:
    env = make()
    fraction = _drag_holding_fraction(env)
    assert 0.01 < fraction < 0.2
    action = np.array([0.0, fraction, 0.0], dtype=np.float32)
    infos, terminated, truncated, steps = _run(env, lambda o, i: action, options=NOMINAL)
    assert truncated and not terminated and steps == STEPS
    assert all(i["in_band"] for i in infos)
    # Spent and taken delta-v agree: the thrust gives back what drag takes.
    assert infos[-1]["delta_v_mps"] == pytest.approx(infos[-1]["drag_delta_v_mps"], rel=0.05)


def test_drag_delta_v_is_the_integral_of_the_drag_deceleration() -> None:
    # Non-rotating air: drag delta-v = integral of 1/2 rho B v^2 dt, v from the env's own states.
    env = make(rotating_atmosphere=False)
    env.reset(seed=0, options=NOMINAL)
    bc, atm = 0.022, PiecewiseExponential()
    expected, sim = 0.0, env.unwrapped._sim
    for _ in range(144):  # one day
        g0 = 0.5 * atm.density(geodetic(sim[:3])[2]) * bc * np.linalg.norm(sim[3:6]) ** 2
        _, _, _, _, info = env.step(ZERO)
        g1 = 0.5 * atm.density(geodetic(sim[:3])[2]) * bc * np.linalg.norm(sim[3:6]) ** 2
        expected += 0.5 * 600.0 * (g0 + g1)
    assert info["drag_delta_v_mps"] == pytest.approx(expected, rel=0.02)
    assert 0.3 < info["drag_delta_v_mps"] < 0.8  # ~0.48 m/s a day at 350 km


def test_rotating_air_takes_less_delta_v_than_still_air() -> None:
    taken = {}
    for rotating in (True, False):
        env = make(rotating_atmosphere=rotating)
        infos, *_ = _run(env, lambda o, i: ZERO, options=NOMINAL, steps=36)
        taken[rotating] = infos[-1]["drag_delta_v_mps"]
    # Prograde at 51.6 deg the air moves with the satellite: |v_rel| ~ v (1 - omega r cos i / v).
    assert 0.85 < taken[True] / taken[False] < 0.97


def test_rocket_equation_and_running_out_of_propellant() -> None:
    env = make(propellant_kg=0.001)
    full = np.array([0.0, 1.0, 0.0], dtype=np.float32)
    env.reset(seed=0, options=NOMINAL)
    infos = [env.step(full)[4] for _ in range(5)]
    dry, wet = 100.0 - 0.001, 100.0
    # 10 mN for 600 s burns 0.41 g per step: the third step runs dry and the rest coast.
    assert [i["propellant_kg"] > 0 for i in infos] == [True, True, False, False, False]
    assert infos[-1]["propellant_kg"] == 0.0
    assert infos[-1]["delta_v_mps"] == pytest.approx(1500 * G0 * math.log(wet / dry), rel=1e-9)
    assert infos[3]["step_delta_v_mps"] == 0.0
    obs = env.step(full)[0]
    assert obs[5] == 0.0 and obs[8] == 0.0  # no propellant, no thrust applied


def test_along_track_thrust_raises_the_orbit_at_the_gauss_rate() -> None:
    env = make(drag=False)
    env.reset(seed=0, options=NOMINAL)
    _, _, _, _, info = env.step(np.array([0.0, 1.0, 0.0], dtype=np.float32))
    a = R_EARTH + 350e3
    # da = 2 a^2 v / mu * dv for a circular orbit (Gauss); dv from the rocket equation.
    expected = 2.0 * math.sqrt(a**3 / MU_EARTH) * info["step_delta_v_mps"]
    assert info["sma_error_m"] == pytest.approx(expected, rel=2e-3)
    radial = make(drag=False)
    radial.reset(seed=0, options=NOMINAL)
    _, _, _, _, info_r = radial.step(np.array([1.0, 0.0, 0.0], dtype=np.float32))
    assert abs(info_r["sma_error_m"]) < 0.05 * expected  # radial thrust does ~no net work over 0.1 orbit
