"""orbit_gym: a Gymnasium environment for keeping a low-Earth-orbit satellite on its orbit.

`import orbit_gym` registers `OrbitKeep-v0` with gymnasium (as soon as
gymnasium is imported: this package does not import it itself, so
`orbit_gym.physics`, numpy + numba only, stays light), and selects numba's
`workqueue` threading layer unless NUMBA_THREADING_LAYER is set (see
`orbit_gym._threading`: OpenMP's spinning threads fight torch and any other
load on small machines), and clears numba's cached kernels of the package when
its sources changed since they were written (`orbit_gym._cache`: numba does not
see a change in another module).
"""

from __future__ import annotations

from ._cache import refresh_numba_cache
from ._registration import ENV_ID, ENV_IDS, FLOCK_IDS, register_when_gymnasium_loads
from ._threading import configure_numba_threading

__version__ = "0.1.0"

configure_numba_threading()
refresh_numba_cache()
register_when_gymnasium_loads()

__all__ = ["ENV_ID", "ENV_IDS", "FLOCK_IDS", "__version__"]
