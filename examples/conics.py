"""The conics: one position, rising speed — circle, ellipse, parabola, hyperbola; and the lecture's Earth
orbit about the Sun, integrated for a year and laid over the orbit equation.

From periapsis at 400 km altitude, the speed sets the conic (lecture Sec. 4):
v_c = sqrt(mu / r) gives a circle, v_esc = sqrt(2 mu / r) a parabola, in
between an ellipse and above a hyperbola. Each trajectory is integrated with
`propagate` (two-body, DOP853) and drawn over r = p / (1 + e cos nu).

    python examples/conics.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import (
    MU_EARTH,
    R_EARTH,
    ForceModel,
    eccentricity_vector,
    orbit_type,
    period,
    propagate,
)

TWO_BODY = ForceModel(j2=0.0)


def trajectory(state: np.ndarray, duration: float, fm: ForceModel, samples: int = 400) -> np.ndarray:
    """States (samples, 6) along `duration` [s] from `state` (each sample propagated from the previous)."""
    out = [state]
    for _ in range(samples - 1):
        out.append(
            propagate(out[-1], duration / (samples - 1), fm, method="dop853", step=60.0 * 60 if fm.mu > 1e15 else 30.0)
        )
    return np.array(out)


def orbit_equation(p: float, e: float, nu: np.ndarray) -> np.ndarray:
    """Positions (x, y) [m] of r = p / (1 + e cos nu) in the perifocal frame (lecture: the orbit equation)."""
    r = p / (1.0 + e * np.cos(nu))
    return np.stack([r * np.cos(nu), r * np.sin(nu)], axis=-1)


def main(out: Path) -> dict[str, float]:
    r0 = R_EARTH + 400e3
    v_c, v_esc = math.sqrt(MU_EARTH / r0), math.sqrt(2 * MU_EARTH / r0)
    cases = {"circular": v_c, "elliptic": 1.15 * v_c, "parabolic": v_esc, "hyperbolic": 1.15 * v_esc}
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.6), dpi=100)
    FigureCanvasAgg(fig)
    ax, ax_sun = fig.subplots(1, 2)
    found: dict[str, float] = {}
    for name, v in cases.items():
        state = np.array([r0, 0, 0, 0, v, 0])
        e = float(np.linalg.norm(eccentricity_vector(state[:3], state[3:])))
        kind = str(orbit_type(e))
        assert kind == name, (name, kind, e)
        found[f"e_{name}"] = e
        p = (r0 * v) ** 2 / MU_EARTH  # h^2 / mu
        closed = kind in ("circular", "elliptic")
        limit = math.pi if closed else math.acos(max(-1 / e, -1.0)) - 0.35  # stop short of the asymptotes
        curve = orbit_equation(p, e, np.linspace(-limit, limit, 400))
        duration = float(period(p / (1 - e**2))) if closed else 3 * 3600.0
        traj = trajectory(state, duration, TWO_BODY, 200)
        ax.plot(curve[:, 0] / 1e3, curve[:, 1] / 1e3, lw=3, alpha=0.35)
        ax.plot(traj[:, 0] / 1e3, traj[:, 1] / 1e3, lw=1, color=ax.lines[-1].get_color(), label=f"{name}: e = {e:.3f}")
        # the integrated path lies on its conic: r = p / (1 + e cos nu) at the path's own true anomaly
        nu = np.arctan2(traj[:, 1], traj[:, 0])
        r = np.linalg.norm(traj[:, :3], axis=1)
        assert np.max(np.abs(r - p / (1 + e * np.cos(nu))) / r) < 1e-8
    ax.add_patch(
        __import__("matplotlib.patches", fromlist=["Circle"]).Circle((0, 0), R_EARTH / 1e3, color="tab:blue", alpha=0.3)
    )
    ax.set(title="from the same point, faster and faster (400 km)", xlabel="x [km]", ylabel="y [km]",
           xlim=(-60e3, 12e3), ylim=(-30e3, 30e3), aspect="equal")  # fmt: skip
    ax.legend(fontsize=8, loc="lower left")

    # the lecture's example: the Earth about the Sun, mu = 1.33e20, a = 1.496e11 m, perihelion 1.471e11 m
    mu_sun, a, rp = 1.33e20, 1.496e11, 1.471e11
    vp = math.sqrt(mu_sun * (2 / rp - 1 / a))
    sun = ForceModel(mu=mu_sun, j2=0.0)
    year = 365 * 86400.0
    state = np.array([rp, 0, 0, 0, vp, 0])
    traj = trajectory(state, year, sun, 366)
    e_sun = 1 - rp / a
    p = (rp * vp) ** 2 / mu_sun
    nu = np.arctan2(traj[:, 1], traj[:, 0])
    r = np.linalg.norm(traj[:, :3], axis=1)
    assert abs(e_sun - 0.0167) < 1e-4  # the lecture's e = 0.0167
    assert np.max(np.abs(r - p / (1 + e_sun * np.cos(nu))) / r) < 1e-9  # integration = orbit equation
    assert np.max(np.abs(traj[:, 2])) == 0.0 and np.max(np.abs(traj[:, 5])) == 0.0  # z(t) = 0: a plane orbit
    t_sun = float(period(a, mu=mu_sun)) / 86400.0
    assert abs(t_sun - 364.8) < 0.1  # with the lecture's mu = 1.33e20 (1.32712e20 gives 365.2 days)
    curve = orbit_equation(p, e_sun, np.linspace(-math.pi, math.pi, 400))
    ax_sun.plot(traj[:, 0] / 1.496e11, traj[:, 1] / 1.496e11, label="integrated (DOP853, 1 year)")
    ax_sun.plot(curve[:, 0] / 1.496e11, curve[:, 1] / 1.496e11, ls="--", label="orbit equation")
    ax_sun.plot([0], [0], "o", color="gold", ms=10, label="the Sun (a focus)")
    ax_sun.set(title=f"the Earth about the Sun: e = {e_sun:.4f}, T = {t_sun:.1f} days", xlabel="x [AU]",
               ylabel="y [AU]", aspect="equal")  # fmt: skip
    ax_sun.legend(fontsize=8, loc="lower left")
    publish(out, "conics", fig)
    found.update({"e_sun_earth": e_sun, "period_sun_earth_days": t_sun})
    for k, v in found.items():
        print(f"{k}: {v:.6g}")
    return found


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
