"""Sin, Arcak & Packard's headline scenario (arXiv 1710.00104) on PhaseDrag-v0 with `phase_lp_mpc` (a script).

    .venv/bin/python benchmarks/phase_sin2017.py [--dates 2014-03-01 ...] [--n 105]

Their parameters: 105 satellites released together (the same state) on a circular orbit at 475 km,
inclination 90 deg, 4.9 kg, C_D 2.2, areas 0.0371 / 0.225 m^2; a daily LP; done within 0.1 deg of equal
spacing with matched drift; they report 71 days. Here every satellite knows its state exactly and has no
hidden error or pre-emption, as theirs; the differences are the models': J2 and NRLMSIS 2.1 of the real space
weather on the start date (theirs: an exponential atmosphere with a varying density), the mean phase and
drift fitted to a day of Cowell integration, and this LP's shortest feasible horizon each day (theirs: a
horizon fixed at 71 days). Bar: days to phase within 20 % of 71, final error <= 0.1 deg.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import orbit_gym  # noqa: F401
from orbit_gym.controllers import CONTROLLERS
from orbit_gym.envs.phase_drag import SIN2017


def run(date: str, n: int) -> dict[str, float]:
    env = gym.make("PhaseDrag-v0", n_satellites=n, **SIN2017)
    law = CONTROLLERS["phase_lp_mpc"](altitude_km=475.0, preempt_duty=0.0, expected_free=1.0, prior_c1_m=100.0)
    obs, info = env.reset(seed=0, options={"start_date": date})
    state, start, t0 = None, True, time.perf_counter()
    while True:
        action, state = law.predict(obs, state, np.array([start]))
        start = False
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    return {
        "days": info["days_elapsed"],
        "phased": float(info["phased"]),
        "max_error_deg": float(np.abs(info["phase_error_deg"]).max()),
        "max_drift_deg_per_day": float(np.abs(info["drift_deg_per_day"]).max()),
        "mean_altitude_loss_km": info["altitude_loss_m"] / 1e3,
        "seconds": time.perf_counter() - t0,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dates", nargs="+", default=["2014-03-01", "2012-06-01", "2001-11-01"])
    parser.add_argument("--n", type=int, default=105)
    args = parser.parse_args()
    print(f"# Sin et al.'s scenario, {args.n} satellites, phase_lp_mpc\n")
    print(
        "| start date | phased | days (Sin et al.: 71) | max error [deg] | max drift [deg/day] "
        "| mean altitude loss [km] | wall [s] |"
    )
    print("|---|---|---|---|---|---|---|")
    for date in args.dates:
        r = run(date, args.n)
        print(
            f"| {date} | {'yes' if r['phased'] else 'no'} | {r['days']:.0f} | {r['max_error_deg']:.3f} | "
            f"{r['max_drift_deg_per_day']:.4f} | {r['mean_altitude_loss_km']:.1f} | {r['seconds']:.0f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
