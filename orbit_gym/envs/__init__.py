"""Gymnasium environments of orbit_gym (OrbitKeep-v0, OrbitKeepRealistic-v0/-v1, SlotKeep-v0/-v1, PhaseDrag-v0) and
the kernels they share."""

from __future__ import annotations

from .config import (
    OrbitKeepConfig,
    RealisticConfig,
    RealisticV1Config,
    SlotKeepConfig,
    SlotKeepV1Config,
    parameter_names,
)
from .env import TaskEnv
from .orbit_keep import OrbitKeepEnv
from .orbit_keep_vector import OrbitKeepVectorEnv, TaskVectorEnv
from .phase_drag import PhaseDragConfig, PhaseDragEnv
from .realistic import (
    OrbitKeepRealisticEnv,
    OrbitKeepRealisticV1Env,
    OrbitKeepRealisticV1VectorEnv,
    OrbitKeepRealisticVectorEnv,
)
from .scenario import RESET_OPTIONS
from .slot_keep import SlotKeepEnv, SlotKeepV1Env, SlotKeepV1VectorEnv, SlotKeepVectorEnv
from .spec import TaskSpec

VECTOR_ENVS: dict[str, type[TaskVectorEnv]] = {
    "OrbitKeep-v0": OrbitKeepVectorEnv,
    "OrbitKeepRealistic-v0": OrbitKeepRealisticVectorEnv,
    "SlotKeep-v0": SlotKeepVectorEnv,
    "OrbitKeepRealistic-v1": OrbitKeepRealisticV1VectorEnv,
    "SlotKeep-v1": SlotKeepV1VectorEnv,
}
ENVS: dict[str, type[TaskEnv]] = {
    "OrbitKeep-v0": OrbitKeepEnv,
    "OrbitKeepRealistic-v0": OrbitKeepRealisticEnv,
    "SlotKeep-v0": SlotKeepEnv,
    "OrbitKeepRealistic-v1": OrbitKeepRealisticV1Env,
    "SlotKeep-v1": SlotKeepV1Env,
}


def vector_env_class(env_id: str) -> type[TaskVectorEnv]:
    """The native vector env class of a task id; ValueError naming the ids otherwise."""
    if env_id not in VECTOR_ENVS:
        raise ValueError(f"env_id: unknown task {env_id!r}; valid: {', '.join(VECTOR_ENVS)}")
    return VECTOR_ENVS[env_id]


def env_class(env_id: str) -> type[TaskEnv]:
    """The single env class of a task id; ValueError naming the ids otherwise."""
    if env_id not in ENVS:
        raise ValueError(f"env_id: unknown task {env_id!r}; valid: {', '.join(ENVS)}")
    return ENVS[env_id]


__all__ = [
    "ENVS",
    "RESET_OPTIONS",
    "VECTOR_ENVS",
    "OrbitKeepConfig",
    "OrbitKeepEnv",
    "OrbitKeepRealisticEnv",
    "OrbitKeepRealisticV1Env",
    "OrbitKeepRealisticV1VectorEnv",
    "OrbitKeepRealisticVectorEnv",
    "OrbitKeepVectorEnv",
    "PhaseDragConfig",
    "PhaseDragEnv",
    "RealisticConfig",
    "RealisticV1Config",
    "SlotKeepConfig",
    "SlotKeepEnv",
    "SlotKeepV1Config",
    "SlotKeepV1Env",
    "SlotKeepV1VectorEnv",
    "SlotKeepVectorEnv",
    "TaskEnv",
    "TaskSpec",
    "TaskVectorEnv",
    "env_class",
    "parameter_names",
    "vector_env_class",
]
