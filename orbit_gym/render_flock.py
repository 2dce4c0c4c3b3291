"""Frames of a PhaseDrag-v0 episode: the flock on its ring in the flock's frame (its slots as ticks) and every
satellite's slot error over the days so far. matplotlib is imported when an env first renders; frames come
from an off-screen Agg canvas (headless)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


class FlockRenderer:
    """Draws a flock's slot-error history (days + 1, N) [deg] against its slots' offsets (N,) [deg]."""

    def __init__(self, slots_deg: NDArray[np.float64], episode_days: float, dpi: int = 80) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.slots = np.radians(np.asarray(slots_deg, dtype=np.float64))
        self.fig = Figure(figsize=(8.0, 3.6), dpi=dpi)
        FigureCanvasAgg(self.fig)
        self.episode_days = episode_days

    def draw(self, errors_deg: NDArray[np.float64]) -> NDArray[np.uint8]:
        """An (H, W, 3) frame of the history `errors_deg` (days + 1, N), its last row now."""
        errors = np.asarray(errors_deg, dtype=np.float64)
        day, n = errors.shape[0] - 1, errors.shape[1]
        self.fig.clear()
        ring = self.fig.add_subplot(1, 2, 1, projection="polar")
        ring.scatter(self.slots, np.ones(n), marker="|", s=200, color="0.6")
        ring.scatter(self.slots + np.radians(errors[-1]), np.ones(n), s=30, color="tab:blue")
        ring.set_ylim(0, 1.2)
        ring.set_yticks([])
        ring.set_title(f"day {day}: the flock and its slots", fontsize=9)
        ax = self.fig.add_subplot(1, 2, 2)
        ax.plot(np.arange(day + 1), errors, lw=1)
        ax.set_xlim(0, self.episode_days)
        ax.set_ylim(-180, 180)
        ax.set_xlabel("days")
        ax.set_ylabel("slot error [deg]")
        self.fig.tight_layout()
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[..., :3].copy()  # type: ignore[attr-defined]


__all__ = ["FlockRenderer"]
