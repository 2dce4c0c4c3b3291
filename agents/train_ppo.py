"""Train PPO on OrbitKeep-v0 through the native vector env (Stable-Baselines3).

    python agents/train_ppo.py --out runs/ppo --seed 0

Hyperparameters come from agents/hyperparams/ppo.yml (keyed by env id, in
rl-baselines3-zoo's format) and can be overridden on the command line. The
run folder holds what reproduces and reloads the run: model.zip,
vecnormalize.pkl, config.yml, command.txt, evaluations.npz (EvalCallback),
best_model.zip, checkpoints/ and TensorBoard logs (tb/). Ctrl-C saves
model.zip and vecnormalize.pkl; `--resume` continues a run folder.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

import yaml

ENV_ID = "OrbitKeep-v0"
HYPERPARAMS = Path(__file__).resolve().parent / "hyperparams" / "ppo.yml"
PPO_KEYS = (
    "n_steps",
    "batch_size",
    "n_epochs",
    "gamma",
    "gae_lambda",
    "learning_rate",
    "clip_range",
    "ent_coef",
    "vf_coef",
    "max_grad_norm",
    "policy_kwargs",
)


def load_hyperparams(path: Path, env_id: str = ENV_ID) -> dict[str, Any]:
    with open(path) as f:
        table = yaml.safe_load(f)
    if not isinstance(table, dict) or env_id not in table:
        raise SystemExit(f"error: {path} has no entry for {env_id!r}")
    return dict(table[env_id])


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("runs/ppo"), help="run folder (created)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--total-timesteps", type=int, help="override n_timesteps")
    p.add_argument("--n-envs", type=int, help="override n_envs")
    p.add_argument("--env-kwargs", type=json.loads, default={}, help="JSON, e.g. '{\"band_m\": 300}'")
    p.add_argument("--hyperparams", type=Path, default=HYPERPARAMS)
    p.add_argument("--eval-freq", type=int, default=100_000, help="timesteps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=8)
    p.add_argument("--checkpoint-freq", type=int, default=200_000, help="timesteps between checkpoints")
    p.add_argument("--torch-threads", type=int, default=1, help="1 is fastest for small MLPs on 2 cores")
    p.add_argument("--resume", action="store_true", help="continue the run in --out")
    p.add_argument("--no-progress-bar", action="store_true")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    from orbit_gym.sb3 import make_sb3_vec_env

    torch.set_num_threads(args.torch_threads)
    out: Path = args.out
    if args.resume:
        if not (out / "config.yml").is_file():
            raise SystemExit(f"error: --resume: {out / 'config.yml'} not found (not a run folder)")
        config = yaml.safe_load((out / "config.yml").read_text())
    else:
        if (out / "model.zip").exists():
            raise SystemExit(f"error: {out} already holds a run; pass --resume or another --out")
        hp = load_hyperparams(args.hyperparams)
        if args.total_timesteps is not None:
            hp["n_timesteps"] = args.total_timesteps
        if args.n_envs is not None:
            hp["n_envs"] = args.n_envs
        config = {"env_id": ENV_ID, "seed": args.seed, "env_kwargs": args.env_kwargs, "hyperparams": hp}
    hp = config["hyperparams"]
    env_kwargs = config["env_kwargs"]
    seed = int(config["seed"])
    out.mkdir(parents=True, exist_ok=True)

    train_env = make_sb3_vec_env(int(hp["n_envs"]), seed=seed, **env_kwargs)
    eval_env = make_sb3_vec_env(min(args.eval_episodes, 8), seed=seed + 10_000, **env_kwargs)
    if hp.get("normalize", False):
        if args.resume and (out / "vecnormalize.pkl").is_file():
            train_env = VecNormalize.load(str(out / "vecnormalize.pkl"), train_env)
        else:
            train_env = VecNormalize(train_env, gamma=float(hp["gamma"]))
        eval_env = VecNormalize(eval_env, training=False, norm_reward=False)

    if args.resume:
        model = PPO.load(str(out / "model.zip"), env=train_env, device="cpu", tensorboard_log=str(out / "tb"))
    else:
        (out / "config.yml").write_text(yaml.safe_dump(config, sort_keys=False))
        ppo_kwargs = {k: hp[k] for k in PPO_KEYS if k in hp}
        model = PPO(
            hp.get("policy", "MlpPolicy"),
            train_env,
            seed=seed,
            device="cpu",
            tensorboard_log=str(out / "tb"),
            verbose=0,
            **ppo_kwargs,
        )
    with open(out / "command.txt", "a") as f:
        f.write(shlex.join([sys.executable, *sys.argv]) + "\n")

    n_envs = int(hp["n_envs"])
    callbacks = CallbackList(
        [
            EvalCallback(
                eval_env,
                n_eval_episodes=args.eval_episodes,
                eval_freq=max(1, args.eval_freq // n_envs),
                best_model_save_path=str(out),
                log_path=str(out),
                deterministic=True,
                verbose=0,
            ),
            CheckpointCallback(
                save_freq=max(1, args.checkpoint_freq // n_envs),
                save_path=str(out / "checkpoints"),
                name_prefix="ppo",
                save_vecnormalize=True,
            ),
        ]
    )
    remaining = int(hp["n_timesteps"]) - (model.num_timesteps if args.resume else 0)
    try:
        if remaining > 0:
            model.learn(
                remaining,
                callback=callbacks,
                progress_bar=not args.no_progress_bar,
                reset_num_timesteps=not args.resume,
                tb_log_name="ppo",
            )
        status = 0
    except KeyboardInterrupt:
        print(f"\ninterrupted at {model.num_timesteps} timesteps; saving to {out} (continue with --resume)")
        status = 130
    model.save(str(out / "model.zip"))
    if isinstance(train_env, VecNormalize):
        train_env.save(str(out / "vecnormalize.pkl"))
    print(f"saved {out / 'model.zip'} after {model.num_timesteps} timesteps")
    return status


if __name__ == "__main__":
    sys.exit(main())
