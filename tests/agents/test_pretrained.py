"""The shipped policies (agents/pretrained/<env id>/<entrant>/seed<k>/) are what the README publishes."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from orbit_gym import ENV_IDS, FLOCK_IDS

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "agents"))
import flock
from evaluate import load_policy, run_episodes
from runs import ENTRANTS, NOT_SHIPPED

pytest.importorskip("stable_baselines3")
ROOT = Path(__file__).resolve().parents[2]

PRETRAINED = ROOT / "agents" / "pretrained"
PUBLISHED = PRETRAINED / "benchmark" / "results.json"
RUNS = sorted(PRETRAINED.glob("*/*/seed*"))
EPISODES = 10  # the first ten of the published held-out episodes
FLOCKS = 2  # the first two of the published held-out flocks (~8 s each)


def test_every_task_and_entrant_ships_three_training_seeds_that_say_what_they_use() -> None:
    import yaml
    from ensemble import member_seeds
    from train_pretrained import entry, has_entry

    for env_id in ENV_IDS + FLOCK_IDS:
        for entrant in ENTRANTS:
            if (env_id, entrant) in NOT_SHIPPED:
                assert not (PRETRAINED / env_id / entrant).exists(), f"{env_id} {entrant}: in runs.NOT_SHIPPED"
                continue
            if not has_entry(entrant, env_id):
                continue
            seeds = sorted(p.name for p in (PRETRAINED / env_id / entrant).glob("seed*"))
            assert seeds == ["seed0", "seed1", "seed2"], (env_id, entrant)
            for seed in seeds:
                for name in ("model.zip", "vecnormalize.pkl", "config.yml", "command.txt", "evaluations.npz"):
                    assert (PRETRAINED / env_id / entrant / seed / name).is_file(), (env_id, entrant, seed, name)
                config = yaml.safe_load((PRETRAINED / env_id / entrant / seed / "config.yml").read_text())
                assert set(config["uses"]) <= {"history", "recurrent", "filter", "planner", "demonstrations"}
                assert ("recurrent" in config["uses"]) == (config["algo"] == "recurrent_ppo"), (env_id, entrant)
                members = PRETRAINED / env_id / entrant / seed / "members"  # a snapshot ensemble's other members
                trainings = entry(entrant, env_id).get("ensemble_seeds") or 1  # a seed ensemble's, too
                if trainings > 1:
                    assert config["member_seeds"] == member_seeds(int(seed[4:]), trainings), (env_id, entrant, seed)
                size = (config.get("ensemble") or 1) * trainings - 1
                assert len(list(members.glob("*_steps.pt"))) == len(list(members.glob("*_steps.pkl"))) == size


def test_train_pretrained_retrains_what_is_shipped() -> None:
    """Its default plan is exactly the shipped runs; a pair in NOT_SHIPPED trains only when named."""
    from train_pretrained import planned

    shipped = {(r.parts[-3], r.parts[-2], int(r.name[4:])) for r in RUNS}
    assert set(planned(None, None, [0, 1, 2])) == shipped
    pair = sorted(NOT_SHIPPED)[0]
    assert planned([pair[0]], [pair[1]], [0]) == [(*pair, 0)]
    assert (*pair, 0) not in planned([pair[0]], None, [0])


def test_the_readme_publishes_the_benchmark_table() -> None:
    """The README's headline is the published one, which is what the published results say; the docs' agents
    page takes every published table from results.md itself (docs/hooks.py)."""
    from benchmark import headline

    table = (PRETRAINED / "benchmark" / "results.md").read_text()
    published = headline(json.loads(PUBLISHED.read_text()))
    assert published in table
    body = published.split("\n", 2)[2].strip()  # without its heading
    assert body in (ROOT / "README.md").read_text()
    assert "<!-- benchmark -->" in (ROOT / "docs" / "agents.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("run", RUNS, ids=[f"{r.parts[-3]}-{r.parts[-2]}-{r.name}" for r in RUNS])
def test_a_shipped_policy_flies_its_published_episodes(run: Path) -> None:
    """The returns of the published benchmark, episode by episode: bit for bit on the machine that published
    them, within 2 % elsewhere. Across CPUs torch's last bits differ, and a closed loop with discrete
    decisions can turn that into another episode. A residual on a planner did so on an AMD EPYC host in 1 of
    10 episodes (SlotKeep-v0 and -v1 `residual_ppo`; the commit that published them fails there alike). So
    at least 8 of the 10 must match, and their mean must be within 3 %."""
    env_id, algo = run.parts[-3], run.parts[-2]
    published = json.loads(PUBLISHED.read_text())
    row = published["tasks"][env_id]["policies"][algo]
    k = row["runs"].index(f"{algo}-{run.name}")
    if env_id in FLOCK_IDS:
        import yaml

        policy = flock.load(run, yaml.safe_load((run / "config.yml").read_text()), [])
        returns = flock.run_episodes(policy, FLOCKS, published["seed"], {})["return"]
        assert np.allclose(returns, row["returns"][k][:FLOCKS], rtol=0.02, atol=2.0), (returns, row["returns"][k])
        return
    policy = load_policy(str(run), EPISODES, None, [])
    returns = run_episodes(policy, EPISODES, published["seed"], {}, env_id)["episodes"]["return"]
    expected = np.array(row["returns"][k][:EPISODES])
    match = np.isclose(returns, expected, rtol=0.02, atol=2.0)
    assert match.sum() >= EPISODES - 2, (returns, expected)
    assert abs(np.mean(returns) - expected.mean()) <= 0.03 * abs(expected.mean()) + 2.0, (returns, expected)
