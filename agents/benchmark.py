"""The benchmark: every classical law and every shipped trained policy on every task, with honest statistics.

    python agents/benchmark.py --out agents/pretrained/benchmark   # the published table (~5 min here)
    python agents/benchmark.py --quick --out /tmp/bench  # a smoke run: 4 short episodes a task (CI)
    python agents/benchmark.py --shift dense_air --shift noisy_navigation --out DIR  # robustness (--shift list)

For each task (`--env`, repeatable; default all): the classical controllers that read its observation, and
every trained entrant in `--pretrained` (default agents/pretrained/<env id>/<entrant>/seed<k>/, made by
agents/train_pretrained.py; each behind its run's wrappers), run on the same `--episodes` held-out scenarios
(seed `--seed` + k; the training runs use seeds 0-2 and their evaluations 10,000 on, the controllers'
tuning 0-19, the entrants' tuning 100-119). Per task and policy it reports what the policy uses (its
config.yml's `uses`) and:

- return: interquartile mean (IQM) with a 95 % stratified-bootstrap confidence interval (rliable; Agarwal
  et al., "Deep RL at the edge of the statistical precipice", NeurIPS 2021), over the pooled episodes of
  every training seed (an RL algorithm's runs: seeds x episodes), and the mean;
- the paired difference of return against the best classical law (highest IQM) on the same episodes: per
  episode, the algorithm's mean over its seeds minus the law's, mean with a 95 % bootstrap interval;
- time in band (time in window on SlotKeep-v0), RMS tracked error, delta-v spent, delta-v efficiency (drag
  delta-v / delta-v spent: above 1 only by ending lower than the start, so it does not rank alone), episodes
  ended early;
- the physical upper bound of each: return <= the optimum (in band every step, giving back exactly drag's
  delta-v; from the laws that flew the whole episode), time in band <= 100 %, delta-v >= drag delta-v;
- the spread of the scenarios: density scale and mean density at the spacecraft over the episodes;
- performance profiles: the fraction of episodes whose return / optimum exceeds tau;
- with `--shift NAME` (repeatable; `--shift list` describes them: dense_air, weak_thruster, frequent_outages,
  noisy_navigation), every policy again on the same episodes with the shift's env kwargs laid over the
  scenario, and its loss against the nominal run, paired per episode (on the realistic tasks; OrbitKeep-v0
  runs nominal only).

The flock, PhaseDrag-v0 (agents/flock.py), runs `--flock-episodes` held-out flocks (default 20; a flock of
365 daily decisions is 2-85 s a policy) with the same return statistics, plus the share phased, the days to
phase (paired too), the altitude given up and the final error; its laws are `phase_pd` and `phase_lp_mpc`.

Writes DIR/results.json, DIR/results.md and DIR/<env id>_profile.png, DIR/<env id>_iqm.png (staged, then
moved in: a failed run leaves DIR as it was). `--update` keeps the other tasks of an earlier run in DIR and
replaces only the tasks evaluated now (each task's rows depend on it alone). Bad input exits with status 2
and one line.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import flock
import numpy as np
from evaluate import Policy, load_policy, publish, run_episodes, table_cells
from intervals import iqm_interval, mean_interval, return_columns
from runs import ENTRANTS, MODEL, Parser, UserError, positive

from orbit_gym import ENV_IDS, FLOCK_IDS
from orbit_gym.controllers import CONTROLLERS

PRETRAINED = Path(__file__).resolve().parent / "pretrained"
QUICK_EPISODES, QUICK_DAYS, QUICK_REPS = 4, 0.5, 500
"""--quick: episodes a task, episode length [days], bootstrap resamples"""
QUICK_FLOCK_EPISODES, QUICK_FLOCK_DAYS = 2, 5.0
"""--quick on the flock: flocks, and their days"""
REPS = 20_000
"""bootstrap resamples of the full benchmark"""


def parse_args(argv: list[str] | None) -> Any:
    p = Parser(__doc__)
    p.add_argument("--out", type=Path, default=Path("results"), help="folder of results.json, results.md, plots")
    p.add_argument("--quick", action="store_true", help="4 episodes of half a day per task (a smoke run)")
    p.add_argument("--env", action="append", choices=ENV_IDS + FLOCK_IDS, help="task ids (default: all)")
    p.add_argument("--episodes", type=positive, default=50, help="held-out episodes per task")
    p.add_argument("--flock-episodes", type=positive, default=flock.FLOCK_EPISODES, help="held-out flocks")
    p.add_argument("--update", action="store_true", help="keep the other tasks of the results already in --out")
    p.add_argument("--seed", type=int, default=1000, help="episode k uses seed + k (held out: >= 1000)")
    p.add_argument("--pretrained", type=Path, default=PRETRAINED, help="folder of <env id>/<entrant>/seed<k>/")
    p.add_argument(
        "--shift",
        action="append",
        default=None,
        help="also evaluate under this named shift (repeatable; 'list' prints them); the realistic tasks only",
    )
    return p.parse_args(argv)


SHIFTS: dict[str, tuple[dict[str, Any], str]] = {
    "dense_air": (
        {"density_scale_range": (1.25, 1.6)},
        "denser air than NRLMSIS predicts: the hidden density scale drawn from 1.25-1.6 (nominal 0.8-1.25)",
    ),
    "weak_thruster": (
        {"thrust_scale_sigma": 0.10, "pointing_sigma_deg": 3.0},
        "a degraded thruster: calibration error 10 % and pointing error 3 deg per axis, 1 sigma (nominal 3 %, 1 deg)",
    ),
    "frequent_outages": (
        {"outage_rate_per_day": 0.6},
        "thruster outages three times as often: 0.6 a day, 2-8 h each (nominal 0.2)",
    ),
    "noisy_navigation": (
        {"nav_velocity_sigma_mps": 0.2},
        "navigation velocity noise doubled: 0.2 m/s per axis, 1 sigma (nominal 0.1; position noise stays 10 m)",
    ),
}
"""--shift NAME: (env kwargs laid over every policy's env, what it means); the realistic tasks' kwargs"""
SHIFT_TASKS = ("OrbitKeepRealistic-v0", "SlotKeep-v0", "OrbitKeepRealistic-v1", "SlotKeep-v1")
"""the tasks whose scenario the shifts change (OrbitKeep-v0 has no navigation error, outages or thruster errors)"""


def shift_list() -> str:
    return "\n".join(f"{name}: {what} ({kwargs})" for name, (kwargs, what) in SHIFTS.items())


def policies_for(env_id: str, pretrained: Path, n: int, notes: list[str]) -> dict[str, list[Policy]]:
    """{name: [policy per training seed]}: the controllers that read the task, then each entrant's runs."""
    found: dict[str, list[Policy]] = {
        name: [Policy(name, cls())] for name, cls in CONTROLLERS.items() if env_id in cls.tasks
    }
    for algo in ENTRANTS:
        runs = [run for run in sorted((pretrained / env_id / algo).glob("seed*")) if (run / MODEL).is_file()]
        loaded = [load_policy(str(run), n, None, notes) for run in runs]
        for policy, run in zip(loaded, runs, strict=True):
            if policy.env_id != env_id:
                raise UserError(f"--pretrained: {run} was trained on {policy.env_id}, not {env_id}")
        if loaded:
            found[algo] = loaded
    return found


def evaluate_task(
    env_id: str, policies: dict[str, list[Policy]], episodes: int, seed: int, env_kwargs: dict[str, Any], reps: int
) -> dict[str, Any]:
    """Every policy of one task on the same episodes; the statistics of each."""
    per: dict[str, list[dict[str, Any]]] = {}
    timing: dict[str, float] = {}
    for name, runs in policies.items():
        started = time.perf_counter()
        per[name] = [run_episodes(p, episodes, seed, env_kwargs, env_id)["episodes"] for p in runs]
        timing[name] = time.perf_counter() - started
        print(f"  {env_id} {name}: {len(runs)} run(s) in {timing[name]:.1f} s", flush=True)
    classical = [n for n, runs in policies.items() if runs[0].env_id is None]
    slot = "time_in_window" in per[classical[0]][0]
    # the optimum of an episode, from the classical laws that flew it to the end (drag depends a little on
    # the path): in band every step and exactly drag's delta-v
    bounds = np.array([per[n][0]["return_bound"] for n in classical])
    whole = ~np.array([per[n][0]["ended_early"] for n in classical])
    optimum = np.where(whole.any(axis=0), (bounds * whole).sum(axis=0) / np.maximum(whole.sum(axis=0), 1), np.nan)
    returns = {n: np.array([run["return"] for run in of]) for n, of in per.items()}  # (seeds, episodes)
    iqm = {n: iqm_interval(r.reshape(-1, 1), reps) for n, r in returns.items()}
    best = max((n for n in classical if n != "noop"), key=lambda n: iqm[n][0])
    table: dict[str, Any] = {}
    for name, of_policy in per.items():
        r = returns[name]
        metric = lambda key, of=of_policy: np.array([run[key] for run in of], dtype=float)  # noqa: E731
        spent, drag = metric("delta_v_mps"), metric("drag_delta_v_mps")
        row = {
            "kind": "classical" if name in classical else "trained",
            "uses": list(policies[name][0].uses or []),
            **return_columns([p.name for p in policies[name]], iqm[name], r),
            "paired_vs_best_classical": None,
            "time_in_band": float(metric("time_in_band").mean()),
            "rms_sma_error_m": float(metric("rms_sma_error_m").mean()),
            "delta_v_mps": float(spent.mean()),
            "drag_delta_v_mps": float(drag.mean()),
            "delta_v_efficiency": float(drag.sum() / spent.sum()) if spent.sum() > 0 else None,
            "ended_early": int(metric("ended_early").sum()),
            "episodes": int(r.size),
            "seconds": timing[name],
            "normalized_return": (r / np.where(np.isfinite(optimum), optimum, np.nan)).tolist(),
        }
        if slot:
            row["time_in_window"] = float(metric("time_in_window").mean())
            row["rms_slot_error_m"] = float(metric("rms_slot_error_m").mean())
        paired = {law: mean_interval(r.mean(axis=0) - returns[law][0], reps) for law in classical if law != name}
        row["paired"] = {law: {"mean": m, "ci95": [lo, hi]} for law, (m, lo, hi) in paired.items()}
        row["paired_vs_best_classical"] = row["paired"].get(best)
        table[name] = row
    first = per[classical[0]][0]
    spread: dict[str, Any] = {"density_scale": _quantiles(first["density_scale"])}
    if "mean_density_kg_m3" in first:
        spread["mean_density_kg_m3"] = _quantiles(first["mean_density_kg_m3"])
    return {
        "best_classical": best,
        "optimum_mean": float(np.nanmean(optimum)),
        "optimum_per_episode": optimum.tolist(),
        "scenario_spread": spread,
        "policies": table,
        "slot": slot,
    }


def shift_rows(nominal: dict[str, Any], shifted: dict[str, Any], reps: int) -> dict[str, Any]:
    """Per policy: the return under a shift and its loss against the nominal run, paired per episode (each
    policy's mean over its training seeds, nominal minus shifted; mean with a 95 % bootstrap interval)."""
    out: dict[str, Any] = {}
    for name, row in shifted["policies"].items():
        base = np.array(nominal["policies"][name]["returns"]).mean(axis=0)
        loss, low, high = mean_interval(base - np.array(row["returns"]).mean(axis=0), reps)
        out[name] = {
            "return_iqm": row["return_iqm"],
            "return_mean": row["return_mean"],
            "loss_mean": loss,
            "loss_ci95": [low, high],
            "ended_early": row["ended_early"],
            "episodes": row["episodes"],
        }
    return out


def shift_markdown(env_id: str, task: dict[str, Any]) -> str:
    """The table of one task under every shift asked for: each policy's mean return and its loss."""
    names = list(task["shifts"])
    lines = [
        f"### {env_id} under shift",
        "",
        "Mean return on the same held-out episodes under each shift, and in brackets its change against the "
        "nominal run (shifted minus nominal, paired per episode: mean [95 % CI]); the smaller the loss, the more "
        "robust.",
        "",
        "| policy | uses | nominal | " + " | ".join(names) + " |",
        "|---|---|---|" + "---|" * len(names),
    ]
    for name, row in task["policies"].items():
        if name == "noop":
            continue
        cells = []
        for shift in names:
            c = task["shifts"][shift]["policies"][name]
            lo, hi = c["loss_ci95"]
            cells.append(f"{c['return_mean']:.1f} ({-c['loss_mean']:+.1f} [{-hi:+.1f}, {-lo:+.1f}])")
        uses = ", ".join(row["uses"]) or ("—" if row["kind"] == "trained" else "classical")
        lines.append(f"| {name} | {uses} | {row['return_mean']:.1f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _quantiles(values: list[float]) -> dict[str, float]:
    v = np.asarray(values, dtype=float)
    return {"min": float(v.min()), "median": float(np.median(v)), "max": float(v.max())}


def markdown(env_id: str, task: dict[str, Any], episodes: int, seed: int) -> str:
    slot = task["slot"]
    spread = task["scenario_spread"]
    lines = [
        f"### {env_id}",
        "",
        f"{episodes} held-out episodes (seeds {seed}..{seed + episodes - 1}), the same for every policy; "
        f"trained policies pool their training seeds. Optimum (mean): {task['optimum_mean']:.1f}. "
        f"Best classical: `{task['best_classical']}`. Density scale {_span(spread['density_scale'], '.2f')}"
        + (
            f"; mean density at the spacecraft {_span(spread['mean_density_kg_m3'], '.2e')} kg/m^3."
            if "mean_density_kg_m3" in spread
            else "."
        ),
        "",
        "| policy | uses | runs | return IQM [95 % CI] | mean | paired Δ vs best classical [95 % CI] | "
        + ("time in window | RMS slot error [m] | " if slot else "")
        + "time in band | RMS sma error [m] | Δv [m/s] | drag Δv [m/s] | Δv efficiency | ended early |",
        "|---|---|---|---|---|---|" + ("---|---|" if slot else "") + "---|---|---|---|---|---|",
        "| *bound* | | | ≤ optimum | ≤ optimum | | "
        + ("≤ 100 % | ≥ 0 | " if slot else "")
        + "≤ 100 % | ≥ 0 | ≥ drag Δv | | ≈ 1 | 0 |",
    ]
    for name, row in task["policies"].items():
        low, high = row["return_iqm_ci95"]
        paired = row["paired_vs_best_classical"]
        diff = "—" if paired is None else f"{paired['mean']:+.1f} [{paired['ci95'][0]:+.1f}, {paired['ci95'][1]:+.1f}]"
        eff, window = table_cells(row, slot)
        uses = ", ".join(row["uses"]) or ("—" if row["kind"] == "trained" else "classical")
        lines.append(
            f"| {name} | {uses} | {len(row['runs'])} | {row['return_iqm']:.1f} [{low:.1f}, {high:.1f}] | "
            f"{row['return_mean']:.1f} | {diff} | {window}{100 * row['time_in_band']:.2f} % | "
            f"{row['rms_sma_error_m']:.1f} | {row['delta_v_mps']:.3f} | {row['drag_delta_v_mps']:.3f} | {eff} | "
            f"{row['ended_early']} / {row['episodes']} |"
        )
    trained = [n for n, row in task["policies"].items() if row["kind"] == "trained"]
    laws = [n for n, row in task["policies"].items() if row["kind"] == "classical" and n != "noop"]
    if trained:
        lines += ["", "Paired return differences, trained minus classical, same episodes (mean [95 % CI]):", ""]
        lines += ["| trained | " + " | ".join(f"− {law}" for law in laws) + " |", "|---|" + "---|" * len(laws)]
        for name in trained:
            cells = [task["policies"][name]["paired"][law] for law in laws]
            lines.append(f"| {name} | " + " | ".join(
                f"{c['mean']:+.1f} [{c['ci95'][0]:+.1f}, {c['ci95'][1]:+.1f}]" for c in cells) + " |")  # fmt: skip
    return "\n".join(lines) + "\n"


END_TO_END = {"history", "recurrent"}
"""what an end-to-end entrant may use: memory, but no filter, planner or demonstrations (DESIGN's labels)"""


def _diff(paired: dict[str, Any]) -> str:
    return f"{paired['mean']:+.1f} [{paired['ci95'][0]:+.1f}, {paired['ci95'][1]:+.1f}]"


def headline(results: dict[str, Any]) -> str:
    """One line per task: the best law, the best learner and the best end-to-end learner, by mean return, with
    the paired differences the learning bars are about (learner against the best law, end-to-end against the
    task's dead band)."""
    lines = [
        "### Headline",
        "",
        "Mean return on the held-out episodes; paired differences per episode, mean [95 % bootstrap CI]; "
        "end to end: memory allowed, no filter, planner or demonstrations.",
        "",
        "| task | best law | best learner (uses) | learner − best law | best end-to-end | end-to-end − dead band |",
        "|---|---|---|---|---|---|",
    ]
    for env_id, task in results["tasks"].items():
        if task.get("flock"):
            continue
        rows = task["policies"]
        law = task["best_classical"]
        trained = {n: r for n, r in rows.items() if r["kind"] == "trained"}
        if not trained:
            continue
        best = max(trained, key=lambda n: trained[n]["return_mean"])
        e2e = {n: r for n, r in trained.items() if set(r["uses"]) <= END_TO_END}
        band = "slot_deadband" if task["slot"] else "deadband"
        cells = [f"`{law}` {rows[law]['return_mean']:.1f}",
                 f"`{best}` ({', '.join(trained[best]['uses']) or '—'}) {trained[best]['return_mean']:.1f}",
                 _diff(trained[best]["paired"][law])]  # fmt: skip
        if e2e:
            top = max(e2e, key=lambda n: e2e[n]["return_mean"])
            cells += [f"`{top}` {e2e[top]['return_mean']:.1f}", f"{_diff(e2e[top]['paired'][band])} vs `{band}`"]
        else:
            cells += ["—", "—"]
        lines.append(f"| {env_id} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def section(env_id: str, task: dict[str, Any], results: dict[str, Any]) -> str:
    """The markdown of one task of `results` (and its shifts), from its stored rows."""
    if task.get("flock"):
        return flock.markdown(task, results.get("flock_episodes", flock.FLOCK_EPISODES), results["seed"])
    text = markdown(env_id, task, results["episodes"], results["seed"])
    return text + ("\n" + shift_markdown(env_id, task) if "shifts" in task else "")


def previous_results(out: Path, tasks: list[str]) -> dict[str, Any]:
    """--update: the results already in `out` (UserError when there are none)."""
    path = out / "results.json"
    if not path.is_file() or not (out / "results.md").is_file():
        raise UserError(f"--update: {path} or results.md not found (nothing to update)")
    return dict(json.loads(path.read_text()))


def _span(q: dict[str, float], fmt: str) -> str:
    return f"{q['min']:{fmt}} .. {q['max']:{fmt}} (median {q['median']:{fmt}})"


def plots(env_id: str, task: dict[str, Any], folder: Path) -> list[str]:
    """The performance profile (return / optimum) and the IQM intervals of one task."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from rliable import library as rly
    from rliable import plot_utils

    names = [n for n in task["policies"] if n != "noop"]
    scores = {n: np.nan_to_num(np.array(task["policies"][n]["normalized_return"]).reshape(-1, 1)) for n in names}
    taus = np.linspace(0.5, 1.05, 56)
    np.random.seed(0)  # noqa: NPY002  rliable's profile bootstrap draws from numpy's global generator
    profiles, cis = rly.create_performance_profile(scores, taus, reps=500)
    fig = Figure(figsize=(7, 4), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    plot_utils.plot_performance_profiles(profiles, taus, performance_profile_cis=cis, ax=ax,
                                         xlabel="return / optimum (τ)", ylabel="fraction of episodes > τ")  # fmt: skip
    ax.legend(names, fontsize=7, loc="lower left")
    ax.set_title(f"{env_id}: performance profiles", fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / f"{env_id}_profile.png")

    fig = Figure(figsize=(7, 0.45 * len(names) + 1.2), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for k, n in enumerate(names):
        row = task["policies"][n]
        low, high = row["return_iqm_ci95"]
        ax.plot([low, high], [k, k], lw=6, alpha=0.5, color="tab:blue" if row["kind"] == "trained" else "tab:gray")
        ax.plot([row["return_iqm"]], [k], "k|", ms=12)
    ax.axvline(task["optimum_mean"], color="tab:green", ls="--", lw=1, label="optimum (mean)")
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.set_xlabel("return: IQM and 95 % CI")
    ax.set_title(f"{env_id}", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(folder / f"{env_id}_iqm.png")
    return [f"{env_id}_profile.png", f"{env_id}_iqm.png"]


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    episodes = QUICK_EPISODES if args.quick else args.episodes
    env_kwargs = {"episode_days": QUICK_DAYS} if args.quick else {}
    reps = QUICK_REPS if args.quick else REPS
    notes: list[str] = []
    shifts = args.shift or []
    if "list" in shifts:
        print(shift_list())
        return 0
    try:
        for name in shifts:
            if name not in SHIFTS:
                raise UserError(f"--shift: {name!r} is not one of {', '.join(SHIFTS)} (--shift list describes them)")
        if shifts and args.env and set(args.env) - set(SHIFT_TASKS):
            raise UserError(f"--shift: the shifts change the realistic tasks only ({', '.join(SHIFT_TASKS)})")
        if args.out.exists() and not args.out.is_dir():
            raise UserError(f"--out: {args.out} is a file, not a folder")
        if args.seed < 1000:
            raise UserError(f"--seed: {args.seed} overlaps the training and tuning seeds (use >= 1000)")
        if not args.pretrained.is_dir():
            raise UserError(f"--pretrained: {args.pretrained} is not a folder")
        tasks = args.env or list(ENV_IDS + FLOCK_IDS)
        policies: dict[str, Any] = {
            env_id: flock.policies_for(args.pretrained, notes)
            if flock.is_flock(env_id)
            else policies_for(env_id, args.pretrained, episodes, notes)
            for env_id in tasks
        }
        earlier = previous_results(args.out, tasks) if args.update else None
        if earlier is not None and (earlier["seed"], earlier["quick"]) != (args.seed, args.quick):
            raise UserError(f"--update: {args.out} holds a run of --seed {earlier['seed']} (quick: {earlier['quick']})")
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for note in notes:
        print(f"note: {note}")
    import torch

    torch.set_num_threads(1)
    started = time.time()
    flocks = QUICK_FLOCK_EPISODES if args.quick else args.flock_episodes
    flock_kwargs = {"episode_days": QUICK_FLOCK_DAYS} if args.quick else {}
    results = {
        "episodes": episodes,
        "flock_episodes": flocks,
        "seed": args.seed,
        "quick": args.quick,
        "env_kwargs": env_kwargs,
        "bootstrap_reps": reps,
        "tasks": {},
    }
    if earlier is not None:  # --update: the tasks not evaluated now, as published
        results["tasks"] = {k: v for k, v in earlier["tasks"].items() if k not in tasks}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".bench-", dir=args.out.parent))
    try:
        files = ["results.json", "results.md"]
        if earlier is not None:
            files += [f for f in earlier.get("files", []) if f not in files and f.split("_")[0] in results["tasks"]]
            for f in files[2:]:
                shutil.copy2(args.out / f, staging / f)
        for env_id in tasks:
            if flock.is_flock(env_id):
                task = flock.evaluate(policies[env_id], flocks, args.seed, flock_kwargs, reps)
                results["tasks"][env_id] = task
                continue
            task = evaluate_task(env_id, policies[env_id], episodes, args.seed, env_kwargs, reps)
            results["tasks"][env_id] = task
            if shifts and env_id in SHIFT_TASKS:
                task["shifts"] = {}
                for name in shifts:
                    print(f"  shift {name}:", flush=True)
                    kwargs = {**env_kwargs, **SHIFTS[name][0]}
                    shifted = evaluate_task(env_id, policies[env_id], episodes, args.seed, kwargs, reps)
                    task["shifts"][name] = {"env_kwargs": kwargs, "policies": shift_rows(task, shifted, reps)}
            files += plots(env_id, task, staging)
        results["seconds"] = time.time() - started
        results["files"] = files
        # the registry's order, whatever was updated: the headline's rows and the sections read task by task
        results["tasks"] = {e: results["tasks"][e] for e in ENV_IDS + FLOCK_IDS if e in results["tasks"]}
        sections = [section(env_id, task, results) for env_id, task in results["tasks"].items()]
        command = "python agents/benchmark.py" + (" --quick" if args.quick else "")
        command += "".join(f" --env {e}" for e in args.env or [])
        command += "".join(f" --shift {name}" for name in shifts) + (" --update" if args.update else "") + " --out DIR"
        made = f"Made by `{command}` in {results['seconds']:.0f} s."
        if earlier is not None:
            before = earlier.get("made_by") or [(args.out / "results.md").read_text().split("\n\n", 1)[0]]
            results["made_by"] = [line for line in before if not line.startswith(tuple(tasks))]
            results["made_by"].append(f"{', '.join(tasks)}: {made}")
        else:
            results["made_by"] = [made]
        head = "\n".join(results["made_by"]) + "\n\n"  # one paragraph (the docs' pages drop it)
        (staging / "results.md").write_text(head + "\n".join([headline(results), *sections]))
        (staging / "results.json").write_text(json.dumps(results, indent=1))
        publish(staging, args.out, "results.json")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print((args.out / "results.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
