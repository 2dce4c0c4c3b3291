import itertools
import math
import subprocess
import sys

import numba
import numpy as np
import pytest

from orbit_gym.physics import (
    DEFAULT_STEPS,
    J2_EARTH,
    MU_EARTH,
    R_EARTH,
    Exponential,
    ForceModel,
    PiecewiseExponential,
    eccentricity_vector,
    escape_speed,
    geodetic,
    kepler_propagate,
    period,
    propagate,
    rv_to_coe,
    specific_energy,
)
from orbit_gym.physics.forces import NO_EPHEMERIS
from orbit_gym.physics.geodesy import ellipsoid_height
from orbit_gym.physics.integrators import ORDER, integrate_batch, integrate_one

from .helpers import leo_state, state_from_elements

TWO_BODY = ForceModel(j2=0.0)
DAY = 86400.0


def _invariants(s: np.ndarray, mu: float = MU_EARTH) -> tuple[float, np.ndarray, np.ndarray]:
    r, v = s[..., :3], s[..., 3:]
    return specific_energy(r, v, mu), np.cross(r, v), eccentricity_vector(r, v, mu)


def _trajectory(state: np.ndarray, times: np.ndarray, fm: ForceModel, **kw: object) -> np.ndarray:
    """States at `times` [s] (increasing), propagated leg by leg."""
    out, s, t = [], state, 0.0
    for t_next in times:
        s = propagate(s, t_next - t, fm, **kw)  # type: ignore[arg-type]
        out.append(s)
        t = t_next
    return np.array(out)


# --- free motion --------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["rk4", "dop853"])
@pytest.mark.parametrize(
    "state",
    [leo_state(400e3, 51.6), leo_state(500e3, 51.6, e=0.01, argp=0.4)],
    ids=["leo-circular", "leo-e=0.01"],
)
def test_free_motion_conserves_energy_momentum_and_eccentricity(method: str, state: np.ndarray) -> None:
    a = rv_to_coe(state[:3], state[3:]).a
    final = propagate(state, 10 * period(a), TWO_BODY, method=method)
    e0, h0, ev0 = _invariants(state)
    e1, h1, ev1 = _invariants(final)
    tol = 1e-9 if method == "rk4" else 1e-10
    assert abs(e1 / e0 - 1.0) <= tol
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) <= tol
    # The eccentricity vector is dimensionless, of natural scale 1: compare absolutely.
    assert np.linalg.norm(ev1 - ev0) <= tol


def test_period_matches_keplers_third_law() -> None:
    state = state_from_elements(8e6, 0.1, 0.5, 0.3, 0.2, 0.1)
    p = period(rv_to_coe(state[:3], state[3:]).a)
    assert p == pytest.approx(2 * math.pi * math.sqrt(8e6**3 / MU_EARTH), rel=1e-12)
    speed = np.linalg.norm(state[3:])
    # Closing within 2 cm means the orbit's period equals P to within 2e-2 / speed ~ 3 us.
    assert np.linalg.norm(propagate(state, p, TWO_BODY)[:3] - state[:3]) < 2e-2
    assert np.linalg.norm(propagate(state, p * 0.999, TWO_BODY)[:3] - state[:3]) > 0.5 * speed * p * 1e-3


def test_matches_exact_kepler_solution() -> None:
    state = leo_state(400e3, 51.6, raan=0.4, nu=1.0)
    final = propagate(state, DAY, TWO_BODY)
    assert np.linalg.norm(final[:3] - kepler_propagate(state, DAY)[:3]) < 1.0


# --- the lecture's examples ---------------------------------------------------------------


def test_lecture_earth_about_the_sun_closes_in_the_ecliptic() -> None:
    mu, a, rp = 1.33e20, 1.496e11, 1.471e11
    vp = math.sqrt(mu * (2 / rp - 1 / a))
    x0 = np.array([rp, 0.0, 0.0, 0.0, vp, 0.0])
    sun = ForceModel(mu=mu, j2=0.0)
    p = period(a, mu)
    el = rv_to_coe(x0[:3], x0[3:], mu)
    assert el.e == pytest.approx(0.0167, abs=5e-5)
    traj = _trajectory(x0, np.linspace(p / 12, p, 12), sun, method="dop853", step=DAY)
    assert np.all(traj[:, 2] == 0.0) and np.all(traj[:, 5] == 0.0)  # stays in the plane z = 0
    assert np.linalg.norm(traj[-1, :3] - x0[:3]) / rp < 1e-9  # closes after one period


def test_lecture_escape_at_escape_speed_is_parabolic_and_recedes() -> None:
    mu, r0 = 0.4e15, 6e6
    ve = math.sqrt(2 * mu / r0)
    assert ve == pytest.approx(escape_speed(r0, mu))
    assert ve == pytest.approx(11547.0, abs=1.0)
    x0 = np.array([r0, 0.0, 0.0, ve / math.sqrt(2), ve / math.sqrt(2), 0.0])
    el = rv_to_coe(x0[:3], x0[3:], mu)
    assert abs(el.e - 1.0) < 1e-12 and el.a == math.inf
    assert abs(specific_energy(x0[:3], x0[3:], mu)) < 1e-8 * mu / r0
    fm = ForceModel(mu=mu, r_earth=r0, j2=0.0)  # the lecture's planet, launched from its surface
    traj = _trajectory(x0, np.linspace(100.0, 43200.0, 432), fm)
    radii = np.linalg.norm(traj[:, :3], axis=1)
    assert np.all(np.diff(radii) > 0) and radii[0] > r0
    assert abs(specific_energy(traj[-1, :3], traj[-1, 3:], mu)) < 1e-8 * mu / r0


def test_lecture_escape_at_11_2_km_s_is_bound_and_conserves_energy() -> None:
    mu, r0, v = 0.4e15, 6e6, 11.2e3
    assert v < escape_speed(r0, mu)
    x0 = np.array([r0, 0.0, 0.0, v / math.sqrt(2), v / math.sqrt(2), 0.0])
    el = rv_to_coe(x0[:3], x0[3:], mu)
    assert el.e < 1.0 and el.a > 0
    fm = ForceModel(mu=mu, r_earth=r0, j2=0.0)
    # The default step is set for LEO; this orbit dives to r = 6000 km at 11 km/s, so take 60 s DOP853.
    final = propagate(x0, 43200.0, fm, method="dop853", step=60.0)
    e0, e1 = specific_energy(x0[:3], x0[3:], mu), specific_energy(final[:3], final[3:], mu)
    assert e0 < 0.0
    assert abs(e1 / e0 - 1.0) < 1e-10


# --- drag ---------------------------------------------------------------------------------


@pytest.mark.parametrize("geodetic_height", [True, False], ids=["geodetic", "spherical"])
def test_drag_decay_matches_the_circular_orbit_rate(geodetic_height: bool) -> None:
    # da/dt = -rho B sqrt(mu a) (Gauss's da/dt = 2 a^2 v T / mu, T = -rho B v^2 / 2) for a circular orbit
    # in a non-rotating atmosphere, rho averaged over the orbit at the height the model uses.
    atm, bc = PiecewiseExponential(), 0.022
    fm = ForceModel(
        j2=0.0, atmosphere=atm, ballistic_coefficient=bc, rotating_atmosphere=False, geodetic_height=geodetic_height
    )
    state = leo_state(420e3, 51.6)
    a0 = rv_to_coe(state[:3], state[3:]).a
    a1 = rv_to_coe(*np.split(propagate(state, DAY, fm), 2)).a
    ring = np.array([leo_state(420e3, 51.6, nu=nu)[:3] for nu in np.linspace(0, 2 * np.pi, 720, endpoint=False)])
    ring /= np.linalg.norm(ring, axis=1, keepdims=True)

    def rate(a: float) -> float:
        h = geodetic(a * ring)[2] if geodetic_height else np.full(len(ring), a - R_EARTH)
        return -float(np.mean(atm.density(h))) * bc * math.sqrt(MU_EARTH * a)

    a, step = a0, 600.0  # RK4 on the scalar ODE
    for _ in range(int(DAY / step)):
        k1 = rate(a)
        k2 = rate(a + step / 2 * k1)
        k3 = rate(a + step / 2 * k2)
        a += step / 6 * (k1 + 2 * k2 + 2 * k3 + rate(a + step * k3))
    assert a0 - a1 > 100.0  # 235 m a day at 420 km (262 m with the density at |r| - R)
    assert (a0 - a1) == pytest.approx(a0 - a, rel=0.02)


def test_drag_acceleration_uses_the_co_rotating_air() -> None:
    state = leo_state(400e3, 51.6, nu=0.3)
    atm, bc = Exponential(), 0.022
    for rotating in (True, False):
        fm = ForceModel(atmosphere=atm, ballistic_coefficient=bc, rotating_atmosphere=rotating)
        drag = fm.acceleration(state) - ForceModel().acceleration(state)
        r, v = state[:3], state[3:]
        v_rel = v - np.cross([0.0, 0.0, 7.292115e-5 if rotating else 0.0], r)
        rho = atm.density(ellipsoid_height(*r))  # the density's height (within metres of the geodetic one)
        np.testing.assert_allclose(drag, -0.5 * rho * bc * np.linalg.norm(v_rel) * v_rel, rtol=1e-6)
        rho_geodetic = atm.density(geodetic(r)[2])
        np.testing.assert_allclose(drag, -0.5 * rho_geodetic * bc * np.linalg.norm(v_rel) * v_rel, rtol=1e-4)


def test_density_scale_speeds_up_decay() -> None:
    fm = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    state = leo_state(380e3, 51.6)
    a = lambda s: fm.energy_sma(s)  # noqa: E731
    nominal = a(state) - a(propagate(state, 6 * 3600.0, fm))
    doubled = a(state) - a(propagate(state, 6 * 3600.0, fm, density_scale=2.0))
    assert doubled == pytest.approx(2 * nominal, rel=0.01)


# --- J2 -----------------------------------------------------------------------------------


def test_j2_nodal_regression_matches_the_secular_rate() -> None:
    state = leo_state(400e3, 51.6, raan=0.2)
    times = np.arange(600.0, 2 * DAY + 1.0, 600.0)
    traj = _trajectory(state, times, ForceModel())
    el = rv_to_coe(traj[:, :3], traj[:, 3:])
    raan = np.unwrap(el.raan)
    rate = np.polyfit(times, raan, 1)[0]
    a_mean, e_mean, i_mean = el.a.mean(), el.e.mean(), el.i.mean()
    n, p = math.sqrt(MU_EARTH / a_mean**3), a_mean * (1 - e_mean**2)
    secular = -1.5 * n * J2_EARTH * (R_EARTH / p) ** 2 * math.cos(i_mean)
    assert math.degrees(secular) * DAY == pytest.approx(-5.0, abs=0.2)  # about -5 deg/day
    assert rate == pytest.approx(secular, rel=0.01)


def test_energy_sma_is_constant_under_j2_while_osculating_a_swings() -> None:
    fm = ForceModel()
    state = leo_state(400e3, 51.6)
    traj = _trajectory(state, np.arange(120.0, DAY + 1.0, 120.0), fm)
    a_e = fm.energy_sma(traj)
    a_osc = rv_to_coe(traj[:, :3], traj[:, 3:]).a
    assert np.ptp(a_e) < 0.01  # < 1 cm over the day
    assert 8e3 < np.ptp(a_osc) < 16e3  # ~12 km peak to peak at 400 km, 51.6 deg


# --- thrust -------------------------------------------------------------------------------


def test_along_track_thrust_raises_a_at_the_gauss_rate() -> None:
    state = leo_state(400e3, 51.6)
    a0 = rv_to_coe(state[:3], state[3:]).a
    accel = 1e-4  # [m/s^2]
    dt = period(a0)
    final = propagate(state, dt, TWO_BODY, thrust=[0.0, accel, 0.0], thrust_frame="rtn")
    a1 = rv_to_coe(final[:3], final[3:]).a
    # Gauss's equation for a circular orbit: da/dt = 2 a^2 v T / mu = 2 T sqrt(a^3 / mu).
    assert a1 - a0 == pytest.approx(2 * accel * math.sqrt(a0**3 / MU_EARTH) * dt, rel=1e-3)
    normal = propagate(state, dt, TWO_BODY, thrust=[0.0, 0.0, accel], thrust_frame="rtn")
    assert abs(rv_to_coe(normal[:3], normal[3:]).a - a0) < 1e-3 * (a1 - a0)


def test_eci_thrust_is_a_constant_acceleration() -> None:
    state = leo_state(400e3, 51.6)
    thrust = np.array([1e-3, -2e-3, 5e-4])
    got = ForceModel().acceleration(state, thrust) - ForceModel().acceleration(state)
    np.testing.assert_allclose(got, thrust, rtol=1e-9)


# --- batches, determinism and convergence -------------------------------------------------


def _batch(n: int, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    states = np.array(
        [
            leo_state(rng.uniform(300e3, 600e3), rng.uniform(0, 98), e=rng.uniform(0, 0.01), nu=rng.uniform(0, 6))
            for _ in range(n)
        ]
    )
    thrust = rng.uniform(-1e-4, 1e-4, (n, 3))
    return states, thrust


@pytest.mark.parametrize("method", ["rk4", "dop853"])
def test_batch_is_bit_identical_to_single_states(method: str) -> None:
    fm = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    states, thrust = _batch(80)
    scale = np.linspace(0.3, 3.0, 80)
    batch = propagate(states, 3600.0, fm, method=method, thrust=thrust, thrust_frame="rtn", density_scale=scale)
    for i in range(len(states)):
        one = propagate(
            states[i], 3600.0, fm, method=method, thrust=thrust[i], thrust_frame="rtn", density_scale=scale[i]
        )
        assert np.array_equal(one, batch[i])


def test_parallel_batch_does_not_depend_on_thread_count() -> None:
    fm = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    states, thrust = _batch(64)
    scale = np.ones(len(states))
    one_by_one = states.copy()
    for i in range(len(states)):
        args = (fm.params, fm.table, 1.0, thrust[i], True, 0.0, 0.0, NO_EPHEMERIS, 0.0, 1.0)
        assert integrate_one(one_by_one[i], 60, 10.0, 0, *args) == 60
    previous = numba.get_num_threads()
    try:
        for parallel, threads in [(False, previous), *((True, t) for t in sorted({1, numba.config.NUMBA_NUM_THREADS}))]:
            numba.set_num_threads(threads)
            out = states.copy()
            done = np.zeros(len(states), dtype=np.int64)
            args = (fm.params, fm.table, scale, thrust, True, 0.0, done, parallel, 0.0, NO_EPHEMERIS, 0.0, 1.0)
            integrate_batch(out, 60, 10.0, 0, *args)
            assert np.array_equal(out, one_by_one) and np.all(done == 60), (parallel, threads)
    finally:
        numba.set_num_threads(previous)


def test_leading_dimensions_are_kept() -> None:
    states, _ = _batch(6)
    out = propagate(states.reshape(2, 3, 6), 600.0)
    assert out.shape == (2, 3, 6)
    assert np.array_equal(out.reshape(6, 6), propagate(states, 600.0))


@pytest.mark.parametrize(("method", "divisions"), [("rk4", (200, 400, 800)), ("dop853", (16, 32, 64))])
def test_measured_convergence_order(method: str, divisions: tuple[int, ...]) -> None:
    state = leo_state(400e3, 51.6, raan=0.3)
    p = period(rv_to_coe(state[:3], state[3:]).a)
    exact = kepler_propagate(state, p)
    errors = [
        np.linalg.norm(propagate(state, p, TWO_BODY, method=method, step=p / d)[:3] - exact[:3]) for d in divisions
    ]
    for coarse, fine in itertools.pairwise(errors):
        assert math.log2(coarse / fine) == pytest.approx(ORDER[method], rel=0.10)


def test_default_steps_meet_one_metre_a_day_with_j2() -> None:
    state = leo_state(400e3, 51.6)
    reference = propagate(state, DAY, ForceModel(), method="dop853", step=60.0)
    for method in ("rk4", "dop853"):
        error = np.linalg.norm(propagate(state, DAY, ForceModel(), method=method)[:3] - reference[:3])
        assert error <= 1.0, (method, DEFAULT_STEPS[method], error)


def test_same_input_gives_identical_output() -> None:
    fm = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    state = leo_state(350e3, 97.0)
    assert np.array_equal(propagate(state, 5000.0, fm), propagate(state, 5000.0, fm))


def test_zero_duration_returns_a_copy() -> None:
    state = leo_state()
    out = propagate(state, 0.0)
    assert np.array_equal(out, state) and out is not state


# --- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"state": [math.nan, 0, 0, 0, 7e3, 0]}, r"state: must be finite"),
        ({"state": [7e6, math.inf, 0, 0, 7e3, 0]}, r"state: must be finite"),
        ({"state": [0.0, 0, 0, 0, 7e3, 0]}, r"state: position must be non-zero \(\|r\| > 0 m\)"),
        ({"state": [7e6, 0, 0, 0, 7e3]}, r"state: expected shape \(\.\.\., 6\)"),
        ({"step": 0.0}, r"step: must be > 0 s"),
        ({"step": -10.0}, r"step: must be > 0 s"),
        ({"step": math.nan}, r"step: must be a finite real number"),
        ({"duration": -1.0}, r"duration: must be >= 0 s"),
        ({"duration": math.inf}, r"duration: must be a finite real number"),
        ({"method": "euler"}, r"method: must be one of 'rk4', 'dop853'"),
        ({"thrust": [0.0, math.nan, 0.0]}, r"thrust: must be finite"),
        ({"thrust": [[0.0, 1.0, 0.0]] * 2}, r"thrust: shape \(2, 3\) does not broadcast"),
        ({"thrust_frame": "lvlh"}, r"thrust_frame: must be 'eci' or 'rtn'"),
        ({"density_scale": -1.0}, r"density_scale: must be >= 0"),
    ],
)
def test_propagate_rejects_bad_input(kwargs: dict[str, object], message: str) -> None:
    args = {"state": leo_state(), "duration": 600.0, **kwargs}
    state, duration = args.pop("state"), args.pop("duration")
    with pytest.raises(ValueError, match=message):
        propagate(state, duration, **args)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu": 0.0}, r"mu: must be > 0 m\^3/s\^2"),
        ({"mu": -3.9e14}, r"mu: must be > 0 m\^3/s\^2"),
        ({"r_earth": 0.0}, r"r_earth: must be > 0 m"),
        ({"j2": math.nan}, r"j2: must be a finite real number"),
        ({"ballistic_coefficient": -0.01}, r"ballistic_coefficient: must be >= 0 m\^2/kg"),
        ({"atmosphere": "msis"}, r"atmosphere: must be None, an Atmosphere"),
        ({"omega_earth": math.inf}, r"omega_earth: must be a finite real number"),
    ],
)
def test_force_model_rejects_bad_parameters(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        ForceModel(**kwargs)  # type: ignore[arg-type]


def test_a_diverging_integration_raises_instead_of_returning_inf() -> None:
    with pytest.raises(FloatingPointError, match="non-finite state"):
        propagate([7e6, 0.0, 0.0, 0.0, 1e307, 0.0], 100.0)


def test_importing_physics_imports_neither_gymnasium_nor_torch() -> None:
    code = "import sys, orbit_gym.physics; print(sorted(m for m in ('gymnasium', 'torch') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
