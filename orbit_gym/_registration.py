"""Register OrbitKeep-v0 with gymnasium without importing gymnasium from `import orbit_gym`.

`import orbit_gym.physics` must stay free of gymnasium, yet `import orbit_gym`
must register the env. So: register now if gymnasium is already imported,
else as soon as its import finishes (a one-shot post-import hook, removed
after it fires). `gym.make("orbit_gym:OrbitKeep-v0")` imports gymnasium
first and then this package, so it always finds the env.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable
from types import ModuleType
from typing import Any

ENV_ID = "OrbitKeep-v0"

# Each env truncates itself at its episode_days, so the registry holds no TimeLimit (one source of the
# horizon, however the env is built).
_ENTRY_POINTS: dict[str, tuple[str, str | None]] = {
    "OrbitKeep-v0": ("orbit_keep:OrbitKeepEnv", "orbit_keep_vector:OrbitKeepVectorEnv"),
    "OrbitKeepRealistic-v0": ("realistic:OrbitKeepRealisticEnv", "realistic:OrbitKeepRealisticVectorEnv"),
    "SlotKeep-v0": ("slot_keep:SlotKeepEnv", "slot_keep:SlotKeepVectorEnv"),
    "OrbitKeepRealistic-v1": ("realistic:OrbitKeepRealisticV1Env", "realistic:OrbitKeepRealisticV1VectorEnv"),
    "SlotKeep-v1": ("slot_keep:SlotKeepV1Env", "slot_keep:SlotKeepV1VectorEnv"),
}
ENV_IDS = tuple(_ENTRY_POINTS)
"""the station-keeping tasks (one satellite each), which the agents' scripts train and benchmark"""
_FLOCK_ENTRY_POINTS: dict[str, tuple[str, str | None]] = {
    "PhaseDrag-v0": ("phase_drag:PhaseDragEnv", None),  # a flock is already a batch: gym.make_vec syncs copies
}
FLOCK_IDS = tuple(_FLOCK_ENTRY_POINTS)
"""the flock tasks (many satellites in one env)"""


def register_envs() -> None:
    """Register every task (idempotent): one line each."""
    from gymnasium.envs.registration import register, registry

    for env_id, (single, vector) in (_ENTRY_POINTS | _FLOCK_ENTRY_POINTS).items():
        if env_id not in registry:
            register(
                id=env_id,
                entry_point=f"orbit_gym.envs.{single}",
                vector_entry_point=None if vector is None else f"orbit_gym.envs.{vector}",
            )


class _Loader(importlib.abc.Loader):
    """Wraps gymnasium's loader and calls `callback` once the module has executed."""

    def __init__(self, inner: importlib.abc.Loader, callback: Callable[[], None]) -> None:
        self._inner = inner
        self._callback = callback

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType | None:
        return self._inner.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        self._inner.exec_module(module)
        self._callback()

    def __getattr__(self, name: str) -> Any:  # resource readers and the like
        return getattr(self._inner, name)


class _AfterImport(importlib.abc.MetaPathFinder):
    def __init__(self, name: str, callback: Callable[[], None]) -> None:
        self._name = name
        self._callback = callback

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        if fullname != self._name:
            return None
        sys.meta_path.remove(self)  # one shot; also lets find_spec below use the real finders
        spec = importlib.util.find_spec(fullname)
        if spec is not None and spec.loader is not None:
            spec.loader = _Loader(spec.loader, self._callback)
        return spec


def register_when_gymnasium_loads() -> None:
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _AfterImport) for f in sys.meta_path):
        sys.meta_path.insert(0, _AfterImport("gymnasium", register_envs))
