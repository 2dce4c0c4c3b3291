"""Physical constants of the Earth, in SI units, each with its source."""

from __future__ import annotations

MU_EARTH: float = 3.986004418e14
"""Earth's gravitational parameter GM [m^3/s^2] (WGS 84 / EGM96)."""

R_EARTH: float = 6378137.0
"""Earth's equatorial radius [m] (WGS 84)."""

J2_EARTH: float = 1.08262668e-3
"""Earth's second zonal harmonic J2 [-] (EGM96: J2 = -sqrt(5) * C20_bar, C20_bar = -4.84165371736e-4)."""

ZONALS_EGM96: tuple[float, ...] = (J2_EARTH, -2.53265649e-6, -1.61962159e-6, -2.27296083e-7, 5.40681239e-7)
"""Zonal harmonics J2..J6 [-] of EGM96 (Lemoine et al. 1998, NASA/TP-1998-206861): J_n = -sqrt(2n + 1) C_n0_bar
with C_30 = 9.57254173792e-7, C_40 = 5.39873863789e-7, C_50 = 6.8532347563e-8, C_60 = -1.49957994714e-7."""

OMEGA_EARTH: float = 7.292115e-5
"""Earth's rotation rate [rad/s] (WGS 84)."""

G0: float = 9.80665
"""Standard gravity [m/s^2] (CGPM 1901), used by the rocket equation m_dot = -F / (Isp * g0)."""

__all__ = ["G0", "J2_EARTH", "MU_EARTH", "OMEGA_EARTH", "R_EARTH", "ZONALS_EGM96"]
