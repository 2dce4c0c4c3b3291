"""A station-keeping episode of each classical controller, on each task.

The same scenario (seed 1000: the benchmark's first held-out episode) flown
by every law of `orbit_gym.controllers` that reads the task: the tracked
error against the band (on SlotKeep-v0 the slot error against its window),
and the delta-v spent against the delta-v drag took (the physical minimum).
NoOp shows the decay the others fight: the orbit leaves the band within
days.

    python examples/station_keeping.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.controllers import CONTROLLERS
from orbit_gym.envs import vector_env_class

SEED = 1000


def fly(env_id: str, name: str) -> dict[str, np.ndarray | float]:
    """One episode of controller `name` on task `env_id`: its error [m], delta-v and drag delta-v [m/s]."""
    env = vector_env_class(env_id)(1)
    obs, _ = env.reset(seed=SEED)
    law = CONTROLLERS[name]()
    state, start = None, np.ones(1, dtype=bool)
    errors, dv, drag = [], [], []
    total = 0.0
    for _ in range(env.max_episode_steps):
        action, state = law.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward[0])
        errors.append(info["slot_error_m"][0] if "slot_error_m" in info else info["sma_error_m"][0])
        dv.append(info["delta_v_mps"][0])
        drag.append(info["drag_delta_v_mps"][0])
        if terminated[0] or truncated[0]:
            break
    band = env.config.window_m if "slot_error_m" in info else env.config.band_m  # type: ignore[attr-defined]
    return {"error": np.array(errors), "dv": np.array(dv), "drag": np.array(drag), "return": total,
            "band": band, "dt": env.config.decision_interval_s, "steps": env.max_episode_steps}  # fmt: skip


def main(out: Path) -> dict[str, float]:
    tasks = {"OrbitKeep-v0": ("noop", "deadband", "feedback", "kalman_feedback", "mpc"),
             "OrbitKeepRealistic-v0": ("noop", "deadband", "kalman_feedback", "mpc"),
             "SlotKeep-v0": ("noop", "slot_deadband", "slot_mpc")}  # fmt: skip
    runs = {env_id: {name: fly(env_id, name) for name in names} for env_id, names in tasks.items()}
    ideal = runs["OrbitKeep-v0"]
    band = float(ideal["feedback"]["band"])  # type: ignore[arg-type]
    for name in ("deadband", "feedback", "kalman_feedback", "mpc"):
        err = ideal[name]["error"]
        assert np.all(np.abs(err) <= band), name  # type: ignore[operator]  # in band every step
        assert abs(ideal[name]["dv"][-1] / ideal[name]["drag"][-1] - 1) < 0.05, name  # type: ignore[index]  # Δv ≈ drag
    assert np.abs(ideal["noop"]["error"]).max() > band  # type: ignore[union-attr]  # without thrust it leaves
    slot = runs["SlotKeep-v0"]
    window = float(slot["slot_mpc"]["band"])  # type: ignore[arg-type]
    for name in ("slot_deadband", "slot_mpc"):  # the slot held >= 95 % of the episode
        assert np.mean(np.abs(slot[name]["error"]) <= window) >= 0.95, name  # type: ignore[operator]
    assert np.sum(np.abs(slot["noop"]["error"]) <= window) / slot["noop"]["steps"] < 0.1  # type: ignore[operator]  # it ends early

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 9.6), dpi=100)
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 2)
    for row, (env_id, flown) in zip(axes, runs.items(), strict=True):
        ax_err, ax_dv = row
        b = float(next(iter(flown.values()))["band"])  # type: ignore[arg-type]
        ax_err.axhspan(-b, b, color="tab:green", alpha=0.12, label="window" if env_id == "SlotKeep-v0" else "band")
        for name, r in flown.items():
            days = np.arange(1, len(r["error"]) + 1) * float(r["dt"]) / 86400  # type: ignore[arg-type]
            ax_err.plot(days, r["error"], lw=0.7, label=f"{name} ({float(r['return']):.0f})")  # type: ignore[arg-type]
            if name != "noop":
                ax_dv.plot(days, r["dv"], lw=1, label=name)
        best = "slot_mpc" if "slot_mpc" in flown else "mpc"
        days = np.arange(1, len(flown[best]["drag"]) + 1) * float(flown[best]["dt"]) / 86400  # type: ignore[arg-type]
        ax_dv.plot(days, flown[best]["drag"], "k--", lw=1, label=f"drag Δv ({best}'s episode)")
        what = "slot error" if best == "slot_mpc" else "tracked sma error"
        ax_err.set(title=f"{env_id}: {what} (return)", xlabel="days", ylabel="m", ylim=(-3 * b, 3 * b))
        ax_dv.set(title=f"{env_id}: Δv spent", xlabel="days", ylabel="m/s")
        ax_err.legend(fontsize=7, ncol=2, loc="lower left")
        ax_dv.legend(fontsize=7)
    lines = ["| task | controller | return | time in band (window) | Δv [m/s] | drag Δv [m/s] |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for env_id, flown in runs.items():
        for name, r in flown.items():
            in_band = float(np.sum(np.abs(r["error"]) <= float(r["band"]))) / float(r["steps"])  # type: ignore[arg-type]
            lines.append(f"| {env_id} | {name} | {float(r['return']):.1f} | {100 * in_band:.1f} % "  # type: ignore[arg-type]
                         f"| {float(r['dv'][-1]):.3f} | {float(r['drag'][-1]):.3f} |")  # type: ignore[index]  # fmt: skip
    publish(out, "station_keeping", fig, lines)
    return {"feedback_return": float(ideal["feedback"]["return"])}  # type: ignore[arg-type]


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
