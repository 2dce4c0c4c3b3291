"""Accuracy and speed of orbit_gym.physics.propagate (a script, not a test).

    .venv/bin/python benchmarks/bench_propagator.py [--quick]

Case: 400 km circular orbit, i = 51.6 deg, two-body + J2, one day. Reference:
scipy `solve_ivp` DOP853 at rtol = 1e-13. Prints markdown tables:

1. position error after one day and CPU time per simulated satellite-day,
   one state, per method and step;
2. the same per satellite-day in a batch of 4096 (one thread and all threads);
3. scipy `solve_ivp` (DOP853, plain-Python right-hand side) at the loosest
   tolerance that is as accurate as orbit_gym's settings, and the speed-up.

Timings are the best of several repeats (the machine is shared); compare the
ratios measured in one run.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable
from functools import partial

import numba
import numpy as np
from scipy.integrate import solve_ivp

from orbit_gym.physics import (
    DEFAULT_STEPS,
    J2_EARTH,
    MU_EARTH,
    R_EARTH,
    ForceModel,
    PiecewiseExponential,
    coe_to_rv,
    propagate,
)

DAY = 86400.0
CASE = "400 km circular, i = 51.6 deg, two-body + J2, one day"


def initial_state() -> np.ndarray:
    r, v = coe_to_rv(R_EARTH + 400e3, 0.0, math.radians(51.6), 0.0, 0.0, 0.0)
    return np.concatenate([r, v])


def rhs_two_body_j2(_t: float, y: np.ndarray) -> list[float]:
    """Two-body + J2 in plain Python (the fastest right-hand side a scipy user would write)."""
    x, yy, z, vx, vy, vz = y
    r2 = x * x + yy * yy + z * z
    r = math.sqrt(r2)
    k = -MU_EARTH / (r2 * r)
    f = 1.5 * J2_EARTH * MU_EARTH * R_EARTH**2 / (r2 * r2 * r)
    q = 5.0 * z * z / r2
    return [vx, vy, vz, k * x + f * x * (q - 1), k * yy + f * yy * (q - 1), k * z + f * z * (q - 3)]


def scipy_day(state: np.ndarray, rtol: float) -> tuple[np.ndarray, int]:
    sol = solve_ivp(rhs_two_body_j2, (0.0, DAY), state, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    return sol.y[:, -1], int(sol.nfev)


def best_time(fn: Callable[[], object], repeats: int, clock: Callable[[], float] = time.process_time) -> float:
    fn()  # warm up (compilation, caches)
    best = math.inf
    for _ in range(repeats):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="fewer repeats and a smaller batch")
    args = parser.parse_args()
    repeats = 3 if args.quick else 7
    batch_n = 1024 if args.quick else 4096

    state = initial_state()
    ref, _ = scipy_day(state, 1e-13)
    ref_check = propagate(state, DAY, ForceModel(), method="dop853", step=30.0)
    print(f"# propagate() benchmark: {CASE}\n")
    print(
        f"reference: scipy DOP853 rtol 1e-13; its distance to fixed-step DOP853 at 30 s: "
        f"{np.linalg.norm(ref[:3] - ref_check[:3]):.1e} m (errors below that are reference noise)\n"
    )

    fm = ForceModel()
    drag = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)
    print("## One state\n")
    print(
        "| method | step [s] | evaluations / day | position error after 1 day [m] | CPU / satellite-day [ms] "
        "| with drag [ms] |"
    )
    print("|---|---|---|---|---|---|")
    errors: dict[tuple[str, float], float] = {}
    grid = (("rk4", (5.0, 10.0, 20.0, 30.0, 60.0), 4), ("dop853", (60.0, 120.0, 180.0, 200.0, 240.0, 300.0), 12))
    for method, steps, evals in grid:
        for step in steps:
            out = propagate(state, DAY, fm, method=method, step=step)
            err = float(np.linalg.norm(out[:3] - ref[:3]))
            errors[(method, step)] = err
            t = best_time(partial(propagate, state, DAY, fm, method=method, step=step), repeats)
            td = best_time(partial(propagate, state, DAY, drag, method=method, step=step), repeats)
            default = " (default)" if DEFAULT_STEPS[method] == step else ""
            n_evals = evals * math.ceil(DAY / step)
            print(f"| {method}{default} | {step:g} | {n_evals} | {err:.1e} | {t * 1e3:.3f} | {td * 1e3:.3f} |")

    print(f"\n## Batch of {batch_n} (two-body + J2 + drag, per satellite-day; {numba.get_num_threads()} threads)\n")
    print("| method | step [s] | one thread [ms] | all threads [ms] |")
    print("|---|---|---|---|")
    rng = np.random.default_rng(0)
    r, v = coe_to_rv(
        R_EARTH + rng.uniform(300e3, 600e3, batch_n),
        0.0,
        rng.uniform(0.0, 1.7, batch_n),
        rng.uniform(0.0, 6.0, batch_n),
        0.0,
        rng.uniform(0.0, 6.0, batch_n),
    )
    states = np.concatenate([r, v], axis=1)
    batch_repeats = max(2, repeats // 2)
    for method in ("rk4", "dop853"):
        step = DEFAULT_STEPS[method]
        previous = numba.get_num_threads()
        numba.set_num_threads(1)
        t1 = best_time(partial(propagate, states, DAY, drag, method=method), batch_repeats, time.perf_counter)
        numba.set_num_threads(previous)
        tn = best_time(partial(propagate, states, DAY, drag, method=method), batch_repeats, time.perf_counter)
        print(f"| {method} | {step:g} | {t1 / batch_n * 1e3:.3f} | {tn / batch_n * 1e3:.3f} |")

    print("\n## Against scipy solve_ivp (DOP853, adaptive), same day\n")
    print(
        "| orbit_gym setting | its error [m] | its CPU [ms] | scipy rtol at equal or better error | scipy error [m] "
        "| scipy evaluations | scipy CPU [ms] | speed-up |"
    )
    print("|---|---|---|---|---|---|---|---|")
    scipy_runs = []
    for rtol in (1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13):
        out, nfev = scipy_day(state, rtol)
        scipy_runs.append((rtol, float(np.linalg.norm(out[:3] - ref[:3])), nfev))
    for method in ("rk4", "dop853"):
        step = DEFAULT_STEPS[method]
        err = errors[(method, step)]
        ours = best_time(partial(propagate, state, DAY, fm, method=method), repeats)
        match = next(((rt, e, n) for rt, e, n in scipy_runs if e <= max(err, 1e-6)), scipy_runs[-1])
        rtol, s_err, nfev = match
        theirs = best_time(partial(scipy_day, state, rtol), max(1, repeats // 3))
        print(
            f"| {method} {step:g} s | {err:.1e} | {ours * 1e3:.3f} | {rtol:.0e} | {s_err:.1e} | {nfev} "
            f"| {theirs * 1e3:.1f} | {theirs / ours:.0f}x |"
        )


if __name__ == "__main__":
    main()
