"""numba's cache and the package's sources: a change anywhere in the package clears the cached kernels (numba
itself only sees a change in a kernel's own file), an unchanged package keeps them."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import orbit_gym

PACKAGE = Path(orbit_gym.__file__).resolve().parent


def _import(root: Path) -> None:
    subprocess.run([sys.executable, "-c", "import orbit_gym"], cwd=root, check=True, env={"PYTHONPATH": str(root)})


def test_a_changed_source_clears_the_cached_kernels_and_an_unchanged_one_keeps_them(tmp_path: Path) -> None:
    copy = tmp_path / "orbit_gym"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__", "*.npz"))
    _import(tmp_path)  # first import: writes the digest
    stamp = copy / "__pycache__" / "orbit_gym-sources.sha256"
    assert stamp.is_file()
    cached = copy / "envs" / "tasks" / "__pycache__"
    cached.mkdir(parents=True, exist_ok=True)
    kept = [cached / "slot.move_slot-87.py311.nbi", cached / "slot.move_slot-87.py311.0.nbc"]
    for path in kept:
        path.write_bytes(b"a kernel compiled against these sources")
    _import(tmp_path)
    assert all(p.is_file() for p in kept)  # nothing changed: the cache stays
    digest = stamp.read_text()
    layout = copy / "envs" / "layout.py"
    layout.write_text(layout.read_text() + "\n# a changed constant elsewhere\n")
    _import(tmp_path)
    assert not any(p.exists() for p in kept)  # slot.py did not change, but what it reads did
    assert stamp.read_text() != digest


@pytest.mark.slow
def test_a_first_compile_says_so_once_on_stderr_and_a_cached_run_is_silent(tmp_path: Path) -> None:
    """A fresh interpreter with an empty NUMBA_CACHE_DIR: the first env says it compiles, once; the next process,
    which finds the cache, says nothing."""
    code = (
        "import gymnasium as gym, numpy as np, orbit_gym\n"
        "env = gym.make('OrbitKeep-v0'); env.reset(seed=0); env.step(np.zeros(3, np.float32))\n"
        "gym.make('OrbitKeep-v0')\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    first = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert first.stderr.count("orbit_gym: compiling the simulation kernels") == 1, first.stderr
    assert str(tmp_path / "numba") in first.stderr
    second = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert "compiling" not in second.stderr, second.stderr
