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


def test_human_mode_without_a_display_warns_once_and_runs() -> None:
    code = (
        "import warnings, numpy as np, gymnasium as gym, orbit_gym\n"
        "env = gym.make('OrbitKeep-v0', render_mode='human')\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    env.reset(seed=0)\n"
        "    for _ in range(3): env.step(np.zeros(3, dtype=np.float32))\n"
        "env.close(); print(sum('has no window' in str(w.message) for w in caught))"
    )
    env = {**os.environ, "MPLBACKEND": "Agg"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "1"  # once, not per frame


def test_blitted_frames_equal_a_full_redraw() -> None:
    """Each frame redraws only the moving artists on a saved background: it must look like a full redraw."""
    env = make(render_mode="rgb_array")
    env.reset(seed=1)
    for _ in range(40):
        env.step(np.array([0.0, 0.1, 0.0], dtype=np.float32))
        blitted = env.render()
    full = env.unwrapped._renderer.draw(np.asarray(env.unwrapped._history), redraw=True)
    differ = np.any(blitted != full, axis=-1).mean()
    assert differ < 0.002, differ  # only where a moving line crosses a legend


def test_the_satellite_moves_on_the_orbit_panel() -> None:
    env = make(render_mode="rgb_array")
    env.reset(seed=0)
    frames = []
    for k in range(21):
        env.step(np.zeros(3, dtype=np.float32))
        if k in (10, 20):
            frames.append(env.render())
    for panel in (slice(0, 150), slice(190, 460)):  # the orbit and the ground track
        assert np.any(frames[0][:, panel] != frames[1][:, panel], axis=-1).sum() > 100, panel


def test_the_ground_track_follows_the_turning_earth() -> None:
    from orbit_gym.physics import OMEGA_EARTH, R_EARTH
    from orbit_gym.render import _ground_track, coastline_rings

    r = np.array([[R_EARTH + 350e3, 0.0, 0.0]] * 2)
    t = np.array([0.0, 3600.0])
    lon, lat = _ground_track(r, t)
    assert lon[0] == pytest.approx(0.0) and lat[0] == pytest.approx(0.0, abs=1e-9)
    assert lon[1] == pytest.approx(-np.degrees(OMEGA_EARTH * 3600.0))  # a fixed ECI point drifts west
    rings = coastline_rings()
    points = np.concatenate(rings)
    assert len(rings) == 288 and np.abs(points[:, 0]).max() <= 180.0 and np.abs(points[:, 1]).max() <= 90.0
    assert points[:, 1].min() < -80.0 and points[:, 1].max() > 80.0  # Antarctica to the Arctic islands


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
