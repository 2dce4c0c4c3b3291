"""The agent scripts as a user runs them: train a little, evaluate, resume, interrupt, and reject bad input."""

import json
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

ROOT = Path(__file__).resolve().parents[2]
TRAIN = [sys.executable, str(ROOT / "agents" / "train.py")]
EVALUATE = [sys.executable, str(ROOT / "agents" / "evaluate.py")]
BENCHMARK = [sys.executable, str(ROOT / "agents" / "benchmark.py")]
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
    done = _run([*TRAIN, "--out", str(out), "--total-timesteps", "4096", "--seed", "3", "--env-kwargs",
                 '{"band_m": 400}', *SMALL])  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "[2,048 steps] evaluation return" in done.stdout and "summary: 4,096 steps" in done.stdout, done.stdout
    return out


@pytest.mark.slow
def test_training_writes_a_reproducible_run_folder(run_dir: Path) -> None:
    for name in ("model.zip", "vecnormalize.pkl", "config.yml", "command.txt", "evaluations.npz", "best_model.zip",
                 "best_vecnormalize.pkl"):  # fmt: skip
        assert (run_dir / name).is_file(), name
    assert list((run_dir / "checkpoints").glob("*.zip")) and list((run_dir / "checkpoints").glob("*vecnormalize*.pkl"))
    events = list((run_dir / "tb").rglob("events.out.tfevents.*"))
    assert events and b"orbit/time_in_band" in b"".join(e.read_bytes() for e in events)  # the station-keeping metrics
    assert (run_dir / "learning_curve.png").stat().st_size > 5_000
    config = (run_dir / "config.yml").read_text()
    assert "n_timesteps: 4096" in config and "seed: 3" in config and "band_m: 400" in config
    assert "eval_freq: 2048" in config and "checkpoint_freq: 2048" in config  # the run settings, for --resume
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
    # every policy in the env the run was trained for, and the table says which
    assert all(m["env_kwargs"] == {"band_m": 400} for m in report["policies"].values())
    table = (out / "metrics.md").read_text()
    assert "| deadband |" in table and 'Env kwargs of every policy: {"band_m": 400}' in table
    # an explicit --env-kwargs overrides it, and says so
    again = _run([*EVALUATE, "--policy", str(run_dir), "--policy", "feedback", "--episodes", "1", "--out", str(out),
                  "--env-kwargs", "{}"])  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert "trained with env kwargs {'band_m': 400}, evaluated with {} (--env-kwargs)" in again.stdout
    assert not (out / "deadband.png").exists()  # the earlier evaluation's picture is gone, not passed off as new


@pytest.mark.slow
def test_evaluate_writes_videos_of_chosen_episodes(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "video"
    done = _run([*EVALUATE, "--policy", str(run_dir), "--policy", "feedback", "--episodes", "2", "--video", "1",
                 "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    for name in ("ppo_episode1.mp4", "feedback_episode1.mp4"):
        assert (out / name).stat().st_size > 10_000, name
    refused = _run([*EVALUATE, "--policy", "feedback", "--episodes", "2", "--video", "2", "--out", str(tmp_path / "x")])
    assert refused.returncode == 2 and "--video: episode 2 is not in 0..1" in refused.stderr


@pytest.mark.slow
def test_resume_continues_the_run(run_dir: Path, tmp_path: Path) -> None:
    import shutil

    copy = tmp_path / "resumed"
    shutil.copytree(run_dir, copy)
    done = _run([*TRAIN, "--out", str(copy), "--resume", "--total-timesteps", "6144", "--no-progress-bar"])
    assert done.returncode == 0, done.stderr
    assert "after 6144 timesteps" in done.stdout
    config = (copy / "config.yml").read_text()
    assert "n_timesteps: 6144" in config and "eval_freq: 2048" in config  # the override is kept, the rest stays
    refused = _run([*TRAIN, "--out", str(copy), "--total-timesteps", "2048", *SMALL])
    assert refused.returncode == 2 and "already holds a run" in refused.stderr
    changed = _run([*TRAIN, "--out", str(copy), "--resume", "--n-envs", "8"])
    assert changed.returncode == 2 and "--n-envs: a resumed run keeps its 4" in changed.stderr


@pytest.mark.slow
def test_a_killed_run_resumes_from_its_newest_checkpoint(run_dir: Path, tmp_path: Path) -> None:
    import shutil

    copy = tmp_path / "killed"
    shutil.copytree(run_dir, copy)
    (copy / "model.zip").unlink()  # killed before it could save
    (copy / "vecnormalize.pkl").unlink()
    done = _run([*TRAIN, "--out", str(copy), "--resume", "--total-timesteps", "6144", "--no-progress-bar"])
    assert done.returncode == 0, done.stderr
    assert "resuming from" in done.stderr and "ppo_4096_steps.zip" in done.stderr
    assert "after 6144 timesteps" in done.stdout and (copy / "vecnormalize.pkl").is_file()


@pytest.mark.slow
def test_evaluate_pairs_each_model_with_its_own_statistics(run_dir: Path, tmp_path: Path) -> None:
    checkpoint = run_dir / "checkpoints" / "ppo_4096_steps.zip"
    done = _run([*EVALUATE, "--policy", str(checkpoint), "--policy", str(run_dir / "best_model.zip"),
                 "--episodes", "1", "--out", str(tmp_path / "eval")])  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert set(json.loads((tmp_path / "eval" / "metrics.json").read_text())["policies"]) == {
        "ppo_4096_steps",
        "best_model",
    }
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    import shutil

    shutil.copy(checkpoint, lonely / checkpoint.name)
    refused = _run([*EVALUATE, "--policy", str(lonely / checkpoint.name), "--out", str(tmp_path / "e2")])
    assert refused.returncode == 2 and "ppo_vecnormalize_4096_steps.pkl not found" in refused.stderr
    shutil.copy(run_dir / "checkpoints" / "ppo_vecnormalize_4096_steps.pkl", lonely / "its_stats.pkl")
    spec = f"{lonely / checkpoint.name}::{lonely / 'its_stats.pkl'}"
    alone = _run([*EVALUATE, "--policy", spec, "--episodes", "1", "--out", str(tmp_path / "e3")])
    assert alone.returncode == 2 and "put its run's config.yml (which names its wrappers) beside it" in alone.stderr
    shutil.copy(run_dir / "config.yml", lonely / "config.yml")  # OrbitKeep-v0's PPO acts behind AlongTrack
    named = _run([*EVALUATE, "--policy", spec, "--episodes", "1", "--out", str(tmp_path / "e3")])
    assert named.returncode == 0, named.stderr


@pytest.mark.slow
def test_a_short_run_still_evaluates_and_checkpoints(tmp_path: Path) -> None:
    out = tmp_path / "short"
    done = _run([*TRAIN, "--out", str(out), "--total-timesteps", "3000", "--n-envs", "4", "--no-progress-bar"])
    assert done.returncode == 0, done.stderr
    assert "rounded up to 3,072" in done.stderr  # whole rollouts: the progress bar ends at its total
    assert (out / "evaluations.npz").is_file() and list((out / "checkpoints").glob("*.zip"))


@pytest.mark.parametrize(
    "args",
    [
        ["--env-kwargs", "{band_m: 300}"],
        ["--env-kwargs", "[300]"],
        ["--env-kwargs", '{"band_m": -1}'],
        ["--env-kwargs", '{"no_such_kwarg": 1}'],
        ["--total-timesteps", "-5"],
        ["--n-envs", "0"],
        ["--eval-freq", "often"],
        ["--hyperparams", "no/such/file.yml"],
        ["--resume"],
    ],
    ids=["not-json", "not-an-object", "out-of-range", "unknown-kwarg", "negative-budget", "no-envs", "not-a-number",
         "no-hyperparams", "resume-nothing"],
)  # fmt: skip
def test_bad_training_input_exits_2_with_one_line_and_writes_nothing(tmp_path: Path, args: list[str]) -> None:
    out = tmp_path / "run"
    done = _run([*TRAIN, "--out", str(out), *args])
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "error: error" not in lines[0], done.stderr
    assert not out.exists()


@pytest.mark.slow
def test_every_evaluation_runs_the_same_episodes(tmp_path: Path) -> None:
    import yaml

    frozen = {"n_envs": 4, "n_steps": 256, "batch_size": 256, "n_timesteps": 3072, "normalize": False,
              "learning_rate": 0.0}  # fmt: skip
    hyperparams = tmp_path / "frozen.yml"
    hyperparams.write_text(yaml.safe_dump({"OrbitKeep-v0": frozen}))
    out = tmp_path / "run"
    done = _run([*TRAIN, "--hyperparams", str(hyperparams), "--out", str(out), "--eval-freq", "1024",
                 "--eval-episodes", "3", "--no-progress-bar"])  # fmt: skip
    assert done.returncode == 0, done.stderr
    results = np.load(out / "evaluations.npz")["results"]
    assert results.shape == (3, 3) and len(set(results[0])) == 3  # three evaluations of three different episodes
    assert (results == results[0]).all()  # a policy that does not learn scores the same: the same episodes each time


@pytest.mark.slow
def test_a_snapshot_ensemble_flies_the_mean_action_of_its_members(tmp_path: Path) -> None:
    import yaml

    sys.path.insert(0, str(ROOT / "agents"))
    import ensemble
    from evaluate import load_policy

    entry = {"n_envs": 4, "n_steps": 256, "batch_size": 256, "n_timesteps": 4096, "normalize": True, "gamma": 0.99,
             "ensemble": 3}  # fmt: skip
    hyperparams = tmp_path / "ensemble.yml"
    hyperparams.write_text(yaml.safe_dump({"OrbitKeep-v0": entry}))
    out = tmp_path / "run"
    done = _run([*TRAIN, "--hyperparams", str(hyperparams), "--out", str(out), "--checkpoint-freq", "1024",
                 "--eval-freq", "2048", "--eval-episodes", "2", "--no-progress-bar"])  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "ensemble: the final model and the checkpoints at 2,048, 3,072 steps" in done.stdout, done.stdout
    assert sorted(f.name for f in (out / "members").iterdir()) == [
        "ppo_2048_steps.pt", "ppo_3072_steps.pt", "ppo_vecnormalize_2048_steps.pkl", "ppo_vecnormalize_3072_steps.pkl"
    ]  # fmt: skip
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["ensemble"] == 3 and "ensemble" not in config["hyperparams"]
    notes: list[str] = []
    policy = load_policy(str(out), 5, None, notes)
    assert isinstance(policy.predictor, ensemble.Ensemble) and len(policy.predictor.members) == 3
    singles = [load_policy(str(out / "checkpoints" / f"ppo_{n}_steps.zip"), 5, None, notes) for n in (2048, 3072)]
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 10)).astype(np.float32)
    for p in (policy, *singles):
        p.begin(5)
    final, stats = policy.predictor.members[-1]
    expected = [p.act(obs) for p in singles] + [final.predict(stats.normalize_obs(obs), deterministic=True)[0]]
    assert np.allclose(policy.act(obs), np.mean(expected, axis=0), atol=1e-6)  # each member through its own stats
    assert not np.allclose(expected[0], expected[2])  # the members differ: the mean is not one of them
    shutil.rmtree(out / "members")
    single = load_policy(str(out), 5, None, notes)  # an unfinished run: its final model, and a note saying so
    assert single.predictor is not None and not isinstance(single.predictor, ensemble.Ensemble)
    assert "no members/ (the run did not finish)" in notes[-1]


@pytest.mark.slow
def test_a_seed_ensemble_flies_the_mean_action_of_its_trainings(tmp_path: Path) -> None:
    import yaml

    sys.path.insert(0, str(ROOT / "agents"))
    import ensemble
    from evaluate import load_policy
    from runs import UserError

    entry = {"n_envs": 4, "n_steps": 256, "batch_size": 256, "n_timesteps": 4096, "normalize": True, "gamma": 0.99,
             "ensemble": 2, "ensemble_seeds": 2}  # fmt: skip
    hyperparams = tmp_path / "ensemble.yml"
    hyperparams.write_text(yaml.safe_dump({"OrbitKeep-v0": entry}))
    runs = [tmp_path / "seed0", tmp_path / "seed100"]
    for seed, out in zip(ensemble.member_seeds(0, 2), runs, strict=True):
        done = _run([*TRAIN, "--hyperparams", str(hyperparams), "--out", str(out), "--seed", str(seed),
                     "--checkpoint-freq", "1024", "--eval-freq", "2048", "--eval-episodes", "2",
                     "--no-progress-bar"])  # fmt: skip
        assert done.returncode == 0, done.stderr
        (out / "train.log").write_text(done.stdout)  # as train_pretrained.py keeps it
    assert "this run is one of 2 members; the shipped run flies it with seeds 200" in done.stdout, done.stdout
    assert yaml.safe_load((runs[0] / "config.yml").read_text())["ensemble_seeds"] == 2
    notes: list[str] = []
    alone = [load_policy(str(r), 5, None, notes) for r in runs]  # each a snapshot ensemble of 2
    shipped = tmp_path / "shipped"
    shutil.copytree(runs[0], shipped)
    other = tmp_path / "other"  # another recipe: refused, nothing changed
    shutil.copytree(runs[1], other)
    config = yaml.safe_load((other / "config.yml").read_text())
    config["hyperparams"]["gamma"] = 0.9
    (other / "config.yml").write_text(yaml.safe_dump(config))
    with pytest.raises(UserError, match="another recipe"):
        ensemble.add_seeds(shipped, [runs[1], other], "ppo")
    before = ["ppo_3072_steps.pt", "ppo_vecnormalize_3072_steps.pkl"]
    assert sorted(f.name for f in (shipped / "members").iterdir()) == before
    assert ensemble.add_seeds(shipped, [runs[1]], "ppo") == [100]
    assert sorted(f.name for f in (shipped / "members").iterdir()) == [
        "command_seed100.txt", "ppo_3072_steps.pt", "ppo_seed100_3072_steps.pt", "ppo_seed100_4096_steps.pt",
        "ppo_vecnormalize_3072_steps.pkl", "ppo_vecnormalize_seed100_3072_steps.pkl",
        "ppo_vecnormalize_seed100_4096_steps.pkl", "train_seed100.log",
    ]  # fmt: skip
    assert yaml.safe_load((shipped / "config.yml").read_text())["member_seeds"] == [0, 100]
    policy = load_policy(str(shipped), 5, None, notes)
    assert isinstance(policy.predictor, ensemble.Ensemble) and len(policy.predictor.members) == 4
    obs = np.random.default_rng(1).uniform(-1, 1, (5, 10)).astype(np.float32)
    for p in (policy, *alone):
        p.begin(5)
    expected = np.mean([p.act(obs) for p in alone], axis=0)  # every member weighs the same
    assert np.allclose(policy.act(obs), expected, atol=1e-6)
    assert not np.allclose(alone[0].act(obs), alone[1].act(obs))
    (shipped / "members" / "ppo_seed100_4096_steps.pt").unlink()
    (shipped / "members" / "ppo_seed100_3072_steps.pt").unlink()
    with pytest.raises(UserError, match=r"lists member seeds \[100\] that"):
        load_policy(str(shipped), 5, None, notes)


@pytest.mark.parametrize(
    ("change", "message"),
    [({"ensemble": 1}, "ensemble must be an integer in [2, 10]"), ({"ensemble": 4, "n_timesteps": 2048},
     "ensemble 4 needs 3 checkpoints before the final model"), ({"ensemble_seeds": 11},
     "ensemble_seeds must be an integer in [2, 10]")],
)  # fmt: skip
def test_a_bad_ensemble_exits_2_and_writes_nothing(tmp_path: Path, change: dict[str, object], message: str) -> None:
    import yaml

    entry = {"n_envs": 4, "n_steps": 256, "batch_size": 256, "n_timesteps": 4096, "normalize": True, **change}
    hyperparams = tmp_path / "ensemble.yml"
    hyperparams.write_text(yaml.safe_dump({"OrbitKeep-v0": entry}))
    out = tmp_path / "run"
    done = _run([*TRAIN, "--hyperparams", str(hyperparams), "--out", str(out), "--checkpoint-freq", "1024"])
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert not out.exists()


def test_a_new_run_refuses_a_folder_with_checkpoints_and_resume_needs_statistics(tmp_path: Path) -> None:
    out = tmp_path / "run"
    (out / "checkpoints").mkdir(parents=True)
    (out / "checkpoints" / "ppo_2048_steps.zip").write_bytes(b"x")
    done = _run([*TRAIN, "--out", str(out), "--total-timesteps", "2048"])
    assert done.returncode == 2 and "already holds a run (checkpoints/)" in done.stderr
    (out / "config.yml").write_text("env_id: OrbitKeep-v0\nseed: 0\nenv_kwargs: {}\nhyperparams: {n_envs: 4, "
                                    "n_steps: 256, normalize: true, n_timesteps: 4096, gamma: 0.99}\n")  # fmt: skip
    (out / "model.zip").write_bytes(b"x")
    done = _run([*TRAIN, "--out", str(out), "--resume"])
    assert done.returncode == 2 and "vecnormalize.pkl not found" in done.stderr


def test_evaluate_refuses_bad_output_and_env_kwargs(tmp_path: Path) -> None:
    afile = tmp_path / "a_file"
    afile.write_text("")
    done = _run([*EVALUATE, "--policy", "noop", "--out", str(afile)])
    assert done.returncode == 2 and "--out:" in done.stderr and "is a file" in done.stderr
    for flag, bad, message in (
        ("--env-kwargs", "{oops", "not JSON"),
        ("--env-kwargs", '{"band_m": -3}', "band_m"),
        ("--episodes", "0", "--episodes: must be an integer >= 1"),
        ("--seed", "x", "--seed"),
    ):
        done = _run([*EVALUATE, "--policy", "noop", flag, bad, "--out", str(tmp_path / "e")])
        assert done.returncode == 2 and message in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "e").exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("stop", "status", "message"),
    [(signal.SIGINT, 130, "interrupted at"), (signal.SIGTERM, 143, "terminated (SIGTERM) at")],
    ids=["ctrl-c", "sigterm"],
)
def test_ctrl_c_and_sigterm_save_the_run(tmp_path: Path, stop: signal.Signals, status: int, message: str) -> None:
    out = tmp_path / "stopped"
    proc = subprocess.Popen([*TRAIN, "--out", str(out), "--total-timesteps", "10000000", *SMALL], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    deadline = time.time() + 120
    while not list((out / "checkpoints").glob("*.zip")) and time.time() < deadline:  # learning is under way
        time.sleep(0.2)
    proc.send_signal(stop)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == status, stderr
    assert message in stdout and (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()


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
    assert (
        done.returncode == 2
        and "--policy 'pid': not a controller (noop, deadband, feedback, kalman_feedback, mpc, slot_deadband, "
        "slot_mpc, phase_pd, phase_lp_mpc)"
        in done.stderr
    )
    assert not out.exists()


def test_evaluate_runs_the_controllers_of_another_task(tmp_path: Path) -> None:
    out = tmp_path / "eval"
    done = _run([*EVALUATE, "--env", "SlotKeep-v0", "--policy", "slot_deadband", "--policy", "noop",
                 "--episodes", "2", "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert report["env_id"] == "SlotKeep-v0" and set(report["policies"]) == {"slot_deadband", "noop"}
    assert "time in window" in (out / "metrics.md").read_text()
    assert report["policies"]["slot_deadband"]["time_in_window"] > report["policies"]["noop"]["time_in_window"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--env", "SlotKeep-v0", "--policy", "feedback"], "--policy feedback: reads the observation of OrbitKeep-v0"),
        (["--env", "CartPole-v1", "--policy", "noop"], "argument --env: invalid choice: 'CartPole-v1'"),
    ],
)
def test_evaluate_refuses_a_task_a_policy_cannot_read(tmp_path: Path, args: list[str], message: str) -> None:
    out = tmp_path / "eval"
    done = _run([*EVALUATE, *args, "--out", str(out)])
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not out.exists()


@pytest.mark.slow
def test_train_and_evaluate_on_a_realistic_task(tmp_path: Path) -> None:
    run = tmp_path / "realistic"
    done = _run([*TRAIN, "--env", "OrbitKeepRealistic-v0", "--out", str(run), "--total-timesteps", "2048", *SMALL])
    assert done.returncode == 0, done.stderr
    assert "env_id: OrbitKeepRealistic-v0" in (run / "config.yml").read_text()
    out = tmp_path / "eval"
    done = _run([*EVALUATE, "--policy", str(run), "--policy", "deadband", "--episodes", "2", "--out", str(out)])
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert report["env_id"] == "OrbitKeepRealistic-v0"  # the task the run was trained on
    resumed = _run([*TRAIN, "--out", str(run), "--resume", "--env", "SlotKeep-v0"])
    assert resumed.returncode == 2 and "--env: a resumed run keeps its 'OrbitKeepRealistic-v0'" in resumed.stderr


def test_train_ppo_is_train_with_algo_ppo(tmp_path: Path) -> None:
    wrapper = [sys.executable, str(ROOT / "agents" / "train_ppo.py")]
    done = _run([*wrapper, "--out", str(tmp_path / "r"), "--n-envs", "0"])
    assert done.returncode == 2 and "--n-envs: must be an integer >= 1" in done.stderr
    changed = _run([*TRAIN, "--algo", "sac", "--resume", "--out", str(tmp_path / "r")])
    assert changed.returncode == 2 and "not found (not a run folder)" in changed.stderr


@pytest.fixture(scope="module")
def tiny_runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A pretrained-style folder: a tiny run of each algorithm on SlotKeep-v0 (<env id>/<algo>/seed0)."""
    root = tmp_path_factory.mktemp("pretrained")
    for algo in ("ppo", "recurrent_ppo", "sac"):
        out = root / "SlotKeep-v0" / algo / "seed0"
        done = _run([*TRAIN, "--algo", algo, "--env", "SlotKeep-v0", "--out", str(out), "--total-timesteps", "2048",
                     *SMALL])  # fmt: skip
        assert done.returncode == 0, (algo, done.stderr)
        assert re.search(r"threads: torch 1, numba (workqueue|no parallel launch) ", done.stdout), done.stdout
        assert f"algo: {algo}" in (out / "config.yml").read_text()
        assert (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()
        assert list((out / "checkpoints").glob(f"{algo}_*_steps.zip")), algo
    for entrant in ("history_ppo", "kalman_ppo", "residual_ppo"):  # PPO behind orbit_gym.wrappers
        out = root / "SlotKeep-v0" / entrant / "seed0"
        hyperparams = ROOT / "agents" / "hyperparams" / f"{entrant}.yml"
        done = _run([*TRAIN, "--algo", "ppo", "--hyperparams", str(hyperparams), "--env", "SlotKeep-v0", "--out",
                     str(out), "--total-timesteps", "2048", *SMALL])  # fmt: skip
        assert done.returncode == 0, (entrant, done.stderr)
    return root


@pytest.mark.slow
def test_a_wrapped_entrant_records_what_it_uses_and_evaluates_behind_its_wrappers(
    tiny_runs: Path, tmp_path: Path
) -> None:
    import yaml

    expected = {"history_ppo": ["history"], "kalman_ppo": ["filter"], "residual_ppo": ["planner"], "ppo": [],
                "recurrent_ppo": ["recurrent"], "sac": []}  # fmt: skip
    for entrant, uses in expected.items():
        config = yaml.safe_load((tiny_runs / "SlotKeep-v0" / entrant / "seed0" / "config.yml").read_text())
        assert config["uses"] == uses, entrant
    residual = yaml.safe_load((tiny_runs / "SlotKeep-v0" / "residual_ppo" / "seed0" / "config.yml").read_text())
    assert [(w["name"], w["law"]) for w in residual["wrappers"]] == [("residual", "slot_mpc")]
    out = tmp_path / "eval"
    runs = [str(tiny_runs / "SlotKeep-v0" / e / "seed0") for e in ("history_ppo", "kalman_ppo", "residual_ppo")]
    done = _run([*EVALUATE, *[a for r in runs for a in ("--policy", r)], "--episodes", "2", "--out", str(out)])
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert set(report["policies"]) == {"history_ppo-seed0", "kalman_ppo-seed0", "residual_ppo-seed0"}


@pytest.mark.slow
def test_benchmark_under_a_shift_reports_each_policys_loss(tiny_runs: Path, tmp_path: Path) -> None:
    out = tmp_path / "bench"
    done = _run([*BENCHMARK, "--quick", "--env", "SlotKeep-v0", "--pretrained", str(tiny_runs), "--shift",
                 "dense_air", "--shift", "frequent_outages", "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    task = json.loads((out / "results.json").read_text())["tasks"]["SlotKeep-v0"]
    assert set(task["shifts"]) == {"dense_air", "frequent_outages"}
    assert task["shifts"]["dense_air"]["env_kwargs"]["density_scale_range"] == [1.25, 1.6]
    for shift in task["shifts"].values():
        assert set(shift["policies"]) == set(task["policies"])
        for name, row in shift["policies"].items():
            low, high = row["loss_ci95"]
            assert low <= row["loss_mean"] <= high, name
            nominal = np.mean(task["policies"][name]["returns"], axis=0).mean()
            assert abs(nominal - row["return_mean"] - row["loss_mean"]) < 1e-6 * max(1.0, abs(nominal)), name
    text = (out / "results.md").read_text()
    assert "### SlotKeep-v0 under shift" in text and "| residual_ppo | planner |" in text
    assert "### Headline" in text and "| SlotKeep-v0 | `slot_" in text  # the README's table, from this run


@pytest.mark.slow
def test_every_algorithm_trains_and_evaluates(tiny_runs: Path, tmp_path: Path) -> None:
    runs = [str(tiny_runs / "SlotKeep-v0" / algo / "seed0") for algo in ("ppo", "recurrent_ppo", "sac")]
    out = tmp_path / "eval"
    done = _run([*EVALUATE, *[a for r in runs for a in ("--policy", f"{r}/model.zip")], "--policy", "slot_mpc",
                 "--episodes", "2", "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert report["env_id"] == "SlotKeep-v0"
    assert set(report["policies"]) == {"ppo-seed0", "recurrent_ppo-seed0", "sac-seed0", "slot_mpc"}


@pytest.mark.slow
def test_benchmark_quick_writes_every_metric(tiny_runs: Path, tmp_path: Path) -> None:
    import math

    out = tmp_path / "bench"
    done = _run([*BENCHMARK, "--quick", "--env", "SlotKeep-v0", "--pretrained", str(tiny_runs), "--out", str(out)])
    assert done.returncode == 0, done.stderr
    results = json.loads((out / "results.json").read_text())
    task = results["tasks"]["SlotKeep-v0"]
    assert set(task["policies"]) == {"noop", "slot_deadband", "slot_mpc", "ppo", "recurrent_ppo", "sac",
                                     "history_ppo", "kalman_ppo", "residual_ppo"}  # fmt: skip
    assert task["best_classical"] in ("slot_deadband", "slot_mpc")
    for name, row in task["policies"].items():
        for key in ("return_iqm", "return_mean", "time_in_band", "time_in_window", "rms_sma_error_m",
                    "rms_slot_error_m", "delta_v_mps", "drag_delta_v_mps"):  # fmt: skip
            assert math.isfinite(row[key]), (name, key)
        low, high = row["return_iqm_ci95"]
        assert low <= row["return_iqm"] <= high, name
        if name != task["best_classical"]:
            paired = row["paired_vs_best_classical"]
            assert paired["ci95"][0] <= paired["mean"] <= paired["ci95"][1], name
    assert math.isfinite(task["optimum_mean"]) and task["scenario_spread"]["mean_density_kg_m3"]["min"] > 0
    for f in results["files"]:
        assert (out / f).stat().st_size > 1000, f
    assert "| slot_mpc | classical | 1 |" in (out / "results.md").read_text()


def test_benchmark_refuses_bad_input(tmp_path: Path) -> None:
    for args, message in (
        (["--seed", "5"], "--seed: 5 overlaps the training and tuning seeds"),
        (["--pretrained", str(tmp_path / "none")], "is not a folder"),
        (["--episodes", "0"], "--episodes: must be an integer >= 1"),
        (["--shift", "storm"], "--shift: 'storm' is not one of dense_air"),
        (["--shift", "dense_air", "--env", "OrbitKeep-v0"], "--shift: the shifts change the realistic tasks only"),
    ):
        done = _run([*BENCHMARK, *args, "--out", str(tmp_path / "b")])
        assert done.returncode == 2 and message in done.stderr, done.stderr
        assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "b").exists()


def test_train_pretrained_reports_the_shipped_runs() -> None:
    done = _run([sys.executable, str(ROOT / "agents" / "train_pretrained.py"), "--report"])
    assert done.returncode == 0, done.stderr
    rows = [line for line in done.stdout.splitlines() if line.startswith("| ") and "steps" not in line]
    shipped = {p.parent.parent for p in (ROOT / "agents" / "pretrained").glob("*/*/seed0/train.log")}
    assert len(rows) == len(shipped) >= 15  # every (task, entrant), each with its three seeds' wall time and fps
    for row in rows:
        walls = [float(w) for w in row.split("|")[4].split(",")]
        assert len(walls) == 3 and max(walls) <= 60.0  # the bar: every shipped run within 60 min here


def _has_ray() -> bool:
    import importlib.util

    return importlib.util.find_spec("ray") is not None


@pytest.mark.skipif(_has_ray(), reason="the message of an install without the rllib extra")
def test_rllib_paths_without_ray_say_what_to_install(tmp_path: Path) -> None:
    done = _run([sys.executable, str(ROOT / "agents" / "train_rllib.py"), "--out", str(tmp_path / "r")])
    assert done.returncode == 2 and 'needs Ray RLlib: pip install -e ".[rllib]"' in done.stderr, done.stderr
    assert not (tmp_path / "r").exists()
    run = tmp_path / "rllib_run"
    (run / "checkpoint").mkdir(parents=True)
    (run / "checkpoint" / "rllib_checkpoint.json").write_text("{}")
    (run / "config.yml").write_text("framework: rllib\nalgo: ppo\nenv_id: OrbitKeep-v0\nenv_kwargs: {}\n")
    done = _run([*EVALUATE, "--policy", str(run), "--out", str(tmp_path / "ev")])
    assert done.returncode == 2 and "an RLlib checkpoint needs Ray RLlib" in done.stderr, done.stderr


def _bc_hyperparams(tmp_path: Path, wrappers: list[dict[str, object]] | None = None, **demonstrations: object) -> Path:
    import yaml

    entry = yaml.safe_load((ROOT / "agents" / "hyperparams" / "bc_ppo.yml").read_text())["SlotKeep-v1"]
    entry["demonstrations"] = {**entry["demonstrations"], **demonstrations}
    entry["wrappers"] = entry["wrappers"] + (wrappers or [])
    entry["learning_rate"] = "lin_0.0001"
    path = tmp_path / "bc.yml"
    path.write_text(yaml.safe_dump({"SlotKeep-v1": entry}))
    return path


@pytest.mark.slow
def test_a_policy_started_from_demonstrations_clones_the_law_first(tmp_path: Path) -> None:
    """bc_ppo: the law's episodes, then a supervised fit whose loss falls, then PPO; config.yml says so."""
    import yaml

    hp = _bc_hyperparams(tmp_path, steps=2048, epochs=3, batch_size=256)
    out = tmp_path / "bc"
    done = _run([*TRAIN, "--algo", "ppo", "--env", "SlotKeep-v1", "--hyperparams", str(hp), "--out", str(out),
                 "--total-timesteps", "1024", *SMALL])  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "demonstrations: slot_mpc flew 2,048 steps" in done.stdout, done.stdout
    losses = [float(m) for m in re.findall(r"cloning epoch \d: action mse ([\d.]+)", done.stdout)]
    assert len(losses) == 3 and losses[-1] < losses[0], done.stdout
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["uses"] == ["filter", "history", "demonstrations"]
    assert config["demonstrations"]["law"] == "slot_mpc" and config["hyperparams"]["learning_rate"] == "lin_0.0001"
    evaluated = _run([*EVALUATE, "--policy", str(out), "--episodes", "1", "--out", str(tmp_path / "eval")])
    assert evaluated.returncode == 0, evaluated.stderr
    assert "Could not deserialize" not in evaluated.stderr  # SB3's own LinearSchedule pickles plainly


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"law": "deadband"}, "law must be one of noop, slot_deadband, slot_mpc for SlotKeep-v1"),
        ({"steps": 0}, "steps must be an integer >= 1"),
        ({"learning_rate": 2.0}, "learning_rate must be in (0, 1]"),
        ({"speed": 1}, "unknown fields ['speed']"),
        ({"wrappers": [{"name": "along_track"}]}, "the law's command is not the policy's action behind along_track"),
    ],
    ids=["wrong-law", "no-steps", "bad-rate", "unknown-field", "one-entry-action"],
)
def test_bad_demonstrations_exit_2_and_write_nothing(tmp_path: Path, change: dict[str, object], message: str) -> None:
    out = tmp_path / "bc"
    done = _run([*TRAIN, "--algo", "ppo", "--env", "SlotKeep-v1", "--hyperparams",
                 str(_bc_hyperparams(tmp_path, **change)), "--out", str(out)])  # fmt: skip
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert not out.exists()


FLOCK = '{"n_satellites": 4, "episode_days": 6}'


@pytest.fixture(scope="module")
def flock_runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A pretrained-style folder of the flock: tiny centralised `ppo` and `residual_ppo` runs and a tiny
    `shared_ppo` run."""
    pytest.importorskip("pettingzoo")
    root = tmp_path_factory.mktemp("pretrained")
    for entrant in ("ppo", "residual_ppo", "shared_ppo"):
        hyperparams = f"{entrant}.yml"
        out = root / "PhaseDrag-v0" / entrant / "seed0"
        done = _run([*TRAIN, "--algo", "ppo", "--hyperparams", str(ROOT / "agents" / "hyperparams" / hyperparams),
                     "--env", "PhaseDrag-v0", "--env-kwargs", FLOCK, "--total-timesteps", "48", "--out", str(out),
                     "--eval-freq", "24", "--eval-episodes", "1", "--no-progress-bar"])  # fmt: skip
        assert done.returncode == 0, (entrant, done.stderr)
        assert "phased" in done.stdout and "altitude lost" in done.stdout, done.stdout
        assert (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()
    return root


@pytest.mark.slow
def test_flock_entrants_train_record_their_setting_and_evaluate_side_by_side_with_the_laws(
    flock_runs: Path, tmp_path: Path
) -> None:
    import yaml

    shared = yaml.safe_load((flock_runs / "PhaseDrag-v0" / "shared_ppo" / "seed0" / "config.yml").read_text())
    central = yaml.safe_load((flock_runs / "PhaseDrag-v0" / "ppo" / "seed0" / "config.yml").read_text())
    residual = yaml.safe_load((flock_runs / "PhaseDrag-v0" / "residual_ppo" / "seed0" / "config.yml").read_text())
    assert shared["multiagent"] == {"reward": "individual"} and "multiagent" not in central
    assert shared["uses"] == central["uses"] == [] and shared["env_kwargs"]["n_satellites"] == 4
    assert residual["uses"] == ["planner"] and residual["wrappers"][0]["law"] == "phase_pd"
    # rollouts of whole agents' steps: n_steps x copies x satellites
    assert shared["hyperparams"]["n_timesteps"] % (730 * 4) == 0
    out = tmp_path / "eval"
    runs = [str(flock_runs / "PhaseDrag-v0" / e / "seed0") for e in ("ppo", "residual_ppo", "shared_ppo")]
    done = _run([*EVALUATE, "--policy", "phase_pd", *[a for r in runs for a in ("--policy", r)], "--episodes", "2",
                 "--env-kwargs", FLOCK, "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert set(report["policies"]) == {"phase_pd", "ppo-seed0", "residual_ppo-seed0", "shared_ppo-seed0"}
    assert report["policies"]["shared_ppo-seed0"]["shared"] and report["best_classical"] == "phase_pd"
    assert "| shared_ppo-seed0 | shared policy | 1 |" in (out / "metrics.md").read_text()
    assert "| residual_ppo-seed0 | planner | 1 |" in (out / "metrics.md").read_text()
    wrong = _run([*EVALUATE, "--policy", "deadband", "--env", "PhaseDrag-v0", "--out", str(tmp_path / "w")])
    assert wrong.returncode == 2 and "--policy deadband: reads the observation of" in wrong.stderr


@pytest.mark.slow
def test_benchmark_adds_the_flock_to_published_results_with_update(
    tiny_runs: Path, flock_runs: Path, tmp_path: Path
) -> None:
    """--update replaces only the tasks evaluated now; the flock's rows carry the paired days to phase."""
    out, pretrained = tmp_path / "bench", tmp_path / "pretrained"
    shutil.copytree(tiny_runs / "SlotKeep-v0" / "ppo", pretrained / "SlotKeep-v0" / "ppo")
    done = _run([*BENCHMARK, "--quick", "--env", "SlotKeep-v0", "--pretrained", str(pretrained), "--out", str(out)])
    assert done.returncode == 0, done.stderr
    before = json.loads((out / "results.json").read_text())
    shutil.copytree(flock_runs / "PhaseDrag-v0", pretrained / "PhaseDrag-v0")
    done = _run([*BENCHMARK, "--quick", "--env", "PhaseDrag-v0", "--pretrained", str(pretrained), "--update",
                 "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    after = json.loads((out / "results.json").read_text())
    assert after["tasks"]["SlotKeep-v0"] == before["tasks"]["SlotKeep-v0"]
    task = after["tasks"]["PhaseDrag-v0"]
    assert set(task["policies"]) == {"phase_pd", "phase_lp_mpc", "ppo", "residual_ppo", "shared_ppo"}
    for name, row in task["policies"].items():
        low, high = row["return_iqm_ci95"]
        assert low <= row["return_iqm"] <= high and row["episodes"] == 2, name
        if name != task["best_classical"]:
            days = row["paired_vs_best_classical"]["days"]
            assert days["low"] <= days["mean"] <= days["high"], name
    text = (out / "results.md").read_text()
    assert "### SlotKeep-v0" in text and "### PhaseDrag-v0" in text and "### Headline" in text
    assert all((out / f).is_file() for f in after["files"])
    # a task the registry lists first, added last, still comes first: in results.json and in every table
    done = _run([*BENCHMARK, "--quick", "--env", "OrbitKeep-v0", "--pretrained", str(pretrained), "--update",
                 "--out", str(out)])  # fmt: skip
    assert done.returncode == 0, done.stderr
    tasks = list(json.loads((out / "results.json").read_text())["tasks"])
    assert tasks == ["OrbitKeep-v0", "SlotKeep-v0", "PhaseDrag-v0"]
    text = (out / "results.md").read_text()
    assert text.index("### OrbitKeep-v0\n") < text.index("### SlotKeep-v0\n") < text.index("### PhaseDrag-v0")
    missing = _run([*BENCHMARK, "--quick", "--env", "PhaseDrag-v0", "--update", "--out", str(tmp_path / "none")])
    assert missing.returncode == 2 and "--update:" in missing.stderr


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"multiagent": {"reward": "individual"}}, "wrappers act on the centralised env, not with multiagent"),
        ({"wrappers": [{"name": "residual", "law": "slot_mpc"}]}, "law: slot_mpc reads the observation of"),
        ({"demonstrations": {"law": "phase_pd"}}, "PhaseDrag-v0 takes no demonstrations"),
    ],
    ids=["wrappers-and-multiagent", "wrong-law", "demonstrations"],
)
def test_bad_flock_hyperparams_exit_2_and_write_nothing(
    tmp_path: Path, change: dict[str, object], message: str
) -> None:
    import yaml

    entry = yaml.safe_load((ROOT / "agents" / "hyperparams" / "residual_ppo.yml").read_text())["PhaseDrag-v0"]
    path = tmp_path / "flock.yml"
    path.write_text(yaml.safe_dump({"PhaseDrag-v0": {**entry, **change}}))
    out = tmp_path / "run"
    done = _run([*TRAIN, "--env", "PhaseDrag-v0", "--hyperparams", str(path), "--out", str(out)])
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not out.exists()
