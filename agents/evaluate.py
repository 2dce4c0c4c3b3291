"""Evaluate policies side by side on the same pinned OrbitKeep-v0 scenarios.

    python agents/evaluate.py --policy deadband --policy feedback --policy agents/pretrained --out eval/

`--policy` is repeatable: `noop`, `deadband`, `feedback`, a training run folder
(model.zip + vecnormalize.pkl) or a model.zip (with vecnormalize.pkl beside
it). Episode k of every policy starts from the scenario of seed `--seed` + k
(solar activity, sma offset, phase, eccentricity: the env's own draws), so
all policies face the same orbits. Writes DIR/metrics.json, DIR/metrics.md
(the table) and DIR/<policy>.png (tracked error against the band, thrust
profile, cumulative delta-v against drag delta-v). Trained models run with
their normalisation statistics frozen. Inputs are checked before anything is
written; a bad one exits with status 2 and leaves --out untouched.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from orbit_gym.controllers import CONTROLLERS
from orbit_gym.envs import OrbitKeepVectorEnv


class InputError(Exception):
    """A bad --policy (or other input): reported without a traceback, exit status 2."""


@dataclass
class Policy:
    name: str
    predictor: Any
    normalizer: Any = None  # a frozen VecNormalize for trained models

    def act(self, obs: np.ndarray) -> np.ndarray:
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        action, _ = self.predictor.predict(obs, deterministic=True)
        return np.asarray(action, dtype=np.float32)


def load_policy(spec: str, n_envs: int, env_kwargs: dict[str, Any]) -> Policy:
    """A controller by name, or a trained PPO model from a run folder or a model.zip."""
    if spec in CONTROLLERS:
        return Policy(spec, CONTROLLERS[spec]())
    path = Path(spec)
    if path.is_dir():
        model_file, folder = path / "model.zip", path
    elif path.suffix == ".zip" or path.exists():
        model_file, folder = path, path.parent
    else:
        names = ", ".join(CONTROLLERS)
        raise InputError(f"--policy {spec!r}: not a controller ({names}), a run folder or a model.zip")
    if not model_file.is_file():
        raise InputError(f"--policy {spec!r}: model file {model_file} not found")
    stats = folder / "vecnormalize.pkl"
    if not stats.is_file():
        raise InputError(f"--policy {spec!r}: {stats} not found (a trained model needs its normalisation statistics)")
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from orbit_gym.sb3 import OrbitKeepSB3VecEnv

    try:
        model = PPO.load(str(model_file), device="cpu")
    except Exception as exc:  # zipfile.BadZipFile, pickle errors, ...: all mean the same to the user
        raise InputError(f"--policy {spec!r}: cannot load model {model_file}: {exc}") from None
    try:
        normalizer = VecNormalize.load(str(stats), OrbitKeepSB3VecEnv(n_envs, **env_kwargs))
    except Exception as exc:
        raise InputError(f"--policy {spec!r}: cannot load {stats}: {exc}") from None
    normalizer.training = False
    normalizer.norm_reward = False
    name = folder.name if path.is_dir() or model_file.name == "model.zip" else model_file.stem
    return Policy(name, model, normalizer)


def run_episodes(policy: Policy, episodes: int, seed: int, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """One episode per sub-env of a vector env; sub-env k starts from the scenario of seed + k."""
    env = OrbitKeepVectorEnv(episodes, **env_kwargs)
    steps = env.max_episode_steps
    obs, info = env.reset(seed=seed)
    scenario = {"density_scale": info["density_scale"].tolist(), "initial_sma_error_m": info["sma_error_m"].tolist()}
    alive = np.ones(episodes, dtype=bool)
    returns = np.zeros(episodes)
    errors = np.full((steps, episodes), np.nan)
    thrust = np.zeros((steps, episodes, 3))
    dv = np.full((steps, episodes), np.nan)
    drag_dv = np.full((steps, episodes), np.nan)
    propellant0 = info["propellant_kg"].copy()
    propellant = propellant0.copy()
    ended_early = np.zeros(episodes, dtype=bool)
    ran = steps
    for t in range(steps):
        obs, rewards, terminated, truncated, info = env.step(policy.act(obs))
        returns += np.where(alive, rewards, 0.0)
        errors[t] = np.where(alive, info["sma_error_m"], np.nan)
        thrust[t] = np.where(alive[:, None], obs[:, 7:10], 0.0)
        dv[t] = np.where(alive, info["delta_v_mps"], np.nan)
        drag_dv[t] = np.where(alive, info["drag_delta_v_mps"], np.nan)
        propellant = np.where(alive, info["propellant_kg"], propellant)
        ended_early |= alive & terminated
        alive &= ~(terminated | truncated)
        if not alive.any():
            ran = t + 1
            break
    spent = np.nanmax(dv, axis=0)
    taken = np.nanmax(drag_dv, axis=0)
    in_band = np.nansum(np.abs(errors) <= env.config.band_m, axis=0) / steps  # steps after an early end count as out
    with np.errstate(divide="ignore", invalid="ignore"):
        efficiency = np.where(spent > 0, taken / spent, np.nan)
    per_episode = {
        "seed": [seed + k for k in range(episodes)],
        **scenario,
        "return": returns.tolist(),
        "time_in_band": in_band.tolist(),
        "rms_sma_error_m": np.sqrt(np.nanmean(errors**2, axis=0)).tolist(),
        "max_abs_sma_error_m": np.nanmax(np.abs(errors), axis=0).tolist(),
        "delta_v_mps": spent.tolist(),
        "drag_delta_v_mps": taken.tolist(),
        "delta_v_efficiency": [None if math.isnan(x) else x for x in efficiency.tolist()],
        "propellant_used_kg": (propellant0 - propellant).tolist(),
        "ended_early": ended_early.tolist(),
    }
    summary = {
        "return_mean": float(returns.mean()),
        "return_std": float(returns.std()),
        "time_in_band": float(in_band.mean()),
        "rms_sma_error_m": float(np.mean(per_episode["rms_sma_error_m"])),
        "max_abs_sma_error_m": float(np.max(per_episode["max_abs_sma_error_m"])),
        "delta_v_mps": float(spent.mean()),
        "drag_delta_v_mps": float(taken.mean()),
        "delta_v_efficiency": None if spent.sum() == 0 else float(taken.sum() / spent.sum()),
        "propellant_used_kg": float(np.mean(per_episode["propellant_used_kg"])),
        "episodes_ended_early": int(ended_early.sum()),
    }
    series = {
        "errors": errors[:ran],
        "thrust": thrust[:ran],
        "dv": dv[:ran],
        "drag_dv": drag_dv[:ran],
        "dt": env.config.decision_interval_s,
    }
    return {"summary": summary, "episodes": per_episode, "series": series, "band_m": env.config.band_m}


def markdown_table(results: dict[str, dict[str, Any]], episodes: int, seed: int) -> str:
    head = (
        f"Evaluation over {episodes} episodes (seeds {seed}..{seed + episodes - 1}, "
        "the same scenarios for every policy)\n\n"
        "| policy | return (mean ± std) | time in band | RMS sma error [m] | max abs sma error [m] | Δv spent [m/s] "
        "| drag Δv [m/s] | Δv efficiency | propellant used [kg] | ended early |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for name, r in results.items():
        s = r["summary"]
        eff = "—" if s["delta_v_efficiency"] is None else f"{s['delta_v_efficiency']:.3f}"
        rows.append(
            f"| {name} | {s['return_mean']:.1f} ± {s['return_std']:.1f} | {100 * s['time_in_band']:.2f} % "
            f"| {s['rms_sma_error_m']:.1f} | {s['max_abs_sma_error_m']:.1f} | {s['delta_v_mps']:.3f} "
            f"| {s['drag_delta_v_mps']:.3f} | {eff} | {s['propellant_used_kg']:.4f} | {s['episodes_ended_early']} |"
        )
    return head + "\n".join(rows) + "\n"


def plot(name: str, result: dict[str, Any], path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    series, band = result["series"], result["band_m"]
    days = np.arange(1, series["errors"].shape[0] + 1) * series["dt"] / 86400.0
    fig = Figure(figsize=(13, 3.6), dpi=90)
    FigureCanvasAgg(fig)
    ax_err, ax_thrust, ax_dv = fig.subplots(1, 3)
    ax_err.axhspan(-band, band, color="tab:green", alpha=0.15, label="band")
    ax_err.plot(days, series["errors"], lw=0.6)
    ax_err.set(title=f"{name}: tracked sma error [m]", xlabel="time [days]")
    ax_thrust.plot(days, series["thrust"][:, 0, 1], lw=0.6, label="along-track")
    ax_thrust.plot(days, np.linalg.norm(series["thrust"][:, 0], axis=1), lw=0.6, ls="--", label="|thrust|")
    ax_thrust.set(title="thrust, episode 0 [fraction of max]", xlabel="time [days]")
    ax_thrust.legend(fontsize=8)
    ax_dv.plot(days, np.nanmean(series["dv"], axis=1), label="thrust Δv (mean)")
    ax_dv.plot(days, np.nanmean(series["drag_dv"], axis=1), ls="--", label="drag Δv (mean)")
    ax_dv.set(title="cumulative Δv [m/s]", xlabel="time [days]")
    ax_dv.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--policy", action="append", required=True, help="noop | deadband | feedback | RUN_DIR | MODEL.zip")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=1000, help="episode k uses seed + k")
    p.add_argument("--out", type=Path, default=Path("eval"))
    p.add_argument("--env-kwargs", type=json.loads, default={}, help="JSON scenario kwargs")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        if args.episodes < 1:
            raise InputError(f"--episodes: must be >= 1 (got {args.episodes})")
        policies = [load_policy(spec, args.episodes, args.env_kwargs) for spec in args.policy]
        names = [p.name for p in policies]
        if len(set(names)) != len(names):
            raise InputError(f"--policy: two policies share a name ({names}); rename a run folder")
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    import torch

    torch.set_num_threads(1)
    results = {p.name: run_episodes(p, args.episodes, args.seed, args.env_kwargs) for p in policies}
    report = {
        "episodes": args.episodes,
        "seed": args.seed,
        "env_kwargs": args.env_kwargs,
        "policies": {
            n: {"spec": s, **r["summary"], "per_episode": r["episodes"]}
            for (n, r), s in zip(results.items(), args.policy, strict=True)
        },
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".eval-", dir=args.out.parent))
    try:
        (staging / "metrics.json").write_text(json.dumps(report, indent=2))
        (staging / "metrics.md").write_text(markdown_table(results, args.episodes, args.seed))
        for name, r in results.items():
            plot(name, r, staging / f"{name}.png")
        args.out.mkdir(exist_ok=True)
        for f in staging.iterdir():
            os.replace(f, args.out / f.name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print((args.out / "metrics.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
