"""The package's one threading decision: numba's `workqueue` layer, and one lock around parallel kernels.

numba picks its threading layer at the first parallel kernel launch. Its
default prefers OpenMP when present, and on this project's 2-core machines
OpenMP's spinning worker threads fight every other busy thread: the native
vector env ran ~9x slower under a concurrent load, and the OpenMP layer
resets torch's thread count (it shares the OpenMP runtime) from the
`torch.set_num_threads(1)` a training script set to 2, which made SB3 PPO
~5x slower. The built-in `workqueue` layer sleeps instead of spinning and
leaves OpenMP alone (benchmarks/bench_threads.py measures both).

`workqueue` wakes its threads through condition variables, which costs
~0.15 ms a launch here and more while the scheduler first places the woken
threads: measured on the env step kernel, a parallel batch of 256 ran at
0.77x the serial loop, 512 at 1.06x, 2048 at 1.64x. So a batch goes parallel
only when its estimated work reaches `PARALLEL_MIN_SECONDS` (`run_parallel`).

`workqueue` must not be entered by two threads at once (numba aborts the
process), so every parallel kernel of this package runs under
`PARALLEL_LOCK`. A user who sets NUMBA_THREADING_LAYER keeps their choice.
"""

from __future__ import annotations

import os
import sys
import threading

THREADING_LAYER = "workqueue"
"""numba threading layer orbit_gym selects unless NUMBA_THREADING_LAYER is set."""

PARALLEL_LOCK = threading.Lock()
"""Held around every call of a parallel (prange) kernel of the package."""

EVAL_SECONDS = 30e-9
"""CPU time of one force evaluation (two-body + J2 + drag + thrust; 22-44 ns measured)."""

PARALLEL_MIN_SECONDS = 3e-3
"""Estimated serial work [s] from which a batch kernel spreads its rows over numba's threads."""


def run_parallel(rows: int, evaluations_per_row: float) -> bool:
    """Whether a batch of `rows` rows of `evaluations_per_row` force evaluations each is worth threads."""
    return bool(rows >= 2 and rows * evaluations_per_row * EVAL_SECONDS >= PARALLEL_MIN_SECONDS)


def configure_numba_threading() -> None:
    """Select `THREADING_LAYER` unless the user chose one (call before the first parallel launch)."""
    if "NUMBA_THREADING_LAYER" in os.environ:
        return
    # The environment variable survives numba's config reloads and reaches worker processes
    # (SubprocVecEnv, Ray), which then make the same choice.
    os.environ["NUMBA_THREADING_LAYER"] = THREADING_LAYER
    numba = sys.modules.get("numba")
    if numba is not None and numba.config.THREADING_LAYER == "default":
        numba.config.THREADING_LAYER = THREADING_LAYER
