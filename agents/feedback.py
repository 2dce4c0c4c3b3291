"""What a training run tells its user: station-keeping metrics in TensorBoard and on the console, a summary
at the end, and the learning curve from evaluations.npz. Imports Stable-Baselines3 (train_ppo.py loads it
after checking its inputs)."""

from __future__ import annotations

import time
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback


class EpisodeMetrics(BaseCallback):
    """Per finished training episode: return, time in band, delta-v spent and drag delta-v (from the env's
    info); their means over the last 100 episodes go to TensorBoard under `orbit/` at every rollout."""

    def __init__(self) -> None:
        super().__init__()
        self.episodes: deque[dict[str, float]] = deque(maxlen=100)
        self._in_band = self._steps = np.zeros(0)
        self.started = time.time()

    def _on_training_start(self) -> None:
        self._in_band = np.zeros(self.training_env.num_envs)
        self._steps = np.zeros(self.training_env.num_envs)

    def _on_step(self) -> bool:
        infos = self.locals["infos"]
        dones = self.locals["dones"]
        for i, info in enumerate(infos):
            self._in_band[i] += float(info.get("in_band", 0.0))
            self._steps[i] += 1
            if dones[i]:
                episode = info.get("episode", {})
                self.episodes.append(
                    {
                        "return": float(episode.get("r", np.nan)),
                        "time_in_band": self._in_band[i] / self._steps[i],
                        "delta_v_mps": float(info.get("delta_v_mps", np.nan)),
                        "drag_delta_v_mps": float(info.get("drag_delta_v_mps", np.nan)),
                    }
                )
                self._in_band[i] = self._steps[i] = 0.0
        return True

    def means(self) -> dict[str, float]:
        if not self.episodes:
            return {}
        out = {k: float(np.mean([e[k] for e in self.episodes])) for k in self.episodes[0]}
        if out["delta_v_mps"] > 0:
            out["delta_v_efficiency"] = out["drag_delta_v_mps"] / out["delta_v_mps"]
        return out

    def _on_rollout_end(self) -> None:
        for key, value in self.means().items():
            self.logger.record(f"orbit/{key}", value)

    def line(self) -> str:
        m = self.means()
        if not m:
            return "no training episode finished yet"
        eff = f", efficiency {m['delta_v_efficiency']:.3f}" if "delta_v_efficiency" in m else ""
        return (
            f"last {len(self.episodes)} training episodes: return {m['return']:.1f}, in band "
            f"{100 * m['time_in_band']:.1f} %, delta-v {m['delta_v_mps']:.3f} m/s "
            f"(drag {m['drag_delta_v_mps']:.3f}{eff})"
        )


class FlockMetrics(EpisodeMetrics):
    """EpisodeMetrics of PhaseDrag-v0: per finished flock, its return (per sub-env: a shared policy's agents
    each count), whether it phased, its days and the altitude it gave up (`orbit/` in TensorBoard)."""

    def _on_step(self) -> bool:
        for info, done in zip(self.locals["infos"], self.locals["dones"], strict=True):
            if done:
                self.episodes.append(
                    {
                        "return": float(info.get("episode", {}).get("r", np.nan)),
                        "phased": float(info.get("phased", False)),
                        "days": float(info.get("days_elapsed", np.nan)),
                        "altitude_loss_km": float(info.get("altitude_loss_m", np.nan)) / 1e3,
                    }
                )
        return True

    def means(self) -> dict[str, float]:
        return {k: float(np.mean([e[k] for e in self.episodes])) for k in self.episodes[0]} if self.episodes else {}

    def line(self) -> str:
        m = self.means()
        if not m:
            return "no training episode finished yet"
        return (
            f"last {len(self.episodes)} training episodes: return {m['return']:.1f}, phased "
            f"{100 * m['phased']:.0f} %, {m['days']:.0f} days, altitude lost {m['altitude_loss_km']:.1f} km"
        )


class PrintEvaluation(BaseCallback):
    """After each evaluation: one console line with its result and the training episodes' metrics."""

    def __init__(self, metrics: EpisodeMetrics) -> None:
        super().__init__()
        self.metrics = metrics

    def _on_step(self) -> bool:
        parent: Any = self.parent
        print(
            f"[{self.num_timesteps:,} steps] evaluation return {parent.last_mean_reward:.1f} "
            f"(best {parent.best_mean_reward:.1f}); {self.metrics.line()}",
            flush=True,
        )
        return True


def summary(metrics: EpisodeMetrics, num_timesteps: int, out: Path) -> str:
    """The end-of-run summary: steps, wall time, throughput, best evaluation and the training metrics."""
    wall = time.time() - metrics.started
    best = ""
    evaluations = out / "evaluations.npz"
    if evaluations.is_file():
        with np.load(evaluations) as d:
            if d["results"].size:
                means = d["results"].mean(axis=1)
                k = int(np.argmax(means))
                best = f"; best evaluation {means[k]:.1f} at {int(d['timesteps'][k]):,} steps"
    fps = num_timesteps / max(wall, 1e-9)
    return f"summary: {num_timesteps:,} steps in {wall:.0f} s ({fps:,.0f} fps){best}; {metrics.line()}"


def learning_curve(out: Path) -> Path | None:
    """learning_curve.png from evaluations.npz (mean and spread of the evaluation returns), or None."""
    evaluations = out / "evaluations.npz"
    if not evaluations.is_file():
        return None
    with np.load(evaluations) as d:
        steps, results = d["timesteps"], d["results"]
    if results.size == 0:
        return None
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 3.4), dpi=90)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    mean, low, high = results.mean(axis=1), results.min(axis=1), results.max(axis=1)
    ax.fill_between(steps, low, high, alpha=0.25, label="min-max over evaluation episodes")
    ax.plot(steps, mean, marker="o", ms=3, label="mean evaluation return")
    ax.set(xlabel="timesteps", ylabel="episode return", title=f"learning curve: {out.name}")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path = out / "learning_curve.png"
    fig.savefig(path)
    return path
