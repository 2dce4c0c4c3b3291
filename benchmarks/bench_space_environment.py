"""Cost and self-consistency of the space-environment force model (a script, not a test).

    .venv/bin/python benchmarks/bench_space_environment.py [--quick]

350 km, e = 0.001, i = 51.6 deg, one day from 2024-05-10, fixed-step DOP853.

1. CPU per satellite-day of the J2 + table-drag model and of the full model
   (J2..J6, Sun, Moon, radiation pressure with the conical shadow, table
   drag at the geodetic height), measured in alternating rounds; the ratio
   per round.
2. Self-consistency: the position difference after a day between a step h
   and h/2, for the full model and for each term added alone to J2 + drag.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from orbit_gym.physics import R_EARTH, ForceModel, PiecewiseExponential, coe_to_rv, propagate

EPOCH = "2024-05-10"
DRAG = {"atmosphere": PiecewiseExponential(), "ballistic_coefficient": 0.022}
MODELS = {
    "J2 + table drag": ForceModel(**DRAG),
    "full (J2..J6, Sun, Moon, SRP + shadow, drag)": ForceModel(
        **DRAG, epoch=EPOCH, zonal_degree=6, sun=True, moon=True, srp_area_to_mass=0.01
    ),
}
TERMS = {
    "J2 + drag": {},
    "+ J3..J6": {"zonal_degree": 6},
    "+ Sun": {"sun": True},
    "+ Moon": {"moon": True},
    "+ SRP (A/m 0.01, conical shadow)": {"srp_area_to_mass": 0.01},
}


def state() -> np.ndarray:
    r, v = coe_to_rv((R_EARTH + 350e3) * (1 - 1e-6), 0.001, np.radians(51.6), 0.3, 0.2, 0.1)
    return np.concatenate([r, v])


def cost_ms(fm: ForceModel, step: float, repeats: int) -> float:
    s = state()
    propagate(s, 86400.0, fm, method="dop853", step=step)
    t0 = time.process_time()
    for _ in range(repeats):
        propagate(s, 86400.0, fm, method="dop853", step=step)
    return (time.process_time() - t0) / repeats * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    rounds, repeats = (3, 3) if args.quick else (7, 5)

    print("# Space-environment force model (350 km, 51.6 deg, DOP853, one day)\n")
    print("| step [s] | J2 + table drag [ms / sat-day] | full model [ms / sat-day] | ratio (median of rounds) |")
    print("|---|---|---|---|")
    names = list(MODELS)
    for step in (180.0, 120.0, 60.0):
        samples: dict[str, list[float]] = {n: [] for n in names}
        ratios = []
        for _ in range(rounds):
            base = cost_ms(MODELS[names[0]], step, repeats)
            full = cost_ms(MODELS[names[1]], step, repeats)
            samples[names[0]].append(base)
            samples[names[1]].append(full)
            ratios.append(full / base)
        b, f = statistics.median(samples[names[0]]), statistics.median(samples[names[1]])
        print(f"| {step:.0f} | {b:.3f} | {f:.3f} | {statistics.median(ratios):.2f} (bar: <= 3) |")

    print("\n| model | h = 180 s vs 90 s [m] | 120 vs 60 [m] | 60 vs 30 [m] |")
    print("|---|---|---|---|")
    s = state()
    rows = {**{k: ForceModel(**DRAG, epoch=EPOCH, **v) for k, v in TERMS.items()}, "full": MODELS[names[1]]}
    for name, fm in rows.items():
        cells = []
        for step in (180.0, 120.0, 60.0):
            a = propagate(s, 86400.0, fm, method="dop853", step=step)
            b = propagate(s, 86400.0, fm, method="dop853", step=step / 2)
            cells.append(f"{np.linalg.norm(a[:3] - b[:3]):.1e}")
        print(f"| {name} | {' | '.join(cells)} |")
    print("\n(bar: <= 1 mm/day against itself at half the step)")


if __name__ == "__main__":
    main()
