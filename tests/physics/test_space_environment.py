"""The space environment: time, geodesy, Sun and Moon, shadow, zonal gravity, third bodies, radiation pressure,
and the space-weather history. Against textbook examples (Vallado), ERFA (pyerfa) and closed forms."""

from __future__ import annotations

import math
from datetime import date, datetime, timedelta, timezone

import numpy as np
import pytest

from orbit_gym.physics import (
    AU,
    MU_EARTH,
    MU_MOON,
    MU_SUN,
    R_EARTH,
    ZONALS_EGM96,
    ForceModel,
    coe_to_rv,
    ecef_to_eci,
    eci_to_ecef,
    geodetic,
    gmst,
    moon_position,
    propagate,
    rv_to_coe,
    seconds_since_j2000,
    shadow_fraction,
    space_weather,
    sun_position,
)
from orbit_gym.physics.forces import P_SUN, zonal_potential
from orbit_gym.physics.time import JD_J2000

from .helpers import leo_state

erfa = pytest.importorskip("erfa")


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(min(1.0, max(-1.0, c))))


# --- time ------------------------------------------------------------------------------------


def test_gmst_matches_vallado_example_3_5_and_erfa() -> None:
    # Vallado (4th ed.) Example 3-5: 1992 August 20, 12:14 UT1 -> GMST = 152.578787810 deg.
    assert gmst(datetime(1992, 8, 20, 12, 14)) == pytest.approx(math.radians(152.578787810), abs=1e-6)
    rng = np.random.default_rng(0)
    for t in rng.uniform(-1.5e9, 1.5e9, 500):  # 1952-2047
        d = (gmst(float(t)) - erfa.gmst82(JD_J2000, t / 86400.0) + math.pi) % (2 * math.pi) - math.pi
        assert abs(d) < 1e-9


def test_epochs_parse_to_seconds_since_j2000() -> None:
    assert seconds_since_j2000("2000-01-01T12:00:00") == 0.0
    assert seconds_since_j2000("2000-01-02") == 43200.0
    assert seconds_since_j2000(date(2000, 1, 2)) == 43200.0
    assert seconds_since_j2000("2000-01-01T13:00:00Z") == 3600.0
    aware = datetime(2000, 1, 1, 14, 0, tzinfo=timezone(timedelta(hours=2)))
    assert seconds_since_j2000(aware) == 0.0  # 14:00 at UTC+2 is noon UTC
    assert seconds_since_j2000(datetime(2000, 1, 1, 12)) == 0.0  # naive means UTC
    assert seconds_since_j2000(86400.0) == 86400.0
    for bad in ("2024-13-01", "yesterday", True, None, [2024], math.nan):
        with pytest.raises(ValueError, match="when"):
            seconds_since_j2000(bad)


# --- geodesy ---------------------------------------------------------------------------------


def test_geodetic_matches_erfa_to_a_millimetre_from_the_surface_to_geo() -> None:
    rng = np.random.default_rng(1)
    lat = np.radians(np.r_[rng.uniform(-90, 90, 4000), -90.0, 90.0, 0.0, 89.9999, -1e-7])
    lon = rng.uniform(-math.pi, math.pi, lat.size)
    for top in (0.0, 2000e3, 36000e3):
        h = rng.uniform(0.0, top, lat.size)
        xyz = erfa.gd2gc(1, lon, lat, h)  # WGS-84
        la, lo, hh = geodetic(xyz)
        assert np.max(np.abs(hh - h)) < 1e-3  # the bar is 1 m
        assert np.max(np.abs(la - lat)) < 1e-8
        assert np.max(np.abs((lo - lon + math.pi) % (2 * math.pi) - math.pi)) < 1e-12


def test_the_density_height_is_within_metres_of_the_geodetic_height() -> None:
    from orbit_gym.physics.geodesy import WGS84_A, WGS84_B, ellipsoid_height, ellipsoid_radius

    rng = np.random.default_rng(4)
    c2 = rng.uniform(0.0, 1.0, 2000)
    exact = WGS84_A * WGS84_B / np.sqrt(WGS84_A**2 * (1 - c2) + WGS84_B**2 * c2)
    assert max(abs(ellipsoid_radius(float(c)) - e) for c, e in zip(c2, exact, strict=True)) < 4e-3
    lat = np.radians(np.r_[rng.uniform(-90, 90, 3000), -90.0, 90.0, 0.0])
    lon = rng.uniform(-math.pi, math.pi, lat.size)
    for top, bound in ((100e3, 0.6), (400e3, 2.2), (2000e3, 9.0)):
        h = rng.uniform(0.0, top, lat.size)
        got = np.array([ellipsoid_height(*p) for p in erfa.gd2gc(1, lon, lat, h)])
        assert np.max(np.abs(got - h)) < bound  # the radius is off the normal by < 0.2 deg


def test_eci_to_ecef_turns_by_gmst() -> None:
    when = "2024-05-10T06:30:00"
    theta = gmst(when)
    greenwich = np.array([R_EARTH, 0.0, 0.0])
    eci = np.array([R_EARTH * math.cos(theta), R_EARTH * math.sin(theta), 0.0])
    np.testing.assert_allclose(eci_to_ecef(eci, when), greenwich, atol=1e-6)
    np.testing.assert_allclose(ecef_to_eci(greenwich, when), eci, atol=1e-6)
    pts = np.random.default_rng(2).normal(size=(10, 3)) * 7e6
    np.testing.assert_allclose(ecef_to_eci(eci_to_ecef(pts, when), when), pts, atol=1e-6)


# --- Sun and Moon ----------------------------------------------------------------------------


def test_sun_matches_vallado_example_5_1_and_erfa() -> None:
    # Vallado Example 5-1: 2006 April 2, 00:00 UT1; mean-of-date r = (0.9771945, 0.1924424, 0.0834308) AU.
    t = seconds_since_j2000("2006-04-02")
    mod = erfa.pmat76(JD_J2000, t / 86400.0) @ sun_position("2006-04-02")
    assert _angle_deg(mod, np.array([0.9771945, 0.1924424, 0.0834308])) < 0.01
    assert np.linalg.norm(mod) / AU == pytest.approx(np.linalg.norm([0.9771945, 0.1924424, 0.0834308]), abs=2e-6)
    worst = 0.0
    for t in np.linspace(seconds_since_j2000("1960-01-01"), seconds_since_j2000("2040-01-01"), 300):
        earth_helio = erfa.epv00(JD_J2000, t / 86400.0)[0][0]  # BCRS ~ J2000 axes [AU]
        worst = max(worst, _angle_deg(sun_position(float(t)), -np.array(list(earth_helio))))
    assert worst < 0.015  # measured 0.0138 deg (the almanac formula is apparent, epv00 geometric)


def test_moon_matches_vallado_example_5_3_and_erfa() -> None:
    # Vallado Example 5-3: 1994 April 28, 00:00 UT1; r = (-134240.626, -311571.590, -126693.785) km (of date).
    t = seconds_since_j2000("1994-04-28")
    mod = erfa.pmat76(JD_J2000, t / 86400.0) @ moon_position("1994-04-28")
    np.testing.assert_allclose(mod / 1e3, [-134240.626, -311571.590, -126693.785], atol=0.01)
    worst = 0.0
    for t in np.linspace(seconds_since_j2000("1960-01-01"), seconds_since_j2000("2040-01-01"), 1500):
        ref = np.array(list(erfa.moon98(JD_J2000, t / 86400.0)[0])) * AU
        worst = max(worst, _angle_deg(moon_position(float(t)), ref))
    assert worst < 0.37  # measured 0.362 deg over 1960-2040 against ERFA's moon98


# --- shadow ----------------------------------------------------------------------------------


def _ring(beta_deg: float, altitude: float = 350e3, n: int = 100_001) -> tuple[np.ndarray, np.ndarray, float]:
    r = R_EARTH + altitude
    th = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    b = math.radians(beta_deg)
    sun = AU * np.array([math.cos(b), 0.0, math.sin(b)])  # orbit in the x-y plane, Sun beta above it
    return r * np.stack([np.cos(th), np.sin(th), 0.0 * th], axis=1), sun, r


@pytest.mark.parametrize("beta_deg", [0.0, 30.0, 60.0, 70.0])
def test_shadow_entry_and_exit_match_the_geometric_closed_form(beta_deg: float) -> None:
    pos, sun, r = _ring(beta_deg)
    f = shadow_fraction(pos, sun)
    th = np.linspace(0.0, 2.0 * math.pi, len(pos), endpoint=False)
    dark = th[f < 0.5]  # the half-disc point of the penumbra is the cylinder's edge
    entry, exit_ = dark.min(), dark.max()
    # Cylinder: in shadow when r cos(th) cos(beta) < -sqrt(r^2 - R^2)
    half = math.acos(math.sqrt(r * r - R_EARTH**2) / (r * math.cos(math.radians(beta_deg))))
    # within 0.03 deg of orbit (0.4 s); the grazing passes of high beta differ most
    assert entry == pytest.approx(math.pi - half, abs=5e-4) and exit_ == pytest.approx(math.pi + half, abs=5e-4)
    assert np.min(f) == 0.0  # an umbra, entered through a penumbra
    penumbra = np.count_nonzero((f > 0.0) & (f < 1.0)) / len(f) * 5491.0  # seconds of a 350 km orbit
    assert 2 * 7.0 < penumbra < 2 * 90.0  # 8 s each way at beta = 0, longer on grazing passes


def test_no_eclipse_above_the_limiting_beta_angle() -> None:
    beta_star = math.degrees(math.asin(R_EARTH / (R_EARTH + 350e3)))
    assert beta_star == pytest.approx(71.44, abs=0.01)  # the 71.4 deg at 350 km
    assert np.min(shadow_fraction(*_ring(beta_star - 1.0)[:2])) == 0.0
    assert 0.0 < np.min(shadow_fraction(*_ring(beta_star - 0.2)[:2])) < 0.5  # the umbra cone narrows: penumbra
    assert 0.0 < np.min(shadow_fraction(*_ring(beta_star + 0.05)[:2])) < 1.0  # the Sun's disc grazes the limb
    assert np.all(shadow_fraction(*_ring(beta_star + 0.5)[:2]) == 1.0)


# --- zonal gravity ---------------------------------------------------------------------------


def test_zonal_accelerations_are_the_gradient_of_the_zonal_potential() -> None:
    rng = np.random.default_rng(3)
    for degree in range(2, 7):
        fm = ForceModel(zonal_degree=degree)
        for _ in range(20):
            x = rng.normal(size=3)
            x *= (R_EARTH + rng.uniform(200e3, 36000e3)) / np.linalg.norm(x)
            d = 1e-2 * np.linalg.norm(x) * 1e-4
            grad = np.array(
                [
                    (zonal_potential(*(x + d * e), fm.params) - zonal_potential(*(x - d * e), fm.params)) / (2 * d)
                    for e in np.eye(3)
                ]
            )
            acc = fm.acceleration(np.r_[x, 0.0, 0.0, 0.0])
            np.testing.assert_allclose(acc, -grad, rtol=1e-7, atol=1e-12 * np.linalg.norm(acc))


@pytest.mark.parametrize("degree", [3, 6])
def test_energy_with_the_zonal_potential_is_conserved(degree: int) -> None:
    fm = ForceModel(zonal_degree=degree)
    state = leo_state(350e3, 63.0, e=0.01, argp=1.0)
    final = propagate(state, 10 * 5500.0, fm, method="dop853", step=60.0)
    a0, a1 = fm.energy_sma(state), fm.energy_sma(final)
    assert abs(a1 - a0) < 1e-3  # metres of a_E over 10 orbits; J3..J6 move the osculating a by ~100 m
    lower = ForceModel(zonal_degree=degree - 1)
    assert abs(lower.energy_sma(final) - lower.energy_sma(state)) > 0.05  # the energy of the lower degree is not


def _mean_e_vector(traj: np.ndarray) -> np.ndarray:
    """Orbit-averaged (e cos w, e sin w) of samples over whole orbits."""
    el = rv_to_coe(traj[:, :3], traj[:, 3:])
    return np.array([np.mean(el.e * np.cos(el.argp)), np.mean(el.e * np.sin(el.argp))])


def test_j3_freezes_an_orbit_at_the_analytic_frozen_eccentricity() -> None:
    # J2 + J3, w = 90 deg: de/dt = dw/dt = 0 at e_f = -J3 R sin i / (2 J2 a) (Cook 1966, Planet. Space
    # Sci. 14:433). Starting on it the mean eccentricity vector stays; starting near e = 0 it circles it.
    a, i = R_EARTH + 350e3, math.radians(51.6)
    e_f = -ZONALS_EGM96[1] * R_EARTH * math.sin(i) / (2 * ZONALS_EGM96[0] * a)
    fm = ForceModel(zonal_degree=3)
    period = 2 * math.pi * math.sqrt(a**3 / MU_EARTH)
    samples = np.linspace(0.0, period, 97)[:-1]

    def trajectory(s0: np.ndarray, t0: float) -> np.ndarray:
        out, s = [], propagate(s0, t0, fm, method="dop853", step=60.0) if t0 else s0
        for dt in np.diff(np.r_[0.0, samples]):
            s = propagate(s, dt, fm, method="dop853", step=60.0) if dt else s
            out.append(s)
        return np.array(out)

    def start(target: np.ndarray) -> np.ndarray:
        # Osculating start whose orbit-averaged e-vector is `target` (a few fixed-point corrections).
        ev = target.copy()
        for _ in range(4):
            e, w = float(np.hypot(*ev)), float(np.arctan2(ev[1], ev[0]))
            r, v = coe_to_rv(a * (1 - e * e), e, i, 0.0, w, -w + math.pi / 2)
            s0 = np.r_[r, v]
            ev += target - _mean_e_vector(trajectory(s0, 0.0))
        return s0

    frozen = start(np.array([0.0, e_f]))
    drift = _mean_e_vector(trajectory(frozen, 30 * 86400.0)) - np.array([0.0, e_f])
    assert np.linalg.norm(drift) < 0.1 * e_f
    free = start(np.array([0.0, 1e-5]))
    moved = _mean_e_vector(trajectory(free, 30 * 86400.0)) - np.array([0.0, 1e-5])
    assert np.linalg.norm(moved) > 0.5 * e_f  # J3 drives it around the frozen point (period ~95 days)


# --- third bodies and radiation pressure -----------------------------------------------------


def test_third_body_accelerations_are_the_tidal_field_near_the_earth() -> None:
    when = "2024-05-10"
    base = ForceModel(j2=0.0, epoch=when)
    for body, mu, pos in (("sun", MU_SUN, sun_position(when)), ("moon", MU_MOON, moon_position(when))):
        fm = ForceModel(j2=0.0, epoch=when, **{body: True})
        d = np.linalg.norm(pos)
        s = pos / d
        for r in (leo_state(350e3, 51.6, nu=k)[:3] for k in (0.0, 1.0, 2.5)):
            got = fm.acceleration(np.r_[r, 0, 0, 0]) - base.acceleration(np.r_[r, 0, 0, 0])
            tidal = mu / d**3 * (3 * np.dot(r, s) * s - r)  # first order in r/d (Montenbruck & Gill Eq. 3.40)
            np.testing.assert_allclose(got, tidal, rtol=0.02, atol=0.02 * np.linalg.norm(tidal))


def test_radiation_pressure_in_sunlight_and_in_shadow() -> None:
    when = "2024-05-10"
    s = sun_position(when)
    fm = ForceModel(j2=0.0, epoch=when, srp_area_to_mass=0.02, c_r=1.5)
    base = ForceModel(j2=0.0, epoch=when)
    r_lit = (R_EARTH + 350e3) * s / np.linalg.norm(s)  # between the Earth and the Sun
    got = fm.acceleration(np.r_[r_lit, 0, 0, 0]) - base.acceleration(np.r_[r_lit, 0, 0, 0])
    expected = P_SUN * 1.5 * 0.02 * (AU / np.linalg.norm(s - r_lit)) ** 2
    np.testing.assert_allclose(got, -expected * s / np.linalg.norm(s), rtol=1e-7)  # Sun interpolated in time
    got = fm.acceleration(np.r_[-r_lit, 0, 0, 0]) - base.acceleration(np.r_[-r_lit, 0, 0, 0])
    assert np.all(got == 0.0)  # behind the Earth: umbra


@pytest.mark.parametrize("altitude", [350e3, 35786e3], ids=["350 km", "GEO"])
def test_perturbation_magnitudes_match_their_orders(altitude: float) -> None:
    # Closed-form orders (Montenbruck & Gill Sec. 3.1, the magnitudes behind their Fig. 3.1): a zonal J_n
    # pulls ~ (n + 1) mu J_n R^n / r^(n+2) at its strongest latitude, a third body 2 mu_b r / d^3,
    # radiation pressure P C_R A/m.
    when = "2024-05-10"
    r = R_EARTH + altitude
    states = np.array([leo_state(altitude, 90.0, nu=nu) for nu in np.linspace(0, math.pi, 181)])
    kw = {"epoch": when}
    for n in range(3, 7):
        a = np.linalg.norm(
            ForceModel(zonal_degree=n, **kw).acceleration(states)
            - ForceModel(zonal_degree=n - 1, **kw).acceleration(states),
            axis=1,
        )
        expected = (n + 1) * MU_EARTH * abs(ZONALS_EGM96[n - 2]) * R_EARTH**n / r ** (n + 2)
        assert expected / 1.5 < a.max() < 1.5 * expected, (n, a.max(), expected)
    base = ForceModel(**kw).acceleration(states)
    for body, mu, d in (
        ("sun", MU_SUN, np.linalg.norm(sun_position(when))),
        ("moon", MU_MOON, np.linalg.norm(moon_position(when))),
    ):
        a = np.linalg.norm(ForceModel(**kw, **{body: True}).acceleration(states) - base, axis=1)
        expected = 2 * mu * r / d**3
        assert expected / 1.5 < a.max() < 1.5 * expected, (body, a.max(), expected)
    a = np.linalg.norm(ForceModel(**kw, srp_area_to_mass=0.01).acceleration(states) - base, axis=1)
    assert a.max() == pytest.approx(P_SUN * 1.3 * 0.01, rel=0.04)  # (AU/d)^2 is 0.97-1.03 over a year


# --- space weather ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("day", "f107", "f107a", "ap", "ap_3h"),
    [
        # The source rows (CelesTrak SW-All): F10.7 obs, Ctr81 obs, Ap avg, eight 3-hourly ap.
        ("2003-10-29", 291.7, 146.8, 204, [39, 27, 400, 207, 179, 179, 300, 300]),
        ("2024-05-10", 223.4, 176.2, 105, [12, 12, 9, 7, 22, 179, 300, 300]),
        ("2008-12-15", 68.9, 69.2, 3, [3, 5, 3, 2, 0, 2, 2, 4]),
        ("1957-10-01", 269.3, 266.6, 21, [32, 27, 15, 7, 22, 9, 32, 22]),
    ],
)
def test_space_weather_spot_values_equal_the_source(
    day: str, f107: float, f107a: float, ap: int, ap_3h: list[int]
) -> None:
    sw = space_weather(day + "T18:00:00")
    assert (sw["f107"], sw["f107a"], sw["ap"]) == (f107, f107a, ap)
    assert list(sw["ap_3h"]) == ap_3h


def test_space_weather_outside_the_data_names_the_covered_range() -> None:
    for day in ("1957-09-30", "2030-01-01"):
        with pytest.raises(
            ValueError, match=r"outside the space-weather history, which covers 1957-10-01 to 2025-07-20"
        ):
            space_weather(day)


def test_the_parser_reads_both_celestrak_formats() -> None:
    from orbit_gym.physics.data.build_space_weather import parse_csv, parse_txt

    row = (
        "2024 05 10 2601 20 27 27 23 20 37 77 87 87 383  12  12   9   7  22 179 300 300 105 1.9 8 172 227.9 0 "
        "179.6 162.8 223.4 176.2 162.9"
    )
    (txt,) = parse_txt(f"UPDATED x\nBEGIN OBSERVED\n{row}\nEND OBSERVED\n")
    header = (
        "DATE,BSRN,ND,KP1,KP2,KP3,KP4,KP5,KP6,KP7,KP8,KP_SUM,AP1,AP2,AP3,AP4,AP5,AP6,AP7,AP8,AP_AVG,CP,C9,ISN,"
        "F10.7_OBS,F10.7_ADJ,F10.7_DATA_TYPE,F10.7_OBS_CENTER81,F10.7_OBS_LAST81,F10.7_ADJ_CENTER81,F10.7_ADJ_LAST81"
    )
    line = (
        "2024-05-10,2601,20,27,27,23,20,37,77,87,87,383,12,12,9,7,22,179,300,300,105,1.9,8,172,223.4,227.9,OBS,"
        "176.2,162.9,179.6,162.8"
    )
    (csv,) = parse_csv(f"{header}\n{line}\n")
    assert txt == csv == (date(2024, 5, 10), 2234, 1762, 105, [12, 12, 9, 7, 22, 179, 300, 300])
    with pytest.raises(ValueError, match="unexpected row"):
        parse_txt("BEGIN OBSERVED\n2024 05 10 1 2 3\nEND OBSERVED\n")


# --- bad input -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"sun": True}, r"epoch: the Sun, the Moon, radiation pressure and the NRLMSIS"),
        ({"srp_area_to_mass": 0.01}, r"epoch: the Sun, the Moon, radiation pressure and the NRLMSIS"),
        ({"epoch": "the day after tomorrow"}, r"epoch: not an ISO 8601 date"),
        ({"zonal_degree": 7}, r"zonal_degree: must be an integer in \[2, 6\]"),
        ({"zonal_degree": 1}, r"zonal_degree: must be an integer in \[2, 6\]"),
        ({"zonal_degree": True}, r"zonal_degree: must be an integer in \[2, 6\]"),
        ({"srp_area_to_mass": -1.0, "epoch": "2024-01-01"}, r"srp_area_to_mass: must be >= 0 m\^2/kg"),
        ({"c_r": 3.0}, r"c_r: must be in \[0, 2\]"),
        ({"c_r": -0.1}, r"c_r: must be in \[0, 2\]"),
        ({"r_earth": 6.0e6, "geodetic_height": True}, r"geodetic_height: heights over WGS-84 need the Earth's r_earth"),
        ({"moon": 1}, r"moon: must be True or False"),
    ],
)
def test_force_model_refuses_bad_space_environment_input(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        ForceModel(**kwargs)  # type: ignore[arg-type]
