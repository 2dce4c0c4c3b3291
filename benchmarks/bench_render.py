"""Rendering speed of OrbitKeep-v0 (a script, not a test).

    .venv/bin/python benchmarks/bench_render.py [--quick]

1. One `rgb_array` frame at the default size (800 x 256), rendered after
   every step of a full episode (1440 steps): median and 90th percentile.
2. A full-episode video: gymnasium's RecordVideo (moviepy + imageio-ffmpeg,
   which bundles ffmpeg) over 1440 steps, wall time from reset to the file.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import orbit_gym  # noqa: F401  (registers OrbitKeep-v0)


def frames(steps: int) -> list[float]:
    env = gym.make("OrbitKeep-v0", render_mode="rgb_array")
    env.reset(seed=0)
    env.render()  # the figure is made once
    out = []
    for k in range(steps):
        env.step(np.array([0.0, 0.3 if k % 6 == 0 else 0.0, 0.0], dtype=np.float32))
        t = time.perf_counter()
        env.render()
        out.append(time.perf_counter() - t)
    env.close()
    return out


def video(steps: int) -> tuple[float, int]:
    from gymnasium.wrappers import RecordVideo

    with tempfile.TemporaryDirectory() as folder:
        t = time.perf_counter()
        env = RecordVideo(gym.make("OrbitKeep-v0", render_mode="rgb_array"), f"{folder}/videos", disable_logger=True)
        env.reset(seed=0)
        for k in range(steps):
            env.step(np.array([0.0, 0.3 if k % 6 == 0 else 0.0, 0.0], dtype=np.float32))
        env.close()
        wall = time.perf_counter() - t
        size = sum(f.stat().st_size for f in Path(folder, "videos").glob("*.mp4"))
    return wall, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    steps = 300 if args.quick else 1440
    ms = np.array(frames(steps)) * 1e3
    print(f"| rgb_array frame, {steps} steps | median {np.median(ms):.2f} ms | p90 {np.percentile(ms, 90):.2f} ms "
          f"| max {ms.max():.1f} ms (a background redraw) | bar: <= 10 ms |")  # fmt: skip
    wall, size = video(steps)
    print(f"| video of {steps} steps (RecordVideo) | {wall:.1f} s wall | {size / 1e6:.2f} MB | bar: <= 60 s |")


if __name__ == "__main__":
    main()
