"""The perturbations ranked: every force of `ForceModel` against altitude, after Montenbruck & Gill's
Fig. 3.1.

Each term is the difference of two total accelerations, with and without it,
so it is the model's own force, not a formula beside it: the central
attraction, J2, J3..J6 (EGM96), the Sun's and the Moon's tidal pulls, solar
radiation pressure on a plate of A/m = 0.01 m^2/kg (c_r = 1.3), and drag for
C_D A/m = 0.022 m^2/kg at low (F10.7 = 70 sfu, Ap = 4) and high (250 sfu,
Ap = 15) solar activity (NRLMSIS 2.1). Each value is the largest over 24
points of a circular orbit inclined 45 deg, sunlit, on 2010-03-21.

Montenbruck & Gill, *Satellite Orbits* (2000), Fig. 3.1 and Sec. 3.1: the
same ranking. J2 dominates every perturbation from LEO to GEO, drag beats the
Sun and Moon in low orbits and vanishes above ~1000 km, the Moon overtakes
the higher zonals above a few thousand km, and rivals J2 itself at GEO.

    python examples/perturbations.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import R_EARTH, ForceModel, NRLMSISTable, coe_to_rv

EPOCH = "2010-03-21T12:00:00"
DRAG_TOP_M = 1000e3  # above it drag is negligible here (and the density table ends)


def positions(h: float) -> np.ndarray:
    """24 states of a circular orbit at altitude h [m], inclined 45 deg."""
    a = R_EARTH + h
    r, v = coe_to_rv(a, 0.0, math.radians(45.0), 0.0, 0.0, np.linspace(0, 2 * math.pi, 24, endpoint=False))
    return np.concatenate([r, v], axis=-1)


def term(states: np.ndarray, with_it: ForceModel, without: ForceModel) -> float:
    return float(np.max(np.linalg.norm(with_it.acceleration(states) - without.acceleration(states), axis=-1)))


def ranking(h: float) -> dict[str, float]:
    """The magnitude [m/s^2] of each force at altitude h [m]."""
    s = positions(h)
    base = ForceModel(j2=0.0, epoch=EPOCH)
    out = {"central": float(np.max(np.linalg.norm(base.acceleration(s), axis=-1)))}
    out["J2"] = term(s, ForceModel(epoch=EPOCH), base)
    for n in range(3, 7):
        out[f"J{n}"] = term(s, ForceModel(zonal_degree=n, epoch=EPOCH), ForceModel(zonal_degree=n - 1, epoch=EPOCH))
    out["Sun"] = term(s, ForceModel(j2=0.0, sun=True, epoch=EPOCH), base)
    out["Moon"] = term(s, ForceModel(j2=0.0, moon=True, epoch=EPOCH), base)
    out["radiation pressure"] = term(s, ForceModel(j2=0.0, srp_area_to_mass=0.01, c_r=1.3, epoch=EPOCH), base)
    for name, (f107, ap) in (("drag, low activity", (70.0, 4.0)), ("drag, high activity", (250.0, 15.0))):
        if h <= DRAG_TOP_M:
            air = NRLMSISTable(f107=f107, f107a=f107, ap=ap)
            out[name] = term(s, ForceModel(j2=0.0, atmosphere=air, ballistic_coefficient=0.022, epoch=EPOCH), base)
        else:
            out[name] = math.nan
    return out


def main(out: Path) -> dict[str, float]:
    heights = np.geomspace(200e3, 60_000e3, 44)
    table = [ranking(float(h)) for h in heights]
    at = {round(h / 1e3): ranking(h) for h in (400e3, 500e3, 800e3, 20_202e3, 35_786e3)}
    leo, geo = at[500], at[35786]
    # the ranking Montenbruck & Gill show
    assert 7e-3 < leo["J2"] < 2e-2  # J2: ~1e-2 m/s^2 at 500 km
    assert leo["J2"] > 100 * max(leo[f"J{n}"] for n in range(3, 7))  # J2 dwarfs the other zonals
    assert leo["drag, high activity"] > leo["Sun"] and leo["drag, high activity"] > 10 * leo["drag, low activity"]
    assert leo["Moon"] > leo["Sun"] > leo["radiation pressure"]  # the Moon's tide is ~2x the Sun's
    assert at[20202]["Moon"] > at[20202]["Sun"] > 10 * max(at[20202][f"J{n}"] for n in range(3, 7))  # GPS
    assert 0.5 < geo["Moon"] / geo["J2"] < 2  # at GEO the Moon's pull rivals J2
    assert at[400]["drag, high activity"] > at[800]["drag, high activity"] * 30
    crossing = next(float(h) for h, r in zip(heights, table, strict=True) if r["Moon"] > r["J2"])
    assert 30_000e3 < crossing < 60_000e3

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 5.5), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for name in table[0]:
        values = np.array([r[name] for r in table])
        ax.loglog(heights / 1e3, values, label=name, ls="--" if "drag" in name else "-")
    ax.set(title="Accelerations on a satellite against altitude (after Montenbruck & Gill, Fig. 3.1)",
           xlabel="altitude [km]", ylabel="acceleration [m/s^2]", ylim=(1e-12, 20))  # fmt: skip
    ax.title.set_fontsize(10)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    lines = ["| force | 400 km | 500 km | 800 km | 20,202 km (GPS) | 35,786 km (GEO) |", "|---|---|---|---|---|---|"]
    for name in leo:
        cells = " | ".join("—" if math.isnan(r[name]) else f"{r[name]:.1e}" for r in at.values())
        lines.append(f"| {name} | {cells} |")
    publish(out, "perturbations", fig, lines)
    print(f"the Moon overtakes J2 at ~{crossing / 1e3:,.0f} km")
    return {"j2_500km": leo["J2"], "moon_over_j2_km": crossing / 1e3}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
