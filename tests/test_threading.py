"""The package's threading choice (orbit_gym._threading): workqueue, torch's thread count kept, concurrent calls safe.

Each check runs in a fresh interpreter: numba fixes its threading layer at
the first parallel launch of a process. Speed under load is measured by
benchmarks/bench_threads.py, not asserted here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

BIG = 4096  # large enough for the vector env's parallel kernel


def _run(code: str, **env: str) -> dict[str, object]:
    clean = {k: v for k, v in os.environ.items() if k not in ("NUMBA_THREADING_LAYER", "NUMBA_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env={**clean, **env})
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


PARALLEL_WORK = f"""
import json, numpy as np, numba
import orbit_gym
from orbit_gym.envs import OrbitKeepVectorEnv
from orbit_gym.physics import propagate, R_EARTH
env = OrbitKeepVectorEnv({BIG})
assert env._parallel
env.reset(seed=0)
env.step(np.zeros(({BIG}, 3)))
states = np.tile([R_EARTH + 400e3, 0, 0, 0, 7670.0, 0], (512, 1))
propagate(states, 3600.0)
"""


@pytest.mark.parametrize(
    "first", ["import torch", "import numpy, torch", "import orbit_gym, torch"], ids=["torch", "numpy", "orbit_gym"]
)
def test_import_selects_workqueue_and_torch_keeps_its_thread_count(first: str) -> None:
    # With OpenMP, "import torch" first ended with torch at 2 threads after the first parallel kernel.
    pytest.importorskip("torch")
    code = (
        f"{first}\ntorch.set_num_threads(1)\n"
        + PARALLEL_WORK
        + "print(json.dumps({'layer': numba.threading_layer(), 'torch': torch.get_num_threads()}))"
    )
    assert _run(code) == {"layer": "workqueue", "torch": 1}


def test_numba_imported_first_still_gets_workqueue() -> None:
    code = "import numba\n" + PARALLEL_WORK + "print(json.dumps({'layer': numba.threading_layer()}))"
    assert _run(code) == {"layer": "workqueue"}


def test_a_users_own_choice_is_kept() -> None:
    code = PARALLEL_WORK + "print(json.dumps({'layer': numba.threading_layer()}))"
    assert _run(code, NUMBA_THREADING_LAYER="omp") == {"layer": "omp"}


def test_parallel_kernels_from_several_python_threads_do_not_abort() -> None:
    # workqueue aborts the process on concurrent entry; the package's lock serialises its parallel kernels.
    code = f"""
import json, threading, numpy as np
import orbit_gym
from orbit_gym.envs import OrbitKeepVectorEnv
from orbit_gym.physics import propagate, R_EARTH
actions = np.random.default_rng(0).uniform(-1, 1, (5, {BIG}, 3))
def run(out, k):
    env = OrbitKeepVectorEnv({BIG})
    env.reset(seed=k)
    out[k] = [env.step(a)[0] for a in actions]
def prop(out, k):
    states = np.tile([R_EARTH + 400e3 + k, 0, 0, 0, 7670.0, 0], (512, 1))
    out[k] = [propagate(states, 1800.0)]
threaded = {{}}
workers = [threading.Thread(target=f, args=(threaded, k)) for k, f in enumerate([run, run, prop, prop])]
for w in workers: w.start()
for w in workers: w.join()
alone = {{}}
for k, f in enumerate([run, run, prop, prop]): f(alone, k)
same = all(np.array_equal(x, y) for k in alone for x, y in zip(alone[k], threaded[k]))
print(json.dumps({{"same": bool(same), "n": len(threaded)}}))
"""
    assert _run(code) == {"same": True, "n": 4}
