"""Classical orbital elements <-> position and velocity: Vallado's Example 2-5 and a round trip over every
kind of conic.

`rv_to_coe` (Vallado, Algorithm 9) turns an ECI state into (p, e, i, RAAN,
argp, nu); `coe_to_rv` (the lecture's perifocal formulas rotated by
R3(-RAAN) R1(-i) R3(-argp)) turns them back. The book's example is
reproduced to its printed precision, and 2,000 random orbits (ellipses and
hyperbolas, prograde and retrograde) come back to within a millimetre.

    python examples/coe_round_trip.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import R_EARTH, coe_to_rv, rv_to_coe

KM = 1e3


def main(out: Path) -> dict[str, float]:
    # Vallado, Fundamentals of Astrodynamics and Applications (4th ed.), Example 2-5, mu = 398600.4418 km^3/s^2
    mu = 398600.4418e9
    r = np.array([6524.834, 6862.875, 6448.296]) * KM
    v = np.array([4.901327, 5.533756, -1.976341]) * KM
    el = rv_to_coe(r, v, mu)
    book = {"p_km": 11067.790, "a_km": 36127.343, "e": 0.832853, "i_deg": 87.870, "raan_deg": 227.89,
            "argp_deg": 53.38, "nu_deg": 92.335}  # fmt: skip
    ours = {"p_km": el.p / KM, "a_km": el.a / KM, "e": el.e, "i_deg": math.degrees(el.i),
            "raan_deg": math.degrees(el.raan), "argp_deg": math.degrees(el.argp),
            "nu_deg": math.degrees(el.nu)}  # fmt: skip
    # the book's printed precision: p and a to ~1e-6 relative (its rounded intermediate values), e to 1e-6,
    # i and nu to 1e-3 deg, RAAN and argp to 1e-2 deg
    tolerance = {"p_km": 1e-6 * 11067.790, "a_km": 1e-6 * 36127.343, "e": 1e-6, "i_deg": 1e-3, "raan_deg": 1e-2,
                 "argp_deg": 1e-2, "nu_deg": 1e-3}  # fmt: skip
    for k, want in book.items():
        assert abs(float(ours[k]) - want) <= tolerance[k], (k, ours[k], want)

    rng = np.random.default_rng(0)
    n = 2000
    e = np.concatenate([rng.uniform(0.001, 0.95, n // 2), rng.uniform(1.05, 3.0, n // 2)])
    p = rng.uniform(R_EARTH + 200e3, 50_000e3, n)
    i, raan, argp = rng.uniform(0.01, math.pi - 0.01, n), rng.uniform(0, 2 * math.pi, n), rng.uniform(0, 2 * math.pi, n)
    limit = np.where(e < 1, math.pi, np.arccos(np.maximum(-1 / e, -1.0)) - 0.05)  # between the asymptotes
    nu = rng.uniform(-1, 1, n) * limit
    r0, v0 = coe_to_rv(p, e, i, raan, argp, nu)
    back = rv_to_coe(r0, v0)
    r1, v1 = coe_to_rv(back.p, back.e, back.i, back.raan, back.argp, back.nu)
    dr = np.linalg.norm(r1 - r0, axis=1)
    dv = np.linalg.norm(v1 - v0, axis=1)
    assert float(dr.max()) < 1e-3 and float(dv.max()) < 1e-6  # < 1 mm, < 1 um/s
    assert np.allclose(back.e, e, rtol=1e-10) and np.allclose(back.p, p, rtol=1e-10)

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 3.4), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.semilogy(e, np.maximum(dr, 1e-12), ".", ms=2)
    ax.set(title="rv -> elements -> rv: position error of 2,000 random orbits", xlabel="eccentricity",
           ylabel="|r' - r| [m]")  # fmt: skip
    lines = ["| element | Vallado Ex. 2-5 | orbit_gym |", "|---|---|---|"]
    lines += [f"| {k} | {want} | {float(ours[k]):.6f} |" for k, want in book.items()]
    publish(out, "coe_round_trip", fig, lines)
    print(f"round trip: max position error {dr.max():.1e} m, velocity {dv.max():.1e} m/s")
    return {"max_position_error_m": float(dr.max())}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
