"""The classical baselines of the benchmark: floors they reach on fixed seeds, a consistent filter, an exact QP."""

import sys
from pathlib import Path

import numpy as np
import pytest

from orbit_gym.controllers import CONTROLLERS, MPC, KalmanFeedback, SlotMPC
from orbit_gym.envs import vector_env_class

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "agents"))
from evaluate import Policy, run_episodes

SEEDS = 20  # the training seeds 0..19 (the controllers' tuning seeds): fixed, and where the floors were measured

# (task, law): floor of time in band, time in window (SlotKeep-v0), delta-v efficiency, most early ends.
# Measured on these seeds: OrbitKeep-v0 every law 100 % in band, efficiency 1.003-1.004; realistic deadband
# 99.6 %, kalman_feedback 99.6 %, mpc 99.9 %; slot_deadband 91.3 % in window (3 ended), slot_mpc 98.3 % (0).
FLOORS = {
    ("OrbitKeep-v0", "deadband"): (0.99, None, 0.97, 0),
    ("OrbitKeep-v0", "feedback"): (0.99, None, 0.97, 0),
    ("OrbitKeep-v0", "kalman_feedback"): (0.99, None, 0.97, 0),
    ("OrbitKeep-v0", "mpc"): (0.99, None, 0.97, 0),
    ("OrbitKeepRealistic-v0", "deadband"): (0.98, None, 0.97, 1),
    ("OrbitKeepRealistic-v0", "kalman_feedback"): (0.98, None, 0.97, 1),
    ("OrbitKeepRealistic-v0", "mpc"): (0.99, None, 0.97, 0),
    ("SlotKeep-v0", "slot_deadband"): (0.9, 0.88, 0.97, 4),
    ("SlotKeep-v0", "slot_mpc"): (0.99, 0.97, 0.97, 0),
}


@pytest.fixture(scope="module")
def summaries() -> dict[tuple[str, str], dict]:  # type: ignore[type-arg]
    return {
        (env_id, law): run_episodes(Policy(law, CONTROLLERS[law]()), SEEDS, 0, {}, env_id=env_id)["summary"]
        for env_id, law in FLOORS
    }


@pytest.mark.slow
@pytest.mark.parametrize("key", list(FLOORS), ids=[f"{t}-{law}" for t, law in FLOORS])
def test_each_classical_baseline_meets_its_floor(summaries: dict, key: tuple[str, str]) -> None:  # type: ignore[type-arg]
    band, window, efficiency, ended = FLOORS[key]
    s = summaries[key]
    assert s["time_in_band"] >= band
    if window is not None:
        assert s["time_in_window"] >= window
    assert s["delta_v_efficiency"] >= efficiency
    assert s["episodes_ended_early"] <= ended


@pytest.mark.slow
def test_mpc_is_at_least_as_good_as_the_best_law_it_was_built_to_beat(summaries: dict) -> None:  # type: ignore[type-arg]
    assert (
        summaries["OrbitKeepRealistic-v0", "mpc"]["return_mean"]
        >= (summaries["OrbitKeepRealistic-v0", "kalman_feedback"]["return_mean"])
    )
    assert (
        summaries["SlotKeep-v0", "slot_mpc"]["return_mean"] > summaries["SlotKeep-v0", "slot_deadband"]["return_mean"]
    )


def _filter_run(law: KalmanFeedback, n: int = 20, steps: int = 1440) -> dict[str, float]:
    """Realised against predicted variances of the filter riding on the law, after a 50-step settling."""
    env = vector_env_class("OrbitKeepRealistic-v0")(n)
    band = env.config.band_m
    obs, info = env.reset(seed=5000)
    state, start = None, np.ones(n, dtype=bool)
    errors, predicted, innovations, innovation_var = [], [], [], []
    for t in range(steps):
        if state is not None and t > 50:
            e = state[:, 0] + state[:, 1] + law.band_per_step * obs[:, 8]
            innovations.append(obs[:, 0] - e)
            innovation_var.append(state[:, 2] + 2 * state[:, 3] + state[:, 4] + law.sigma**2)
        action, state = law.predict(obs, state=state, episode_start=start)
        start[:] = False
        if t > 50:
            errors.append(state[:, 0] - info["sma_error_m"] / band)
            predicted.append(state[:, 2])
        obs, _, terminated, _truncated, info = env.step(action)
        assert not terminated.any()
    return {
        "estimate": float(np.var(errors) / np.mean(predicted)),
        "innovation": float(np.var(innovations) / np.mean(innovation_var)),
        "bias": float(np.mean(errors) / np.sqrt(np.mean(predicted))),
    }


@pytest.mark.slow
def test_the_filter_predicts_its_own_error() -> None:
    """With the rate noise that describes this task's drag (q = 2.5e-4 band/step a step, from this check), the
    estimate error's variance is the covariance the filter carries, within 20 %; its innovations have their
    predicted variance too. The law's tuned q = 0.002 (a faster filter, better returns) over-predicts its
    error (realised / predicted ~0.77): conservative, and its innovations still match within 10 %."""
    consistent = _filter_run(KalmanFeedback(rate_noise=2.5e-4))
    assert 0.8 <= consistent["estimate"] <= 1.2 and 0.8 <= consistent["innovation"] <= 1.2
    assert abs(consistent["bias"]) < 0.1
    tuned = _filter_run(KalmanFeedback())
    assert 0.6 <= tuned["estimate"] <= 1.0 and 0.9 <= tuned["innovation"] <= 1.1


@pytest.mark.parametrize("law", [MPC(horizon=24), SlotMPC(horizon=24)], ids=["band", "slot"])
def test_the_mpc_plan_solves_its_qp(law: MPC) -> None:
    """FISTA's plan against scipy's bounded quasi-Newton on the same QP, with random states and bounds."""
    optimize = pytest.importorskip("scipy.optimize")
    law = type(law)(horizon=24, iterations=3000)
    rng = np.random.default_rng(1)
    n, h = 5, law.horizon
    s = np.zeros((n, 6 + h))
    s[:, 0] = rng.uniform(-1.0, 1.0, n)
    s[:, 1] = rng.uniform(-0.08, 0.0, n)
    obs = np.zeros((n, law.obs_size), dtype=np.float32)
    obs[:, 0] = rng.uniform(-1.0, 1.0, n)  # the slot error (SlotKeep-v0's first entry)
    y_free = law._outputs(s, obs)
    ub = rng.uniform(0.0, 1.0, (n, h))
    u = law.plan(y_free, ub, np.zeros((n, h)))
    g = law._gain

    def cost(x: np.ndarray, k: int) -> float:
        y = y_free[k] + g @ x
        return float(y @ y + law.propellant_weight * x.sum())

    for k in range(n):
        ref = optimize.minimize(
            cost, np.zeros(h), args=(k,), method="L-BFGS-B", bounds=list(zip(np.zeros(h), ub[k], strict=True)),
            jac=lambda x, k=k: 2 * g.T @ (y_free[k] + g @ x) + law.propellant_weight, options={"ftol": 1e-15},
        )  # fmt: skip
        assert cost(u[k], k) <= ref.fun + 1e-6 * max(1.0, abs(ref.fun))
        assert np.all(u[k] >= 0.0) and np.all(u[k] <= ub[k])


def test_mpc_bounds_follow_the_outage_and_the_shadow() -> None:
    law = MPC(horizon=36)
    obs = np.zeros((3, 18), dtype=np.float32)
    o = 10
    obs[:, o + 3] = 1.0  # full battery
    obs[:, o + 4] = 1.0  # thruster available
    obs[:, o + 5] = 1.0  # no outage within a day
    obs[:, o + 1], obs[:, o + 2] = 0.5, 0.85  # shadow from half an orbit on, for 35 % of it
    obs[1, o + 5] = 2 * 600 / 86400  # an outage in two steps
    obs[2, o + 3] = 0.7  # battery at its reserve
    ub = law.bounds(obs)
    assert ub.shape == (3, 36) and np.all((ub >= 0) & (ub <= 1))
    assert ub[0, 0] == 1.0 and ub[0, 6] < 1.0  # sunlit now; step 6 (0.66 orbit) in the shadow
    assert np.all(ub[1, 2:32] == 0.0) and ub[1, 1] == 1.0  # the announced outage, its assumed 30 steps
    assert ub[2, 6] == 0.0 and ub[2, 0] == 1.0  # no battery: nothing in the dark, all in the sun
    assert np.all(MPC().bounds(np.zeros((2, 10), dtype=np.float32)) == 1.0)  # OrbitKeep-v0: no limits seen
