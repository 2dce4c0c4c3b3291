"""Cost and self-consistency of the space-environment force model (a script, not a test).

    .venv/bin/python benchmarks/bench_space_environment.py [--quick]

350 km, e = 0.001, i = 51.6 deg, one day from 2024-05-10, fixed-step DOP853.

1. CPU per satellite-day of the J2 + table-drag model and of the full model
   (J2..J6, Sun, Moon, radiation pressure with the conical shadow, NRLMSIS
   drag driven by the space-weather history: the May 2024 storm), measured
   in alternating rounds; the ratio per round.
2. Self-consistency: the position difference after a day between a step h
   and h/2, for the full model and for each term added alone to J2 + drag.
3. One density evaluation: the NRLMSIS table kernel and Vallado's layer
   table, in a compiled loop over random LEO points (at random times, and
   at the same times in order, as an integrator asks), and pymsis (NRLMSIS
   2.1 itself, batched) for reference.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from numba import njit

from orbit_gym.physics import R_EARTH, ForceModel, NRLMSISTable, PiecewiseExponential, coe_to_rv, propagate
from orbit_gym.physics.atmosphere import VALLADO_TABLE, density_kernel
from orbit_gym.physics.nrlmsis import msis_density
from orbit_gym.physics.time import seconds_since_j2000

EPOCH = "2024-05-10"
DRAG = {"atmosphere": PiecewiseExponential(), "ballistic_coefficient": 0.022}
MSIS_DRAG = {"atmosphere": NRLMSISTable(), "ballistic_coefficient": 0.022}
MODELS = {
    "J2 + table drag": ForceModel(**DRAG),
    "full, table drag": ForceModel(**DRAG, epoch=EPOCH, zonal_degree=6, sun=True, moon=True, srp_area_to_mass=0.01),
    "full (J2..J6, Sun, Moon, SRP + shadow, NRLMSIS drag)": ForceModel(
        **MSIS_DRAG, epoch=EPOCH, zonal_degree=6, sun=True, moon=True, srp_area_to_mass=0.01
    ),
}
BATCH = 64
TERMS = {
    "J2 + drag": {},
    "+ J3..J6": {"zonal_degree": 6},
    "+ Sun": {"sun": True},
    "+ Moon": {"moon": True},
    "+ SRP (A/m 0.01, conical shadow)": {"srp_area_to_mass": 0.01},
    "NRLMSIS drag instead of the table": MSIS_DRAG,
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
    names = list(MODELS)
    print("| step [s] | " + " | ".join(f"{n} [ms / sat-day]" for n in names) + " | ratios to the first (median) |")
    print("|---" * (len(names) + 2) + "|")
    for step in (180.0, 120.0, 60.0):
        samples: dict[str, list[float]] = {n: [] for n in names}
        ratios: dict[str, list[float]] = {n: [] for n in names[1:]}
        for _ in range(rounds):
            base = cost_ms(MODELS[names[0]], step, repeats)
            samples[names[0]].append(base)
            for n in names[1:]:
                samples[n].append(cost_ms(MODELS[n], step, repeats))
                ratios[n].append(samples[n][-1] / base)
        cells = " | ".join(f"{statistics.median(samples[n]):.3f}" for n in names)
        rat = ", ".join(f"{statistics.median(ratios[n]):.2f}" for n in names[1:])
        print(f"| {step:.0f} | {cells} | {rat} (bar: <= 3) |")
    print(f"\nA batch of {BATCH} satellites in one call (the time table built once), per satellite-day at 180 s:")
    batch = np.repeat(state()[None], BATCH, axis=0)
    for n in names:
        propagate(batch, 86400.0, MODELS[n], method="dop853", step=180.0)
        t0 = time.process_time()
        propagate(batch, 86400.0, MODELS[n], method="dop853", step=180.0)
        print(f"- {n}: {(time.process_time() - t0) / BATCH * 1e3:.3f} ms (CPU, all threads)")
    print("\n| model | h = 180 s vs 90 s [m] | 120 vs 60 [m] | 60 vs 30 [m] |")
    print("|---|---|---|---|")
    s = state()
    rows = {**{k: ForceModel(**{**DRAG, **v}, epoch=EPOCH) for k, v in TERMS.items()}, "full": MODELS[names[-1]]}
    for name, fm in rows.items():
        cells = []
        for step in (180.0, 120.0, 60.0):
            a = propagate(s, 86400.0, fm, method="dop853", step=step)
            b = propagate(s, 86400.0, fm, method="dop853", step=step / 2)
            cells.append(f"{np.linalg.norm(a[:3] - b[:3]):.1e}")
        print(f"| {name} | {' | '.join(cells)} |")
    print("\n(bar: <= 1 mm/day against itself at half the step)")
    density_costs(rounds)
    row_costs(rounds)


# Not cached: numba checks only this file's timestamp, so a cached loop would keep the package's kernels it
# compiled in (the density's) after they change; the package's own cache is checked against its sources.
@njit
def _msis_loop(r: np.ndarray, times: np.ndarray, rows: np.ndarray, dt: float) -> float:
    total = 0.0
    for i in range(r.shape[0]):
        total += msis_density(r[i, 0], r[i, 1], r[i, 2], times[i], 0.0, dt, rows, 0)
    return total


@njit
def _table_loop(r: np.ndarray, table: np.ndarray) -> float:
    total = 0.0
    for i in range(r.shape[0]):
        total += density_kernel(np.sqrt(r[i, 0] ** 2 + r[i, 1] ** 2 + r[i, 2] ** 2) - 6378137.0, table)
    return total


def density_costs(rounds: int) -> None:
    rng = np.random.default_rng(0)
    n = 200_000
    r = rng.normal(size=(n, 3))
    r *= (R_EARTH + rng.uniform(200e3, 700e3, n))[:, None] / np.linalg.norm(r, axis=1)[:, None]
    times = rng.uniform(0.0, 86400.0, n)
    in_order = np.sort(times)  # as an integrator asks: the same two rows for an hour, in cache
    t0 = seconds_since_j2000(EPOCH)
    rows = NRLMSISTable().coefficient_rows(t0 + 3600.0 * np.arange(26))
    _msis_loop(r[:10], times[:10], rows, 3600.0)
    _table_loop(r[:10], VALLADO_TABLE)
    samples: dict[str, list[float]] = {"random": [], "in order": [], "table": []}
    for _ in range(rounds):
        for key, ts in (("random", times), ("in order", in_order)):
            t = time.perf_counter()
            _msis_loop(r, ts, rows, 3600.0)
            samples[key].append((time.perf_counter() - t) / n * 1e9)
        t = time.perf_counter()
        _table_loop(r, VALLADO_TABLE)
        samples["table"].append((time.perf_counter() - t) / n * 1e9)
    med = {k: statistics.median(v) for k, v in samples.items()}
    print("\n| density evaluation | per point |\n|---|---|")
    print(
        f"| NRLMSIS table kernel, times in order (as in the integrator) | {med['in order']:.0f} ns "
        f"(min {min(samples['in order']):.0f}) | bar: <= 150 ns (the same kernel in every mode: the mode is in the "
        "rows)"
    )
    print(f"| NRLMSIS table kernel, random times (rows from L2) | {med['random']:.0f} ns |")
    print(f"| Vallado layer table | {med['table']:.0f} ns |")
    try:
        import pymsis
    except ImportError:
        return
    m = 20_000
    dates = np.datetime64("2024-05-10T00:00") + (times[:m] * 1e6).astype("timedelta64[us]")
    args = (dates, rng.uniform(-180, 180, m), rng.uniform(-90, 90, m), rng.uniform(200, 700, m))
    t = time.perf_counter()
    pymsis.calculate(*args, np.full(m, 150.0), np.full(m, 150.0), np.full((m, 7), 15.0))
    print(f"| pymsis (NRLMSIS 2.1, batched) | {(time.perf_counter() - t) / m * 1e9:.0f} ns |")


def row_costs(rounds: int) -> None:
    """The hourly coefficient rows of each mode (storm time has 174 temporal functions, daily 156), interleaved."""
    t0 = seconds_since_j2000(EPOCH)
    times = t0 + 3600.0 * np.arange(24 * 30)
    tables = {mode: NRLMSISTable(mode=mode) for mode in ("interpolated", "daily", "storm")}
    for table in tables.values():
        table.coefficient_rows(times[:2], before=True)
    costs: dict[str, list[float]] = {mode: [] for mode in tables}
    for _ in range(rounds):
        for mode, table in tables.items():
            t = time.perf_counter()
            table.coefficient_rows(times, before=True)
            costs[mode].append((time.perf_counter() - t) / times.size * 1e6)
    print("\n| NRLMSIS mode | one hourly row (indices + contraction) |\n|---|---|")
    for mode, c in costs.items():
        print(f"| {mode} | {statistics.median(c):.1f} us (min {min(c):.1f}) |")


if __name__ == "__main__":
    main()
