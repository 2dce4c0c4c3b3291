"""Gymnasium environments of orbit_gym (OrbitKeep-v0) and the MDP kernels they share."""

from __future__ import annotations

from .config import OrbitKeepConfig, parameter_names
from .orbit_keep import OrbitKeepEnv
from .orbit_keep_vector import OrbitKeepVectorEnv
from .scenario import RESET_OPTIONS

__all__ = ["RESET_OPTIONS", "OrbitKeepConfig", "OrbitKeepEnv", "OrbitKeepVectorEnv", "parameter_names"]
