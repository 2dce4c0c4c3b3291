"""The NRLMSIS 2.1 table: against pymsis (the model itself), its driving by the space-weather history, drag decay
against the orbit-averaged density, and its input checks."""

from __future__ import annotations

import math
from datetime import datetime, timedelta, timezone

import numpy as np
import pytest

from orbit_gym.physics import (
    MU_EARTH,
    ForceModel,
    NRLMSISTable,
    ecef_to_eci,
    propagate,
    seconds_since_j2000,
    space_weather,
)
from orbit_gym.physics.geodesy import WGS84_A, WGS84_E2
from orbit_gym.physics.nrlmsis import DATA_FILE, ROW_LENGTH
from orbit_gym.physics.space_weather import DATA_FILE as SPACE_WEATHER_FILE

pymsis = pytest.importorskip("pymsis")


def _ecef(lat_deg: np.ndarray, lon_deg: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Geodetic (lat, lon [deg], h [m]) over WGS-84 to Earth-fixed [m] (Vallado Eq. 3-7)."""
    la, lo = np.radians(lat_deg), np.radians(lon_deg)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * np.sin(la) ** 2)
    return np.stack(
        [(n + h) * np.cos(la) * np.cos(lo), (n + h) * np.cos(la) * np.sin(lo), (n * (1 - WGS84_E2) + h) * np.sin(la)],
        axis=-1,
    )


def _msis(when: datetime, lat: float, lon: float, h: float, f107: float, f107a: float, ap: float) -> float:
    date = np.datetime64(when.replace(tzinfo=None), "us")
    out = pymsis.calculate(date, lon, lat, h / 1e3, f107, f107a, [[ap] * 7], version=2.1)
    return float(np.asarray(out).reshape(-1, 11)[0, 0])


def test_density_matches_nrlmsis_2_1_at_random_points() -> None:
    """The issue's bar: median |error| <= 2 %, 99th percentile <= 10 %, over 200-700 km, every latitude, local
    time, longitude and season, F10.7 65-300 (within 120 sfu of its 81-day mean, as every observed day since
    1957 but flare-contaminated ones), Ap 0-400."""
    rng = np.random.default_rng(9)
    n = 2000
    table = NRLMSISTable(mode="daily")
    start = datetime(2000, 1, 1, tzinfo=timezone.utc)
    errors = np.empty(n)
    for i in range(n):
        when = start + timedelta(seconds=float(rng.uniform(0.0, 25 * 365.25 * 86400)))
        lat = math.degrees(math.asin(rng.uniform(-1.0, 1.0)))
        lon = rng.uniform(-180.0, 180.0)
        h = rng.uniform(200e3, 700e3)
        f107a = rng.uniform(65.0, 300.0)
        f107 = float(np.clip(f107a + rng.uniform(-120.0, 120.0), 65.0, 300.0))
        ap = rng.uniform(0.0, 400.0) if rng.random() < 0.5 else math.exp(rng.uniform(0.0, math.log(400.0)))
        r = ecef_to_eci(_ecef(np.array(lat), np.array(lon), np.array(h)), when)
        rho = table.density_at(when, r, f107=f107, f107a=f107a, ap=ap)
        errors[i] = abs(rho / _msis(when, lat, lon, h, f107, f107a, ap) - 1.0)
    median, p99 = np.percentile(errors, [50, 99])
    print(f"vs NRLMSIS 2.1 (n={n}): median {median:.4f}, p99 {p99:.4f}, max {errors.max():.4f}")
    assert median <= 0.02
    assert p99 <= 0.10


def test_the_interpolated_mode_of_v0_drives_the_indices_between_the_days_noons() -> None:
    table = NRLMSISTable(mode="interpolated")
    noon = datetime(2003, 10, 29, 12, tzinfo=timezone.utc)
    f107, f107a, ap = (float(v[0]) for v in table.indices(seconds_since_j2000(noon)))
    assert f107 == pytest.approx(space_weather(noon - timedelta(days=1))["f107"])  # the previous day's flux
    assert f107a == pytest.approx(space_weather(noon)["f107a"])
    assert ap == pytest.approx(min(space_weather(noon)["ap"], 400.0))
    # halfway between two noons: halfway between the days' values
    evening = seconds_since_j2000(noon) + 43200.0
    mid = table.indices(evening)[2][0]
    assert mid == pytest.approx(0.5 * (space_weather(noon)["ap"] + space_weather(noon + timedelta(days=1))["ap"]))


def test_storms_and_the_solar_cycle_move_the_density() -> None:
    table = NRLMSISTable()
    r = ecef_to_eci(_ecef(np.array(0.0), np.array(0.0), np.array(400e3)), "2003-10-29T12:00")
    storm = table.density_at("2003-10-29T12:00", r)
    before = table.density_at(
        "2003-10-20T12:00", ecef_to_eci(_ecef(np.array(0.0), np.array(0.0), np.array(400e3)), "2003-10-20T12:00")
    )
    assert storm > 2.0 * before  # the Halloween storms (Ap 204 on 29 October)
    quiet = NRLMSISTable(f107=70.0, f107a=70.0, ap=4.0).density_at("2008-12-15T12:00", r)
    active = NRLMSISTable(f107=250.0, f107a=250.0, ap=4.0).density_at("2008-12-15T12:00", r)
    assert 5.0 < active / quiet < 30.0  # solar minimum to maximum at 400 km


def test_density_is_finite_and_positive_everywhere() -> None:
    rng = np.random.default_rng(3)
    r = rng.normal(size=(5000, 3))
    r *= (WGS84_A + rng.uniform(-50e3, 3000e3, 5000))[:, None] / np.linalg.norm(r, axis=1)[:, None]
    r[:3] = [[0.0, 0.0, 6.5e6], [0.0, 0.0, -6.5e6], [7e6, 0.0, 0.0]]  # the poles and the equator
    for indices in ((60.0, 60.0, 0.0), (310.0, 310.0, 400.0), (60.0, 220.0, 400.0)):
        rho = NRLMSISTable(*indices).density_at("2010-06-01", r)
        assert np.all(np.isfinite(rho)) and np.all(rho > 0.0)
        assert rho.max() < 1e-5  # held below the base: no runaway below 100 km


def test_the_force_model_uses_the_table_and_decays_as_the_orbit_averaged_density_says() -> None:
    """Two-body + drag at fixed indices over one day: da/dt = -rho B sqrt(mu a) (circular orbit, still air) with
    rho the density of the same model averaged along the orbit, within 3 %."""
    bc = 0.01
    table = NRLMSISTable(f107=150.0, f107a=150.0, ap=15.0)
    epoch = "2015-03-20T00:00"
    fm = ForceModel(j2=0.0, atmosphere=table, ballistic_coefficient=bc, rotating_atmosphere=False, epoch=epoch)
    a0 = WGS84_A + 400e3
    v = math.sqrt(MU_EARTH / a0)
    i = math.radians(51.6)
    state = np.array([a0, 0.0, 0.0, 0.0, v * math.cos(i), v * math.sin(i)])
    leg, legs = 60.0, 1440
    t0 = seconds_since_j2000(epoch)
    states = [state]
    for k in range(legs):
        states.append(propagate(states[-1], leg, fm, step=20.0, method="dop853", epoch=t0 + k * leg))
    times = t0 + leg * np.arange(legs + 1)
    rho = table.density_at(times, np.array(states)[:, :3])
    s = states[-1]
    rho_mean = float(np.mean(0.5 * (rho[1:] + rho[:-1])))
    a1 = -MU_EARTH / (2.0 * (0.5 * float(s[3:] @ s[3:]) - MU_EARTH / float(np.linalg.norm(s[:3]))))
    expected = -rho_mean * bc * math.sqrt(MU_EARTH * a0) * leg * legs
    print(f"decay {a1 - a0:.3f} m, analytic {expected:.3f} m")
    assert (a1 - a0) == pytest.approx(expected, rel=0.03)


def test_the_kernel_density_agrees_with_density_at() -> None:
    """The force kernel interpolates coefficient rows an hour apart; `density_at` computes them at the exact time
    (away from the hour after a new 3-hourly ap, which the rows blend in over that hour: never ahead of time)."""
    table = NRLMSISTable()
    epoch = "2024-05-10T00:00"
    fm = ForceModel(atmosphere=table, ballistic_coefficient=0.02, epoch=epoch, j2=0.0, rotating_atmosphere=False)
    bare = ForceModel(j2=0.0)
    rng = np.random.default_rng(1)
    for t in rng.integers(0, 8, 50) * 10800.0 + rng.uniform(3600.0, 10800.0, 50):
        r = rng.normal(size=3)
        r *= (WGS84_A + rng.uniform(250e3, 650e3)) / np.linalg.norm(r)
        v = np.cross([0.0, 0.0, 1.0], r)
        v *= 7600.0 / np.linalg.norm(v)
        state = np.concatenate([r, v])
        drag = fm.acceleration(state, t=t) - bare.acceleration(state)
        rho = float(table.density_at(seconds_since_j2000(epoch) + t, r))
        expected = -0.5 * rho * 0.02 * 7600.0 * v
        np.testing.assert_allclose(drag, expected, rtol=5e-3, atol=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"f107": 500.0}, "f107: must be in \\[60, 310\\]"),
        ({"f107a": 20.0}, "f107a: must be in \\[60, 310\\]"),
        ({"ap": -1.0}, "ap: must be in \\[0, 400\\]"),
        ({"ap": "high"}, "ap: must be a number"),
        ({"scale": 0.0}, "scale: must be a number in \\(0, 1000\\)"),
    ],
)
def test_bad_indices_name_the_parameter_and_the_range(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        NRLMSISTable(**kwargs)  # type: ignore[arg-type]
    if "scale" not in kwargs:
        with pytest.raises(ValueError, match=message):
            NRLMSISTable().density_at("2010-01-01", [7e6, 0.0, 0.0], **kwargs)  # type: ignore[arg-type]


def test_dates_outside_the_history_and_a_missing_epoch_are_refused() -> None:
    with pytest.raises(ValueError, match="outside the space-weather history, which covers 1957-10-01"):
        NRLMSISTable().density_at("1950-01-01", [7e6, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"epoch: .*NRLMSIS atmosphere need an epoch"):
        ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.01)
    fm = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.01, epoch="1950-01-01")
    state = np.array([WGS84_A + 400e3, 0.0, 0.0, 0.0, 7670.0, 0.0])
    with pytest.raises(ValueError, match="outside the space-weather history"):
        propagate(state, 600.0, fm)
    # fixed indices need no history: any date works
    assert NRLMSISTable(150.0, 150.0, 4.0).density_at("1950-01-01", [WGS84_A + 400e3, 0.0, 0.0]) > 0.0


def test_the_time_table_carries_the_rows_and_the_package_data_is_small() -> None:
    fm = ForceModel(atmosphere=NRLMSISTable(), ballistic_coefficient=0.01, epoch="2020-01-01")
    table, t0, dt = fm.ephemeris(0.0, 86400.0)
    assert table.shape[1] == 6 + ROW_LENGTH and dt == 3600.0 and t0 <= 0.0
    assert np.all(table[:, :6] == 0.0)  # no Sun or Moon asked for
    assert DATA_FILE.stat().st_size + SPACE_WEATHER_FILE.stat().st_size <= 2e6
