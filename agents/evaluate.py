"""Evaluate policies side by side on the same pinned scenarios of a task.

    python agents/evaluate.py --policy deadband --policy feedback --policy agents/pretrained/OrbitKeep-v0/ppo/seed0
    python agents/evaluate.py --env SlotKeep-v0 --policy slot_mpc --policy slot_deadband --policy noop

`--env` is the task (default: the one the trained policies were trained on,
else OrbitKeep-v0); a controller must read that task's observation
(`noop`, `deadband`, `feedback`, `kalman_feedback`, `mpc` on the band tasks;
`slot_deadband`, `slot_mpc` and `noop` on SlotKeep-v0; `phase_pd` and
`phase_lp_mpc` on the flock, PhaseDrag-v0, whose policies are controllers
and run folders, evaluated as agents/benchmark.py does: agents/flock.py). `--policy` is
repeatable: a controller, a training run folder (its model.zip; PPO,
RecurrentPPO or SAC, as its config.yml says), or a model file: model.zip,
best_model.zip, a checkpoint
(checkpoints/<algo>_<n>_steps.zip) or an rl_zoo3 run's model. Each model runs
with its own normalisation statistics, frozen (agents/runs.py pairs them:
vecnormalize.pkl, best_vecnormalize.pkl, the checkpoint's own file), or
with the file named after `::` (`--policy MODEL.zip::STATS.pkl`). A run whose
config.yml says `ensemble: K` flies as its snapshot ensemble (agents/ensemble.py:
members/, each member with its own statistics), one with `member_seeds` as the
ensemble of those trainings. An RLlib
run folder (agents/train_rllib.py's: its checkpoint/) or an RLlib checkpoint
folder runs its module's deterministic action (needs the rllib extra).
Load only runs you trust: a model.zip, a VecNormalize .pkl and an RLlib
checkpoint are pickled Python, which runs code as it loads.

Each trained policy is evaluated in the env it was trained for (the env
kwargs in its run's config.yml); the controllers in that env too when all
trained policies agree. `--env-kwargs` overrides the env of every policy, and
the output says which trained policy it changes. Episode k of every policy
starts from the scenario of seed `--seed` + k (solar activity, sma offset,
phase, eccentricity: the env's own draws), so policies in the same env face
the same orbits. Writes DIR/metrics.json, DIR/metrics.md (the table) and
DIR/<policy>.png (tracked error against the band, thrust profile,
cumulative delta-v against drag delta-v), replacing the files of an earlier
evaluation in DIR. Inputs are checked before anything runs; a bad one exits
with status 2, one line, and leaves --out untouched.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import ensemble
import numpy as np
from runs import (
    CHECKPOINTS,
    CONFIG,
    ENTRANTS,
    MODEL,
    RLLIB_CHECKPOINT,
    Parser,
    UserError,
    algo_class,
    check_env_kwargs,
    env_kwargs_arg,
    positive,
    run_config,
    stats_for,
)

from orbit_gym import ENV_IDS, FLOCK_IDS
from orbit_gym.controllers import CONTROLLERS
from orbit_gym.envs import vector_env_class


@dataclass
class Policy:
    name: str
    predictor: Any
    normalizer: Any = None  # a frozen VecNormalize for trained models
    env_kwargs: dict[str, Any] | None = None  # the env it was trained for (None: a controller)
    env_id: str | None = None  # the task it was trained for (None: a controller)

    wrappers: list[dict[str, Any]] | None = None  # its run's orbit_gym.wrappers (None: none)
    uses: list[str] | None = None  # what it uses beyond the observation (config.yml's `uses`)

    state: Any = None  # a stateful controller's memory (SB3's `state` of predict)
    starts: Any = None  # which episodes start at this call (SB3's `episode_start`)
    augment: Any = None  # the wrappers' augmenter of the current episodes

    def act(self, obs: np.ndarray) -> np.ndarray:
        starts = self.starts
        if self.augment is not None:
            obs = self.augment.step(obs, starts)
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        action, self.state = self.predictor.predict(obs, state=self.state, episode_start=starts, deterministic=True)
        self.starts = np.zeros(len(obs), dtype=bool)
        action = np.asarray(action, dtype=np.float32)
        return action if self.augment is None else self.augment.action(action)

    def begin(self, n: int, env: Any = None) -> None:
        """A new set of `n` episodes (in `env`, a vector env or a single one): the memory starts afresh."""
        self.state = None
        self.starts = np.ones(n, dtype=bool)
        if self.wrappers:
            from orbit_gym.wrappers import augmenter

            space = getattr(env, "single_observation_space", None) or env.observation_space
            self.augment = augmenter(self.wrappers, space, str(self.env_id))


def load_policy(spec: str, n_envs: int, override: dict[str, Any] | None, notes: list[str]) -> Policy:
    """A controller by name, or a trained model (run folder or model file; PPO, RecurrentPPO or SAC, as its
    config.yml says) with its own statistics."""
    if spec in CONTROLLERS:
        return Policy(spec, CONTROLLERS[spec]())
    spec_model, _, spec_stats = spec.partition("::")  # MODEL.zip::STATS.pkl names the statistics explicitly
    path = Path(spec_model)
    checkpoint = rllib_checkpoint(path)
    if checkpoint is not None:
        return load_rllib_policy(spec, path, checkpoint, override, notes)
    if path.is_dir():
        model_file = path / MODEL
    elif path.suffix == ".zip" or path.exists():
        model_file = path
    else:
        names = ", ".join(CONTROLLERS)
        raise UserError(f"--policy {spec!r}: not a controller ({names}), a run folder or a model .zip")
    if not model_file.is_file():
        raise UserError(f"--policy {spec!r}: model file {model_file} not found")
    stats = Path(spec_stats) if spec_stats else stats_for(model_file)
    if not stats.is_file():
        raise UserError(f"--policy {spec!r}: {stats} not found (a trained model needs its normalisation statistics)")
    if stats.name == "vecnormalize.pkl" and model_file.name == "best_model.zip":
        notes.append(f"{spec}: rl_zoo3 keeps only the final statistics; {model_file} runs with {stats}")
    config = run_config(model_file)
    env_id, env_kwargs = trained_env(spec, config, override, notes)
    from orbit_gym.sb3 import OrbitKeepSB3VecEnv

    algo = "ppo" if config is None else str(config.get("algo", "ppo"))
    try:
        model = algo_class(algo).load(str(model_file), device="cpu")
    except Exception as exc:  # zipfile.BadZipFile, pickle errors, ...: all mean the same to the user
        raise UserError(f"--policy {spec!r}: cannot load model {model_file}: {exc}") from None
    wrappers = [] if config is None else list(config.get("wrappers") or [])
    try:
        venv = OrbitKeepSB3VecEnv(n_envs, env_id=env_id, wrappers=wrappers, **env_kwargs)
        normalizer = frozen_stats(stats, venv)
    except Exception as exc:
        raise UserError(f"--policy {spec!r}: cannot load {stats}: {exc}") from None
    if model.action_space.shape != venv.action_space.shape:  # a model file away from its run's config.yml
        raise UserError(
            f"--policy {spec!r}: the model acts in {model.action_space.shape}, the env (wrappers {wrappers}) in "
            f"{venv.action_space.shape}: put its run's {CONFIG} (which names its wrappers) beside it"
        )
    if normalizer.obs_rms.mean.shape != model.observation_space.shape:
        raise UserError(f"--policy {spec!r}: {stats} holds statistics of another observation space")
    name = path.name if path.is_dir() else (model_file.parent.name if model_file.name == MODEL else model_file.stem)
    if re.fullmatch(r"seed\d+", name):  # the shipped layout, <env id>/<entrant>/seed<k>/: say which entrant
        entrant = model_file.parent.parent.name
        name = f"{entrant if entrant in ENTRANTS else algo}-{name}"
    uses = None if config is None else list(config.get("uses") or [])
    if config is not None and (config.get("ensemble") or config.get("member_seeds")) and model_file.name == MODEL:
        if not (model_file.parent / ensemble.MEMBERS).is_dir():
            notes.append(f"{spec}: no {ensemble.MEMBERS}/ (the run did not finish): its final model alone")
        else:
            predictor = ensemble.load(
                model_file.parent, algo, lambda: algo_class(algo).load(str(model_file), device="cpu"),
                model, normalizer, lambda path: frozen_stats(path, venv), config.get("member_seeds"),
            )  # fmt: skip
            return Policy(name, predictor, None, env_kwargs, env_id, wrappers, uses)
    return Policy(name, model, normalizer, env_kwargs, env_id, wrappers, uses)


def frozen_stats(path: Path, venv: Any) -> Any:
    """The VecNormalize statistics in `path` over `venv`, frozen (no update, no reward scaling)."""
    from stable_baselines3.common.vec_env import VecNormalize

    stats = VecNormalize.load(str(path), venv)
    stats.training, stats.norm_reward = False, False
    return stats


def rllib_checkpoint(path: Path) -> Path | None:
    """The RLlib checkpoint of `path` (an RLlib run folder: its checkpoint/; or a checkpoint folder), or None."""
    if (path / "rllib_checkpoint.json").is_file():
        return path
    config = run_config(path / CONFIG) if (path / CONFIG).is_file() else None
    if config is not None and config.get("framework") == "rllib":
        return path / RLLIB_CHECKPOINT
    return None


def trained_env(
    spec: str, config: dict[str, Any] | None, override: dict[str, Any] | None, notes: list[str]
) -> tuple[str, dict[str, Any]]:
    """(env id, env kwargs) a trained run flies in: its config.yml's, or `override` (--env-kwargs); the notes
    say when there is no config or the override changes the env."""
    trained = {} if config is None else dict(config["env_kwargs"])
    env_id = "OrbitKeep-v0" if config is None else str(config.get("env_id", "OrbitKeep-v0"))
    if config is None:
        notes.append(f"{spec}: no config.yml beside it; assuming it was trained in the default env")
    if override is not None and override != trained:
        notes.append(f"{spec}: trained with env kwargs {trained}, evaluated with {override} (--env-kwargs)")
    return env_id, trained if override is None else override


def load_rllib_policy(
    spec: str, path: Path, checkpoint: Path, override: dict[str, Any] | None, notes: list[str]
) -> Policy:
    """An RLlib run (`path`) or checkpoint (train_rllib.py's; `checkpoint`, from `rllib_checkpoint`) as a frozen
    policy, in the env its run was trained for."""
    try:
        from orbit_gym.rllib import RLlibPolicy
    except ImportError:
        raise UserError(f'--policy {spec!r}: an RLlib checkpoint needs Ray RLlib: pip install -e ".[rllib]"') from None
    if not (checkpoint / "rllib_checkpoint.json").is_file():
        raise UserError(f"--policy {spec!r}: {checkpoint} is not a finished RLlib checkpoint")
    config = run_config(checkpoint)
    env_id, env_kwargs = trained_env(spec, config, override, notes)
    try:
        predictor = RLlibPolicy.load(checkpoint)
    except Exception as exc:  # a damaged or foreign checkpoint: all mean the same to the user
        raise UserError(f"--policy {spec!r}: cannot load RLlib checkpoint {checkpoint}: {exc}") from None
    if checkpoint != path:  # a run folder
        name = path.name
    elif checkpoint.parent.name == CHECKPOINTS:  # run/checkpoints/iter_<n>
        name = f"{checkpoint.parent.parent.name}-{checkpoint.name}"
    else:  # run/checkpoint, or a checkpoint folder anywhere
        name = checkpoint.parent.name if checkpoint.name == RLLIB_CHECKPOINT else checkpoint.name
    if re.fullmatch(r"seed\d+", name):
        name = f"rllib_{'ppo' if config is None else config['algo']}-{name}"
    return Policy(name, predictor, None, env_kwargs, env_id)


def choose_env(given: str | None, policies: list[Policy]) -> str:
    """The task of the evaluation: `--env`, else the trained policies' own, else OrbitKeep-v0; UserError when a
    policy cannot run on it."""
    trained = sorted({p.env_id for p in policies if p.env_id is not None})
    if given is None and len(trained) > 1:
        raise UserError(f"--env: the trained policies come from different tasks ({', '.join(trained)}); pick one")
    env_id = given or (trained[0] if trained else "OrbitKeep-v0")
    for p in policies:
        if p.env_id is None and env_id not in p.predictor.tasks:
            raise UserError(f"--policy {p.name}: reads the observation of {', '.join(p.predictor.tasks)}, not {env_id}")
        if p.env_id is not None and p.env_id != env_id:
            raise UserError(f"--policy {p.name}: trained on {p.env_id}, not {env_id} (another observation)")
    return env_id


def _daily(step_rewards: np.ndarray, per_day: int) -> np.ndarray:
    """(episodes, days): the rewards of each UTC day of the episodes (episodes start at UTC midnight)."""
    steps, episodes = step_rewards.shape
    days = -(-steps // max(per_day, 1))
    padded = np.zeros((days * max(per_day, 1), episodes))
    padded[:steps] = step_rewards
    return padded.reshape(days, -1, episodes).sum(axis=1).T


def run_episodes(
    policy: Policy,
    episodes: int,
    seed: int,
    env_kwargs: dict[str, Any],
    env_id: str = "OrbitKeep-v0",
    options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """One episode per sub-env of a vector env; sub-env k starts from the scenario of seed + k (`options` pin
    scenario values of every episode, e.g. a start date)."""
    env = vector_env_class(env_id)(episodes, **env_kwargs)
    steps = env.max_episode_steps
    obs, info = env.reset(seed=seed, options=options)
    policy.begin(episodes, env)
    slot_task = "slot_error_m" in info
    last = slice(9, 12) if slot_task else slice(7, 10)  # the last applied thrust's entries
    slot_errors = np.full((steps, episodes), np.nan)
    rewards_sum = {k: np.zeros(episodes) for k in env.task.reward_keys}
    scenario = {"density_scale": info["density_scale"].tolist(), "initial_sma_error_m": info["sma_error_m"].tolist()}
    alive = np.ones(episodes, dtype=bool)
    returns = np.zeros(episodes)
    errors = np.full((steps, episodes), np.nan)
    thrust = np.full((steps, episodes, 3), np.nan)
    dv = np.full((steps, episodes), np.nan)
    drag_dv = np.full((steps, episodes), np.nan)
    density_sum = np.zeros(episodes)
    propellant0 = info["propellant_kg"].copy()
    propellant = propellant0.copy()
    ended_early = np.zeros(episodes, dtype=bool)
    step_rewards = np.zeros((steps, episodes))
    start_s = env.episode_epochs
    ran = steps
    for t in range(steps):
        obs, rewards, terminated, truncated, info = env.step(policy.act(obs))
        step_rewards[t] = np.where(alive, rewards, 0.0)
        returns += step_rewards[t]
        errors[t] = np.where(alive, info["sma_error_m"], np.nan)
        if slot_task:
            slot_errors[t] = np.where(alive, info["slot_error_m"], np.nan)
        for k, total in rewards_sum.items():
            total += np.where(alive, info[k], 0.0)
        thrust[t] = np.where(alive[:, None], obs[:, last], np.nan)  # an ended episode's line stops
        dv[t] = np.where(alive, info["delta_v_mps"], np.nan)
        drag_dv[t] = np.where(alive, info["drag_delta_v_mps"], np.nan)
        propellant = np.where(alive, info["propellant_kg"], propellant)
        if "density_kg_m3" in info:
            density_sum += np.where(alive, info["density_kg_m3"], 0.0)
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
    # the physical optimum: in band (window) every step, centred, giving back exactly drag's delta-v
    cfg = env.config
    dv_scale = cfg.max_thrust_n / cfg.wet_mass_kg * cfg.decision_interval_s
    bound = steps * cfg.reward_in_band - cfg.reward_propellant * taken / dv_scale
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
        "return_bound": bound.tolist(),
        "steps": np.sum(~np.isnan(errors), axis=0).tolist(),
        "start_s": start_s.tolist(),
        "daily_return": _daily(step_rewards, round(86400.0 / cfg.decision_interval_s)).tolist(),
        **{f"sum_{k}": v.tolist() for k, v in rewards_sum.items()},
    }
    if "density_kg_m3" in info:
        per_episode["mean_density_kg_m3"] = (density_sum / np.maximum(per_episode["steps"], 1)).tolist()
    if slot_task:
        window = env.config.window_m  # type: ignore[attr-defined]
        per_episode["time_in_window"] = (np.nansum(np.abs(slot_errors) <= window, axis=0) / steps).tolist()
        per_episode["rms_slot_error_m"] = np.sqrt(np.nanmean(slot_errors**2, axis=0)).tolist()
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
        "return_bound_mean": float(bound.mean()),
    }
    if slot_task:
        summary["time_in_window"] = float(np.mean(per_episode["time_in_window"]))
        summary["rms_slot_error_m"] = float(np.mean(per_episode["rms_slot_error_m"]))
    series = {
        "errors": errors[:ran],
        "thrust": thrust[:ran],
        "dv": dv[:ran],
        "drag_dv": drag_dv[:ran],
        "dt": env.config.decision_interval_s,
    }
    box = env.config.box_multiple * env.config.band_m
    return {
        "summary": summary,
        "episodes": per_episode,
        "series": series,
        "band_m": env.config.band_m,
        "box_m": box,
        "max_steps": steps,
    }


def markdown_table(results: dict[str, dict[str, Any]], episodes: int, seed: int) -> str:
    head = (
        f"Evaluation over {episodes} episodes (seeds {seed}..{seed + episodes - 1}, "
        "the same scenarios for every policy)\n\n"
        "| policy | return (mean ± std) | time in band | RMS sma error [m] | max abs sma error [m] | Δv spent [m/s] "
        "| drag Δv [m/s] | Δv efficiency | propellant used [kg] | ended early |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    slot = all("time_in_window" in r["summary"] for r in results.values())
    if slot:  # SlotKeep-v0: the window is the task, the sma band its inner limit
        head = head.replace("| time in band |", "| time in window | RMS slot error [m] | time in band |", 1)
        head = head.replace("|---|---|---|", "|---|---|---|---|---|", 1)
    rows = []
    for name, r in results.items():
        s = r["summary"]
        eff, window = table_cells(s, slot)
        rows.append(
            f"| {name} | {s['return_mean']:.1f} ± {s['return_std']:.1f} | {window}{100 * s['time_in_band']:.2f} % "
            f"| {s['rms_sma_error_m']:.1f} | {s['max_abs_sma_error_m']:.1f} | {s['delta_v_mps']:.3f} "
            f"| {s['drag_delta_v_mps']:.3f} | {eff} | {s['propellant_used_kg']:.4f} | {s['episodes_ended_early']} |"
        )
    return head + "\n".join(rows) + "\n"


def table_cells(s: dict[str, Any], slot: bool) -> tuple[str, str]:
    """The efficiency cell ("—" without thrust) and the slot cells (time in window, RMS slot error) of a row."""
    eff = "—" if s["delta_v_efficiency"] is None else f"{s['delta_v_efficiency']:.3f}"
    window = f"{100 * s['time_in_window']:.2f} % | {s['rms_slot_error_m']:.0f} | " if slot else ""
    return eff, window


def plot(name: str, result: dict[str, Any], path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    series, band = result["series"], result["band_m"]
    days = np.arange(1, series["errors"].shape[0] + 1) * series["dt"] / 86400.0
    fig = Figure(figsize=(13, 3.6), dpi=90)
    FigureCanvasAgg(fig)
    ax_err, ax_thrust, ax_dv = fig.subplots(1, 3)
    ax_err.axhspan(-band, band, color="tab:green", alpha=0.15, label="band")
    for y, label in ((-result["box_m"], "termination"), (result["box_m"], None)):
        ax_err.axhline(y, color="tab:red", lw=0.8, ls="--", label=label)
    ax_err.plot(days, series["errors"], lw=0.6)
    ax_err.set(title=f"{name}: tracked sma error [m]", xlabel="time [days]")
    ax_err.legend(fontsize=8, loc="lower left")
    ax_thrust.plot(days, series["thrust"][:, 0, 1], lw=0.6, label="along-track")
    ax_thrust.plot(days, np.linalg.norm(series["thrust"][:, 0], axis=1), lw=0.6, ls="--", label="|thrust|")
    ax_thrust.set(title="thrust, episode 0 [fraction of max]", xlabel="time [days]")
    ax_thrust.legend(fontsize=8)
    # an ended episode keeps its final delta-v in the mean (averaging only the survivors would make it fall)
    ax_dv.plot(days, np.mean(_held(series["dv"]), axis=1), label="thrust Δv (mean)")
    ax_dv.plot(days, np.mean(_held(series["drag_dv"]), axis=1), ls="--", label="drag Δv (mean)")
    ended = int(np.isnan(series["dv"][-1]).sum())
    ax_dv.set(title="cumulative Δv [m/s]", xlabel="time [days]")
    ax_dv.legend(fontsize=8, title=f"{ended} ended: held at their last value" if ended else None, title_fontsize=7)
    fig.tight_layout()
    fig.savefig(path)


def record_video(
    policy: Policy, seed: int, env_kwargs: dict[str, Any], steps: int, path: Path, env_id: str = "OrbitKeep-v0"
) -> int:
    """An mp4 of one episode of at most `steps` (the scenario of `seed`, as in the evaluation) at 30 frames a
    second; returns its frame count."""
    from moviepy.video.io.ImageSequenceClip import ImageSequenceClip

    from orbit_gym.envs import env_class

    env = env_class(env_id)(render_mode="rgb_array", **env_kwargs)
    obs, _ = env.reset(seed=seed)
    policy.begin(1, env)
    frames = [env.render()]
    for _ in range(steps):
        obs, _, terminated, _, _ = env.step(policy.act(obs[None])[0])
        frames.append(env.render())
        if terminated:
            break
    env.close()
    ImageSequenceClip(frames, fps=30).write_videofile(str(path), logger=None)
    return len(frames)


def _held(x: np.ndarray) -> np.ndarray:
    """Columns of a (time, episode) series carried forward past their last value (NaN after an episode ended)."""
    out = x.copy()
    for t in range(1, out.shape[0]):
        gap = np.isnan(out[t])
        out[t, gap] = out[t - 1, gap]
    return np.nan_to_num(out)


def parse_args(argv: list[str] | None) -> Any:
    p = Parser(__doc__)
    p.add_argument(
        "--policy",
        action="append",
        required=True,
        help=f"a controller ({', '.join(CONTROLLERS)}), RUN_DIR, MODEL.zip[::STATS.pkl]",
    )
    p.add_argument("--episodes", type=positive, default=20)
    p.add_argument("--seed", type=int, default=1000, help="episode k uses seed + k")
    p.add_argument("--out", type=Path, default=Path("eval"))
    p.add_argument(
        "--env",
        choices=ENV_IDS + FLOCK_IDS,
        default=None,
        help="task id (default: the trained policies', else OrbitKeep-v0)",
    )
    p.add_argument("--env-kwargs", type=env_kwargs_arg, default=None, help="JSON: the env of every policy")
    p.add_argument(
        "--video",
        type=int,
        action="append",
        default=[],
        metavar="K",
        help="also write <policy>_episode<K>.mp4 of episode K (0-based; repeatable)",
    )
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    notes: list[str] = []
    try:
        if args.out.exists() and not args.out.is_dir():
            raise UserError(f"--out: {args.out} is a file, not a folder")
        for k in args.video:
            if not 0 <= k < args.episodes:
                raise UserError(f"--video: episode {k} is not in 0..{args.episodes - 1} (--episodes {args.episodes})")
        if args.env in FLOCK_IDS or any(flock_run(spec) for spec in args.policy):
            return flock_main(args, notes)
        policies = [load_policy(spec, args.episodes, args.env_kwargs, notes) for spec in args.policy]
        names = [p.name for p in policies]
        if len(set(names)) != len(names):
            raise UserError(f"--policy: two policies share a name ({names}); rename a run folder")
        env_id = choose_env(args.env, policies)
        if args.env_kwargs is not None:
            check_env_kwargs(args.env_kwargs, env_id=env_id)
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    trained = [p.env_kwargs for p in policies if p.env_kwargs is not None]
    shared = args.env_kwargs if args.env_kwargs is not None else (trained[0] if trained else {})
    if args.env_kwargs is None and any(k != trained[0] for k in trained):
        shared = {}
        notes.append("the trained policies come from different envs: controllers run in the default env")
    for p in policies:
        if p.env_kwargs is None:
            p.env_kwargs = shared
    for note in notes:
        print(f"note: {note}")
    import torch

    torch.set_num_threads(1)
    results = {p.name: run_episodes(p, args.episodes, args.seed, p.env_kwargs or {}, env_id) for p in policies}
    envs = {p.name: p.env_kwargs or {} for p in policies}
    report = {
        "env_id": env_id,
        "episodes": args.episodes,
        "seed": args.seed,
        "env_kwargs": args.env_kwargs,
        "policies": {
            p.name: {"spec": s, "env_kwargs": envs[p.name], **results[p.name]["summary"],
                     "per_episode": results[p.name]["episodes"]}
            for p, s in zip(policies, args.policy, strict=True)
        },
        "files": ["metrics.json", "metrics.md", *[f"{n}.png" for n in results]],
    }  # fmt: skip
    table = f"{env_id}: " + markdown_table(results, args.episodes, args.seed)
    if len({json.dumps(e, sort_keys=True) for e in envs.values()}) > 1:
        table += "\nEnvs differ between policies (env kwargs):\n\n" + "".join(
            f"- {n}: {json.dumps(e, sort_keys=True)}\n" for n, e in envs.items()
        )
    elif any(envs.values()):
        table += f"\nEnv kwargs of every policy: {json.dumps(next(iter(envs.values())), sort_keys=True)}\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".eval-", dir=args.out.parent))
    try:
        (staging / "metrics.md").write_text(table)
        for name, r in results.items():
            plot(name, r, staging / f"{name}.png")
        for p in policies:
            for k in sorted(set(args.video)):
                steps = results[p.name]["max_steps"]
                record_video(p, args.seed + k, p.env_kwargs or {}, steps, staging / f"{p.name}_episode{k}.mp4", env_id)
                report["files"].append(f"{p.name}_episode{k}.mp4")
        (staging / "metrics.json").write_text(json.dumps(report, indent=2))
        publish(staging, args.out, "metrics.json")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print((args.out / "metrics.md").read_text())
    return 0


def flock_run(spec: str) -> bool:
    """Whether `spec` is a run folder (or its model) trained on the flock."""
    path = Path(spec.partition("::")[0])
    config = run_config(path / MODEL if path.is_dir() else path) if path.exists() else None
    return config is not None and str(config.get("env_id")) in FLOCK_IDS


def flock_main(args: Any, notes: list[str]) -> int:
    """The flock's evaluation: laws and run folders on the same flocks (agents/flock.py); metrics.json and
    metrics.md (its table, IQM and paired intervals as the benchmark's). Raises UserError on bad input."""
    import flock
    import yaml

    policies: dict[str, list[flock.FlockPolicy]] = {}
    for spec in args.policy:
        path = Path(spec)
        if spec in CONTROLLERS:
            if "PhaseDrag-v0" not in CONTROLLERS[spec].tasks:
                raise UserError(f"--policy {spec}: reads the observation of {', '.join(CONTROLLERS[spec].tasks)}")
            policy = flock.FlockPolicy(spec, CONTROLLERS[spec]())
        elif path.is_dir() and (path / CONFIG).is_file() and flock_run(spec):
            policy = flock.load(path, yaml.safe_load((path / CONFIG).read_text()), notes)
        else:
            raise UserError(
                f"--policy {spec!r}: on PhaseDrag-v0, a controller (phase_pd, phase_lp_mpc) or a run folder"
            )
        if policy.name in policies:
            raise UserError(f"--policy: two policies share the name {policy.name}; rename a run folder")
        policies[policy.name] = [policy]
    if args.video:
        raise UserError("--video: PhaseDrag-v0 has no video; its docs page shows the flock's animation")
    if args.env_kwargs is not None:
        flock.check_kwargs(args.env_kwargs)
    for note in notes:
        print(f"note: {note}")
    import torch

    torch.set_num_threads(1)
    task = flock.evaluate(policies, args.episodes, args.seed, args.env_kwargs or {}, 2000)
    report = {"env_id": "PhaseDrag-v0", "episodes": args.episodes, "seed": args.seed, "env_kwargs": args.env_kwargs,
              **task, "files": ["metrics.json", "metrics.md"]}  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".eval-", dir=args.out.parent))
    try:
        (staging / "metrics.md").write_text(flock.markdown(task, args.episodes, args.seed))
        (staging / "metrics.json").write_text(json.dumps(report, indent=2))
        publish(staging, args.out, "metrics.json")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print((args.out / "metrics.md").read_text())
    return 0


def publish(staging: Path, out: Path, index: str) -> None:
    """Move the staged files into `out`, first removing what an earlier run listed in its `index` json (its
    pictures must not pass for this run's)."""
    out.mkdir(exist_ok=True)
    for stale in _previous_files(out, index):
        (out / stale).unlink(missing_ok=True)
    for f in staging.iterdir():
        os.replace(f, out / f.name)


def _previous_files(out: Path, index: str) -> list[str]:
    """The files an earlier run wrote into `out` (listed under "files" in its `index` json)."""
    try:
        files = json.loads((out / index).read_text()).get("files", [])
    except (OSError, ValueError, AttributeError):
        return []
    return [f for f in files if isinstance(f, str) and "/" not in f and not f.startswith(".")]


if __name__ == "__main__":
    sys.exit(main())
