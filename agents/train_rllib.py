"""Train PPO or SAC on a task with Ray RLlib (new API stack), on a local Ray or an existing cluster.

    python agents/train_rllib.py --env OrbitKeep-v0 --out runs/rllib_ppo --iterations 300
    python agents/train_rllib.py --algo sac --env SlotKeep-v0 --out runs/rllib_sac
    python agents/train_rllib.py --address auto --num-env-runners 8 --num-envs-per-runner 64 --out runs/big

Needs the rllib extra (`pip install -e ".[rllib]"`). Every env runner steps
its `--num-envs-per-runner` satellites in one kernel call (the native vector
env, `gym_env_vectorize_mode="vector_entry_point"`; `--vectorize sync` builds
Gymnasium's SyncVectorEnv of single envs instead), with NUMBA_NUM_THREADS=1
and numba's workqueue layer set in the workers' runtime_env unless you set
them. The learner runs in this process. Without `--address` a local Ray
starts on this machine's CPUs; `--address auto` (or host:port) joins a
running cluster, whose nodes must have orbit_gym installed or take it from
`--ship-package`.

Hyperparameters come from agents/hyperparams/rllib_<algo>.yml (keyed by env
id). The run folder holds config.yml (framework: rllib, algorithm, task, seed,
env kwargs, hyperparameters, run settings), checkpoint/ (the newest
Algorithm checkpoint), checkpoints/iter_<n>/ every `--checkpoint-every`
iterations, progress.jsonl (one line of results per iteration), command.txt
and tb/ (TensorBoard: RLlib's results under rllib/, and orbit/ time in band,
delta-v, drag delta-v and efficiency of the training episodes that finished
in the iteration, as the SB3 path logs them). Ctrl-C or SIGTERM saves checkpoint/; `--resume`
continues a run up to `--iterations`. `agents/evaluate.py --policy RUN_DIR`
evaluates the run next to SB3 runs and the controllers. Bad input exits with
status 2, one line, and writes nothing.
"""

from __future__ import annotations

import json
import numbers
import os
import shlex
import shutil
import signal
import sys
import time
from pathlib import Path
from typing import Any

# One CPU a process: this one's env runner (--num-env-runners 0) steps its envs on one numba thread, as every
# worker does (orbit_gym.rllib.runtime_env); set before numba is imported.
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import yaml
from runs import (
    CHECKPOINTS,
    CONFIG,
    PROGRESS,
    RLLIB_CHECKPOINT,
    Parser,
    UserError,
    check_env_kwargs,
    check_kept,
    env_kwargs_arg,
    non_negative,
    on_sigterm,
    positive,
    stopped,
    stored_run,
)

from orbit_gym import ENV_IDS

ENV_ID = "OrbitKeep-v0"
ALGOS = ("ppo", "sac")
HYPERPARAMS = Path(__file__).resolve().parent / "hyperparams"
"""one file per algorithm: rllib_<algo>.yml"""
SECTIONS = ("training", "model", "reporting")
"""the parts of a hyperparameter entry (AlgorithmConfig.training / DefaultModelConfig / .reporting)"""
SETTINGS = ("iterations", "initial_log_std")
"""the entry's own settings: the budget, and PPO's initial log standard deviation of its Gaussian (SB3's
log_std_init; RLlib's default module starts near 0, a std of 1)"""
RUN_SETTINGS = ("num_env_runners", "num_envs_per_runner", "vectorize", "checkpoint_every")
"""stored in config.yml["run"]"""


def load_hyperparams(path: Path, env_id: str) -> dict[str, Any]:
    """The entry of `env_id` in `path`: `iterations` and the SECTIONS (UserError when it has none)."""
    try:
        table = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise UserError(f"--hyperparams: cannot read {path} ({exc})") from None
    if not isinstance(table, dict) or not isinstance(table.get(env_id), dict):
        raise UserError(f"--hyperparams: {path} has no entry for {env_id!r}")
    entry = dict(table[env_id])
    unknown = set(entry) - {*SETTINGS, *SECTIONS}
    if unknown:
        valid = ", ".join(SETTINGS + SECTIONS)
        raise UserError(f"--hyperparams: {path}: unknown keys {sorted(unknown)} (valid: {valid})")
    return entry


def parse_args(argv: list[str] | None = None) -> Any:
    p = Parser(__doc__)
    p.add_argument("--algo", choices=ALGOS, default=None, help="algorithm of a new run (default ppo)")
    p.add_argument("--env", choices=ENV_IDS, default=None, help=f"task id of a new run (default {ENV_ID})")
    p.add_argument("--out", type=Path, default=None, help="run folder (created; default runs/rllib_<algo>)")
    p.add_argument("--iterations", type=positive, default=None, help="iterations in all (default: the entry's)")
    p.add_argument("--seed", type=int, default=None, help="seed of a new run (default 0)")
    p.add_argument("--env-kwargs", type=env_kwargs_arg, default=None, help="JSON, e.g. '{\"band_m\": 300}'")
    p.add_argument("--hyperparams", type=Path, default=None, help="default agents/hyperparams/rllib_<algo>.yml")
    p.add_argument(
        "--num-env-runners", type=non_negative, default=None, help="remote env runners (default 1; 0: this process)"
    )
    p.add_argument("--num-envs-per-runner", type=positive, default=None, help="satellites per env runner (default 16)")
    p.add_argument(
        "--vectorize",
        choices=("vector_entry_point", "sync"),
        default=None,
        help="how an env runner builds its envs (default vector_entry_point: the native vector env)",
    )
    p.add_argument("--checkpoint-every", type=positive, default=None, help="iterations between checkpoints "
                   "(default: a fifth of the run)")  # fmt: skip
    p.add_argument(
        "--address", default=None, help="a running Ray cluster ('auto', host:port); default: a new local Ray of its own"
    )
    p.add_argument("--num-cpus", type=positive, default=None, help="CPUs of the local Ray (default: all)")
    p.add_argument("--ship-package", action="store_true", help="send orbit_gym to the workers in the runtime_env")
    p.add_argument("--torch-threads", type=positive, default=1, help="the learner's torch threads")
    p.add_argument("--log-every", type=positive, default=10, help="iterations between console lines")
    p.add_argument("--resume", action="store_true", help="continue the run in --out")
    args = p.parse_args(argv)
    if args.out is None:
        args.out = Path("runs") / f"rllib_{args.algo or 'ppo'}"
    return args


def plan(args: Any) -> tuple[dict[str, Any], Path | None]:
    """(config, checkpoint to resume or None). Checks every input; writes nothing."""
    out: Path = args.out
    stored = stored_run(out, args.resume)
    if stored is not None:
        config = stored
        if config.get("framework") != "rllib":
            raise UserError(f"--resume: {out} is not an RLlib run (resume SB3 runs with train.py)")
        check_kept(
            [
                ("--algo", args.algo, config["algo"]),
                ("--env", args.env, config["env_id"]),
                ("--seed", args.seed, config["seed"]),
                ("--env-kwargs", args.env_kwargs, config["env_kwargs"]),
                ("--num-envs-per-runner", args.num_envs_per_runner, config["run"]["num_envs_per_runner"]),
                ("--vectorize", args.vectorize, config["run"]["vectorize"]),
            ]
        )
        source = newest_checkpoint(out)
        if source is None:
            raise UserError(f"--resume: {out} holds no checkpoint ({RLLIB_CHECKPOINT}/ or {CHECKPOINTS}/iter_<n>/)")
    else:
        algo = args.algo or "ppo"
        env_id = args.env or ENV_ID
        env_kwargs = args.env_kwargs or {}
        check_env_kwargs(env_kwargs, env_id=env_id)
        config = {
            "framework": "rllib",
            "algo": algo,
            "env_id": env_id,
            "seed": 0 if args.seed is None else args.seed,
            "env_kwargs": env_kwargs,
            "hyperparams": load_hyperparams(args.hyperparams or HYPERPARAMS / f"rllib_{algo}.yml", env_id),
            "run": {"num_env_runners": 1, "num_envs_per_runner": 16, "vectorize": "vector_entry_point"},
        }
        source = None
    hp, run = config["hyperparams"], config["run"]
    if args.iterations is not None:
        hp["iterations"] = args.iterations
    for name in RUN_SETTINGS:
        given = getattr(args, name)
        if given is not None:
            run[name] = given
    run.setdefault("checkpoint_every", max(1, int(hp["iterations"]) // 5))
    return config, source


def newest_checkpoint(out: Path) -> Path | None:
    """checkpoint/ if complete, else the newest complete checkpoints/iter_<n>/ (a folder with its metadata)."""
    done = [p for p in (out / CHECKPOINTS).glob("iter_*") if (p / "rllib_checkpoint.json").is_file()]
    final = out / RLLIB_CHECKPOINT
    if (final / "rllib_checkpoint.json").is_file():
        return final
    return max(done, key=lambda p: int(p.name.removeprefix("iter_")), default=None)


def checked_config(config: dict[str, Any]) -> Any:
    """`algorithm_config`, validated by RLlib before Ray starts; UserError for a missing rllib extra or
    hyperparameters RLlib refuses."""
    try:
        import ray  # noqa: F401
    except ImportError:
        raise UserError('train_rllib.py needs Ray RLlib: pip install -e ".[rllib]"') from None
    if config["algo"] != "ppo" and "initial_log_std" in config["hyperparams"]:
        raise UserError(f"--hyperparams: initial_log_std is a PPO setting (the {config['algo']} entry has it)")
    import logging

    # RLlib announces its new API stack on every validation; it is the only stack this script uses
    logging.getLogger("ray.rllib.algorithms.algorithm_config").addFilter(
        lambda record: "running PPO on the new API stack" not in record.getMessage()
    )
    try:
        algo_config = algorithm_config(config)
        algo_config.validate()
    except (TypeError, ValueError) as exc:  # an unknown keyword, an inconsistent batch size, ...
        why = " ".join(str(exc).split())  # one line
        raise UserError(
            f"--hyperparams: RLlib refuses the {config['algo']} entry of {config['env_id']}: {why}"
        ) from None
    return algo_config


def algorithm_config(config: dict[str, Any]) -> Any:
    """The RLlib AlgorithmConfig of a run's config.yml (RLlib imported here)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.algorithms.sac import SACConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    from orbit_gym.rllib import OrbitMetrics

    hp, run = config["hyperparams"], config["run"]
    algo_config = PPOConfig() if config["algo"] == "ppo" else SACConfig()
    return (
        algo_config.environment(config["env_id"], env_config=dict(config["env_kwargs"]))
        .env_runners(
            num_env_runners=int(run["num_env_runners"]),
            num_envs_per_env_runner=int(run["num_envs_per_runner"]),
            gym_env_vectorize_mode=str(run["vectorize"]),
        )
        .training(**dict(hp.get("training") or {}))
        .rl_module(model_config=DefaultModelConfig(**dict(hp.get("model") or {})))
        .reporting(**dict(hp.get("reporting") or {}))
        .callbacks(OrbitMetrics)
        .debugging(seed=int(config["seed"]), log_level="WARN")
    )


def set_initial_log_std(algo: Any, value: float) -> None:
    """PPO's Gaussian starts with log std near `value` in every action dimension: `value` is written into the
    bias of the policy head's log-std half (its weights are small at the start, so the log stds scatter by
    ~0.2 around it), on the learner and then the env runners."""
    import torch
    from ray.rllib.core import DEFAULT_MODULE_ID

    def apply(learner: Any) -> None:
        layer = learner.module[DEFAULT_MODULE_ID].pi.net.mlp[-1]
        half = layer.out_features // 2  # [means, log stds]
        with torch.no_grad():
            layer.bias[half:] = value

    algo.learner_group.foreach_learner(apply)
    # a timeout: with RLlib's default of 0 the remote runners were seen to keep their old weights
    algo.env_runner_group.sync_weights(
        from_worker_or_learner_group=algo.learner_group, inference_only=True, timeout_seconds=60.0
    )


def start_ray(address: str | None, num_cpus: int | None, ship_package: bool) -> None:
    """Join `address` or start a local Ray, with orbit_gym's worker settings in the job's runtime_env."""
    import ray

    from orbit_gym.rllib import register_rllib_envs, runtime_env

    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    common = {"runtime_env": runtime_env(ship_package), "logging_level": "WARNING", "log_to_driver": True}
    if address is None:  # "local": a fresh Ray of its own, never the last cluster `ray start` left running here
        ray.init(address="local", num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, **common)
    else:
        ray.init(address=address, **common)
    register_rllib_envs()


def flat_scalars(tree: dict[str, Any], prefix: str = "") -> dict[str, float]:
    """The numeric leaves of a results dict as {"a/b/c": value} (config and NaN left out)."""
    out: dict[str, float] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if key == "config":
            continue
        if isinstance(value, dict):
            out.update(flat_scalars(value, name + "/"))
        elif isinstance(value, numbers.Real) and not isinstance(value, bool) and value == value:
            out[name] = float(value)  # numpy's scalars too (RLlib reports both kinds)
    return out


def orbit_means(result: dict[str, Any]) -> dict[str, float]:
    """The `orbit/` metrics of an iteration's results and the efficiency; empty when no episode finished in it
    (RLlib then reports NaN)."""
    means = {k: float(v) for k, v in result.get("env_runners", {}).get("orbit", {}).items() if v == v}
    if "time_in_band" not in means:
        return {}
    if means.get("delta_v_mps", 0.0) > 0:
        means["delta_v_efficiency"] = means["drag_delta_v_mps"] / means["delta_v_mps"]
    return means


def line(result: dict[str, Any], latest: tuple[int, dict[str, float]] | None) -> str:
    """One console line: the iteration, and the station keeping of the episodes that finished in the latest
    iteration that had any (`latest`: that iteration and its `orbit_means`)."""
    steps = int(result.get("num_env_steps_sampled_lifetime", 0))
    head = f"[iteration {result['training_iteration']}, {steps:,} env steps, {result['time_total_s']:.0f} s]"
    if latest is None:
        return f"{head} no training episode finished yet"
    it, m = latest
    eff = f", efficiency {m['delta_v_efficiency']:.3f}" if "delta_v_efficiency" in m else ""
    return (
        f"{head} training episodes of iteration {it}: return {m['env_return']:.1f}, in band "
        f"{100 * m['time_in_band']:.1f} %, delta-v {m['delta_v_mps']:.3f} m/s (drag {m['drag_delta_v_mps']:.3f}{eff})"
    )


def save(algo: Any, folder: Path) -> None:
    """Algorithm checkpoint into `folder`, replacing it only once the new one is complete."""
    staging = folder.with_name(f".{folder.name}.partial")
    shutil.rmtree(staging, ignore_errors=True)
    algo.save_to_path(str(staging.resolve()))
    old = folder.with_name(f".{folder.name}.old")
    if folder.exists():
        os.replace(folder, old)
    os.replace(staging, folder)
    shutil.rmtree(old, ignore_errors=True)


def worker_report(algo: Any) -> tuple[str, str]:
    """(what every env runner reports of its threads: NUMBA_NUM_THREADS, numba's layer setting, torch threads;
    how many env runners on how many nodes)."""

    def probe(runner: Any) -> tuple[str, str, int, str]:
        import numba
        import ray
        import torch

        node = ray.get_runtime_context().get_node_id() if ray.is_initialized() else "local"
        return (str(numba.config.NUMBA_NUM_THREADS), str(numba.config.THREADING_LAYER), torch.get_num_threads(), node)

    group = algo.env_runner_group
    found = group.foreach_env_runner(probe, local_env_runner=group.num_remote_env_runners() == 0)
    threads = "; ".join(f"numba {n} ({layer}), torch {t}" for n, layer, t in sorted({f[:3] for f in found}))
    nodes = len({f[3] for f in found})
    return threads, f"{len(found)} on {nodes} node{'s' if nodes > 1 else ''}"


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        config, source = plan(args)
        algo_config = checked_config(config)
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    import torch
    from torch.utils.tensorboard import SummaryWriter

    torch.set_num_threads(args.torch_threads)
    out: Path = args.out
    hp, run = config["hyperparams"], config["run"]
    start_ray(args.address, args.num_cpus, args.ship_package)
    algo = algo_config.build_algo()
    if source is None and "initial_log_std" in hp:
        set_initial_log_std(algo, float(hp["initial_log_std"]))
    if source is not None:
        algo.restore_from_path(str(source.resolve()))
        print(f"resumed from {source} at iteration {algo.iteration}")
    out.mkdir(parents=True, exist_ok=True)
    (out / CONFIG).write_text(yaml.safe_dump(config, sort_keys=False))
    with open(out / "command.txt", "a") as f:
        f.write(shlex.join([sys.executable, *sys.argv]) + "\n")
    writer = SummaryWriter(str(out / "tb"))
    total = int(hp["iterations"])
    started = time.time()
    first: tuple[float, int] | None = None  # (time, steps) after the first iteration: numba compiles in it
    result: dict[str, Any] = {}
    latest: tuple[int, dict[str, float]] | None = None
    previous = signal.signal(signal.SIGTERM, on_sigterm)
    status = 0
    try:
        while algo.iteration < total:
            result = algo.train()
            steps = int(result.get("num_env_steps_sampled_lifetime", 0))
            first = (time.time(), steps) if first is None else first
            it = int(result["training_iteration"])
            scalars = flat_scalars(result)
            for tag, value in scalars.items():
                writer.add_scalar(f"rllib/{tag}", value, steps)
            means = orbit_means(result)
            latest = (it, means) if means else latest
            for tag, value in means.items():
                writer.add_scalar(f"orbit/{tag}", value, steps)
            with open(out / PROGRESS, "a") as f:
                f.write(json.dumps({"training_iteration": it, **scalars}) + "\n")
            if it % args.log_every == 0 or it == total:
                print(line(result, latest), flush=True)
            if it % int(run["checkpoint_every"]) == 0 and it < total:
                save(algo, out / CHECKPOINTS / f"iter_{it:06d}")
    except KeyboardInterrupt as stop:
        status = stopped(stop, f"iteration {algo.iteration}", out)
    finally:
        signal.signal(signal.SIGTERM, previous)
        writer.close()
    save(algo, out / RLLIB_CHECKPOINT)
    now = time.time()
    wall = now - started
    steps = int(result.get("num_env_steps_sampled_lifetime", 0)) if result else 0
    rate = (steps - first[1]) / max(now - first[0], 1e-9) if first is not None else 0.0
    print(f"saved {out / RLLIB_CHECKPOINT} after iteration {algo.iteration} ({steps:,} env steps)")
    print(f"summary: {algo.iteration} iterations in {wall:.0f} s (~{rate:,.0f} env steps/s after the first); "
          + (line(result, latest).split("] ", 1)[1] if result else "no iteration ran"))  # fmt: skip
    threads, placement = worker_report(algo)
    print(f"threads: env runners {threads}; learner torch {torch.get_num_threads()}")
    print(f"env runners: {placement}")
    print(f"evaluate: python agents/evaluate.py --policy {out}; TensorBoard: tensorboard --logdir {out / 'tb'}")
    algo.stop()
    return status


if __name__ == "__main__":
    sys.exit(main())
