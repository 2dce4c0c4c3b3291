import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from orbit_gym.physics import mean_to_true, true_to_mean
from orbit_gym.physics.anomalies import eccentric_to_mean, eccentric_to_true, mean_to_eccentric, true_to_eccentric

eccentricities = st.floats(0.0, 0.99)
angles = st.floats(-20.0, 20.0)


def test_vallado_example_2_1_kepler_equation() -> None:
    # Vallado, Fundamentals of Astrodynamics and Applications (4th ed.), Example 2-1:
    # M = 235.4 deg, e = 0.4 -> E = 220.512 074 767 522 deg.
    big_e = mean_to_eccentric(math.radians(235.4), 0.4)
    assert math.degrees(big_e) == pytest.approx(220.512074767522, abs=1e-9)


@given(m=angles, e=eccentricities)
def test_kepler_solution_satisfies_kepler_equation(m: float, e: float) -> None:
    big_e = mean_to_eccentric(m, e)
    assert abs(big_e - e * math.sin(big_e) - m) <= 1e-13


@given(nu=angles, e=eccentricities)
def test_true_mean_round_trip_keeps_revolutions(nu: float, e: float) -> None:
    m = true_to_mean(nu, e)
    assert mean_to_true(m, e) == pytest.approx(nu, abs=1e-10)


def test_e_up_to_0_99_converges_everywhere() -> None:
    m = np.linspace(-np.pi, np.pi, 20001)
    for e in (0.0, 0.5, 0.9, 0.99):
        big_e = mean_to_eccentric(m, e)
        assert np.max(np.abs(big_e - e * np.sin(big_e) - m)) <= 1e-14


def test_lecture_half_angle_relation() -> None:
    # tan(E/2) = sqrt((1-e)/(1+e)) tan(theta/2)
    nu, e = 1.1, 0.3
    big_e = true_to_eccentric(nu, e)
    assert math.tan(big_e / 2) == pytest.approx(math.sqrt((1 - e) / (1 + e)) * math.tan(nu / 2), rel=1e-14)
    assert eccentric_to_true(big_e, e) == pytest.approx(nu, abs=1e-15)


def test_circular_orbit_anomalies_coincide() -> None:
    nu = np.linspace(0.0, 6.0, 7)
    np.testing.assert_allclose(true_to_mean(nu, 0.0), nu, atol=1e-15)
    np.testing.assert_allclose(eccentric_to_mean(nu, 0.0), nu, atol=1e-15)


@pytest.mark.parametrize("e", [-0.1, 1.0, 1.5, float("nan")])
def test_non_elliptic_eccentricity_is_rejected(e: float) -> None:
    with pytest.raises(ValueError, match="e: "):
        mean_to_true(0.5, e)


def test_nan_anomaly_is_rejected() -> None:
    with pytest.raises(ValueError, match="M: must be finite"):
        mean_to_eccentric(float("nan"), 0.1)
