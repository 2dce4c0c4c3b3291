"""numba's cache and the package's sources: a change anywhere in the package clears the cached kernels (numba
itself only sees a change in a kernel's own file), an unchanged package keeps them."""

from __future__ import annotations

import ast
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
    wrappers = copy / "wrappers.py"
    wrappers.write_text(wrappers.read_text() + "\n# a change no kernel reads\n")
    _import(tmp_path)
    assert all(p.is_file() for p in kept)  # outside the digest (NO_KERNELS): the cache stays
    digest = stamp.read_text()
    layout = copy / "envs" / "layout.py"
    layout.write_text(layout.read_text() + "\n# a changed constant elsewhere\n")
    _import(tmp_path)
    assert not any(p.exists() for p in kept)  # slot.py did not change, but what it reads did
    assert stamp.read_text() != digest


def test_the_modules_outside_the_digest_hold_no_kernel_and_no_kernel_module_imports_them() -> None:
    """Editing wrappers.py, render.py or a bridge keeps the cache; that is safe while they compile nothing and
    no module with a kernel imports them."""
    from orbit_gym._cache import NO_KERNELS, kernel_sources

    outside = {Path(name).stem for name in NO_KERNELS} - {"__init__"} | {"multiagent"}
    for name in NO_KERNELS:
        assert "njit" not in (PACKAGE / name).read_text(), name
    kernel_modules = [p for p in kernel_sources() if "@njit" in p.read_text()]
    assert len(kernel_modules) > 10
    for path in kernel_modules:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                names = [*(node.module or "").split("."), *(a.name for a in node.names)]
            elif isinstance(node, ast.Import):
                names = [part for a in node.names for part in a.name.split(".")]
            else:
                continue
            assert not outside & set(names), (path, names)


@pytest.mark.slow
def test_a_first_compile_says_so_once_on_stderr_and_a_cached_run_is_silent(tmp_path: Path) -> None:
    """Fresh interpreters sharing one empty NUMBA_CACHE_DIR: the first env of a kind of kernel says it compiles,
    once; the next process of that kind, which finds the cache, says nothing. The ideal task's kernels
    (`kernel.machinery` None) are their own compile, so the first realistic task still announces its own."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}

    def first_step(env_id: str) -> str:
        code = (
            "import gymnasium as gym, numpy as np, orbit_gym\n"
            f"env = gym.make({env_id!r}); env.reset(seed=0); env.step(np.zeros(3, np.float32))\n"
            f"gym.make({env_id!r})\n"
        )
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stderr

    first = first_step("OrbitKeep-v0")
    assert first.count("orbit_gym: compiling the ideal task's kernels") == 1, first
    assert str(tmp_path / "numba") in first
    assert "compiling" not in first_step("OrbitKeep-v0")
    realistic = first_step("OrbitKeepRealistic-v1")
    assert realistic.count("orbit_gym: compiling the simulation kernels") == 1, realistic
    assert "compiling" not in first_step("SlotKeep-v0")  # the same kernels as every realistic task
