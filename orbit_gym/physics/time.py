"""Simulation time: epochs (UTC) as float seconds since J2000, Julian centuries, and Greenwich mean sidereal time.

At the API a time is a `datetime` (UTC; a naive one is taken as UTC), an
ISO 8601 string ("2024-05-10" is that day's midnight UTC) or a float (the
internal scale). Inside, times are float seconds since J2000.0 =
2000-01-01T12:00:00 UTC counted in days of 86,400 s, leap seconds ignored,
so a day is always 86,400 s and calendar arithmetic is exact.

Accuracy of the approximations (the analytic models need no better): UT1
is taken as UTC (|UT1 - UTC| < 0.9 s: at most 3.8e-5 rad of Earth rotation)
and TT / TDB as UTC (they run 64-69 s ahead in 2000-2025: the Moon moves
0.01 deg in that time, the Sun 0.0008 deg).
"""

from __future__ import annotations

import math
from datetime import date, datetime, timezone
from typing import Any

import numpy as np
from numba import njit

J2000 = datetime(2000, 1, 1, 12, 0, 0, tzinfo=timezone.utc)
"""The reference epoch J2000.0 (2000-01-01T12:00:00), here in UTC."""

JD_J2000 = 2451545.0
"""Julian date of J2000.0 [days]."""

DAY = 86400.0
"""Seconds in a day [s] (leap seconds ignored)."""

_TWO_PI = 2.0 * math.pi


def seconds_since_j2000(when: Any, name: str = "when") -> float:
    """`when` (datetime, date, ISO 8601 string, or float seconds) as seconds since J2000.0 UTC [s]."""
    if isinstance(when, bool):
        raise ValueError(f"{name}: must be a datetime, an ISO 8601 string or seconds since J2000 (got {when!r})")
    if isinstance(when, int | float | np.integer | np.floating):
        t = float(when)
        if not math.isfinite(t):
            raise ValueError(f"{name}: seconds since J2000 must be finite (got {when!r})")
        return t
    if isinstance(when, str):
        try:
            parsed = datetime.fromisoformat(when.strip().replace("Z", "+00:00"))
        except ValueError:
            raise ValueError(
                f"{name}: not an ISO 8601 date or time, e.g. '2024-05-10T06:00:00' (got {when!r})"
            ) from None
        return seconds_since_j2000(parsed, name)
    if isinstance(when, datetime):
        aware = when.replace(tzinfo=timezone.utc) if when.tzinfo is None else when.astimezone(timezone.utc)
        delta = aware - J2000
        return delta.days * DAY + delta.seconds + delta.microseconds * 1e-6
    if isinstance(when, date):
        return seconds_since_j2000(datetime(when.year, when.month, when.day, tzinfo=timezone.utc), name)
    raise ValueError(
        f"{name}: must be a datetime, a date, an ISO 8601 string or seconds since J2000 (got {type(when).__name__})"
    )


def to_datetime(seconds: float) -> datetime:
    """Seconds since J2000.0 UTC as an aware UTC datetime (microsecond resolution)."""
    from datetime import timedelta

    return J2000 + timedelta(seconds=float(seconds))


@njit(cache=True, error_model="numpy", inline="always")
def julian_centuries(t: float) -> float:
    """Julian centuries of 36,525 days since J2000.0 of time `t` [s since J2000]."""
    return t / (36525.0 * DAY)


@njit(cache=True, error_model="numpy")
def gmst_kernel(t: float) -> float:
    """Greenwich mean sidereal angle [rad] in [0, 2 pi) at `t` [s since J2000, UT1 ~ UTC].

    IAU-82 (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
    Eq. 3-47): theta = 67310.54841 s + (876600 h + 8640184.812866 s) T
    + 0.093104 s T^2 - 6.2e-6 s T^3, T in Julian centuries of UT1.
    """
    tc = julian_centuries(t)
    # (876600 h) T is exactly 86400 s per day since J2000, i.e. t itself: adding t keeps the precision of the
    # whole-turn part, which the modulo then removes.
    sec = 67310.54841 + t + (8640184.812866 + (0.093104 - 6.2e-6 * tc) * tc) * tc
    angle = (sec % DAY) / DAY * _TWO_PI
    return angle if angle < _TWO_PI else 0.0


def gmst(when: Any) -> float:
    """Greenwich mean sidereal time at `when` as an angle [rad] in [0, 2 pi) (IAU-82, UT1 = UTC)."""
    return float(gmst_kernel(seconds_since_j2000(when)))


__all__ = [
    "DAY",
    "J2000",
    "JD_J2000",
    "gmst",
    "gmst_kernel",
    "julian_centuries",
    "seconds_since_j2000",
    "to_datetime",
]
