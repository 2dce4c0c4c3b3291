"""The lecture's table of orbit types, computed: period, J2 nodal and apsidal drift.

Each row of the lecture's table (GEO, sun-synchronous, GPS semi-synchronous,
Space Shuttle LEO, Molniya) is rebuilt from its defining property with
`orbit_gym.physics`: the GEO and GPS radii from their periods (a sidereal
day, half of one; Kepler's third law), the sun-synchronous inclination from
J2's nodal drift matching the Sun's mean motion, Molniya's 63.4 deg as the
inclination where J2 leaves the periapsis in place. The computed values are
compared with the table's.

    python examples/orbit_types.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import (
    CRITICAL_INCLINATION,
    OMEGA_EARTH,
    R_EARTH,
    j2_secular_rates,
    period,
    sma_from_period,
    sun_synchronous_inclination,
)

DAY = 86400.0
SIDEREAL_DAY = 2.0 * math.pi / OMEGA_EARTH  # [s] one turn of the Earth against the stars: 86164.09 s


def deg_per_day(rate: float) -> float:
    return math.degrees(rate) * DAY


def rows() -> list[dict[str, float | str]]:
    """Each orbit type: its semi-major axis [km], period [h], inclination [deg], J2 rates [deg/day], and the
    lecture table's values."""
    geo = float(sma_from_period(SIDEREAL_DAY))
    gps = float(sma_from_period(SIDEREAL_DAY / 2))
    sso = R_EARTH + 700e3
    leo = R_EARTH + 300e3
    rp, ra = 7971e3, 45170e3  # Molniya, the table's perigee and apogee radii
    molniya, e_molniya = (rp + ra) / 2, (ra - rp) / (ra + rp)
    orbits = [
        ("Geostationary", geo, 0.0, 0.0, 42158.0),
        ("Sun-synchronous, 700 km", sso, 0.0, float(sun_synchronous_inclination(sso)), None),
        ("GPS semi-synchronous", gps, 0.0, math.radians(55.0), 26610.0),
        ("Space Shuttle LEO, 300 km", leo, 0.0, math.radians(51.6), 6700.0),
        ("Molniya", molniya, e_molniya, CRITICAL_INCLINATION, 26571.0),
    ]
    out: list[dict[str, float | str]] = []
    for name, a, e, i, table_a_km in orbits:
        raan, argp, _ = j2_secular_rates(a, e, i)
        out.append(
            {
                "orbit": name,
                "a_km": a / 1e3,
                "table_a_km": math.nan if table_a_km is None else table_a_km,
                "period_h": float(period(a)) / 3600.0,
                "e": e,
                "i_deg": math.degrees(i),
                "raan_deg_per_day": deg_per_day(float(raan)),
                "argp_deg_per_day": deg_per_day(float(argp)),
            }
        )
    return out


def main(out: Path) -> dict[str, float]:
    table = {str(r["orbit"]): r for r in rows()}
    geo, sso, gps = table["Geostationary"], table["Sun-synchronous, 700 km"], table["GPS semi-synchronous"]
    leo, mol = table["Space Shuttle LEO, 300 km"], table["Molniya"]
    # the numbers the docs page states
    assert abs(float(geo["a_km"]) - 42164.2) < 0.1  # 42,164 km; the lecture's 42,158 km is 6 km (0.015 %) short
    assert abs(float(gps["a_km"]) - 26561.8) < 0.1  # 26,562 km; the table's 26,610 km is 0.18 % long
    assert abs(float(sso["i_deg"]) - 98.19) < 0.01  # the sun-synchronous inclination at 700 km
    assert abs(float(sso["raan_deg_per_day"]) - 360.0 / 365.2421897) < 1e-9  # follows the mean Sun: 0.9856 deg/day
    assert abs(float(mol["argp_deg_per_day"])) < 1e-12  # Molniya: no apsidal drift at 63.43 deg
    assert abs(float(mol["a_km"]) - float(mol["table_a_km"])) < 1.0 and abs(float(mol["period_h"]) - 11.97) < 0.01
    assert abs(float(leo["period_h"]) * 60 - 90.5) < 0.1  # "~90 min"
    assert abs(float(geo["period_h"]) - 23.934) < 1e-3  # a sidereal day, 23 h 56 min
    # the drift of the periapsis just off the critical inclination, at Molniya's 63.4 deg of the table
    near = deg_per_day(float(j2_secular_rates(mol["a_km"] * 1e3, mol["e"], math.radians(63.4))[1]))  # type: ignore[operator]
    assert 0 < near < 0.002

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 3.8), dpi=100)
    FigureCanvasAgg(fig)
    ax_node, ax_apse = fig.subplots(1, 2)
    inc = np.radians(np.linspace(0, 180, 721))
    for a, e, label in ((R_EARTH + 700e3, 0.0, "LEO, 700 km"), (mol["a_km"] * 1e3, mol["e"], "Molniya")):  # type: ignore[operator]
        raan, argp, _ = j2_secular_rates(a, e, inc)
        ax_node.plot(np.degrees(inc), np.degrees(raan) * DAY, label=label)
        ax_apse.plot(np.degrees(inc), np.degrees(argp) * DAY, label=label)
    ax_node.axhline(360 / 365.2421897, color="k", lw=0.8, ls="--", label="the mean Sun (+0.9856 deg/day)")
    ax_node.plot(
        sso["i_deg"], sso["raan_deg_per_day"], "o", color="tab:red", label=f"sun-synchronous: {sso['i_deg']:.2f} deg"
    )
    ax_apse.axvline(math.degrees(CRITICAL_INCLINATION), color="k", lw=0.8, ls="--", label="63.43 deg")
    ax_node.set(title="J2 nodal drift", xlabel="inclination [deg]", ylabel="dRAAN/dt [deg/day]")
    ax_apse.set(title="J2 apsidal drift", xlabel="inclination [deg]", ylabel="dargp/dt [deg/day]")
    ax_node.legend(fontsize=8)
    ax_apse.legend(fontsize=8)
    lines = ["| orbit | a [km] (table) | period [h] | e | i [deg] | dRAAN/dt [deg/day] | dargp/dt [deg/day] |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in table.values():
        ta = "" if math.isnan(float(r["table_a_km"])) else f" ({float(r['table_a_km']):,.0f})"
        cells = [f"{float(r['a_km']):,.1f}{ta}", f"{float(r['period_h']):.3f}", f"{float(r['e']):.3f}",
                 f"{float(r['i_deg']):.2f}", f"{float(r['raan_deg_per_day']):+.4f}",
                 f"{float(r['argp_deg_per_day']):+.4f}"]  # fmt: skip
        lines.append(f"| {r['orbit']} | " + " | ".join(cells) + " |")
    publish(out, "orbit_types", fig, lines)
    return {"sso_inclination_deg": float(sso["i_deg"]), "geo_radius_km": float(geo["a_km"])}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
