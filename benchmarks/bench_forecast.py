"""The skill of the -v1 tasks' Ap forecast (`orbit_gym.physics.forecast`) against the truth it forecasts.

    python benchmarks/bench_forecast.py [--first 2000-01-01] [--last 2024-12-28] [--seed 0]

For every issue day of the range: the forecast of days d, d+1, d+2 (one draw
of its errors per day, from --seed) against the observed daily Ap, and the
same for persistence (the last complete day's Ap, d-1) and for the 27-day
recurrence (the Ap of 27 days before the forecast day). Reported per lead:
RMSE of Ap and of ln(1 + Ap), the skill 1 - RMSE / RMSE(persistence), and,
for the storm watch against a storm day (observed Ap >= 30 on one of the three
days), the probability of detection and the false-alarm ratio. Compare:
SWPC's Ap verification (https://www.swpc.noaa.gov/forecast_verification/Ap.html)
and the SIDC's next-day K >= 5 forecasts (POD 36 %, FAR 53 %; persistence
11 %, 80 %: Devos et al. 2014, J. Space Weather Space Clim. 4, A29).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from orbit_gym.physics.forecast import LEADS, WATCH_AP, forecast_days
from orbit_gym.physics.nrlmsis import daily_indices
from orbit_gym.physics.space_weather import history
from orbit_gym.physics.time import seconds_since_j2000


def day_index(iso: str) -> int:
    return int((seconds_since_j2000(iso) - history().first_day_s) // 86400)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--first", default="2000-01-01")
    p.add_argument("--last", default="2024-12-28")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    ap = daily_indices()[2]
    days = np.arange(day_index(args.first), day_index(args.last) + 1)
    rng = np.random.default_rng(args.seed)
    forecasts = np.array([forecast_days(ap, int(d), tuple(rng.standard_normal(LEADS))) for d in days])
    print(f"Ap forecast skill, {args.first} to {args.last} ({days.size} issue days)\n")
    print(
        "| lead [days] | RMSE Ap: forecast | persistence | 27-day recurrence | RMSE ln(1+Ap): forecast "
        "| persistence | skill vs persistence (Ap) |"
    )
    print("|---|---|---|---|---|---|---|")
    for lead in range(LEADS):
        truth = ap[days + lead]
        fc, persistence, recurrence = forecasts[:, lead], ap[days - 1], ap[days + lead - 27]

        def rmse(x: np.ndarray, log: bool = False, truth: np.ndarray = truth) -> float:
            return float(np.sqrt(np.mean((np.log1p(x) - np.log1p(truth)) ** 2 if log else (x - truth) ** 2)))

        print(
            f"| {lead} | {rmse(fc):.1f} | {rmse(persistence):.1f} | {rmse(recurrence):.1f} | "
            f"{rmse(fc, True):.3f} | {rmse(persistence, True):.3f} | {1.0 - rmse(fc) / rmse(persistence):+.3f} |"
        )
    watch = forecasts.max(1) >= WATCH_AP
    storm = np.max(np.stack([ap[days + k] for k in range(LEADS)]), axis=0) >= WATCH_AP
    persistence_watch = ap[days - 1] >= WATCH_AP
    for name, w in (("watch", watch), ("persistence (yesterday's Ap >= 30)", persistence_watch)):
        hits, misses, false = int(np.sum(w & storm)), int(np.sum(~w & storm)), int(np.sum(w & ~storm))
        pod = hits / max(hits + misses, 1)
        far = false / max(hits + false, 1)
        print(f"\n{name}: POD {100 * pod:.0f} %, FAR {100 * far:.0f} % ({hits + misses} storm windows of 3 days)")
    print(f"\nstorm windows: {100 * storm.mean():.1f} % of issue days; watch on: {100 * watch.mean():.1f} %")
    return 0 if math.isfinite(float(forecasts.sum())) else 1


if __name__ == "__main__":
    raise SystemExit(main())
