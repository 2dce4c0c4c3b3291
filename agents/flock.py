"""PhaseDrag-v0 (the flock) for the agents' scripts: its training envs, its policies and its episodes.

A flock entrant is PPO either on the centralised env (one policy sets all N shares: `ppo`) or with
parameter sharing on the PettingZoo env (`shared_ppo`: one policy, each satellite an agent on its local
observation, `orbit_gym.sb3.SharedPolicyVecEnv`); a hyperparameter entry's `multiagent` key (the
PettingZoo env's kwargs, e.g. `{reward: individual}`) selects the second. Both are evaluated on the
centralised env's episodes (the PettingZoo env steps it bit for bit), like the classical laws
`phase_pd` and `phase_lp_mpc`, so every policy faces the same flocks.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from intervals import iqm_interval, mean_interval, return_columns
from runs import CONFIG, ENTRANTS, UserError

from orbit_gym import FLOCK_IDS

FLOCK_EPISODES = 20
"""held-out episodes of the flock benchmark (365 daily decisions each; phase_lp_mpc needs 15-85 s a flock)"""
EVAL_EPISODES = 2
"""flock episodes of each evaluation during training (one is ~8 s of the env alone)"""


def is_flock(env_id: str) -> bool:
    return env_id in FLOCK_IDS


def check_kwargs(kwargs: dict[str, Any], flag: str = "--env-kwargs") -> None:
    """UserError naming the bad kwarg unless PhaseDrag-v0 accepts `kwargs`."""
    from orbit_gym.envs.phase_drag import PhaseDragConfig

    try:
        PhaseDragConfig.from_kwargs(**kwargs)
    except ValueError as exc:
        raise UserError(f"{flag}: {exc}") from None


def check_multiagent(spec: Any) -> dict[str, Any] | None:
    """The entry's `multiagent` key: None (centralised) or the PettingZoo env's own kwargs (`reward`)."""
    if spec is None:
        return None
    from orbit_gym.multiagent.phase_drag_v0 import REWARDS

    if not isinstance(spec, dict) or set(spec) - {"reward"} or spec.get("reward", "shared") not in REWARDS:
        raise UserError(f"--hyperparams: multiagent must be {{reward: one of {', '.join(REWARDS)}}} (got {spec!r})")
    return dict(spec)


def observation_space(env_kwargs: dict[str, Any]) -> Any:
    """A box of the centralised flock's observation shape (4N + 1,), to check wrappers against (only the
    shape matters there)."""
    from gymnasium import spaces

    from orbit_gym.envs.phase_drag import N_FEATURES

    return spaces.Box(-10.0, 10.0, (N_FEATURES * int(env_kwargs.get("n_satellites", 12)) + 1,), np.float32)


def vec_env(
    env_kwargs: dict[str, Any],
    multiagent: dict[str, Any] | None,
    n_envs: int,
    seed: int,
    wrappers: list[dict[str, Any]] | None = None,
) -> Any:
    """SB3's VecEnv of `n_envs` flocks, VecMonitor'ed: centralised (DummyVecEnv of PhaseDrag-v0, behind
    `wrappers`) or, with `multiagent`, every satellite of them an agent of one shared policy."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    from orbit_gym.wrappers import wrap

    if multiagent is None:
        specs = list(wrappers or [])
        venv: Any = DummyVecEnv([lambda: wrap(gym.make("PhaseDrag-v0", **env_kwargs), specs) for _ in range(n_envs)])
    else:
        from orbit_gym.multiagent import phase_drag_v0
        from orbit_gym.sb3 import SharedPolicyVecEnv

        venv = SharedPolicyVecEnv(lambda: phase_drag_v0.parallel_env(**multiagent, **env_kwargs), n_envs)
    venv.seed(seed)
    return VecMonitor(venv)


def agents_per_flock(env_kwargs: dict[str, Any], multiagent: dict[str, Any] | None) -> int:
    """Sub-envs a flock is to SB3: 1 centralised, N with parameter sharing (its episodes count N times)."""
    return 1 if multiagent is None else int(env_kwargs.get("n_satellites", 12))


@dataclass
class FlockPolicy:
    """A classical law (`CONTROLLERS`) or a trained flock policy, acting on PhaseDrag-v0's observation."""

    name: str
    predictor: Any
    normalizer: Any = None
    multiagent: dict[str, Any] | None = None  # a shared policy: acts on each satellite's local observation
    env_kwargs: dict[str, Any] | None = None  # None: a law (flies the benchmark's env)
    uses: list[str] | None = None
    state: Any = None
    wrappers: list[dict[str, Any]] | None = None  # the centralised policy's orbit_gym.wrappers
    _aug: Any = None

    @property
    def trained(self) -> bool:
        return self.env_kwargs is not None

    def begin(self, space: Any = None) -> None:
        """A new episode of the centralised env whose observation space is `space` (its wrappers' input)."""
        self.state = None
        self._start = np.ones(1, dtype=bool)
        if self.wrappers and self._aug is None:
            from orbit_gym.wrappers import augmenter

            self._aug = augmenter(self.wrappers, space, "PhaseDrag-v0")

    def act(self, obs: np.ndarray, local: Any) -> np.ndarray:
        """The flock's actions (N,) from the centralised observation `obs` (4N + 1,); `local` gives the
        agents' observations (N, 13) for a shared policy."""
        x = np.asarray(local() if self.multiagent is not None else obs[None, :], dtype=np.float32)
        if self._aug is not None:
            x = self._aug.step(x, self._start)
        if self.normalizer is not None:
            x = self.normalizer.normalize_obs(x)
        action, self.state = self.predictor.predict(x, state=self.state, episode_start=self._start, deterministic=True)
        self._start = np.zeros(len(x), dtype=bool)
        if self._aug is not None:
            action = self._aug.action(np.asarray(action, dtype=np.float32))
        return np.asarray(action, dtype=np.float32).reshape(-1)


def load(run: Path, config: dict[str, Any], notes: list[str]) -> FlockPolicy:
    """A trained flock run folder (config.yml, model.zip, vecnormalize.pkl) as a frozen policy."""
    from runs import MODEL, STATS, algo_class
    from stable_baselines3.common.vec_env import VecNormalize

    multiagent = config.get("multiagent")
    env_kwargs = dict(config.get("env_kwargs") or {})
    try:
        model = algo_class(str(config.get("algo", "ppo"))).load(str(run / MODEL), device="cpu")
        wrappers = list(config.get("wrappers") or [])
        normalizer = VecNormalize.load(str(run / STATS), vec_env(env_kwargs, multiagent, 1, 0, wrappers))
    except Exception as exc:  # a damaged or foreign file: all mean the same to the user
        raise UserError(f"--policy {run}: cannot load its model or statistics: {exc}") from None
    normalizer.training = False
    normalizer.norm_reward = False
    entrant = run.parent.name
    name = f"{entrant if entrant in ENTRANTS else config.get('algo', 'ppo')}-{run.name}"
    uses = list(config.get("uses") or [])
    return FlockPolicy(name, model, normalizer, multiagent, env_kwargs, uses, wrappers=wrappers)


def run_episodes(policy: FlockPolicy, episodes: int, seed: int, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """Episode k from seed + k in the centralised env (`env_kwargs` laid over a trained policy's own env
    kwargs); per episode: return, phased, days to phase (the horizon when not phased), altitude lost
    [km], the largest final slot error [deg], the seconds it took."""
    from orbit_gym.multiagent import phase_drag_v0

    kwargs = {**(policy.env_kwargs or {}), **env_kwargs}
    par = phase_drag_v0.parallel_env(**(policy.multiagent or {}), **kwargs)
    env = par.env
    out: dict[str, list[Any]] = {k: [] for k in ("seed", "return", "phased", "days", "altitude_loss_km",
                                                 "final_max_error_deg", "seconds")}  # fmt: skip
    for k in range(episodes):
        started = time.perf_counter()
        par.reset(seed=seed + k)
        obs = env.last_observation.copy()
        policy.begin(env.observation_space)
        total, info = 0.0, {}
        done = False
        while not done:
            local = lambda: par.local_observations(env.last_observation)  # noqa: E731
            obs, reward, terminated, truncated, info = env.step(policy.act(obs, local))
            total += float(reward)
            done = terminated or truncated
        out["seed"].append(seed + k)
        out["return"].append(total)
        out["phased"].append(bool(info["phased"]))
        out["days"].append(float(info["days_elapsed"]))
        out["altitude_loss_km"].append(float(info["altitude_loss_m"]) / 1e3)
        out["final_max_error_deg"].append(float(np.abs(info["phase_error_deg"]).max()))
        out["seconds"].append(time.perf_counter() - started)
    par.close()
    return out


def evaluate(
    policies: dict[str, list[FlockPolicy]],
    episodes: int,
    seed: int,
    env_kwargs: dict[str, Any],
    reps: int,
) -> dict[str, Any]:
    """Every flock policy on the same episodes: return IQM [95 % CI] over the pooled seeds' episodes, the
    paired differences of return and of days to phase against every law, phased share, days, altitude."""
    import json

    trained = {json.dumps(p.env_kwargs, sort_keys=True) for runs in policies.values() for p in runs if p.trained}
    # the laws fly the trained policies' env when they share one (as agents/evaluate.py does), else the default
    base = json.loads(trained.pop()) if len(trained) == 1 else {}
    per: dict[str, list[dict[str, Any]]] = {}
    for name, runs in policies.items():
        started = time.perf_counter()
        per[name] = [run_episodes(p, episodes, seed, env_kwargs if p.trained else {**base, **env_kwargs}) for p in runs]
        print(f"  PhaseDrag-v0 {name}: {len(runs)} run(s) in {time.perf_counter() - started:.1f} s", flush=True)
    laws = [n for n, runs in policies.items() if not runs[0].trained]
    returns = {n: np.array([r["return"] for r in of]) for n, of in per.items()}
    days = {n: np.array([r["days"] for r in of]) for n, of in per.items()}
    iqm = {n: iqm_interval(r.reshape(-1, 1), reps) for n, r in returns.items()}
    best = max(laws, key=lambda n: iqm[n][0])
    table: dict[str, Any] = {}
    for name, of in per.items():
        r = returns[name]
        metric = lambda key, of=of: np.array([run[key] for run in of], dtype=float)  # noqa: E731
        paired = {
            law: {
                "return": dict(
                    zip(("mean", "low", "high"), mean_interval(r.mean(0) - returns[law][0], reps), strict=True)
                ),
                "days": dict(
                    zip(("mean", "low", "high"), mean_interval(days[name].mean(0) - days[law][0], reps), strict=True)
                ),
            }
            for law in laws
            if law != name
        }
        table[name] = {
            "kind": "trained" if policies[name][0].trained else "classical",
            "uses": list(policies[name][0].uses or []),
            "shared": policies[name][0].multiagent is not None,
            **return_columns([p.name for p in policies[name]], iqm[name], r),
            "phased": float(metric("phased").mean()),
            "days": float(metric("days").mean()),
            "days_when_phased": float(np.mean(metric("days")[metric("phased") > 0]))
            if metric("phased").any()
            else None,
            "altitude_loss_km": float(metric("altitude_loss_km").mean()),
            "final_max_error_deg": float(np.median(metric("final_max_error_deg"))),
            "episodes": int(r.size),
            "seconds": float(metric("seconds").sum()),
            "paired": paired,
            "paired_vs_best_classical": paired.get(best),
            "per_run": per[name],
        }
    return {"best_classical": best, "policies": table, "flock": True}


def _ci(p: dict[str, float]) -> str:
    return f"{p['mean']:+.1f} [{p['low']:+.1f}, {p['high']:+.1f}]"


def markdown(task: dict[str, Any], episodes: int, seed: int) -> str:
    """The flock's table: return, phased share, days, altitude lost, and the paired differences."""
    best = task["best_classical"]
    lines = [
        "### PhaseDrag-v0",
        "",
        f"{episodes} held-out flocks (seeds {seed}..{seed + episodes - 1}), 12 satellites, the same for every "
        f"policy (hidden authority errors, pre-emption, orbit-determination error); trained policies pool their "
        f"training seeds. Days to phase count an unphased flock as its horizon. Best classical: `{best}`.",
        "",
        "| policy | uses | runs | return IQM [95 % CI] | mean | paired Δ return vs best classical | "
        "paired Δ days vs best classical | phased | days | days when phased | altitude lost [km] | "
        "final max error [deg] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in task["policies"].items():
        low, high = row["return_iqm_ci95"]
        paired = row["paired_vs_best_classical"]
        uses = ", ".join(row["uses"] + (["shared policy"] if row["shared"] else []))
        uses = uses or ("classical" if row["kind"] == "classical" else "—")
        when = "—" if row["days_when_phased"] is None else f"{row['days_when_phased']:.0f}"
        lines.append(
            f"| {name} | {uses} | {len(row['runs'])} | {row['return_iqm']:.1f} [{low:.1f}, {high:.1f}] | "
            f"{row['return_mean']:.1f} | {'—' if paired is None else _ci(paired['return'])} | "
            f"{'—' if paired is None else _ci(paired['days'])} | {100 * row['phased']:.0f} % | {row['days']:.0f} | "
            f"{when} | {row['altitude_loss_km']:.1f} | {row['final_max_error_deg']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def policies_for(pretrained: Path, notes: list[str]) -> dict[str, list[FlockPolicy]]:
    """{name: [policy per training seed]}: the flock's laws, then each entrant's shipped runs."""
    import yaml
    from runs import MODEL

    from orbit_gym.controllers import CONTROLLERS

    found: dict[str, list[FlockPolicy]] = {
        name: [FlockPolicy(name, cls())] for name, cls in CONTROLLERS.items() if "PhaseDrag-v0" in cls.tasks
    }
    for entrant in ENTRANTS:
        runs = [r for r in sorted((pretrained / "PhaseDrag-v0" / entrant).glob("seed*")) if (r / MODEL).is_file()]
        if runs:
            found[entrant] = [load(r, yaml.safe_load((r / CONFIG).read_text()), notes) for r in runs]
    return found


__all__ = [
    "FLOCK_EPISODES",
    "FlockPolicy",
    "evaluate",
    "is_flock",
    "load",
    "markdown",
    "observation_space",
    "run_episodes",
    "vec_env",
]
