"""Atmospheric density models [kg/m^3] as functions of altitude [m].

Both models are tables of exponential layers (h0 [m], rho0 [kg/m^3], H [m]):
rho(h) = scale * rho0 * exp(-(h - h0) / H) with the row of largest h0 <= h
(the first row below its base, the last above 1000 km). The lecture's single
exponential is a one-row table, so one kernel (`density_kernel`) serves both,
from Python and from the force kernels.

Altitude is h = |r| - R_earth over a spherical Earth.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._validation import finite_array, positive_scalar

# Vallado, *Fundamentals of Astrodynamics and Applications* (4th ed.), Table 8-4
# (U.S. Standard Atmosphere 1976 below 25 km, CIRA-72 above): base altitude
# [km], nominal density [kg/m^3], scale height [km].
_VALLADO_TABLE_KM = (
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
)
VALLADO_TABLE: NDArray[np.float64] = np.array(
    [(h0 * 1e3, rho0, scale_h * 1e3) for h0, rho0, scale_h in _VALLADO_TABLE_KM], dtype=np.float64
)
"""Vallado Table 8-4 in SI: rows of (h0 [m], rho0 [kg/m^3], H [m])."""
VALLADO_TABLE.flags.writeable = False


@njit(cache=True, error_model="numpy", inline="always")
def density_kernel(altitude: float, table: NDArray[np.float64]) -> float:
    """Density [kg/m^3] at `altitude` [m] from a layer table (rows h0, rho0, H), scale 1."""
    lo = 0
    hi = table.shape[0] - 1
    if altitude >= table[hi, 0]:
        lo = hi
    else:
        while hi - lo > 1:  # invariant: table[lo, 0] <= altitude < table[hi, 0] (or altitude below row 0)
            mid = (lo + hi) // 2
            if table[mid, 0] <= altitude:
                lo = mid
            else:
                hi = mid
    return table[lo, 1] * math.exp(-(altitude - table[lo, 0]) / table[lo, 2])


def floored_table(table: NDArray[np.float64], floor: float) -> NDArray[np.float64]:
    """`table` [rows h0 m, rho0 kg/m^3, H m] with the density held at its `floor` [m] value below the floor.

    Above the floor the density is the table's (to rounding); below it, where
    a propagation stops (re-entry), it stays at rho(floor): the air below
    would make the step that crosses the floor diverge (`physics.limits`),
    and no state below the floor is propagated further. Cached per
    (table, floor).
    """
    return _floored(table.tobytes(), table.shape[0], float(floor))


@functools.lru_cache(maxsize=64)
def _floored(raw: bytes, rows: int, floor: float) -> NDArray[np.float64]:
    table = np.frombuffer(raw).reshape(rows, 3)
    k = max(int(np.searchsorted(table[:, 0], floor, side="right")) - 1, 0)
    rho_floor = density_kernel(floor, table)
    below = (np.nextafter(floor, -math.inf), rho_floor, math.inf)  # applies below the floor: exp(-x / inf) = 1
    at = (floor, rho_floor, table[k, 2])  # the row in force at the floor, rebased there
    out = np.vstack([below, at, table[k + 1 :][table[k + 1 :, 0] > floor]])
    out.flags.writeable = False
    return out


@njit(cache=True)
def _density_many(altitude: NDArray[np.float64], table: NDArray[np.float64], scale: float) -> NDArray[np.float64]:
    out = np.empty_like(altitude)
    for k in range(altitude.size):
        out.flat[k] = scale * density_kernel(altitude.flat[k], table)
    return out


class Atmosphere:
    """A layered exponential density model: subclasses set `table` and `scale`."""

    table: NDArray[np.float64]
    """layer rows (h0 [m], rho0 [kg/m^3], H [m]), sorted by h0"""
    scale: float
    """density scale factor [-]; solar activity moves LEO density by ~10x (NRLMSISE-00 global means at
    400 km: ~7e-13 kg/m^3 at F10.7 = 70, ~1.2e-11 at 250)"""

    def _set_table(self, table: NDArray[np.float64]) -> None:
        positive_scalar("scale", self.scale)
        object.__setattr__(self, "table", table)

    def density(self, altitude: Any) -> Any:
        """Density [kg/m^3] at `altitude` [m] (float or array, any shape)."""
        h = finite_array("altitude", altitude)
        flat = np.ascontiguousarray(h.reshape(-1))
        rho = _density_many(flat, self.table, float(self.scale)).reshape(h.shape)
        return rho[()] if rho.ndim == 0 else rho


@dataclass(frozen=True)
class Exponential(Atmosphere):
    """The lecture's model rho = scale * rho0 * exp(-(h - h0) / H), for every altitude.

    The defaults are LEO-valid: the 400 km row of Vallado's Table 8-4
    (rho0 = 3.725e-12 kg/m^3 at h0 = 400 km, H = 58.515 km). Sea-level values
    (1.225 kg/m^3, H ~ 8 km) extrapolated to LEO give ~1e-21 kg/m^3 at 400 km,
    eleven orders of magnitude too little: pass parameters fitted near the
    altitude you fly. The lecture writes it in radius, rho0 exp(-(r - r0)/H);
    here h0 = r0 - R_earth.
    """

    rho0: float = 3.725e-12
    """reference density [kg/m^3] at h0"""
    h0: float = 400e3
    """reference altitude [m]"""
    scale_height: float = 58.515e3
    """scale height H [m]"""
    scale: float = 1.0
    """density scale factor [-]"""
    table: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        positive_scalar("rho0", self.rho0, "kg/m^3")
        positive_scalar("scale_height", self.scale_height, "m")
        h0 = float(self.h0)
        if not math.isfinite(h0):
            raise ValueError(f"h0: must be a finite altitude in m (got {self.h0!r})")
        table = np.array([[h0, float(self.rho0), float(self.scale_height)]], dtype=np.float64)
        table.flags.writeable = False
        self._set_table(table)


@dataclass(frozen=True)
class PiecewiseExponential(Atmosphere):
    """Vallado's 0-1000 km exponential table (Table 8-4; US Std. Atm. 1976 / CIRA-72), times `scale`.

    The row with base h0 applies for h0 <= h < next h0; the 1000 km row above
    1000 km and the sea-level row below 0 km.
    """

    scale: float = 1.0
    """density scale factor [-]"""
    table: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._set_table(VALLADO_TABLE)


__all__ = ["VALLADO_TABLE", "Atmosphere", "Exponential", "PiecewiseExponential", "density_kernel", "floored_table"]
