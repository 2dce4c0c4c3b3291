"""Physical constants of the Earth, in SI units, each with its source."""

from __future__ import annotations

MU_EARTH: float = 3.986004418e14
"""Earth's gravitational parameter GM [m^3/s^2] (WGS 84 / EGM96)."""

R_EARTH: float = 6378137.0
"""Earth's equatorial radius [m] (WGS 84)."""

J2_EARTH: float = 1.08262668e-3
"""Earth's second zonal harmonic J2 [-] (EGM96: J2 = -sqrt(5) * C20_bar, C20_bar = -4.84165371736e-4)."""

OMEGA_EARTH: float = 7.292115e-5
"""Earth's rotation rate [rad/s] (WGS 84)."""

G0: float = 9.80665
"""Standard gravity [m/s^2] (CGPM 1901), used by the rocket equation m_dot = -F / (Isp * g0)."""

__all__ = ["G0", "J2_EARTH", "MU_EARTH", "OMEGA_EARTH", "R_EARTH"]
