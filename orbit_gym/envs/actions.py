"""Turning what an agent passes to `step` into float64 thrust commands, or a ValueError saying why not."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

_REAL_KINDS = "fiu"  # float, signed and unsigned integer dtypes


def as_actions(
    value: Any, shape: tuple[int, ...], name: str = "action", *, check_finite: bool = True
) -> NDArray[np.float64]:
    """`value` as a float64 array of `shape` (RTN thrust fractions); ValueError unless real, finite and that shape.

    Bools, complex numbers, strings and objects are refused rather than
    converted (numpy would drop an imaginary part with only a warning).
    `check_finite=False` leaves NaN and inf to the caller (the single env's
    kernel checks them for free).
    """
    if isinstance(value, np.ndarray) and value.dtype.kind == "f" and value.shape == shape:
        arr = value.astype(np.float64, copy=False)  # the policy's own float32/float64 array: the fast path
    else:
        try:
            raw = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"{name}: must be an array of real numbers of shape {shape} (got {value!r}: {exc})"
            ) from None
        if raw.dtype.kind not in _REAL_KINDS:
            raise ValueError(
                f"{name}: must be an array of real numbers of shape {shape} (got {value!r}, dtype {raw.dtype})"
            )
        if raw.shape != shape:
            raise ValueError(f"{name}: expected shape {shape} (RTN thrust fractions), got {raw.shape}")
        arr = raw.astype(np.float64)
    if check_finite and not np.isfinite(arr).all():
        raise ValueError(f"{name}: must be finite (got NaN or inf); the state is unchanged")
    return arr
