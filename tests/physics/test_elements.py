import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from orbit_gym.physics import (
    MU_EARTH,
    apoapsis_radius,
    coe_to_rv,
    eccentricity_vector,
    energy_from_sma,
    escape_speed,
    inclination_type,
    orbit_type,
    periapsis_radius,
    period,
    rv_to_coe,
    semi_major_axis,
    semi_minor_axis,
    specific_energy,
    vis_viva_speed,
)

KM = 1e3
deg = math.radians


def test_vallado_example_2_5_rv_to_coe() -> None:
    # Vallado, Fundamentals of Astrodynamics and Applications (4th ed.), Example 2-5,
    # mu = 398600.4418 km^3/s^2.
    mu = 398600.4418e9
    r = np.array([6524.834, 6862.875, 6448.296]) * KM
    v = np.array([4.901327, 5.533756, -1.976341]) * KM
    el = rv_to_coe(r, v, mu)
    assert el.p == pytest.approx(11067.790 * KM, rel=1e-6)
    assert el.a == pytest.approx(36127.343 * KM, rel=1e-6)
    assert el.e == pytest.approx(0.832853, abs=1e-6)
    assert math.degrees(el.i) == pytest.approx(87.870, abs=1e-3)
    assert math.degrees(el.raan) == pytest.approx(227.89, abs=1e-2)
    assert math.degrees(el.argp) == pytest.approx(53.38, abs=1e-2)
    assert math.degrees(el.nu) == pytest.approx(92.335, abs=1e-3)


def test_vallado_example_2_6_coe_to_rv() -> None:
    # Vallado (4th ed.), Example 2-6; the book's elements are rounded (e to 5 digits),
    # which moves r by ~2e-6 relative.
    mu = 398600.4418e9
    r, v = coe_to_rv(11067.790 * KM, 0.83285, deg(87.87), deg(227.89), deg(53.38), deg(92.335), mu)
    np.testing.assert_allclose(r / KM, [6525.344, 6861.535, 6449.125], rtol=5e-6)
    np.testing.assert_allclose(v / KM, [4.902276, 5.533124, -1.975709], rtol=5e-6)


def test_curtis_example_4_3_rv_to_coe() -> None:
    # Curtis, Orbital Mechanics for Engineering Students (3rd ed.), Example 4.3, mu = 398600 km^3/s^2;
    # the book prints 4 significant digits.
    mu = 398600e9
    r = np.array([-6045.0, -3490.0, 2500.0]) * KM
    v = np.array([-3.457, 6.618, 2.533]) * KM
    el = rv_to_coe(r, v, mu)
    assert math.sqrt(el.p * mu) == pytest.approx(58310e6, rel=1e-4)  # h [m^2/s]
    assert math.degrees(el.i) == pytest.approx(153.2, abs=0.05)
    assert math.degrees(el.raan) == pytest.approx(255.3, abs=0.05)
    assert el.e == pytest.approx(0.1712, abs=1e-4)
    assert math.degrees(el.argp) == pytest.approx(20.07, abs=0.01)
    assert math.degrees(el.nu) == pytest.approx(28.45, abs=0.01)
    assert el.a == pytest.approx(8788 * KM, rel=5e-4)
    assert periapsis_radius(el.p, el.e) == pytest.approx(7284 * KM, rel=5e-4)
    assert apoapsis_radius(el.p, el.e) == pytest.approx(10290 * KM, rel=5e-4)
    assert period(el.a, mu) == pytest.approx(2.278 * 3600, rel=5e-4)


def test_curtis_example_4_7_hyperbolic_coe_to_rv() -> None:
    # Curtis (3rd ed.), Example 4.7: h = 80000 km^2/s, e = 1.4 (a hyperbola), mu = 398600 km^3/s^2.
    mu = 398600e9
    p = (80000e6) ** 2 / mu
    r, v = coe_to_rv(p, 1.4, deg(30), deg(40), deg(60), deg(30), mu)
    np.testing.assert_allclose(r / KM, [-4040, 4815, 3629], rtol=5e-4)
    np.testing.assert_allclose(v / KM, [-10.39, -4.772, 1.744], rtol=5e-4)
    el = rv_to_coe(r, v, mu)
    assert el.e == pytest.approx(1.4, rel=1e-12)
    assert el.a < 0.0
    assert orbit_type(el.e) == "hyperbolic"


def test_lecture_communication_satellite_round_trip() -> None:
    a, e = 50000 * KM, 0.4
    elements = (a * (1 - e * e), e, deg(45), deg(50), deg(110), deg(170))
    r, v = coe_to_rv(*elements)
    el = rv_to_coe(r, v)
    np.testing.assert_allclose([el.p, el.e, el.i, el.raan, el.argp, el.nu], elements, rtol=1e-12)
    assert el.a == pytest.approx(a, rel=1e-12)
    # The position lies on the conic r = p / (1 + e cos nu).
    assert np.linalg.norm(r) == pytest.approx(elements[0] / (1 + e * math.cos(deg(170))), rel=1e-14)


@st.composite
def conics(draw: st.DrawFn) -> tuple[float, ...]:
    p = draw(st.floats(6.6e6, 1e8))
    e = draw(st.one_of(st.floats(1e-6, 0.99), st.floats(1.01, 3.0), st.just(1.0)))
    i = draw(st.floats(1e-3, math.pi - 1e-3))
    raan = draw(st.floats(0.0, 2 * math.pi - 1e-9))
    argp = draw(st.floats(0.0, 2 * math.pi - 1e-9))
    limit = math.pi if e < 1.0 else math.acos(-1.0 / e) - 1e-2  # stay inside the asymptotes
    nu = draw(st.floats(-0.999 * limit, 0.999 * limit))
    return p, e, i, raan, argp, nu % (2 * math.pi)


@given(conics())
def test_round_trip_every_conic(elements: tuple[float, ...]) -> None:
    r, v = coe_to_rv(*elements)
    el = rv_to_coe(r, v)
    r2, v2 = coe_to_rv(el.p, el.e, el.i, el.raan, el.argp, el.nu)
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-9 * np.linalg.norm(r))
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-9 * np.linalg.norm(v))
    p, e, i = elements[:3]
    assert el.p == pytest.approx(p, rel=1e-9)
    assert el.e == pytest.approx(e, rel=1e-9, abs=1e-12)
    assert el.i == pytest.approx(i, abs=1e-9)


def test_parabola_has_infinite_semi_major_axis_and_zero_energy() -> None:
    r, v = coe_to_rv(8e6, 1.0, 0.3, 0.2, 0.1, 0.5)
    el = rv_to_coe(r, v)
    assert abs(el.e - 1.0) <= 1e-12
    assert el.a == math.inf
    assert orbit_type(el.e) == "parabolic"
    assert specific_energy(r, v) == pytest.approx(0.0, abs=1e-6 * MU_EARTH / 8e6)
    assert np.linalg.norm(v) == pytest.approx(escape_speed(np.linalg.norm(r)), rel=1e-14)


RAAN, ARGP, NU = deg(40), deg(30), deg(100)


@pytest.mark.parametrize(
    ("e", "i", "zero", "in_plane"),
    [
        # circular inclined: argp = 0, nu = argument of latitude
        (0.0, deg(51.6), ("argp",), ARGP + NU),
        # equatorial: raan = 0, argp = longitude of periapsis
        (0.1, 0.0, ("raan",), RAAN + ARGP + NU),
        # circular equatorial: nu = true longitude
        (0.0, 0.0, ("raan", "argp"), RAAN + ARGP + NU),
        # retrograde equatorial: angles run about h = -K, so raan enters with the opposite sign
        (0.1, math.pi, ("raan",), ARGP + NU - RAAN),
        (0.0, math.pi, ("raan", "argp"), ARGP + NU - RAAN),
    ],
)
def test_undefined_angles_follow_the_convention(e: float, i: float, zero: tuple[str, ...], in_plane: float) -> None:
    r, v = coe_to_rv(7e6 * (1 - e * e), e, i, RAAN, ARGP, NU)
    el = rv_to_coe(r, v)
    assert np.all(np.isfinite(np.array(el)))
    for name in zero:
        assert getattr(el, name) == 0.0
    if "raan" not in zero:
        assert el.raan == pytest.approx(RAAN, abs=1e-12)
    # The defined combination of the angles (argument of latitude, true longitude) survives.
    diff = (el.argp + el.nu - in_plane) % (2 * math.pi)
    assert min(diff, 2 * math.pi - diff) == pytest.approx(0.0, abs=1e-9)
    r2, v2 = coe_to_rv(el.p, el.e, el.i, el.raan, el.argp, el.nu)
    np.testing.assert_allclose(r2, r, atol=1e-6)
    np.testing.assert_allclose(v2, v, atol=1e-9)


def test_broadcasts_over_leading_dimensions() -> None:
    nu = np.linspace(0, 6, 12).reshape(3, 4)
    r, v = coe_to_rv(7e6, 0.05, 0.9, 0.1, 0.2, nu)
    assert r.shape == v.shape == (3, 4, 3)
    el = rv_to_coe(r, v)
    assert el.e.shape == (3, 4)
    np.testing.assert_allclose(el.nu, nu, atol=1e-12)


def test_lecture_conic_geometry() -> None:
    p, e, mu = 9e6, 0.3, MU_EARTH
    a = semi_major_axis(p, e)
    assert a == pytest.approx(p / (1 - e * e))
    assert semi_minor_axis(p, e) == pytest.approx(a * math.sqrt(1 - e * e))
    assert periapsis_radius(p, e) + apoapsis_radius(p, e) == pytest.approx(2 * a)
    r, v = coe_to_rv(p, e, 0.5, 0.1, 0.2, 1.3)
    rmag, vmag = np.linalg.norm(r), np.linalg.norm(v)
    assert specific_energy(r, v) == pytest.approx(energy_from_sma(a), rel=1e-13)
    assert vis_viva_speed(rmag, a) == pytest.approx(vmag, rel=1e-13)
    assert np.linalg.norm(eccentricity_vector(r, v)) == pytest.approx(e, rel=1e-12)
    # Kepler's third law from the areal velocity: P = 2 pi a b / h.
    h = math.sqrt(mu * p)
    assert period(a) == pytest.approx(2 * math.pi * a * semi_minor_axis(p, e) / h, rel=1e-14)
    assert escape_speed(7e6) == pytest.approx(math.sqrt(2) * math.sqrt(mu / 7e6))
    assert apoapsis_radius(p, 1.5) == math.inf
    assert period(-1e7) == math.inf


def test_orbit_classification() -> None:
    assert [orbit_type(e) for e in (0.0, 0.5, 1.0, 2.0)] == ["circular", "elliptic", "parabolic", "hyperbolic"]
    kinds = [inclination_type(deg(x)) for x in (0, 45, 90, 135, 180)]
    assert kinds == ["equatorial", "prograde", "polar", "retrograde", "equatorial"]
    assert list(orbit_type(np.array([0.0, 0.2]))) == ["circular", "elliptic"]


def test_rv_to_coe_rejects_zero_position() -> None:
    with pytest.raises(ValueError, match=r"r: position must be non-zero"):
        rv_to_coe([0.0, 0.0, 0.0], [7e3, 0.0, 0.0])


@pytest.mark.parametrize("v", [[1e3, 0.0, 0.0], [0.0, 0.0, 0.0], [-2e3, 0.0, 0.0]])
def test_rv_to_coe_rejects_rectilinear_orbit(v: list[float]) -> None:
    with pytest.raises(ValueError, match=r"rectilinear orbit \(h = r x v = 0\)"):
        rv_to_coe([7e6, 0.0, 0.0], v)


def test_rv_to_coe_rejects_bad_mu_and_nan() -> None:
    with pytest.raises(ValueError, match=r"mu: must be > 0"):
        rv_to_coe([7e6, 0, 0], [0, 7e3, 0], mu=0.0)
    with pytest.raises(ValueError, match=r"r: must be finite"):
        rv_to_coe([math.nan, 0, 0], [0, 7e3, 0])


def test_coe_to_rv_rejects_bad_elements() -> None:
    with pytest.raises(ValueError, match=r"e: eccentricity must be >= 0"):
        coe_to_rv(7e6, -0.1, 0, 0, 0, 0)
    with pytest.raises(ValueError, match=r"p: semi-latus rectum must be > 0"):
        coe_to_rv(0.0, 0.1, 0, 0, 0, 0)
    with pytest.raises(ValueError, match=r"p: semi-latus rectum must be > 0"):
        coe_to_rv(-7e6, 0.1, 0, 0, 0, 0)
    with pytest.raises(ValueError, match=r"nu: .*inside the asymptotes"):
        coe_to_rv(7e6, 2.0, 0, 0, 0, math.pi)
