"""Frames of an OrbitKeep episode: the orbit, the tracked error against the band, delta-v against drag.

matplotlib is imported here only, when an env first renders. `rgb_array`
frames come from an off-screen Agg canvas (headless); `human` mode shows the
same figure in a window when matplotlib has an interactive backend.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.physics import R_EARTH

# History columns (see OrbitKeepEnv._record).
H_TIME, H_SMA, H_DV, H_DRAG_DV, H_POS = 0, 1, 2, 3, 4
_NON_INTERACTIVE = ("agg", "pdf", "ps", "svg", "cairo", "template", "inline")


class Renderer:
    """Draws episode histories (rows of time [s], sma error [m], delta-v [m/s], drag delta-v [m/s], r [m] ...)."""

    def __init__(self, band_m: float, box_multiple: float, *, human: bool = False, dpi: int = 80) -> None:
        import matplotlib

        self._band = band_m
        self._box = box_multiple * band_m
        self._window = False
        self._pyplot = human
        if human:
            import matplotlib.pyplot as plt

            self._fig = plt.figure(figsize=(10, 3.2), dpi=dpi)
            # pyplot keeps every figure it made until plt.close, window or not: close it with the
            # renderer, and when an env is dropped without close().
            weakref.finalize(self, plt.close, self._fig)
            self._window = not any(k in matplotlib.get_backend().lower() for k in _NON_INTERACTIVE)
            if self._window:
                plt.show(block=False)
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self._fig = Figure(figsize=(10, 3.2), dpi=dpi)
            FigureCanvasAgg(self._fig)
        self._axes = self._fig.subplots(1, 3, gridspec_kw={"width_ratios": [1, 1.6, 1.6]})
        self._fig.subplots_adjust(left=0.04, right=0.98, bottom=0.17, top=0.88, wspace=0.3)

    def draw(self, history: NDArray[np.float64]) -> NDArray[np.uint8]:
        """Redraw from `history` (steps x columns); returns the frame (H x W x 3, uint8)."""
        orbit, error, dv = self._axes
        for ax in self._axes:
            ax.clear()
        days = history[:, H_TIME] / 86400.0
        self._draw_orbit(orbit, history[:, H_POS : H_POS + 3])
        error.axhspan(-self._band, self._band, color="tab:green", alpha=0.15, label="band")
        for y, label in ((-self._box, "termination"), (self._box, None)):
            error.axhline(y, color="tab:red", lw=0.8, ls="--", label=label)
        error.plot(days, history[:, H_SMA], color="tab:blue", lw=1.2, label="tracked error")
        error.legend(loc="lower left", fontsize=7)
        error.set_ylim(-1.15 * self._box, 1.15 * self._box)
        error.set_xlabel("time [days]")
        error.set_title("tracked sma error [m]", fontsize=10)
        dv.plot(days, history[:, H_DV], color="tab:orange", label="thrust delta-v")
        dv.plot(days, history[:, H_DRAG_DV], color="tab:gray", ls="--", label="drag delta-v")
        dv.set_xlabel("time [days]")
        dv.set_title("cumulative delta-v [m/s]", fontsize=10)
        dv.legend(loc="upper left", fontsize=8)
        canvas: Any = self._fig.canvas  # Agg (or an interactive backend built on it)
        canvas.draw()
        if self._window:
            canvas.flush_events()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    @staticmethod
    def _draw_orbit(ax: Any, positions: NDArray[np.float64]) -> None:
        """The last ~orbit in its own plane (positions and their mean circle), to scale, around the Earth."""
        ax.add_patch(_circle(R_EARTH / 1e3))
        last = positions[-1]
        recent = positions[-12:]
        if len(recent) >= 2 and np.linalg.norm(np.cross(recent[-2], last)) > 0:
            e1 = last / np.linalg.norm(last)
            n = np.cross(recent[-2], last)
            e2 = np.cross(n / np.linalg.norm(n), e1)
            xy = np.stack([recent @ e1, recent @ e2], axis=1) / 1e3
        else:
            xy = np.array([[np.linalg.norm(last) / 1e3, 0.0]])
        radius = float(np.mean(np.hypot(xy[:, 0], xy[:, 1])))
        angle = np.linspace(0.0, 2.0 * np.pi, 181)
        ax.plot(radius * np.cos(angle), radius * np.sin(angle), color="tab:blue", lw=1.0)
        ax.plot(xy[:, 0], xy[:, 1], ".", color="tab:blue", ms=3)
        ax.plot(xy[-1, 0], xy[-1, 1], "o", color="tab:red", ms=4)
        lim = 1.15 * max(float(np.max(np.abs(xy))), R_EARTH / 1e3)
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title("orbit (its plane, to scale)", fontsize=10)

    def close(self) -> None:
        if self._pyplot:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._pyplot = False


def _circle(radius_km: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((0.0, 0.0), radius_km, color="tab:cyan", alpha=0.5)
