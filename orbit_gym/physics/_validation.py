"""Input checks shared by the physics API: each error names the parameter and its valid range."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray


def finite_array(name: str, value: Any, *, last_dim: int | None = None) -> NDArray[np.float64]:
    """`value` as a float64 array; raise ValueError unless finite (and of trailing size `last_dim`)."""
    arr = np.asarray(value, dtype=np.float64)
    if last_dim is not None and (arr.ndim == 0 or arr.shape[-1] != last_dim):
        raise ValueError(f"{name}: expected shape (..., {last_dim}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite (got NaN or inf)")
    return arr


def finite_rv(r: Any, v: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Position r and velocity v as finite float64 arrays of shape (..., 3), broadcast together."""
    r_arr, v_arr = np.broadcast_arrays(finite_array("r", r, last_dim=3), finite_array("v", v, last_dim=3))
    return r_arr, v_arr


def finite_scalar(name: str, value: Any, unit: str = "") -> float:
    """`value` as a float; raise ValueError unless it is a finite real number."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a finite real number{_unit(unit)} (got {value!r})") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}: must be a finite real number{_unit(unit)} (got {value!r})")
    return x


def positive_scalar(name: str, value: Any, unit: str = "") -> float:
    """`value` as a float; raise ValueError unless finite and > 0."""
    x = finite_scalar(name, value, unit)
    if x <= 0.0:
        raise ValueError(f"{name}: must be > 0{_unit(unit)} (got {value!r})")
    return x


def nonnegative_scalar(name: str, value: Any, unit: str = "") -> float:
    """`value` as a float; raise ValueError unless finite and >= 0."""
    x = finite_scalar(name, value, unit)
    if x < 0.0:
        raise ValueError(f"{name}: must be >= 0{_unit(unit)} (got {value!r})")
    return x


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""
