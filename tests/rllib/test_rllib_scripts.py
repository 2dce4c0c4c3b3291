"""agents/train_rllib.py as a user runs it: bad input, a short run, resume, SAC, and evaluate.py on the run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytest.importorskip("ray.rllib")

ROOT = Path(__file__).resolve().parents[2]
TRAIN = [sys.executable, str(ROOT / "agents" / "train_rllib.py")]
EVALUATE = [sys.executable, str(ROOT / "agents" / "evaluate.py")]
KWARGS = '{"band_m": 300, "episode_days": 0.25}'
SMALL = ["--num-envs-per-runner", "8", "--env-kwargs", KWARGS, "--log-every", "1"]


def _run(args: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, capture_output=True, text=True, cwd=ROOT, timeout=600)


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--env-kwargs", '{"band_m": -1}'], "--env-kwargs: band_m"),
        (["--num-env-runners", "-1"], "--num-env-runners: must be an integer >= 0"),
        (["--iterations", "0"], "--iterations: must be an integer >= 1"),
        (["--env", "Nope-v0"], "--env: invalid choice"),
        (["--resume"], "--resume:"),
        (["--hyperparams"], "--hyperparams: RLlib refuses the ppo entry of OrbitKeep-v0: `minibatch_size` (9000)"),
    ],
)
def test_bad_input_exits_2_and_writes_nothing(tmp_path: Path, flags: list[str], message: str) -> None:
    if flags == ["--hyperparams"]:  # an entry RLlib refuses, found before Ray starts
        bad = tmp_path / "bad.yml"
        bad.write_text("OrbitKeep-v0:\n  iterations: 2\n  training:\n    minibatch_size: 9000\n")
        flags = [*flags, str(bad)]
    out = tmp_path / "run"
    done = _run([*TRAIN, "--out", str(out), *flags])
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert not out.exists()


@pytest.fixture(scope="module")
def ppo_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("rllib") / "ppo"
    done = _run([*TRAIN, "--out", str(out), "--iterations", "2", "--checkpoint-every", "1", "--num-env-runners",
                 "1", "--seed", "3", *SMALL])  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    return out, done.stdout


@pytest.mark.slow
def test_a_run_writes_its_folder_and_reports_the_station_keeping(ppo_run: tuple[Path, str]) -> None:
    out, stdout = ppo_run
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["framework"] == "rllib" and config["algo"] == "ppo" and config["seed"] == 3
    assert config["env_kwargs"] == {"band_m": 300, "episode_days": 0.25}
    assert config["run"] == {"num_env_runners": 1, "num_envs_per_runner": 8, "vectorize": "vector_entry_point",
                             "checkpoint_every": 1}  # fmt: skip
    assert (out / "checkpoint" / "rllib_checkpoint.json").is_file()
    assert (out / "checkpoints" / "iter_000001" / "rllib_checkpoint.json").is_file()
    assert not list(out.glob(".*partial")) and any((out / "tb").iterdir())
    lines = [json.loads(x) for x in (out / "progress.jsonl").read_text().splitlines()]
    assert [x["training_iteration"] for x in lines] == [1, 2]
    assert 0.0 <= lines[-1]["env_runners/orbit/time_in_band"] <= 1.0
    assert "[iteration 2, " in stdout and "training episodes of iteration 2: return" in stdout, stdout
    assert "threads: env runners numba 1 (workqueue), torch 1; learner torch 1" in stdout, stdout


@pytest.mark.slow
def test_resume_continues_and_evaluate_reads_the_run(ppo_run: tuple[Path, str], tmp_path: Path) -> None:
    out, _ = ppo_run
    done = _run([*TRAIN, "--out", str(out), "--resume", "--iterations", "3", "--log-every", "1"])
    assert done.returncode == 0, done.stderr[-3000:]
    assert "at iteration 2" in done.stdout and "[iteration 3, " in done.stdout, done.stdout
    lines = [json.loads(x) for x in (out / "progress.jsonl").read_text().splitlines()]
    assert [x["training_iteration"] for x in lines] == [1, 2, 3]
    assert lines[2]["num_env_steps_sampled_lifetime"] > lines[1]["num_env_steps_sampled_lifetime"]

    ev = tmp_path / "eval"
    done = _run([*EVALUATE, "--policy", str(out), "--policy", "feedback", "--policy",
                 str(out / "checkpoints" / "iter_000001"), "--episodes", "3", "--out", str(ev)])  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    report = json.loads((ev / "metrics.json").read_text())
    assert list(report["policies"]) == ["ppo", "feedback", "ppo-iter_000001"]
    for name in report["policies"]:  # every policy flew the run's env (band 300 m, 6 h)
        assert report["policies"][name]["env_kwargs"] == {"band_m": 300, "episode_days": 0.25}
        assert report["policies"][name]["per_episode"]["steps"] == [36, 36, 36]


@pytest.mark.slow
def test_sac_trains_a_few_iterations(tmp_path: Path) -> None:
    hp = yaml.safe_load((ROOT / "agents" / "hyperparams" / "rllib_sac.yml").read_text())
    entry = hp["OrbitKeep-v0"]
    entry["training"]["num_steps_sampled_before_learning_starts"] = 500
    entry["reporting"]["min_sample_timesteps_per_iteration"] = 400
    (tmp_path / "sac.yml").write_text(yaml.safe_dump({"OrbitKeep-v0": entry}))
    out = tmp_path / "sac"
    done = _run([*TRAIN, "--algo", "sac", "--out", str(out), "--iterations", "3", "--num-env-runners", "0",
                 "--hyperparams", str(tmp_path / "sac.yml"), *SMALL])  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    lines = [json.loads(x) for x in (out / "progress.jsonl").read_text().splitlines()]
    assert len(lines) == 3 and any("learners/default_policy/qf_loss" in x for x in lines), sorted(lines[-1])
    assert "threads: env runners numba" in done.stdout


@pytest.mark.slow
def test_sigterm_saves_a_checkpoint_that_resumes(tmp_path: Path) -> None:
    import signal
    import time

    out = tmp_path / "run"
    proc = subprocess.Popen([*TRAIN, "--out", str(out), "--iterations", "100000", *SMALL], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        deadline = time.time() + 300
        while time.time() < deadline and not (out / "progress.jsonl").is_file():
            time.sleep(0.5)
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=300)
    finally:
        proc.kill()
    assert proc.returncode == 143, stderr[-3000:]
    assert "terminated (SIGTERM) at iteration" in stdout, stdout
    assert (out / "checkpoint" / "rllib_checkpoint.json").is_file() and not list(out.glob(".checkpoint*"))
    import re

    at = int(re.search(r"terminated \(SIGTERM\) at iteration (\d+)", stdout)[1])  # type: ignore[index]
    done = _run([*TRAIN, "--out", str(out), "--resume", "--iterations", str(at + 1), "--log-every", "1"])
    assert done.returncode == 0, done.stderr[-3000:]
    assert f"resumed from {out / 'checkpoint'} at iteration {at}" in done.stdout, done.stdout
    assert f"[iteration {at + 1}, " in done.stdout, done.stdout
