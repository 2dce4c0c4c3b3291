"""Along-track phasing: the argument of latitude, the fleet kernel's fitted mean phase and rate against two-body
and J2 references, relative drift, sun-synchronous inclination, differential drag."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orbit_gym.physics import MU_EARTH, R_EARTH, ForceModel, NRLMSISTable, coe_to_rv
from orbit_gym.physics.forces import energy_sma_many
from orbit_gym.physics.phasing import (
    DAY_S,
    F_PHASE,
    F_RATE,
    F_SMA,
    F_STEPS,
    N_FLEET_OUT,
    advance_fleet,
    argument_of_latitude,
    mean_latitude_rate,
    relative_drift_rate,
    sun_synchronous_inclination,
    wrap_deg,
)

A = R_EARTH + 500e3
SSO = float(sun_synchronous_inclination(A))


def _states(us: list[float], a: float = A, inc: float = SSO) -> np.ndarray:
    return np.array([np.concatenate(coe_to_rv(a, 0.0, inc, 0.3, 0.0, u)) for u in us])


def _fly(fm: ForceModel, states: np.ndarray, days: int, scale: np.ndarray | None = None, h: float = 432.0) -> list:
    n = states.shape[0]
    out = np.zeros((n, N_FLEET_OUT))
    eph, e0, edt = fm.ephemeris(0.0, days * DAY_S)
    rho = np.ones(n) if scale is None else scale
    res = []
    for d in range(days):
        advance_fleet(
            states, round(DAY_S / h), h, fm.params, fm.table, rho, -R_EARTH, d * DAY_S, eph, e0, edt, False, out
        )
        res.append(out.copy())
    return res


def test_argument_of_latitude_is_the_angle_from_the_node() -> None:
    for u in (0.0, 0.5, 2.0, -2.5, math.pi):
        r, v = coe_to_rv(A, 0.0, SSO, 1.1, 0.0, u)
        assert float(argument_of_latitude(r, v)) == pytest.approx(wrap_deg(math.degrees(u)) * math.pi / 180, abs=1e-12)
    r, v = coe_to_rv(A, 0.0, 0.0, 0.0, 0.0, 0.7)  # equatorial: from the x axis
    assert float(argument_of_latitude(r, v)) == pytest.approx(0.7, abs=1e-12)
    assert wrap_deg(-180.0) == 180.0 and wrap_deg(190.0) == pytest.approx(-170.0)


def test_sun_synchronous_inclination_matches_published_values() -> None:
    # Vallado Fig. 11-5 / Wertz SMAD Table: 500 km -> 97.40 deg, 800 km -> 98.60 deg
    assert math.degrees(SSO) == pytest.approx(97.40, abs=0.01)
    assert math.degrees(float(sun_synchronous_inclination(R_EARTH + 800e3))) == pytest.approx(98.60, abs=0.01)
    with pytest.raises(ValueError, match="a: no sun-synchronous"):
        sun_synchronous_inclination(R_EARTH + 6000e3)


def test_two_body_mean_phase_and_rate_are_keplers() -> None:
    states = _states([0.0, 1.0])
    out = _fly(ForceModel(j2=0.0), states, 1, h=300.0)[0]
    n = math.sqrt(MU_EARTH / A**3)
    np.testing.assert_allclose(out[:, F_RATE], n, rtol=1e-8)
    expected = (np.array([0.0, 1.0]) + n * DAY_S) % (2 * math.pi)
    np.testing.assert_allclose(out[:, F_PHASE], expected, atol=1e-6)
    assert np.all(out[:, F_STEPS] == 288)


@pytest.mark.parametrize("inc_deg", [97.4, 51.6, 30.0])
def test_j2_mean_rate_matches_the_secular_rate(inc_deg: float) -> None:
    """Started where the osculating and mean semi-major axes agree (u = 45 deg, Brouwer's first order for e = 0),
    the fitted rate matches Vallado Eq. 9-41 to 2 % of J2's own effect, over three days."""
    inc = math.radians(inc_deg)
    states = _states([math.pi / 4], inc=inc)
    formula = float(mean_latitude_rate(A, inc))
    n = math.sqrt(MU_EARTH / A**3)
    for out in _fly(ForceModel(), states, 3):
        assert abs(out[0, F_RATE] - formula) < 0.02 * abs(formula - n)


def test_relative_drift_of_a_higher_orbit_is_three_halves_n_da_over_a() -> None:
    states = np.vstack([_states([0.0]), _states([0.0], a=A + 100.0)])
    out = _fly(ForceModel(), states, 2)[-1]
    assert out[1, F_RATE] - out[0, F_RATE] == pytest.approx(float(relative_drift_rate(100.0, A)), rel=0.01)
    assert float(relative_drift_rate(100.0, A)) < 0.0  # higher is slower


def test_differential_drag_decays_in_proportion_to_the_density_multiplier() -> None:
    fm = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.015, epoch="2014-03-01")
    states = np.vstack([_states([0.0]), _states([0.0])])
    a0 = energy_sma_many(states, fm.params)
    out = _fly(fm, states, 1, scale=np.array([1.0, 3.0]), h=300.0)[0]
    loss = a0 - out[:, F_SMA]
    assert loss[0] > 10.0  # tens of m a day at 500 km, moderate activity
    assert loss[1] / loss[0] == pytest.approx(3.0, rel=0.02)  # the lower one meets denser air: a little more


def test_rows_are_independent_of_the_fleet_and_of_threads() -> None:
    fm = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.015, epoch="2014-03-01")
    eph, e0, edt = fm.ephemeris(0.0, DAY_S)
    us = list(np.linspace(0.0, 6.0, 7))
    scale = np.linspace(1.0, 3.0, 7)
    outs = []
    for parallel in (False, True):
        st = _states(us)
        out = np.zeros((7, N_FLEET_OUT))
        advance_fleet(st, 50, 432.0, fm.params, fm.table, scale, -R_EARTH, 0.0, eph, e0, edt, parallel, out)
        outs.append((st, out))
    one = _states(us[3:4])
    o1 = np.zeros((1, N_FLEET_OUT))
    advance_fleet(one, 50, 432.0, fm.params, fm.table, scale[3:4], -R_EARTH, 0.0, eph, e0, edt, False, o1)
    assert np.array_equal(outs[0][0], outs[1][0]) and np.array_equal(outs[0][1], outs[1][1])
    assert np.array_equal(one[0], outs[0][0][3]) and np.array_equal(o1[0], outs[0][1][3])


def test_bad_inputs_name_the_parameter() -> None:
    with pytest.raises(ValueError, match="a: must be > 0"):
        mean_latitude_rate(-1.0, 0.5)
    with pytest.raises(ValueError, match="e: must be in"):
        mean_latitude_rate(A, 0.5, e=1.5)
    with pytest.raises(ValueError, match="a: must be > 0"):
        relative_drift_rate(1.0, 0.0)


def test_satellites_on_one_orbit_time_shifted_fit_one_mean_motion() -> None:
    """Twelve states of one J2 orbit, a twelfth of a period apart, are one orbit: their fitted mean phases keep
    equal gaps and their rates agree, because the fit separates the short-period terms once and twice an orbit
    (a quadratic alone misses by 6e-3 deg and 0.06 deg/day)."""
    fm = ForceModel()
    y = _states([0.1])[0]
    period = 2 * math.pi * math.sqrt(A**3 / MU_EARTH)
    states = []
    for _ in range(12):
        states.append(y.copy())
        _fly_one(fm, y, period / 12)
    fleet = np.array(states)
    for out in _fly(fm, fleet, 2):
        gaps = np.degrees(np.diff(np.unwrap(out[:, F_PHASE])))
        assert gaps.max() - gaps.min() < 1e-3
        rates = np.degrees(out[:, F_RATE]) * DAY_S
        assert rates.max() - rates.min() < 5e-3


def _fly_one(fm: ForceModel, y: np.ndarray, seconds: float) -> None:
    from orbit_gym.physics.integrators import DOP853, integrate_one

    integrate_one(
        y,
        40,
        seconds / 40,
        DOP853,
        fm.params,
        fm.table,
        1.0,
        np.zeros(3),
        False,
        -R_EARTH,
        0.0,
        np.zeros((4, 6)),
        0.0,
        1.0,
    )


def test_a_step_that_blows_up_under_absurd_drag_is_undone_and_stops_its_row_alone() -> None:
    """Drag only takes energy and J2 conserves it: at a density multiplier of 10^4 the low orbit's fixed
    432 s steps plunge through the Earth and fling the state out (unbound, or with more energy than it had).
    Such a step is undone and stops the row (F_STEPS < n), its energy never above the start; the other row
    flies its day as alone."""
    fm = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.044, epoch="2001-11-01")
    states = _states([0.0, 1.0], a=R_EARTH + 250e3)
    a0 = energy_sma_many(states, fm.params)
    eph, e0, edt = fm.ephemeris(0.0, DAY_S)
    out = np.zeros((2, N_FLEET_OUT))
    floor = 100e3
    advance_fleet(states, 200, 432.0, fm.params, fm.table, np.array([1e4, 1.0]), floor, 0.0, eph, e0, edt, False, out)
    assert out[0, F_STEPS] < 200 and out[1, F_STEPS] == 200
    assert np.all(np.isfinite(states)) and np.all(np.isfinite(out))
    assert 0.0 < out[0, F_SMA] <= a0[0] and energy_sma_many(states, fm.params)[0] <= a0[0]
    alone = _states([1.0], a=R_EARTH + 250e3)
    o1 = np.zeros((1, N_FLEET_OUT))
    advance_fleet(alone, 200, 432.0, fm.params, fm.table, np.array([1.0]), floor, 0.0, eph, e0, edt, False, o1)
    assert np.array_equal(o1[0], out[1])
