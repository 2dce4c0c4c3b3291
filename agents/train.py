"""Train PPO, RecurrentPPO or SAC on a task through the native vector env (Stable-Baselines3, sb3-contrib).

    python agents/train.py --algo ppo --env OrbitKeep-v0 --out runs/ppo --seed 0
    python agents/train.py --algo recurrent_ppo --env OrbitKeepRealistic-v0 --out runs/rppo
    python agents/train.py --algo sac --env SlotKeep-v0 --out runs/sac
    python agents/train.py --env PhaseDrag-v0 --hyperparams agents/hyperparams/shared_ppo.yml --out runs/flock

Hyperparameters come from agents/hyperparams/<algo>.yml (keyed by env id, in
rl-baselines3-zoo's format, `lin_<x>` for a linearly falling learning rate or
clip range) and can be overridden on the command line. An entry's `wrappers`
put the policy behind orbit_gym.wrappers; its `demonstrations` start PPO from
a behaviour clone of a classical law (agents/demonstrations.py); its
`ensemble: K` makes the run's policy the mean action of its final model and
the K - 1 checkpoints before it (members/, agents/ensemble.py); its
`ensemble_seeds: S` makes a shipped run the ensemble of S such runs of other
seeds (this command trains one; agents/train_pretrained.py trains all S and
joins them). On the flock
(PhaseDrag-v0, PPO only) an entry's `multiagent` key trains one policy shared
by every satellite on the PettingZoo env (agents/flock.py); its `wrappers`
act on the centralised env (a residual on phase_pd). The run folder holds
what reproduces and reloads the run (agents/runs.py):
config.yml (algorithm, task, seed, env kwargs, hyperparameters, run
settings), model.zip + vecnormalize.pkl, best_model.zip +
best_vecnormalize.pkl, evaluations.npz and learning_curve.png,
checkpoints/<algo>_<n>_steps.zip (each with its own statistics; SAC's replay
buffer is not saved, so a resumed SAC run refills it), command.txt and
TensorBoard logs (tb/: SB3's, and `orbit/` time in band, delta-v, drag
delta-v and efficiency of the last 100 training episodes). Every evaluation
runs the same episodes (seeds from seed + 10,000, one sub-env each), so the
learning curve and the best model compare policies on common episodes, not
on each evaluation's own draw; each prints one line, and the run ends with a
summary.

Evaluation and checkpoint intervals default to a tenth and a fifth of the
budget (at most 100k and 200k steps), so a short run still writes them.
Ctrl-C or SIGTERM saves model.zip and vecnormalize.pkl; `--resume`
continues a run folder (from its newest checkpoint if the run was killed),
taking --total-timesteps, --eval-freq, --eval-episodes and
--checkpoint-freq from the command line when given. Bad input exits with
status 2, one line, and writes nothing.
"""

from __future__ import annotations

import shlex
import signal
import sys
from pathlib import Path
from typing import Any

import demonstrations
import ensemble
import flock
import yaml
from runs import (
    ALGOS,
    BEST_STATS,
    CHECKPOINTS,
    CONFIG,
    MODEL,
    STATS,
    Parser,
    UserError,
    algo_class,
    check_env_kwargs,
    check_kept,
    env_kwargs_arg,
    newest_checkpoint,
    on_sigterm,
    positive,
    stopped,
    stored_run,
)

from orbit_gym import ENV_IDS, FLOCK_IDS

ENV_ID = "OrbitKeep-v0"
"""the default task"""
HYPERPARAMS = Path(__file__).resolve().parent / "hyperparams"
"""one file per algorithm: <algo>.yml"""
_ON_POLICY = (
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
ALGO_KEYS: dict[str, tuple[str, ...]] = {
    "ppo": _ON_POLICY,
    "recurrent_ppo": _ON_POLICY,
    "sac": (
        "learning_rate",
        "buffer_size",
        "learning_starts",
        "batch_size",
        "tau",
        "gamma",
        "train_freq",
        "gradient_steps",
        "ent_coef",
        "target_entropy",
        "use_sde",
        "policy_kwargs",
    ),
}
"""the constructor arguments each algorithm takes from its hyperparameter entry"""
RUN_SETTINGS = ("eval_freq", "eval_episodes", "checkpoint_freq")
"""stored in config.yml["run"]; a resumed run keeps them unless given again"""


def load_hyperparams(path: Path, env_id: str = ENV_ID) -> dict[str, Any]:
    """The entry of `env_id` in the zoo-format file `path` (UserError when it has none)."""
    try:
        table = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise UserError(f"--hyperparams: cannot read {path} ({exc})") from None
    if not isinstance(table, dict) or env_id not in table:
        raise UserError(f"--hyperparams: {path} has no entry for {env_id!r}")
    return dict(table[env_id])


def schedule(value: Any) -> Any:
    """rl-baselines3-zoo's `lin_<x>` (a learning rate or clip range falling linearly from x to 0 over the run)
    as SB3's schedule; any other value as it is."""
    if isinstance(value, str) and value.startswith("lin_"):
        try:
            start = float(value[4:])
        except ValueError:
            raise UserError(f"--hyperparams: {value!r} is not lin_<number>") from None
        from stable_baselines3.common.utils import LinearSchedule

        return LinearSchedule(start, 0.0, 1.0)  # SB3's own class: a saved model unpickles it anywhere
    return value


def parse_args(argv: list[str] | None = None) -> Any:
    p = Parser(__doc__)
    p.add_argument("--algo", choices=ALGOS, default=None, help="algorithm of a new run (default ppo)")
    p.add_argument("--out", type=Path, default=None, help="run folder (created; default runs/<algo>)")
    p.add_argument("--env", choices=ENV_IDS + FLOCK_IDS, default=None, help=f"task id of a new run (default {ENV_ID})")
    p.add_argument("--seed", type=int, default=None, help="seed of a new run (default 0)")
    p.add_argument("--total-timesteps", type=positive, help="override n_timesteps (also when resuming)")
    p.add_argument("--n-envs", type=positive, help="override n_envs (a new run only)")
    p.add_argument("--env-kwargs", type=env_kwargs_arg, default=None, help="JSON, e.g. '{\"band_m\": 300}'")
    p.add_argument(
        "--hyperparams", type=Path, default=None, help="zoo-format file (default agents/hyperparams/<algo>.yml)"
    )
    p.add_argument("--eval-freq", type=positive, help="timesteps between evaluations (default: budget / 10, <= 100k)")
    p.add_argument("--eval-episodes", type=positive, help="episodes per evaluation (default 8)")
    p.add_argument("--checkpoint-freq", type=positive, help="timesteps between checkpoints (default: budget / 5)")
    p.add_argument("--torch-threads", type=positive, default=1, help="1 is fastest for small MLPs on 2 cores")
    p.add_argument("--resume", action="store_true", help="continue the run in --out")
    p.add_argument("--no-progress-bar", action="store_true")
    args = p.parse_args(argv)
    if args.out is None:
        args.out = Path("runs") / (args.algo or "ppo")
    return args


def plan(args: Any) -> tuple[dict[str, Any], Path | None, Path | None, list[str]]:
    """(config, model to resume or None, its statistics or None, notes). Checks every input; writes nothing."""
    out: Path = args.out
    notes: list[str] = []
    stored = stored_run(out, args.resume)
    if stored is not None:
        config = stored
        hp = config["hyperparams"]
        check_kept(
            [
                ("--n-envs", args.n_envs, hp["n_envs"]),
                ("--env-kwargs", args.env_kwargs, config["env_kwargs"]),
                ("--seed", args.seed, config["seed"]),
                ("--env", args.env, config["env_id"]),
                ("--algo", args.algo, config.get("algo", "ppo")),
            ]
        )
        model, stats = out / MODEL, out / STATS
        if not model.is_file():
            newest = newest_checkpoint(out)
            if newest is None:
                raise UserError(f"--resume: {out} holds no {MODEL} and no checkpoint with its statistics")
            model, stats = newest
            notes.append(f"{out / MODEL} not found (the run was stopped without saving): resuming from {model}")
        if hp.get("normalize", False) and not stats.is_file():
            raise UserError(
                f"--resume: {stats} not found; the model needs its normalisation statistics "
                f"(a checkpoint in {out / CHECKPOINTS} has its own)"
            )
        source: tuple[Path | None, Path | None] = (model, stats if hp.get("normalize", False) else None)
    else:
        env_id = ENV_ID if args.env is None else args.env
        algo = "ppo" if args.algo is None else args.algo
        hp = load_hyperparams(args.hyperparams or HYPERPARAMS / f"{algo}.yml", env_id)
        if args.n_envs is not None:
            hp["n_envs"] = args.n_envs
        env_kwargs = {} if args.env_kwargs is None else args.env_kwargs
        config = {"algo": algo, "env_id": env_id, "seed": 0 if args.seed is None else args.seed}
        if flock.is_flock(env_id):
            flock_entry(config, hp, env_kwargs)
            return finish_plan(args, config, hp, (None, None), notes)
        check_env_kwargs(env_kwargs, env_id=env_id)
        config["env_kwargs"] = env_kwargs
        config["wrappers"] = check_wrappers(hp.pop("wrappers", None) or [], env_id)
        if "env_wrapper" in hp:  # rl-baselines3-zoo's key, naming orbit_gym.wrappers' shells
            from orbit_gym.wrappers import specs_from_env_wrapper

            try:
                zoo = specs_from_env_wrapper(hp.pop("env_wrapper"))
            except ValueError as exc:
                raise UserError(f"--hyperparams: {exc}") from None
            config["wrappers"] = check_wrappers(config["wrappers"] + zoo, env_id)
        demos = demonstrations.check(hp.pop("demonstrations", None), env_id, config["wrappers"])
        if demos is not None:
            if algo != "ppo":
                raise UserError(f"--hyperparams: demonstrations start a PPO policy (got --algo {algo})")
            config["demonstrations"] = demos
        size = ensemble.check(hp.pop("ensemble", None), algo)
        if size is not None:
            config["ensemble"] = size
        seeds = ensemble.check(hp.pop("ensemble_seeds", None), algo, "ensemble_seeds")
        if seeds is not None:  # this run is one member; train_pretrained.py trains the others and joins them
            config["ensemble_seeds"] = seeds
        config["uses"] = policy_uses(algo, config["wrappers"]) + (["demonstrations"] if demos else [])
        config["hyperparams"] = hp
        config["run"] = {}
        source = (None, None)
    return finish_plan(args, config, hp, source, notes)


def flock_entry(config: dict[str, Any], hp: dict[str, Any], env_kwargs: dict[str, Any]) -> None:
    """A new PhaseDrag-v0 run's config: PPO, no demonstrations; centralised (the entry's `wrappers` allowed,
    e.g. a residual on `phase_pd`), or with the entry's `multiagent` key one policy shared by every satellite
    (agents/flock.py)."""
    env_kwargs = {**hp.pop("env_kwargs", {}), **env_kwargs}  # the entry's training kwargs, the command line's over them
    flock.check_kwargs(env_kwargs)
    if config["algo"] != "ppo":
        raise UserError(f"--algo: PhaseDrag-v0's entrants are PPO (got {config['algo']})")
    for key in ("env_wrapper", "demonstrations", "ensemble", "ensemble_seeds"):
        if hp.get(key):
            raise UserError(f"--hyperparams: PhaseDrag-v0 takes no {key}")
        hp.pop(key, None)
    config["env_kwargs"] = env_kwargs
    multiagent = flock.check_multiagent(hp.pop("multiagent", None))
    wrappers = hp.pop("wrappers", None) or []
    if multiagent is not None and wrappers:
        raise UserError("--hyperparams: PhaseDrag-v0's wrappers act on the centralised env, not with multiagent")
    config["wrappers"] = check_wrappers(wrappers, "PhaseDrag-v0", flock.observation_space(env_kwargs))
    if multiagent is not None:
        config["multiagent"] = multiagent
    config["uses"] = policy_uses("ppo", config["wrappers"])
    config["hyperparams"] = hp
    config["run"] = {}


def finish_plan(
    args: Any, config: dict[str, Any], hp: dict[str, Any], source: tuple[Path | None, Path | None], notes: list[str]
) -> tuple[dict[str, Any], Path | None, Path | None, list[str]]:
    """The budget and run settings of `plan` (from the command line over the stored or new config)."""
    if args.total_timesteps is not None:
        hp["n_timesteps"] = args.total_timesteps
    for name in ("learning_rate", "clip_range"):
        schedule(hp.get(name))  # a bad lin_<x> is an input error before anything is written
    per = (
        flock.agents_per_flock(config["env_kwargs"], config.get("multiagent"))
        if flock.is_flock(config["env_id"])
        else 1
    )
    rollout = int(hp.get("n_steps", 1)) * int(hp["n_envs"]) * per  # SB3 counts every agent's step
    total = int(hp["n_timesteps"])
    if total % rollout:
        total = -(-total // rollout) * rollout
        notes.append(f"n_timesteps rounded up to {total:,} (whole rollouts of n_steps x n_envs = {rollout:,})")
        hp["n_timesteps"] = total
    run = dict(config.get("run") or {})
    for name in RUN_SETTINGS:
        given = getattr(args, name)
        if given is not None:
            run[name] = given
    run.setdefault("eval_freq", min(100_000, max(rollout, total // 10)))
    run.setdefault("checkpoint_freq", min(200_000, max(rollout, total // 5)))
    run.setdefault("eval_episodes", flock.EVAL_EPISODES if flock.is_flock(config["env_id"]) else 8)
    size = config.get("ensemble")
    if size and (total - rollout) // run["checkpoint_freq"] < size - 1:
        raise UserError(
            f"--hyperparams: ensemble {size} needs {size - 1} checkpoints before the final model; "
            f"checkpoint_freq {run['checkpoint_freq']:,} over {total:,} steps writes fewer"
        )
    for name, what in (("eval_freq", "no evaluation"), ("checkpoint_freq", "no checkpoint")):
        if run[name] > total:
            notes.append(f"warning: {name} {run[name]:,} > n_timesteps {total:,}: {what} will be written")
    config["run"] = run
    return config, source[0], source[1], notes


def check_wrappers(specs: Any, env_id: str, space: Any = None) -> list[dict[str, Any]]:
    """The hyperparameter entry's `wrappers` list (orbit_gym.wrappers), checked by building it once over the
    task's observation space (`space`, else the vector env's)."""
    from orbit_gym.envs import vector_env_class
    from orbit_gym.wrappers import augmenter

    if not isinstance(specs, list):
        raise UserError(f"--hyperparams: wrappers must be a list of {{name: ..., ...}} entries (got {specs!r})")
    if not specs:
        return []
    if space is None:
        space = vector_env_class(env_id)(1).single_observation_space
    try:
        augmenter(specs, space, env_id)  # type: ignore[arg-type]
    except ValueError as exc:
        raise UserError(f"--hyperparams: {exc}") from None
    return [dict(w) for w in specs]


def policy_uses(algo: str, wrappers: list[dict[str, Any]]) -> list[str]:
    """What the policy uses beyond the last observation (DESIGN's `uses`): history, filter, planner (from its
    wrappers), recurrent (RecurrentPPO's LSTM)."""
    from orbit_gym.wrappers import uses

    out = uses(wrappers)
    if algo == "recurrent_ppo":
        out.append("recurrent")
    return out


def numba_layer() -> str:
    """numba's threading layer, or "no parallel launch" when none ran (then none was chosen)."""
    import numba

    try:
        return str(numba.threading_layer())
    except ValueError:
        return "no parallel launch"


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        config, source, source_stats, notes = plan(args)
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for note in notes:
        print(note, file=sys.stderr)

    import torch
    from feedback import EpisodeMetrics, FlockMetrics, PrintEvaluation, learning_curve, summary
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    from orbit_gym.sb3 import make_sb3_vec_env

    class SaveBestStats(BaseCallback):
        """With each new best model, the statistics of that moment (best_vecnormalize.pkl)."""

        def _on_step(self) -> bool:
            stats = self.model.get_vec_normalize_env()
            if stats is not None:
                stats.save(str(out / BEST_STATS))
            return True

    class SameEpisodes(EvalCallback):
        """An EvalCallback whose every evaluation runs the same episodes (the eval env reseeded with
        `episode_seed` first, one sub-env per episode): checkpoints are compared on common episodes, so the
        best model is the best policy, not the one evaluated on the easiest draw."""

        def __init__(self, episode_seed: int, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self.episode_seed = episode_seed

        def _on_step(self) -> bool:
            if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
                self.eval_env.seed(self.episode_seed)
            return bool(super()._on_step())

    torch.set_num_threads(args.torch_threads)
    out: Path = args.out
    hp, run, env_kwargs, seed = config["hyperparams"], config["run"], config["env_kwargs"], int(config["seed"])
    algo = str(config.get("algo", "ppo"))
    algo_cls = algo_class(algo)
    env_id = config["env_id"]
    n_envs = int(hp["n_envs"])
    wrappers = config.get("wrappers") or []
    eval_episodes = run["eval_episodes"]
    if flock.is_flock(env_id):
        multiagent = config.get("multiagent")
        train_env = flock.vec_env(env_kwargs, multiagent, n_envs, seed, wrappers)
        eval_env = flock.vec_env(env_kwargs, multiagent, 1, seed + 10_000, wrappers)
        eval_episodes *= flock.agents_per_flock(env_kwargs, multiagent)  # SB3 counts each agent's episode
    else:
        train_env = make_sb3_vec_env(env_id, n_envs, seed=seed, wrappers=wrappers, **env_kwargs)
        eval_env = make_sb3_vec_env(env_id, eval_episodes, seed=seed + 10_000, wrappers=wrappers, **env_kwargs)
    if hp.get("normalize", False):
        if source_stats is not None:
            train_env = VecNormalize.load(str(source_stats), train_env)
        else:
            train_env = VecNormalize(train_env, gamma=float(hp["gamma"]))
        eval_env = VecNormalize(eval_env, training=False, norm_reward=False)

    out.mkdir(parents=True, exist_ok=True)
    (out / CONFIG).write_text(yaml.safe_dump(config, sort_keys=False))
    if source is not None:
        model = algo_cls.load(str(source), env=train_env, device="cpu", tensorboard_log=str(out / "tb"))
    else:
        model = algo_cls(
            hp.get("policy", "MlpPolicy"),
            train_env,
            seed=seed,
            device="cpu",
            tensorboard_log=str(out / "tb"),
            verbose=0,
            **{k: schedule(hp[k]) for k in ALGO_KEYS[algo] if k in hp},
        )
    if source is None and config.get("demonstrations"):
        demonstrations.start_from_demonstrations(model, train_env, config)
    with open(out / "command.txt", "a") as f:
        f.write(shlex.join([sys.executable, *sys.argv]) + "\n")

    n_envs = train_env.num_envs  # SB3's count: a shared policy's every agent
    metrics = FlockMetrics() if flock.is_flock(env_id) else EpisodeMetrics()
    callbacks = CallbackList(
        [
            metrics,
            SameEpisodes(
                seed + 10_000,
                eval_env,
                n_eval_episodes=eval_episodes,
                eval_freq=max(1, run["eval_freq"] // n_envs),
                best_model_save_path=str(out),
                log_path=str(out),
                deterministic=True,
                verbose=0,
                callback_on_new_best=SaveBestStats(),
                callback_after_eval=PrintEvaluation(metrics),
            ),
            CheckpointCallback(
                save_freq=max(1, run["checkpoint_freq"] // n_envs),
                save_path=str(out / CHECKPOINTS),
                name_prefix=algo,
                save_vecnormalize=True,
            ),
        ]
    )
    remaining = int(hp["n_timesteps"]) - model.num_timesteps
    previous = signal.signal(signal.SIGTERM, on_sigterm)
    try:
        if remaining > 0:
            model.learn(
                remaining,
                callback=callbacks,
                progress_bar=not args.no_progress_bar,
                reset_num_timesteps=source is None,
                tb_log_name=algo,
            )
        status = 0
    except KeyboardInterrupt as stop:
        status = stopped(stop, f"{model.num_timesteps} timesteps", out)
    finally:
        signal.signal(signal.SIGTERM, previous)
    model.save(str(out / MODEL))
    if isinstance(train_env, VecNormalize):
        train_env.save(str(out / STATS))
    print(f"saved {out / MODEL} after {model.num_timesteps} timesteps")
    print(summary(metrics, model.num_timesteps, out))
    if config.get("ensemble") and status == 0:
        rollout = int(hp.get("n_steps", 1)) * n_envs
        try:
            steps = ensemble.write_members(out, algo, int(config["ensemble"]), model.num_timesteps, rollout)
        except UserError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        print(f"ensemble: the final model and the checkpoints at {', '.join(f'{n:,}' for n in steps)} steps "
              f"({out / ensemble.MEMBERS})")  # fmt: skip
    if config.get("ensemble_seeds") and status == 0:
        others = ensemble.member_seeds(int(config["seed"]), int(config["ensemble_seeds"]))[1:]
        print(f"ensemble_seeds: this run is one of {config['ensemble_seeds']} members; the shipped run flies it with "
              f"seeds {', '.join(map(str, others))} (agents/train_pretrained.py trains and joins them)")  # fmt: skip
    print(f"threads: torch {torch.get_num_threads()}, numba {numba_layer()} (the package's choice holds)")
    curve = learning_curve(out)
    if curve is not None:
        print(f"learning curve: {curve}; TensorBoard: tensorboard --logdir {out / 'tb'}")
    return status


if __name__ == "__main__":
    sys.exit(main())
