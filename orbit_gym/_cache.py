"""Numba's on-disk cache, kept consistent with the package's sources.

Numba invalidates a cached function when *its own* source file changes, not
when a module it reads constants or inlined functions from does: after a
change to `envs/layout.py` alone, `envs/tasks/slot.py`'s cached kernels still
held the old slot indices (seen here as an IndexError inside the step; it
could as well be a silently wrong number). A `git pull` or an editable
install changes only some files, so this happens to developers. At import,
the package hashes its own sources (with the Python and numba versions; not
the few modules no kernel reads, `NO_KERNELS`); when
the digest differs from the one stored beside the cache, it deletes the
package's cached kernels (`.nbi`, `.nbc`, wherever numba's locators put them)
before anything loads one, and stores the new digest. An unchanged package
keeps its cache: the check costs a few milliseconds of hashing.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
STAMP = "orbit_gym-sources.sha256"
"""the digest's file, in the cache folder of the package's __init__.py"""


NO_KERNELS = (
    "wrappers.py",
    "render.py",
    "render_flock.py",
    "sb3.py",
    "rllib.py",
    "_registration.py",
    "envs/phase_drag.py",
    "multiagent/__init__.py",
    "multiagent/phase_drag_v0.py",
)
"""the package's modules that hold no numba kernel and that no kernel reads (`tests/test_cache.py` checks
both): editing them keeps the cache"""


def kernel_sources() -> list[Path]:
    """The package's .py files a cached kernel may depend on: all of them but NO_KERNELS."""
    return sorted(p for p in PACKAGE.rglob("*.py") if p.relative_to(PACKAGE).as_posix() not in NO_KERNELS)


def sources_digest() -> str:
    """SHA-256 of `kernel_sources()` (paths and contents), the Python and the numba version."""
    import numba

    h = hashlib.sha256(f"{sys.version_info[:2]} numba {numba.__version__}".encode())
    for path in kernel_sources():
        h.update(str(path.relative_to(PACKAGE)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _cache_folder(source: Path) -> Path | None:
    """Where numba caches the kernels of `source` (its first locator that applies), or None."""
    from numba.core.caching import CacheImpl

    def probe() -> None:  # the locators take a function; only its file matters here
        pass

    for locator in CacheImpl._locator_classes:
        with contextlib.suppress(Exception):
            found = locator.from_function(probe, str(source))  # type: ignore[attr-defined]
            if found is not None:
                return Path(found.get_cache_path())
    return None


def refresh_numba_cache() -> bool:
    """Delete the package's cached kernels if its sources changed since they were written; True if it did."""
    if os.environ.get("NUMBA_DISABLE_JIT") == "1":
        return False
    home = _cache_folder(PACKAGE / "__init__.py")
    if home is None:
        return False
    digest = sources_digest()
    stamp = home / STAMP
    with contextlib.suppress(OSError):
        if stamp.read_text().strip() == digest:
            return False
    for source in PACKAGE.rglob("*.py"):
        folder = _cache_folder(source)
        if folder is None or not folder.is_dir():
            continue
        for cached in (*folder.glob(f"{source.stem}.*.nbi"), *folder.glob(f"{source.stem}.*.nbc")):
            with contextlib.suppress(OSError):  # another process may have removed it first
                cached.unlink()
    with contextlib.suppress(OSError):  # a read-only install: numba then caches elsewhere or not at all
        home.mkdir(parents=True, exist_ok=True)
        tmp = stamp.with_name(f"{STAMP}.{os.getpid()}.tmp")
        tmp.write_text(digest + "\n")
        tmp.replace(stamp)  # atomic: concurrent imports agree
    return True


_ANNOUNCED = False


def _has_variant(kernel: str, full: bool | None) -> bool | None:
    """Whether numba's cache index of `kernel` holds the compile for `full` (its last argument), None when the
    index cannot be read (numba's internals: `FunctionCache._cache_file`, keys whose first item is the
    signature)."""
    try:
        from numba import types

        from orbit_gym.envs import kernel as kernels

        index = getattr(kernels, kernel)._cache._cache_file._load_index()
        return any(isinstance(key[0][-1], types.NoneType) == (full is None) for key in index)
    except Exception:
        return None


def announce_compile(kernel: str, full: bool | None = True) -> None:
    """Say once per process, on stderr, that the step kernels are about to compile, when numba has no cache of
    `kernel` (a function of `orbit_gym/envs/kernel.py`, e.g. "step_one") for the machinery `full`
    (`kernel.machinery`): a first run otherwise sits silent for half a minute."""
    folder = _cache_folder(PACKAGE / "envs" / "kernel.py")
    if folder is not None and any(folder.glob(f"kernel.{kernel}-*.nbi")) and _has_variant(kernel, full) is not False:
        return
    what, seconds = ("the ideal task's kernels", 10) if full is None else ("the simulation kernels", 25)
    _announce(what, seconds, folder)


def announce_module_compile(source: str, kernel: str, what: str, seconds: int) -> None:
    """`announce_compile` for the kernel `kernel` of the package module `source` (e.g. "physics/phasing.py"),
    which has one compiled variant."""
    folder = _cache_folder(PACKAGE / source)
    if folder is not None and any(folder.glob(f"{Path(source).stem}.{kernel}-*.nbi")):
        return
    _announce(what, seconds, folder)


def _announce(what: str, seconds: int, folder: Path | None) -> None:
    global _ANNOUNCED
    if _ANNOUNCED or os.environ.get("NUMBA_DISABLE_JIT") == "1":
        return
    _ANNOUNCED = True
    where = f"cached in {folder}" if folder is not None else "not cached: no writable cache folder"
    print(
        f"orbit_gym: compiling {what} (numba), about {seconds} s on two cores; "
        f"once: they are {where} for the next runs",
        file=sys.stderr,
        flush=True,
    )


__all__ = [
    "NO_KERNELS",
    "announce_compile",
    "announce_module_compile",
    "kernel_sources",
    "refresh_numba_cache",
    "sources_digest",
]
