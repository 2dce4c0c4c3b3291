"""Frames of an OrbitKeep episode: the satellite on its orbit, its ground track over the coastlines, the
tracked error against the band, delta-v against drag.

matplotlib is imported here only, when an env first renders. `rgb_array`
frames come from an off-screen Agg canvas (headless); `human` mode shows the
same figure in a window when matplotlib has an interactive backend, and
warns once when it has none. Frames are blitted: the axes, the band, the
legends are drawn once (again only when an axis range must grow) and each
frame redraws only the moving artists on a copy of that background.

The ground track's longitude takes Greenwich on the ECI x axis at reset
(OrbitKeep-v0 has no calendar date) and the Earth turning at OMEGA_EARTH;
the coastlines are Natural Earth's 1:110m countries (public domain,
`orbit_gym/data/coastline.npz`, `orbit_gym/data/README.md`).
"""

from __future__ import annotations

import functools
import itertools
import warnings
import weakref
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics import OMEGA_EARTH, R_EARTH, geodetic

# History columns (see OrbitKeepEnv._record).
H_TIME, H_SMA, H_DV, H_DRAG_DV, H_POS = 0, 1, 2, 3, 4
_NON_INTERACTIVE = ("agg", "pdf", "ps", "svg", "cairo", "template", "inline")
TRAIL = 10
"""positions in the orbit panel's trail (one orbit of 10-minute decisions at 350 km)"""
TRACK = 28
"""positions in the ground track (three orbits)"""
COASTLINE = Path(__file__).resolve().parent / "data" / "coastline.npz"


@functools.cache
def coastline_rings() -> list[NDArray[np.float64]]:
    """Natural Earth's 1:110m country outlines as (n, 2) arrays of (longitude, latitude) [deg]."""
    with np.load(COASTLINE) as d:
        points = d["lonlat_centideg"].astype(np.float64) / 100.0
        starts = [*d["ring_starts"].tolist(), len(points)]
    return [points[a:b] for a, b in itertools.pairwise(starts)]


class Renderer:
    """Draws episode histories (rows of time [s], sma error [m], delta-v [m/s], drag delta-v [m/s], r [m] ...)."""

    def __init__(
        self,
        band_m: float,
        box_multiple: float,
        episode_days: float = 10.0,
        *,
        human: bool = False,
        dpi: int = 80,
        error_title: str = "tracked sma error [m]",
        band_label: str = "band",
    ) -> None:
        import matplotlib

        self._error_title = error_title
        self._band_label = band_label
        self._band = band_m
        self._box = box_multiple * band_m
        self._days = float(episode_days)
        self._window = False
        self._pyplot = human
        if human:
            import matplotlib.pyplot as plt

            self._fig = plt.figure(figsize=(12.5, 3.2), dpi=dpi)
            # pyplot keeps every figure it made until plt.close, window or not: close it with the
            # renderer, and when an env is dropped without close().
            weakref.finalize(self, plt.close, self._fig)
            backend = matplotlib.get_backend()
            self._window = not any(k in backend.lower() for k in _NON_INTERACTIVE)
            if self._window:
                plt.show(block=False)
            else:
                warnings.warn(
                    f"render_mode='human': matplotlib's backend {backend!r} has no window, so nothing is shown; "
                    "use render_mode='rgb_array' for frames (or set MPLBACKEND to an interactive backend)",
                    UserWarning,
                    stacklevel=3,
                )
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self._fig = Figure(figsize=(12.5, 3.2), dpi=dpi)
            FigureCanvasAgg(self._fig)
        orbit, ground, error, dv = self._fig.subplots(1, 4, gridspec_kw={"width_ratios": [1, 1.9, 1.6, 1.6]})
        self._fig.subplots_adjust(left=0.015, right=0.985, bottom=0.17, top=0.88, wspace=0.22)
        self._axes = (orbit, error, dv)
        self._static(orbit, error, dv)
        self._static_ground(ground)
        blue, red = "tab:blue", "tab:red"
        self._trail = orbit.plot([], [], color=blue, lw=1.0, animated=True)[0]
        self._satellite = orbit.plot([], [], "o", color=red, ms=5, animated=True)[0]
        self._clock = orbit.text(0.02, 0.02, "", transform=orbit.transAxes, fontsize=8, animated=True)
        self._error = error.plot([], [], color=blue, lw=1.2, label="tracked error", animated=True)[0]
        self._dv = dv.plot([], [], color="tab:orange", label="thrust delta-v", animated=True)[0]
        self._drag = dv.plot([], [], color="tab:gray", ls="--", label="drag delta-v", animated=True)[0]
        self._track = ground.plot([], [], color=blue, lw=1.0, animated=True)[0]
        self._sub = ground.plot([], [], "o", color=red, ms=4, animated=True)[0]
        self._moving = (self._trail, self._satellite, self._clock, self._track, self._sub, self._error, self._dv,
                        self._drag)  # fmt: skip
        error.legend(loc="lower left", fontsize=7)
        dv.legend(loc="upper left", fontsize=8)
        self._limits: tuple[float, float, float] | None = None
        self._background: Any = None

    def _static(self, orbit: Any, error: Any, dv: Any) -> None:
        from matplotlib.patches import Circle

        orbit.add_patch(Circle((0.0, 0.0), R_EARTH / 1e3, color="tab:cyan", alpha=0.5))
        orbit.set_aspect("equal")
        orbit.set_xticks([])
        orbit.set_yticks([])
        orbit.set_title("orbit (ECI, from the north)", fontsize=10)
        error.axhspan(-self._band, self._band, color="tab:green", alpha=0.15, label=self._band_label)
        error.axhline(-self._box, color="tab:red", lw=0.8, ls="--", label="termination")
        error.axhline(self._box, color="tab:red", lw=0.8, ls="--")
        error.set_ylim(-1.15 * self._box, 1.15 * self._box)
        error.set_xlabel("time [days]")
        error.set_title(self._error_title, fontsize=10)
        dv.set_xlabel("time [days]")
        dv.set_title("cumulative delta-v [m/s]", fontsize=10)

    @staticmethod
    def _static_ground(ground: Any) -> None:
        from matplotlib.collections import LineCollection

        ground.add_collection(LineCollection(coastline_rings(), colors="0.45", linewidths=0.5))
        ground.set_xlim(-180.0, 180.0)
        ground.set_ylim(-90.0, 90.0)
        ground.set_aspect("equal")
        ground.set_xticks([-180, -90, 0, 90, 180])
        ground.set_yticks([-60, 0, 60])
        ground.tick_params(labelsize=7)
        ground.set_title("ground track", fontsize=10)

    def draw(self, history: NDArray[np.float64], *, redraw: bool = False) -> NDArray[np.uint8]:
        """Draw `history` (steps x columns); returns the frame (H x W x 3, uint8). `redraw` redraws the
        background too (it is redrawn anyway when an axis range grows)."""
        days = history[:, H_TIME] / 86400.0
        xy = history[:, H_POS : H_POS + 2] / 1e3  # ECI x, y [km]: the orbit seen from above the north pole
        top = max(float(np.nanmax(history[:, [H_DV, H_DRAG_DV]])), 0.0)
        reach = max(float(np.abs(xy).max()), R_EARTH / 1e3)
        orbit_lim = self._limits[2] if self._limits and reach <= self._limits[2] else 1.15 * reach
        limits = (
            _grown(self._limits[0] if self._limits else self._days, float(days[-1])),
            _grown(self._limits[1] if self._limits else 0.5, top),
            orbit_lim,
        )
        canvas: Any = self._fig.canvas  # Agg (or an interactive backend built on it)
        if redraw or limits != self._limits:  # an axis range grew: redraw the background once
            _, error, dv = self._axes
            error.set_xlim(0.0, limits[0])
            dv.set_xlim(0.0, limits[0])
            dv.set_ylim(0.0, limits[1])
            self._axes[0].set_xlim(-limits[2], limits[2])
            self._axes[0].set_ylim(-limits[2], limits[2])
            canvas.draw()
            self._background = canvas.copy_from_bbox(self._fig.bbox)
            self._limits = limits
        else:
            canvas.restore_region(self._background)
        trail = xy[-TRAIL:]
        self._trail.set_data(trail[:, 0], trail[:, 1])
        self._satellite.set_data(trail[-1:, 0], trail[-1:, 1])
        self._clock.set_text(f"day {days[-1]:.2f}")
        lon, lat = _ground_track(history[-TRACK:, H_POS : H_POS + 3], history[-TRACK:, H_TIME])
        self._track.set_data(lon, lat)
        self._sub.set_data(lon[-1:], lat[-1:])
        self._error.set_data(days, history[:, H_SMA])
        self._dv.set_data(days, history[:, H_DV])
        self._drag.set_data(days, history[:, H_DRAG_DV])
        for artist in self._moving:
            artist.axes.draw_artist(artist)
        if self._window:
            canvas.blit(self._fig.bbox)
            canvas.flush_events()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def close(self) -> None:
        if self._pyplot:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._pyplot = False


def _ground_track(r_eci: NDArray[np.float64], t: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """(longitude, latitude) [deg] under ECI positions r [m] at times t [s] after reset (Greenwich on x at 0);
    NaN breaks the line where it crosses the antimeridian."""
    angle = OMEGA_EARTH * t
    c, s = np.cos(angle), np.sin(angle)
    x, y = c * r_eci[:, 0] + s * r_eci[:, 1], -s * r_eci[:, 0] + c * r_eci[:, 1]
    lat, _, _ = geodetic(np.stack([x, y, r_eci[:, 2]], axis=1))
    lon = np.degrees(np.arctan2(y, x))
    lat = np.degrees(np.asarray(lat, dtype=np.float64))
    jump = np.nonzero(np.abs(np.diff(lon)) > 180.0)[0] + 1
    return np.insert(lon, jump, np.nan), np.insert(lat, jump, np.nan)


def _grown(limit: float, value: float) -> float:
    """`limit`, doubled until it holds `value` (so a growing range redraws the background O(log) times)."""
    while value > limit:
        limit *= 2.0
    return limit
