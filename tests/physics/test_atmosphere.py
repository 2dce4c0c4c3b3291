import math

import numpy as np
import pytest

from orbit_gym.physics import VALLADO_TABLE, Exponential, PiecewiseExponential


def test_table_rows_at_their_bases() -> None:
    atm = PiecewiseExponential()
    # Vallado (4th ed.) Table 8-4; 350 km is 9.518e-12 (several copies misprint 9.158e-12).
    for h_km, rho in [(0, 1.225), (150, 2.070e-9), (350, 9.518e-12), (400, 3.725e-12), (1000, 3.019e-15)]:
        assert atm.density(h_km * 1e3) == pytest.approx(rho, rel=1e-12)
    assert VALLADO_TABLE.shape == (28, 3)
    assert np.all(np.diff(VALLADO_TABLE[:, 0]) > 0)


def test_row_applies_from_its_base_up_to_the_next() -> None:
    atm = PiecewiseExponential()
    h = 375e3
    assert atm.density(h) == pytest.approx(9.518e-12 * math.exp(-25.0 / 53.298), rel=1e-12)
    # Just below a base, the lower row's exponential applies; the table is nearly continuous there.
    below, at = atm.density(400e3 - 1e-3), atm.density(400e3)
    assert below == pytest.approx(9.518e-12 * math.exp(-50.0 / 53.298), rel=1e-9)
    assert abs(below / at - 1.0) < 0.05
    assert atm.density(1500e3) == pytest.approx(3.019e-15 * math.exp(-500.0 / 268.0), rel=1e-12)


def test_density_falls_with_altitude() -> None:
    h = np.linspace(0.0, 1200e3, 5001)
    rho = PiecewiseExponential().density(h)
    assert rho.shape == h.shape
    assert np.all(np.diff(rho) < 0.0)


def test_exponential_defaults_are_leo_valid() -> None:
    # The trap: sea-level parameters extrapolated to 400 km give ~1e-21 kg/m^3.
    rho = Exponential().density(400e3)
    assert 1e-12 < rho < 1e-11
    assert rho == pytest.approx(PiecewiseExponential().density(400e3), rel=1e-12)
    sea_level = Exponential(rho0=1.225, h0=0.0, scale_height=8.5e3)
    assert sea_level.density(400e3) < 1e-20  # what the lecture's model gives with sea-level values


def test_exponential_is_the_lecture_formula() -> None:
    atm = Exponential(2e-12, 350e3, 50e3)
    h = np.array([[200e3, 350e3], [500e3, 900e3]])
    np.testing.assert_allclose(atm.density(h), 2e-12 * np.exp(-(h - 350e3) / 50e3), rtol=1e-14)


def test_scale_factor_multiplies_density() -> None:
    for atm, scaled in [
        (PiecewiseExponential(), PiecewiseExponential(scale=3.0)),
        (Exponential(), Exponential(scale=3.0)),
    ]:
        assert scaled.density(420e3) == pytest.approx(3.0 * atm.density(420e3), rel=1e-15)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Exponential(rho0=0.0), "rho0: must be > 0"),
        (lambda: Exponential(scale_height=-1.0), "scale_height: must be > 0"),
        (lambda: Exponential(h0=math.nan), "h0: must be a finite"),
        (lambda: PiecewiseExponential(scale=-2.0), "scale: must be > 0"),
    ],
)
def test_bad_parameters_are_rejected(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=message):
        make()


def test_nan_altitude_is_rejected() -> None:
    with pytest.raises(ValueError, match="altitude: must be finite"):
        PiecewiseExponential().density(math.nan)
