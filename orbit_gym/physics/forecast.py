"""What an operator knows of the coming days: a 3-day daily-Ap forecast of documented skill, and a storm watch.

NOAA SWPC issues, every day, a forecast of the daily Ap for the next three
UTC days (its "3-Day Forecast" and the Ap line of "Forecast Discussion"),
and geomagnetic-storm watches when a CME is on its way. Its verification
(https://www.swpc.noaa.gov/forecast_verification/Ap.html, forecasts of
1986-2013, leads 1-7 days, against persistence, recurrence and climatology)
shows modest skill over persistence that fades with the lead; storms are
missed or mistimed often: the SIDC's next-day forecasts of a K >= 5 storm had
a probability of detection of 36 % and a false-alarm ratio of 53 %
(persistence: 11 % and 80 %; Devos, Verbeeck & Robbrecht 2014, J. Space
Weather Space Clim. 4, A29, Table 4).

The model here is built from the real history, so it is as good as that
skill and no better: issued at 00 UT of day d for days d, d+1, d+2 (leads 0,
1 and 2 days; the last complete day at issue is d-1), in L = ln(1 + Ap),

    L_k = L_p + RHO[k] (L(d + k) - L_p) + NOISE[k] eps_k,   L_p = L(d - 1),

persistence plus a share of the truth's departure from it plus noise, eps
standard normal and independent per issue. A forecast for day d + k reads
only the history up to day d + k (the test perturbs later days), never past
its issue time plus its lead. The watch is on when a forecast reaches Ap
WATCH_AP (SWPC's minor-storm class, Ap 30-49). Measured skill (RMSE of
forecast Ap against the truth and against persistence, the watch's
detection and false-alarm ratios, 2000-2024): `benchmarks/bench_forecast.py`,
reported in the docs' "Storms" page.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

LEADS = 3
"""days forecast: the issue day and the two after"""
RHO = (0.6, 0.4, 0.25)
"""share of the truth's departure from persistence the forecast carries, by lead [-]"""
NOISE = (0.35, 0.45, 0.5)
"""standard deviation of the forecast's own error in ln(1 + Ap), by lead [-]"""
WATCH_AP = 30.0
"""forecast daily Ap [-] at which the storm watch is on (SWPC's minor storm: Ap 30-49)"""
AP_MAX = 400.0


@njit(cache=True, error_model="numpy", inline="always")
def forecast_ap(persistence_ap: float, truth_ap: float, lead: int, eps: float) -> float:
    """The forecast daily Ap [-] for the day `lead` days after the issue day, from the last complete day's Ap
    (`persistence_ap`), the truth of the forecast day and a standard normal `eps`; in [0, AP_MAX]."""
    lp = math.log1p(max(persistence_ap, 0.0))
    lt = math.log1p(max(truth_ap, 0.0))
    return min(max(math.expm1(lp + RHO[lead] * (lt - lp) + NOISE[lead] * eps), 0.0), AP_MAX)


@njit(cache=True, error_model="numpy")
def forecast_days(
    daily_ap: NDArray[np.float64], day: int, eps: tuple[float, float, float]
) -> tuple[float, float, float]:
    """The forecast issued at 00 UT of history day `day` for days day..day + 2, from the history's daily Ap
    (`daily_ap`, held beyond its ends) and three standard normals."""
    n = daily_ap.shape[0]
    persistence = daily_ap[min(max(day - 1, 0), n - 1)]
    f0 = forecast_ap(persistence, daily_ap[min(max(day, 0), n - 1)], 0, eps[0])
    f1 = forecast_ap(persistence, daily_ap[min(max(day + 1, 0), n - 1)], 1, eps[1])
    f2 = forecast_ap(persistence, daily_ap[min(max(day + 2, 0), n - 1)], 2, eps[2])
    return f0, f1, f2


__all__ = ["LEADS", "NOISE", "RHO", "WATCH_AP", "forecast_ap", "forecast_days"]
