"""Two Ray nodes on loopback (`ray.cluster_utils.Cluster`): an env runner on each samples, a PPO iteration
completes, and its results have the shape of the same run on one node."""

from __future__ import annotations

from typing import Any

import pytest

pytest.importorskip("ray.rllib")

import ray
from ray.cluster_utils import Cluster

from orbit_gym.envs.layout import S_TIME
from orbit_gym.rllib import register_rllib_envs, runtime_env
from tests.rllib.test_rllib_local import ppo_config


def flat_keys(tree: dict[str, Any], prefix: str = "") -> set[str]:
    keys: set[str] = set()
    for k, v in tree.items():
        if k in ("config", "date", "hostname", "node_ip", "pid", "timestamp", "trial_id", "timers", "perf"):
            continue
        keys |= flat_keys(v, f"{prefix}{k}/") if isinstance(v, dict) else {prefix + k}
    return keys


def train_on(cpus_per_node: list[int]) -> tuple[list[str], list[float], dict[str, Any]]:
    """(node of each env runner, the simulated time its satellites reached [s], the iteration's results) of one
    PPO iteration with two env runners on a fresh cluster of len(cpus_per_node) nodes."""
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": cpus_per_node[0], "include_dashboard": False})
    for cpus in cpus_per_node[1:]:
        cluster.add_node(num_cpus=cpus)
    cluster.wait_for_nodes()
    try:
        ray.init(address=cluster.address, runtime_env=runtime_env(), logging_level="ERROR")
        register_rllib_envs()
        algo = ppo_config(num_env_runners=2).build_algo()
        try:
            result = algo.train()
            probe = algo.env_runner_group.foreach_env_runner(
                lambda r: (ray.get_runtime_context().get_node_id(), float(r.env.unwrapped._sim[:, S_TIME].max())),
                local_env_runner=False,
            )
        finally:
            algo.stop()
    finally:
        ray.shutdown()
        cluster.shutdown()
    nodes, steps = zip(*probe, strict=True)
    return list(nodes), list(steps), result


@pytest.mark.slow
def test_env_runners_on_two_nodes_train_as_on_one() -> None:
    nodes, sim_time, result = train_on([1, 1])
    assert len(set(nodes)) == 2, nodes  # one env runner on each node
    assert all(t > 0 for t in sim_time), sim_time  # and each stepped its satellites
    assert result["training_iteration"] == 1
    assert result["env_runners"]["num_env_steps_sampled"] == 2 * 256  # the batch: 2 runners x 4 envs x 64
    assert result["env_runners"]["orbit"]["time_in_band"] >= 0.0

    one_nodes, _, one_result = train_on([2])
    assert len(set(one_nodes)) == 1
    assert flat_keys(result) == flat_keys(one_result)


@pytest.mark.slow
def test_the_training_script_joins_a_running_cluster(tmp_path: Any) -> None:
    """train_rllib.py --address: a driver in another process joins the two-node cluster (its auth token and
    all), ships orbit_gym in the runtime_env, and trains with an env runner on each node."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
    cluster.add_node(num_cpus=1)
    cluster.wait_for_nodes()
    try:
        out = tmp_path / "run"
        done = subprocess.run(
            [sys.executable, str(root / "agents" / "train_rllib.py"), "--address", cluster.address, "--out",
             str(out), "--iterations", "1", "--num-env-runners", "2", "--num-envs-per-runner", "4",
             "--ship-package", "--env-kwargs", '{"episode_days": 0.25}'],
            capture_output=True, text=True, cwd=root, timeout=600,
        )  # fmt: skip
    finally:
        cluster.shutdown()
    assert done.returncode == 0, done.stderr[-3000:]
    assert "threads: env runners numba 1 (workqueue), torch 1" in done.stdout, done.stdout
    assert "env runners: 2 on 2 nodes" in done.stdout, done.stdout
    progress = json.loads((out / "progress.jsonl").read_text())
    assert progress["training_iteration"] == 1 and progress["fault_tolerance/num_healthy_workers"] == 2
    assert progress["env_runners/num_env_steps_sampled"] >= 4096
