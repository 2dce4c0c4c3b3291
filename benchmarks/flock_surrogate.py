"""Where the flock's learning gap goes: PPO trained on cheap samples of a linearised flock, flown on PhaseDrag-v0.

    .venv/bin/python benchmarks/flock_surrogate.py [--entrant shared_ppo] [--flocks 1000] [--episodes 20] [--out DIR]

The shipped flock entrants (`ppo`, `shared_ppo`) see 100 flocks a seed, since a simulated flock-day costs
~10-20 ms of Cowell integration, and do not learn to phase. This script asks whether that is the budget: it
trains an entrant's recipe (`--entrant`: `shared_ppo`, `ppo` or `residual_ppo`, the settings of its file in
`agents/hyperparams/`, its wrappers and multi-agent view included) with a larger budget on
`LinearFlockEnv`, PhaseDrag-v0 with its day replaced by the linearised dynamics that `phase_lp_mpc` plans
with (Sin, Arcak & Packard, arXiv 1710.00104, Sec. II: each day a satellite's semi-major axis falls by its
decay at its high-drag share, and its mean motion follows Kepler's third law), then flies the policy,
unchanged, on PhaseDrag-v0's held-out flocks (seeds 1000-1019, the published benchmark's) and pairs its
returns with the published laws'.

The surrogate keeps everything else of PhaseDrag-v0 (it subclasses it): the slots, the hidden per-satellite
errors, pre-emption, orbit-determination noise, the reward and the ends. Its decay at the low-drag attitude is
measured on each episode's commissioning day (one real day of the kernel: the start date's NRLMSIS density),
then grows as exp(-dh / 60 km) with the altitude given up (the density's scale height near 500 km) and varies
from day to day by a common factor (a log-normal AR(1), sigma 0.3, correlation 0.99 a day: space weather the
model does not know). A day costs 0.16 ms against the Cowell env's 9.3 ms (idle machine), and a reset 0.2 s
(the real commissioning day and the episode's hourly rows).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import orbit_gym  # noqa: F401
from orbit_gym.envs.phase_drag import PhaseDragEnv
from orbit_gym.physics import MU_EARTH, R_EARTH
from orbit_gym.physics.forces import energy_sma_many
from orbit_gym.physics.phasing import DAY_S, F_PHASE, F_RATE, F_SMA, F_STEPS

ROOT = Path(__file__).resolve().parents[1]

SCALE_HEIGHT_M = 60e3
"""the density's scale height near 500 km [m] (NRLMSIS at moderate activity: 55-70 km)"""
WEATHER_SIGMA, WEATHER_RHO = 0.3, 0.99
"""the log-density factor common to the flock: stationary sigma, one-day correlation (~100 days: the solar
rotations and the cycle's trend over a year, which the commissioning day does not see)"""


class LinearFlockEnv(PhaseDragEnv):
    """PhaseDrag-v0 with every day after commissioning flown on the linearised relative dynamics."""

    def _advance(self, share: NDArray[np.float64], day: int) -> NDArray[np.float64]:
        if day == 0:  # commissioning: one real day measures the start date's decay at the low-drag attitude
            # the energy semi-major axis with the zonal potential: free of J2's short-period swing
            before = energy_sma_many(self._states, self._force.params)
            sma = super()._advance(share, day)
            self._low_loss = np.maximum(before - self._out[:, F_SMA], 0.0) * (self.config.ballistic_low / self._b_low)
            self._sma_lin = self._out[:, F_SMA].copy()
            self._rate0 = self._out[:, F_RATE].copy()
            self._a_ref = self._sma_lin.copy()
            self._weather = 0.0
            return sma
        rng = self.np_random
        self._weather = WEATHER_RHO * self._weather + math.sqrt(1.0 - WEATHER_RHO**2) * WEATHER_SIGMA * float(
            rng.standard_normal()
        )
        scale = (self._b_low + share * self._authority) / self.config.ballistic_low
        given_up = self._a_ref - self._sma_lin
        loss = self._low_loss * scale * np.exp(given_up / SCALE_HEIGHT_M + self._weather)
        self._sma_lin = self._sma_lin - loss
        n_new = np.sqrt(MU_EARTH / np.maximum(self._sma_lin, 1.0) ** 3)
        rate_old = self._out[:, F_RATE].copy()
        rate_new = self._rate0 + n_new - np.sqrt(MU_EARTH / self._a_ref**3)
        self._out[:, F_PHASE] = np.mod(self._out[:, F_PHASE] + 0.5 * (rate_old + rate_new) * DAY_S, 2.0 * math.pi)
        self._out[:, F_RATE] = rate_new
        self._out[:, F_SMA] = self._sma_lin
        floor = R_EARTH + self._floor
        self._out[:, F_STEPS] = np.where(self._sma_lin < floor, 0, self.config.substeps_per_day)
        return np.maximum(self._sma_lin, floor)


def surrogate_env(wrappers: list[dict[str, Any]]) -> Any:
    """`LinearFlockEnv` behind an entrant's `orbit_gym.wrappers` (it answers to PhaseDrag-v0's spec, whose
    interface it has)."""
    import gymnasium as gym

    from orbit_gym.wrappers import wrap

    env = LinearFlockEnv()
    env.spec = gym.spec("PhaseDrag-v0")
    return wrap(env, wrappers)


def surrogate_parallel_env(**kwargs: Any) -> Any:
    """The PettingZoo view (`orbit_gym.multiagent.phase_drag_v0`) over `LinearFlockEnv`."""
    from orbit_gym.multiagent.phase_drag_v0 import PhaseDragParallelEnv

    par = PhaseDragParallelEnv(**kwargs)
    par.env = LinearFlockEnv(**{k: v for k, v in kwargs.items() if k != "reward"})
    return par


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--entrant", choices=("shared_ppo", "ppo", "residual_ppo"), default="shared_ppo")
    p.add_argument("--flocks", type=int, default=1000, help="training flocks of 365 days (the shipped runs: 100)")
    p.add_argument("--episodes", type=int, default=20, help="held-out PhaseDrag-v0 flocks (seeds 1000..)")
    p.add_argument("--seed", type=int, default=0, help="training seed")
    p.add_argument("--n-envs", type=int, default=4, help="surrogate flocks side by side")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "flock_surrogate")
    args = p.parse_args(argv)
    sys.path.insert(0, str(ROOT / "agents"))  # the flock's episodes and the benchmark's statistics
    import torch
    import yaml
    from flock import FlockPolicy, run_episodes
    from intervals import iqm_interval, mean_interval
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor, VecNormalize

    from orbit_gym.sb3 import SharedPolicyVecEnv
    from orbit_gym.wrappers import uses

    torch.set_num_threads(1)  # as agents/train.py: one core a run
    hp = yaml.safe_load((ROOT / "agents" / "hyperparams" / f"{args.entrant}.yml").read_text())["PhaseDrag-v0"]
    multiagent, wrappers = hp.pop("multiagent", None), hp.pop("wrappers", [])
    for key in ("n_envs", "n_timesteps", "policy", "normalize"):
        hp.pop(key)
    if multiagent is not None:
        venv: Any = SharedPolicyVecEnv(lambda: surrogate_parallel_env(**multiagent), args.n_envs)
    else:
        venv = DummyVecEnv([lambda: surrogate_env(wrappers) for _ in range(args.n_envs)])
    steps = args.flocks * 365 * (12 if multiagent is not None else 1)  # SB3 counts every agent's step
    venv.seed(args.seed)
    venv = VecNormalize(VecMonitor(venv), gamma=hp["gamma"])
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu", verbose=0, **hp)
    started = time.perf_counter()
    done_steps = 0
    chunk = hp["n_steps"] * venv.num_envs * 20
    while done_steps < steps:
        model.learn(min(chunk, steps - done_steps), reset_num_timesteps=False)
        done_steps = model.num_timesteps
        buf = [e["r"] for e in model.ep_info_buffer]
        mean = float(np.mean(buf)) if buf else float("nan")
        print(f"[{done_steps:,} steps, {time.perf_counter() - started:.0f} s] training return {mean:.1f} "
              f"(mean of the last {len(buf)} episodes: an agent's own with multiagent)", flush=True)  # fmt: skip
    train_s = time.perf_counter() - started
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "model.zip")
    venv.save(str(args.out / "vecnormalize.pkl"))
    venv.training, venv.norm_reward = False, False
    policy = FlockPolicy(args.entrant, model, venv, multiagent, {}, uses(wrappers), wrappers=wrappers)
    flown = run_episodes(policy, args.episodes, 1000, {})
    published = json.loads((ROOT / "agents" / "pretrained" / "benchmark" / "results.json").read_text())
    laws = published["tasks"]["PhaseDrag-v0"]["policies"]
    r = np.array(flown["return"])
    iqm, low, high = iqm_interval(r.reshape(-1, 1), 2000)
    report: dict[str, Any] = {
        "entrant": args.entrant,
        "flocks": args.flocks,
        "steps": done_steps,
        "train_seconds": train_s,
        "return_iqm": [iqm, low, high],
        "phased": float(np.mean(flown["phased"])),
        "days": float(np.mean(flown["days"])),
        "altitude_loss_km": float(np.mean(flown["altitude_loss_km"])),
        "episodes": flown,
    }
    print(f"{args.entrant} trained on {args.flocks:,} linearised flocks in {train_s:.0f} s; on PhaseDrag-v0's "
          f"held-out flocks: return IQM {iqm:.1f} [{low:.1f}, {high:.1f}], phased {100 * report['phased']:.0f} %, "
          f"days {report['days']:.0f}, altitude lost {report['altitude_loss_km']:.1f} km")  # fmt: skip
    for law in ("phase_pd", "phase_lp_mpc"):
        ref = np.array(laws[law]["per_run"][0]["return"][: args.episodes])
        ref_days = np.array(laws[law]["per_run"][0]["days"][: args.episodes])
        dr = mean_interval(r - ref, 2000)
        dd = mean_interval(np.array(flown["days"]) - ref_days, 2000)
        report[f"paired_vs_{law}"] = {"return": dr, "days": dd}
        print(f"  paired vs {law}: return {dr[0]:+.1f} [{dr[1]:+.1f}, {dr[2]:+.1f}], "
              f"days {dd[0]:+.1f} [{dd[1]:+.1f}, {dd[2]:+.1f}]")  # fmt: skip
    (args.out / "report.json").write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
