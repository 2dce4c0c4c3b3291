"""Rendering of OrbitKeep-v0: rgb_array frames, headless human mode, RecordVideo."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from .helpers import make

pytest.importorskip("matplotlib")


def test_rgb_array_frames_show_the_episode() -> None:
    env = make(render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for _ in range(30):
        env.step(np.array([0.0, 0.2, 0.0], dtype=np.float32))
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.shape == first.shape and frame.shape[0] >= 200 and frame.shape[1] >= 600
    assert not np.array_equal(frame, first)  # the curves moved
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 20  # a picture, not a blank canvas
    env.close()


def test_render_without_mode_warns_and_returns_none() -> None:
    env = make()
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.unwrapped.render() is None


def test_human_mode_runs_headless() -> None:
    code = (
        "import numpy as np, gymnasium as gym, orbit_gym\n"
        "env = gym.make('OrbitKeep-v0', render_mode='human')\n"
        "env.reset(seed=0)\n"
        "for _ in range(3): env.step(np.zeros(3, dtype=np.float32))\n"
        "env.close(); print('ok')"
    )
    env = {**os.environ, "MPLBACKEND": "Agg"}
    command = [sys.executable, "-W", "error::UserWarning", "-c", code]
    out = subprocess.run(command, capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_record_video_writes_a_file(tmp_path: Path) -> None:
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(
        make(render_mode="rgb_array"), str(tmp_path / "videos"), episode_trigger=lambda e: e == 0, disable_logger=True
    )
    env.reset(seed=0)
    for _ in range(12):
        env.step(np.zeros(3, dtype=np.float32))
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 1000
