"""The space-weather history: daily F10.7 and Ap, from the package data file (no download, ever).

`data/space_weather.npz` holds every observed day of CelesTrak's SW-All file
(https://celestrak.org/SpaceData/; no licensing requirements, cite the URL)
from 1957-10-01 to its last observed day: F10.7 observed at 2800 MHz (not
adjusted to 1 AU) [sfu = 1e-22 W m^-2 Hz^-1], its 81-day centred mean, the
daily Ap and the eight 3-hourly ap (GFZ Potsdam, CC BY 4.0, Matzka et al.
2021, doi:10.5880/Kp.0001). `data/build_space_weather.py` rebuilds it from a
newer CelesTrak download; `data/README.md` states the provenance.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from datetime import date
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .time import DAY, seconds_since_j2000, to_datetime

DATA_FILE = Path(__file__).resolve().parent / "data" / "space_weather.npz"


@dataclass(frozen=True)
class SpaceWeatherHistory:
    """Daily indices; day k is the UTC day starting at `first_day_s` + k days [s since J2000]."""

    first_day: date
    last_day: date
    first_day_s: float
    f107: NDArray[np.float64]
    """observed F10.7 of each day [sfu]"""
    f107a: NDArray[np.float64]
    """its 81-day centred mean [sfu]"""
    ap: NDArray[np.float64]
    """daily Ap [-]"""
    ap_3h: NDArray[np.float64]
    """(days, 8) 3-hourly ap, 00-03 UT first [-]"""
    source: str

    def day_index(self, t: float, name: str = "when") -> int:
        """Index of the UTC day holding `t` [s since J2000]; ValueError outside the covered days."""
        k = math.floor((t - self.first_day_s) / DAY)
        if not 0 <= k < self.f107.size:
            raise ValueError(
                f"{name}: {to_datetime(t).date().isoformat()} is outside the space-weather history, which covers "
                f"{self.first_day.isoformat()} to {self.last_day.isoformat()} (observed days of {self.source})"
            )
        return k


@functools.cache
def history() -> SpaceWeatherHistory:
    """The shipped history (loaded once)."""
    with np.load(DATA_FILE) as d:
        first, last = date.fromisoformat(str(d["first_day"])), date.fromisoformat(str(d["last_day"]))
        arrays = {k: np.asarray(d[k], dtype=np.float64) for k in ("f107_tenths", "f107a_tenths", "ap", "ap_3h")}
        source = str(d["source"])
    for a in arrays.values():
        a.flags.writeable = False
    return SpaceWeatherHistory(
        first,
        last,
        seconds_since_j2000(first),
        arrays["f107_tenths"] / 10.0,
        arrays["f107a_tenths"] / 10.0,
        arrays["ap"],
        arrays["ap_3h"],
        source,
    )


def space_weather(when: Any) -> dict[str, Any]:
    """Indices of the UTC day of `when`: "f107" observed F10.7 [sfu], "f107a" its 81-day centred mean [sfu],
    "ap" daily Ap [-] (CelesTrak SW-All's F10.7_OBS, F10.7_OBS_CENTER81, AP_AVG), and "ap_3h" the day's eight
    3-hourly ap. ValueError, naming the covered range, for a day outside the history.
    """
    h = history()
    k = h.day_index(seconds_since_j2000(when))
    return {"f107": float(h.f107[k]), "f107a": float(h.f107a[k]), "ap": float(h.ap[k]), "ap_3h": h.ap_3h[k].copy()}


__all__ = ["DATA_FILE", "SpaceWeatherHistory", "history", "space_weather"]
