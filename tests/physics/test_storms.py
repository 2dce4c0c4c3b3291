"""Storms as they happen: the storm-time table against pymsis's storm-time mode, indices without look-ahead, the
density model's error process and the Ap forecast."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orbit_gym.physics import NRLMSISTable, ecef_to_eci, seconds_since_j2000, space_weather
from orbit_gym.physics.forecast import NOISE, RHO, forecast_days
from orbit_gym.physics.model_error import AP_STORM, BIAS_STORM, SIGMA_QUIET, SIGMA_STORM, error_moments, error_step
from orbit_gym.physics.nrlmsis import (
    MODE_STORM,
    ROW_LENGTH,
    THREE_HOURS,
    atmosphere_row,
    daily_indices,
    fit_arrays,
)
from orbit_gym.physics.space_weather import history

from .helpers import quiet_after
from .test_nrlmsis import _ecef

pymsis = pytest.importorskip("pymsis")


def _pymsis_ap_arrays(ts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F10.7, F10.7a, ap (n, 7)) at times `ts` [s since J2000] built as pymsis.utils builds them (step-wise: the
    previous day's F10.7, the day's F10.7a and Ap, the 3-hourly ap and its 12-33 h and 36-57 h means), from the
    shipped history: an independent construction of what `NRLMSISTable.indices` must give."""
    h = history()
    ap = h.ap_3h.reshape(-1)
    rolling = np.convolve(ap, np.ones(8) / 8, mode="valid")
    table = np.full((ap.size, 7), np.nan)
    table[:, 0] = np.repeat(h.ap, 8)
    table[:, 1] = ap
    table[1:, 2], table[2:, 3], table[3:, 4] = ap[:-1], ap[:-2], ap[:-3]
    table[11:, 5] = rolling[:-4]
    table[19:, 6] = rolling[:-12]
    days = np.floor((ts - h.first_day_s) / 86400.0).astype(int)
    j = np.floor((ts - h.first_day_s) / THREE_HOURS).astype(int)
    return h.f107[days - 1], h.f107a[days], table[j]


def test_the_indices_are_the_ones_nrlmsis_takes_step_wise() -> None:
    rng = np.random.default_rng(4)
    ts = seconds_since_j2000("2000-01-01") + rng.uniform(0.0, 25 * 365.25 * 86400, 500)
    f107, f107a, aps = _pymsis_ap_arrays(ts)
    f, fa, a = NRLMSISTable().indices(ts)
    np.testing.assert_allclose(f, np.clip(f107, 60.0, 310.0))
    np.testing.assert_allclose(fa, np.clip(f107a, 60.0, 310.0))
    np.testing.assert_allclose(a, np.clip(aps, 0.0, 400.0))
    fd, fad, ad = NRLMSISTable(mode="daily").indices(ts)
    np.testing.assert_array_equal(fd, f)
    np.testing.assert_array_equal(fad, fa)
    np.testing.assert_allclose(ad, np.clip(aps[:, 0], 0.0, 400.0))


def _random_points(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Times (2000-2024, half in 3-hour intervals whose ap history holds an ap >= 50), lat, lon [deg], h [m]."""
    t0 = seconds_since_j2000("2000-01-01")
    candidates = t0 + rng.uniform(0.0, 25 * 365.25 * 86400, 40 * n)
    stormy = _pymsis_ap_arrays(candidates)[2][:, 1:].max(1) >= 50.0
    ts = np.concatenate([candidates[stormy][: n // 2], candidates[~stormy][: n - n // 2]])
    lat = np.degrees(np.arcsin(rng.uniform(-1.0, 1.0, n)))
    return ts, lat, rng.uniform(-180.0, 180.0, n), rng.uniform(200e3, 700e3, n)


@pytest.mark.parametrize("mode", ["storm", "daily"])
def test_the_table_matches_nrlmsis_2_1_in_each_mode_over_real_storms(mode: str) -> None:
    """The issue's bar: median |error| <= 2 %, p99 <= 10 % at random points 200-700 km, every latitude and local
    time, on real days of 2000-2024 (half of them stormy), each mode against pymsis in the same mode."""
    rng = np.random.default_rng(21)
    n = 2000
    ts, lat, lon, h = _random_points(rng, n)
    table = NRLMSISTable(mode=mode)
    f, fa, aps = table.indices(ts)
    if mode == "daily":
        aps = np.repeat(aps[:, None], 7, axis=1)
    dates = np.datetime64("2000-01-01T12:00") + ((ts - seconds_since_j2000("2000-01-01T12:00")) * 1e6).astype(
        "timedelta64[us]"
    )
    ref = pymsis.calculate(
        dates, lon, lat, h / 1e3, f, fa, aps, geomagnetic_activity=-1 if mode == "storm" else 1, version=2.1
    )[:, 0]
    rho = np.array(
        [
            table.density_at(ts[i : i + 1], ecef_to_eci(_ecef(lat[i], lon[i], h[i]), float(ts[i]))[None])[0]
            for i in range(n)
        ]
    )
    errors = np.abs(rho / ref - 1.0)
    median, p99 = np.percentile(errors, [50, 99])
    print(f"{mode} vs NRLMSIS 2.1 (n={n}, half stormy): median {median:.4f}, p99 {p99:.4f}, max {errors.max():.4f}")
    assert median <= 0.02
    assert p99 <= 0.10


def test_storm_time_differs_from_daily_where_nrlmsis_does() -> None:
    """Three hours into the 2024-05-10 storm the storm-time density has risen, as the 3-hourly ap says, while
    the daily mode holds the day's mean Ap all day long (high already at 01 UT, before the storm)."""
    r = ecef_to_eci(_ecef(np.array(0.0), np.array(0.0), np.array(450e3)), "2024-05-10T01:00")
    storm, daily = NRLMSISTable(), NRLMSISTable(mode="daily")
    early = "2024-05-10T01:00"
    late = "2024-05-10T20:00"
    r_late = ecef_to_eci(_ecef(np.array(0.0), np.array(0.0), np.array(450e3)), late)
    assert storm.density_at(early, r) < daily.density_at(early, r)  # the day's Ap 153 before the storm began
    assert storm.density_at(late, r_late) > 1.5 * storm.density_at(
        "2024-05-09T20:00", ecef_to_eci(_ecef(np.array(0.0), np.array(0.0), np.array(450e3)), "2024-05-09T20:00")
    )
    assert space_weather("2024-05-10")["ap"] > 100.0


def test_no_look_ahead_a_storm_enters_the_rows_only_after_its_first_ap() -> None:
    """Fly 2024-05-09 00 UT to 2024-05-11 hourly: the rows of the storm-time table are identical, bit for bit, to
    those of a history whose ap stays quiet from the storm's first 3-hour interval (10 May 15-18 UT, ap 179) on,
    until that interval has begun; afterwards they differ. The interpolated mode of -v0 differs a day early."""
    sw = daily_indices()
    onset = seconds_since_j2000("2024-05-10T15:00")
    quiet = quiet_after(sw, onset)
    w_by_time, ao_shape = fit_arrays("storm")
    hours = seconds_since_j2000("2024-05-09") + 3600.0 * np.arange(49)
    first_day = history().first_day_s
    differs = []
    for t in hours:
        real, calm = np.empty(ROW_LENGTH), np.empty(ROW_LENGTH)
        atmosphere_row(t, first_day, sw, MODE_STORM, w_by_time, ao_shape, real)
        atmosphere_row(t, first_day, quiet, MODE_STORM, w_by_time, ao_shape, calm)
        differs.append(not np.array_equal(real, calm))
    first = hours[differs.index(True)]
    assert first == onset + 3600.0  # the row just after the onset: the hour 15-16 UT interpolates towards it
    assert all(differs[differs.index(True) :])
    # -v0's interpolation between noons let the daily Ap of 10 May (153) into the density from noon of 9 May:
    # Ap 53 at 23 UT on 9 May, when the 3-hourly ap was 7
    late_on_the_9th = seconds_since_j2000("2024-05-09T23:00")
    interp = NRLMSISTable(mode="interpolated").indices(late_on_the_9th)[2][0]
    assert interp > 45.0 > NRLMSISTable().indices(late_on_the_9th)[2][0][1:].max()


@pytest.mark.parametrize("activity", [5.0, 60.0, AP_STORM, 350.0])
def test_the_error_process_has_its_documented_spread_and_correlation(activity: float) -> None:
    """At a fixed activity, ln(truth / model) = mu + sigma z with z a unit OU process: its sample mean, standard
    deviation and lag-12 h correlation over 200,000 hours match the documented parameters."""
    rng = np.random.default_rng(5)
    phi = math.exp(-1.0 / 12.0)
    n = 200_000
    eps = rng.standard_normal(n)
    z = np.empty(n)
    z[0] = error_step(0.0, eps[0], phi, True)
    for k in range(1, n):
        z[k] = error_step(z[k - 1], eps[k], phi, False)
    mean, sd = error_moments(activity, SIGMA_QUIET, SIGMA_STORM, BIAS_STORM)
    x = mean + sd * z
    w = min(activity / AP_STORM, 1.0)
    assert sd == pytest.approx(SIGMA_QUIET + (SIGMA_STORM - SIGMA_QUIET) * w)
    assert mean == pytest.approx(BIAS_STORM * w)
    assert x.mean() == pytest.approx(mean, abs=0.05 * sd)
    assert x.std() == pytest.approx(sd, rel=0.03)
    assert np.corrcoef(z[:-12], z[12:])[0, 1] == pytest.approx(math.exp(-1.0), abs=0.02)


def test_a_forecast_reads_nothing_later_than_its_issue_day_plus_its_lead() -> None:
    rng = np.random.default_rng(8)
    ap = daily_indices()[2].copy()
    eps = (0.3, -1.2, 0.8)
    for day in rng.integers(100, ap.size - 10, 200):
        base = forecast_days(ap, int(day), eps)
        for lead in range(3):
            later = ap.copy()
            later[day + lead + 1 :] = rng.uniform(0.0, 400.0, later.size - day - lead - 1)
            changed = forecast_days(later, int(day), eps)
            assert changed[: lead + 1] == base[: lead + 1]  # leads up to `lead` do not see the changed days
        earlier = ap.copy()
        earlier[day + 2] += 50.0
        assert forecast_days(earlier, int(day), eps)[2] != base[2]  # the last lead does use its own day


def test_the_forecast_beats_persistence_on_the_first_day_and_fades() -> None:
    """RMSE of ln(1 + Ap) over 2000-2024 against the truth: the day-0 forecast beats persistence (yesterday's Ap);
    the skill over persistence shrinks with the lead, as operational verification finds."""
    ap = daily_indices()[2]
    h = history()
    first = int((seconds_since_j2000("2000-01-01") - h.first_day_s) // 86400)
    last = int((seconds_since_j2000("2024-12-29") - h.first_day_s) // 86400)
    rng = np.random.default_rng(2)
    skill = []
    for lead in range(3):
        err_f, err_p = [], []
        for day in range(first, last):
            f = forecast_days(ap, day, tuple(rng.standard_normal(3)))[lead]
            truth = ap[day + lead]
            err_f.append(math.log1p(f) - math.log1p(truth))
            err_p.append(math.log1p(ap[day - 1]) - math.log1p(truth))
        skill.append(1.0 - np.sqrt(np.mean(np.square(err_f))) / np.sqrt(np.mean(np.square(err_p))))
    print("skill over persistence (1 - RMSE ratio) by lead:", np.round(skill, 3), "RHO", RHO, "NOISE", NOISE)
    assert skill[0] > 0.05
    assert skill[0] > skill[1] > skill[2]


def test_a_bad_mode_is_refused_naming_the_parameter_and_the_choices() -> None:
    with pytest.raises(ValueError, match="mode: must be one of 'interpolated', 'daily', 'storm'"):
        NRLMSISTable(mode="hourly")


def test_storm_time_with_fixed_indices_is_a_constant_ap_history() -> None:
    """A fixed `ap` in storm time is NRLMSIS fed seven equal entries: as pymsis gives it, within the fit."""
    r = ecef_to_eci(_ecef(np.array(10.0), np.array(40.0), np.array(400e3)), "2015-06-01T06:00")
    for ap in (3.0, 40.0, 250.0):
        rho = NRLMSISTable(f107=120.0, f107a=130.0, ap=ap).density_at("2015-06-01T06:00", r)
        ref = pymsis.calculate(
            np.datetime64("2015-06-01T06:00"), 40.0, 10.0, 400.0, 120.0, 130.0, [[ap] * 7],
            geomagnetic_activity=-1, version=2.1,
        )[..., 0].item()  # fmt: skip
        assert rho == pytest.approx(ref, rel=0.05)
