"""J2's secular rates and the circular drag decay, against the propagator and against textbook values."""

import math

import numpy as np
import pytest

from orbit_gym.physics import (
    CRITICAL_INCLINATION,
    MU_EARTH,
    OMEGA_EARTH,
    R_EARTH,
    ForceModel,
    PiecewiseExponential,
    ReentryError,
    coe_to_rv,
    j2_secular_rates,
    period,
    propagate,
    rv_to_coe,
    sma_from_period,
    sun_synchronous_inclination,
)
from orbit_gym.physics.decay import circular_decay_rate, circular_lifetime

DAY = 86400.0


def _drift(a: float, e: float, i: float, days: float) -> tuple[float, float]:
    """Fitted d(RAAN)/dt and d(argp)/dt [rad/s] of a two-body + J2 propagation (osculating elements, which
    J2's short-period terms only ripple around the secular line)."""
    r, v = coe_to_rv(a * (1 - e**2), e, i, 0.4, 1.0, 0.0)
    state, fm = np.concatenate([r, v]), ForceModel()
    dt = float(period(a)) / 8
    times, states = [0.0], [state]
    while times[-1] < days * DAY:
        states.append(propagate(states[-1], dt, fm, method="dop853", step=min(dt, 120.0)))
        times.append(times[-1] + dt)
    traj = np.array(states)
    el = rv_to_coe(traj[:, :3], traj[:, 3:])
    return np.polyfit(times, np.unwrap(el.raan), 1)[0], np.polyfit(times, np.unwrap(el.argp), 1)[0]


@pytest.mark.parametrize(("h_km", "e", "i_deg"), [(700.0, 0.01, 98.2), (1000.0, 0.1, 30.0)])
def test_secular_rates_match_a_propagated_orbit(h_km: float, e: float, i_deg: float) -> None:
    a = R_EARTH + h_km * 1e3
    raan, argp = _drift(a, e, math.radians(i_deg), 3.0)
    want_raan, want_argp, _ = j2_secular_rates(a, e, math.radians(i_deg))
    assert raan == pytest.approx(want_raan, rel=0.01)
    assert argp == pytest.approx(want_argp, rel=0.02)


def test_molniya_keeps_its_periapsis_at_the_critical_inclination() -> None:
    a, e = 26_570e3, 0.7
    _, argp = _drift(a, e, CRITICAL_INCLINATION, 10.0)
    _, off, _ = j2_secular_rates(a, e, math.radians(50.0))
    assert abs(argp) < 0.01 * abs(off)  # < 1 % of the drift 13 deg off the critical inclination
    assert math.degrees(CRITICAL_INCLINATION) == pytest.approx(63.435, abs=1e-3)


def test_sun_synchronous_inclination_and_rate() -> None:
    # the node follows the mean Sun: 0.985647 deg/day (360 deg a tropical year)
    i = sun_synchronous_inclination(R_EARTH + 700e3)
    assert math.degrees(i) == pytest.approx(98.19, abs=0.01)
    raan, _, _ = j2_secular_rates(R_EARTH + 700e3, 0.0, i)
    assert math.degrees(raan) * DAY == pytest.approx(0.985647, abs=1e-6)
    # lower orbits drift faster, so they need an inclination nearer 90 deg
    assert sun_synchronous_inclination(R_EARTH + 300e3) < i
    with pytest.raises(ValueError, match="too high for a sun-synchronous orbit"):
        sun_synchronous_inclination(R_EARTH + 10_000e3)
    with pytest.raises(ValueError, match="need an ellipse"):
        j2_secular_rates(7e6, 1.2, 0.5)


def test_geostationary_radius_from_the_sidereal_day() -> None:
    assert float(sma_from_period(2 * math.pi / OMEGA_EARTH)) == pytest.approx(42_164.17e3, abs=20.0)
    assert float(period(sma_from_period(5400.0))) == pytest.approx(5400.0, rel=1e-13)
    with pytest.raises(ValueError, match="period_s: must be finite and > 0 s"):
        sma_from_period(-1.0)


def test_decay_rate_and_lifetime_match_the_propagator() -> None:
    atm, bc = PiecewiseExponential(), 0.022
    fm = ForceModel(j2=0.0, atmosphere=atm, ballistic_coefficient=bc, rotating_atmosphere=False, geodetic_height=False)

    def circular(h: float) -> np.ndarray:
        return np.array([R_EARTH + h, 0, 0, 0, math.sqrt(MU_EARTH / (R_EARTH + h)), 0])

    end = propagate(circular(400e3), DAY, fm, method="dop853", step=60.0)
    measured = (fm.energy_sma(end) - fm.energy_sma(circular(400e3))) / DAY
    assert measured == pytest.approx(circular_decay_rate(R_EARTH + 400e3, atm.density(400e3), bc), rel=0.01)
    with pytest.raises(ReentryError) as info:
        propagate(circular(250e3), 30 * DAY, fm, method="dop853", step=30.0)
    assert float(info.value.times) == pytest.approx(circular_lifetime(250e3, atm, bc), rel=0.02)
    with pytest.raises(ValueError, match="altitude: must be above the floor"):
        circular_lifetime(90e3, atm, bc)
