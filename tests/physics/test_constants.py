import math

from orbit_gym.physics import G0, J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EARTH


def test_constants_match_their_sources() -> None:
    assert MU_EARTH == 3.986004418e14  # WGS 84 / EGM96 [m^3/s^2]
    assert R_EARTH == 6378137.0  # WGS 84 [m]
    assert OMEGA_EARTH == 7.292115e-5  # WGS 84 [rad/s]
    assert G0 == 9.80665  # standard gravity [m/s^2]


def test_j2_is_minus_sqrt5_times_normalised_c20() -> None:
    c20_bar = -4.84165371736e-4  # EGM96
    assert math.isclose(J2_EARTH, -math.sqrt(5.0) * c20_bar, rel_tol=1e-8)
