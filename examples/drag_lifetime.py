"""Drag decay and orbital lifetime against altitude.

A circular orbit sinks at da/dt = -rho B sqrt(mu a) (`circular_decay_rate`;
Vallado Sec. 9.6) and its lifetime is the integral of da / |da/dt| down to
the 100 km Karman line (`circular_lifetime`). Here for the satellite of the
orbit_gym tasks, B = C_D A / m = 0.022 m^2/kg, in Vallado's table
atmosphere (mean solar activity). Checked against the propagator: the
analytic rate against a day of `propagate` at 400 km, and the lifetime
from 250 km against `propagate` flying the orbit down until `ReentryError`.
Solar activity moves the density, and so rate and lifetime, by a factor of
0.1-4 (orbit-averaged NRLMSIS 2.1 against the table at F10.7 = 70 and 250
sfu: 0.22-2.3 at 350 km, 0.12-4.0 at 500 km), drawn as the band.

    python examples/drag_lifetime.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import R_EARTH, ForceModel, PiecewiseExponential, ReentryError, propagate
from orbit_gym.physics.decay import circular_decay_rate, circular_lifetime

B = 0.022  # C_D A / m [m^2/kg] of the tasks' 100 kg satellite
DAY = 86400.0
ACTIVITY = (0.12, 4.0)  # NRLMSIS 2.1 / Vallado's table, orbit-averaged, F10.7 = 70 and 250 sfu at 500 km


def circular(h: float) -> np.ndarray:
    r = R_EARTH + h
    return np.array([r, 0, 0, 0, math.sqrt(3.986004418e14 / r), 0])


def main(out: Path) -> dict[str, float]:
    atm = PiecewiseExponential()
    # air at rest and heights over the sphere: the assumptions of the analytic rate
    fm = ForceModel(j2=0.0, atmosphere=atm, ballistic_coefficient=B, rotating_atmosphere=False, geodetic_height=False)
    h0 = 400e3
    end = propagate(circular(h0), DAY, fm, method="dop853", step=60.0)
    measured = float(fm.energy_sma(end) - fm.energy_sma(circular(h0))) / DAY
    analytic = float(circular_decay_rate(R_EARTH + h0, atm.density(h0), B))
    assert abs(measured / analytic - 1) < 0.01  # the propagator decays at the analytic rate (400 km, one day)

    start = 250e3
    life = circular_lifetime(start, atm, B)
    try:
        propagate(circular(start), 30 * DAY, fm, method="dop853", step=30.0)
        raise AssertionError("the orbit should have re-entered")
    except ReentryError as exc:
        flown = float(exc.times)
    assert abs(flown / life - 1) < 0.05  # the lifetime integral against flying it down

    heights = np.linspace(200e3, 800e3, 61)
    rates = -circular_decay_rate(R_EARTH + heights, atm.density(heights), B) * DAY  # [m/day]
    lifetimes = np.array([circular_lifetime(float(h), atm, B) for h in heights]) / DAY
    table_h = (300e3, 400e3, 500e3, 600e3, 700e3)
    rows = {round(h / 1e3): (float(-circular_decay_rate(R_EARTH + h, atm.density(h), B)) * DAY,
                             circular_lifetime(h, atm, B) / DAY) for h in table_h}  # fmt: skip
    assert 300 < rows[400][0] < 450 and 100 < rows[400][1] < 200  # ~370 m/day, ~140 days from 400 km

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 3.8), dpi=100)
    FigureCanvasAgg(fig)
    ax_rate, ax_life = fig.subplots(1, 2)
    ax_rate.semilogy(heights / 1e3, rates, label="mean activity (Vallado's table)")
    ax_rate.fill_between(heights / 1e3, rates * ACTIVITY[0], rates * ACTIVITY[1], alpha=0.2, label="solar min .. max")
    ax_rate.plot(h0 / 1e3, -measured * DAY, "o", color="tab:red", label="propagate, one day")
    ax_rate.set(title="decay rate, B = 0.022 m^2/kg", xlabel="altitude [km]", ylabel="|da/dt| [m/day]")
    ax_rate.legend(fontsize=8)
    ax_life.semilogy(heights / 1e3, lifetimes, label="lifetime to 100 km")
    ax_life.fill_between(
        heights / 1e3, lifetimes / ACTIVITY[1], lifetimes / ACTIVITY[0], alpha=0.2, label="solar max .. min"
    )
    ax_life.plot(start / 1e3, flown / DAY, "o", color="tab:red", label="propagate to re-entry")
    for years, label in ((1, "1 year"), (25, "25 years")):
        ax_life.axhline(365.25 * years, color="k", lw=0.6, ls="--")
        ax_life.text(205, 365.25 * years * 1.15, label, fontsize=7)
    ax_life.set(title="orbital lifetime", xlabel="altitude [km]", ylabel="days")
    ax_life.legend(fontsize=8, loc="lower right")
    lines = ["| altitude [km] | decay [m/day] | lifetime [days] |", "|---|---|---|"]
    lines += [f"| {h} | {r:,.1f} | {lt:,.0f} |" for h, (r, lt) in rows.items()]
    publish(out, "drag_lifetime", fig, lines)
    print(f"400 km, one day: propagate {-measured * DAY:.2f} m/day, analytic {-analytic * DAY:.2f} m/day")
    print(f"from 250 km: lifetime integral {life / DAY:.2f} days, propagate {flown / DAY:.2f} days")
    return {"decay_400km_m_per_day": -analytic * DAY, "lifetime_250km_days": life / DAY}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
