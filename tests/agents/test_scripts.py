"""The agent scripts as a user runs them: train a little, evaluate, resume, interrupt, and reject bad input."""

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

ROOT = Path(__file__).resolve().parents[2]
TRAIN = [sys.executable, str(ROOT / "agents" / "train_ppo.py")]
EVALUATE = [sys.executable, str(ROOT / "agents" / "evaluate.py")]
SMALL = [
    "--n-envs",
    "4",
    "--eval-freq",
    "2048",
    "--eval-episodes",
    "2",
    "--checkpoint-freq",
    "2048",
    "--no-progress-bar",
]
METRICS = (
    "return_mean",
    "return_std",
    "time_in_band",
    "rms_sma_error_m",
    "max_abs_sma_error_m",
    "delta_v_mps",
    "drag_delta_v_mps",
    "delta_v_efficiency",
    "propellant_used_kg",
    "episodes_ended_early",
)


def _run(args: list[str], **kw: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, capture_output=True, text=True, cwd=ROOT, timeout=600, **kw)  # type: ignore[call-overload]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("runs") / "ppo"
    done = _run([*TRAIN, "--out", str(out), "--total-timesteps", "4096", "--seed", "3", *SMALL])
    assert done.returncode == 0, done.stderr
    return out


@pytest.mark.slow
def test_training_writes_a_reproducible_run_folder(run_dir: Path) -> None:
    for name in ("model.zip", "vecnormalize.pkl", "config.yml", "command.txt", "evaluations.npz", "best_model.zip"):
        assert (run_dir / name).is_file(), name
    assert list((run_dir / "checkpoints").glob("*.zip")) and list((run_dir / "checkpoints").glob("*vecnormalize*.pkl"))
    assert list((run_dir / "tb").rglob("events.out.tfevents.*"))
    config = (run_dir / "config.yml").read_text()
    assert "n_timesteps: 4096" in config and "seed: 3" in config
    assert "--total-timesteps 4096" in (run_dir / "command.txt").read_text()


@pytest.mark.slow
def test_evaluate_compares_a_run_and_controllers(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "eval"
    done = _run([*EVALUATE, "--policy", str(run_dir), "--policy", "deadband", "--policy", "feedback",
                 "--episodes", "2", "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert set(report["policies"]) == {"ppo", "deadband", "feedback"}
    for name, metrics in report["policies"].items():
        for key in METRICS:
            assert key in metrics, (name, key)
        assert len(metrics["per_episode"]["return"]) == 2
        assert (out / f"{name}.png").stat().st_size > 10_000
    assert (
        report["policies"]["deadband"]["per_episode"]["density_scale"]
        == report["policies"]["ppo"]["per_episode"]["density_scale"]
    )
    assert "| deadband |" in (out / "metrics.md").read_text()


@pytest.mark.slow
def test_resume_continues_the_run(run_dir: Path, tmp_path: Path) -> None:
    import shutil

    copy = tmp_path / "resumed"
    shutil.copytree(run_dir, copy)
    config = copy / "config.yml"
    config.write_text(config.read_text().replace("n_timesteps: 4096", "n_timesteps: 6144"))
    done = _run([*TRAIN, "--out", str(copy), "--resume", *SMALL])
    assert done.returncode == 0, done.stderr
    assert "after 6144 timesteps" in done.stdout
    refused = _run([*TRAIN, "--out", str(copy), "--total-timesteps", "2048", *SMALL])
    assert refused.returncode != 0 and "already holds a run" in refused.stderr


@pytest.mark.slow
def test_ctrl_c_saves_a_checkpoint(tmp_path: Path) -> None:
    out = tmp_path / "interrupted"
    proc = subprocess.Popen([*TRAIN, "--out", str(out), "--total-timesteps", "10000000", *SMALL], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    deadline = time.time() + 120
    while not list((out / "checkpoints").glob("*.zip")) and time.time() < deadline:  # learning is under way
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "interrupted at" in stdout and (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()


def _files(folder: Path, *names: str) -> Path:
    """`folder` holding garbage files of these names."""
    for name in names:
        (folder / name).write_bytes(b"not what it says")
    return folder


@pytest.mark.parametrize(
    ("files", "message"),
    [
        ((), r"model file .*model.zip not found"),
        (("model.zip", "vecnormalize.pkl"), r"cannot load model .*model.zip"),
        (("model.zip",), r"vecnormalize.pkl not found"),
    ],
    ids=["missing-model", "corrupt-model", "no-vecnormalize"],
)
def test_bad_model_inputs_fail_cleanly(tmp_path: Path, files: tuple[str, ...], message: str) -> None:
    folder = tmp_path / "run"
    folder.mkdir()
    out = tmp_path / "eval"
    done = _run([*EVALUATE, "--policy", "deadband", "--policy", str(_files(folder, *files)), "--out", str(out)])
    assert done.returncode == 2
    assert done.stderr.startswith("error: --policy") and re.search(message, done.stderr), done.stderr
    assert not out.exists()


def test_unknown_policy_name_fails_cleanly(tmp_path: Path) -> None:
    out = tmp_path / "eval"
    done = _run([*EVALUATE, "--policy", "pid", "--out", str(out)])
    assert done.returncode == 2 and "--policy 'pid': not a controller (noop, deadband, feedback)" in done.stderr
    assert not out.exists()
