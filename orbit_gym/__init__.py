"""orbit_gym: a Gymnasium environment for keeping a low-Earth-orbit satellite on its orbit.

`orbit_gym.physics` is the propagator (numpy + numba only). Importing this
package must stay light: it imports neither gymnasium nor torch by itself.
"""

from __future__ import annotations

__version__ = "0.1.0"
