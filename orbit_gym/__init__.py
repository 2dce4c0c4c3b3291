"""orbit_gym: a Gymnasium environment for keeping a low-Earth-orbit satellite on its orbit.

`import orbit_gym` registers `OrbitKeep-v0` with gymnasium (as soon as
gymnasium is imported: this package does not import it itself, so
`orbit_gym.physics`, numpy + numba only, stays light), and selects numba's
`workqueue` threading layer unless NUMBA_THREADING_LAYER is set (see
`orbit_gym._threading`: OpenMP's spinning threads fight torch and any other
load on small machines).
"""

from __future__ import annotations

from ._registration import ENV_ID, ENV_IDS, register_when_gymnasium_loads
from ._threading import configure_numba_threading

__version__ = "0.1.0"

configure_numba_threading()
register_when_gymnasium_loads()

__all__ = ["ENV_ID", "ENV_IDS", "__version__"]
