"""Rotation matrices between the reference frames of the lecture.

Every matrix returned has shape (..., 3, 3) and broadcasts over leading
dimensions. A basis matrix holds the frame's unit vectors, expressed in the
geocentric equatorial (GE = ECI) frame, as its *rows*, so `M @ x_eci` gives
the components of `x_eci` in that frame and `M.T @ x_frame` maps back.

Frames (lecture Sec. 6; Vallado, *Fundamentals of Astrodynamics and
Applications*, 4th ed., Sec. 3.3):

- RTN: R = r/|r|, N = h/|h| (h = r x v), T = N x R (along-track).
- LVLH: l1 local horizontal (= T), l2 orbit pole (= N), l3 local vertical (= R).
- Local orbital frame: o1 = v/|v|, o2 = orbit pole (= N), o3 = o1 x o2.
- Perifocal: p1 toward periapsis, p3 along h, p2 = p3 x p1. This is
  `rot313(raan, i, argp).T` (see `elements.perifocal_matrix` for the circular
  and equatorial conventions).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import finite_array, finite_rv
from .element_kernels import rot313_many

Matrix = NDArray[np.float64]


def _unit(x: NDArray[np.float64], name: str) -> NDArray[np.float64]:
    norm = np.linalg.norm(x, axis=-1, keepdims=True)
    if np.any(norm == 0.0):
        raise ValueError(f"{name}: must be non-zero (|{name}| > 0)")
    return x / norm


def rtn_matrix(r: Any, v: Any) -> Matrix:
    """Rows R (radial), T = N x R (along-track), N (orbit normal) of the RTN frame.

    r [m], v [m/s] in ECI, shape (..., 3). Raises ValueError for r = 0 or a
    rectilinear orbit (r x v = 0), where the frame is undefined.
    """
    r_arr, v_arr = finite_rv(r, v)
    rhat = _unit(r_arr, "r")
    nhat = _unit(np.cross(r_arr, v_arr), "h")
    that = np.cross(nhat, rhat)
    return np.stack([rhat, that, nhat], axis=-2)


def lvlh_matrix(r: Any, v: Any) -> Matrix:
    """Rows l1 (local horizontal, along motion), l2 (orbit pole), l3 (local vertical) of LVLH.

    The lecture's LVLH frame; l1 x l2 = l3. r [m], v [m/s] in ECI.
    """
    rtn = rtn_matrix(r, v)
    return rtn[..., [1, 2, 0], :]


def local_orbital_matrix(r: Any, v: Any) -> Matrix:
    """Rows o1 = v/|v|, o2 (orbit pole), o3 = o1 x o2 of the lecture's local orbital frame."""
    r_arr, v_arr = finite_rv(r, v)
    o1 = _unit(v_arr, "v")
    o2 = _unit(np.cross(r_arr, v_arr), "h")
    return np.stack([o1, o2, np.cross(o1, o2)], axis=-2)


def rot313(raan: Any, i: Any, argp: Any) -> Matrix:
    """Perifocal -> geocentric equatorial rotation R3(-raan) R1(-i) R3(-argp).

    The lecture's T313(raan, i, argp) (Vallado Eq. 2-98 in transposed form;
    Curtis Eq. 4.49 transposed). Angles [rad]; columns are p1, p2, p3 in GE.
    """
    angles = np.broadcast_arrays(finite_array("raan", raan), finite_array("i", i), finite_array("argp", argp))
    shape = angles[0].shape
    packed = np.stack([np.ravel(x) for x in angles], axis=-1)
    out = np.empty((packed.shape[0], 3, 3))
    rot313_many(packed, out)
    return out.reshape((*shape, 3, 3))


__all__ = ["local_orbital_matrix", "lvlh_matrix", "rot313", "rtn_matrix"]
