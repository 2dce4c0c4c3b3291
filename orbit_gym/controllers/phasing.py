"""The flock's classical phasing law (PhaseDrag-v0): a braking-curve PD on each satellite's slot error.

The relative dynamics of differential-drag phasing (Sin, Arcak & Packard, arXiv 1710.00104, Sec. II):
a satellite's slot error e [deg] moves with its relative drift d [deg/day], and d moves with the
satellite's high-drag share s above the flock's mean (more drag, a lower and faster orbit):

    de/dt = d,    dd/dt = beta (s - mean s),    beta ~ (3/2) n (da/dt per unit share) / a.

`PhasePD` asks each satellite for the drift d* = -sign(e) min(k_p |e|, sqrt(2 b |e|)) (the time-optimal
braking curve of a bounded deceleration b, capped by a linear gain near the slot) and commands shares in
proportion to d* - d, shifted so that the satellite that needs drag least flies the low-drag attitude:
only the differences move the phases, and every share above zero costs the flock altitude.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orbit_gym.controllers.laws import Controller
from orbit_gym.envs.phase_drag import DRIFT_SCALE_DEG_PER_DAY, N_FEATURES, O_DRIFT, O_PHASE, PHASE_SCALE_DEG


@dataclass
class PhasePD(Controller):
    """Braking-curve PD phasing on PhaseDrag-v0's observation (4N + 1 entries; actions (N,)).

    `k_p` [1/day]: drift asked per degree of error near the slot; `brake` [deg/day^2]: the deceleration
    the braking curve assumes (below the nominal authority, ~0.08 deg/day^2 per unit share at 500 km and
    moderate solar activity, since the hidden authority may be half of it); `gain` [day/deg]: share per
    deg/day of drift error.
    """

    k_p: float = 0.05
    brake: float = 0.01
    gain: float = 2.0

    obs_size = N_FEATURES + 1
    tasks = ("PhaseDrag-v0",)

    def command(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """Actions (n, N) in [-1, 1] for observations (n, 4N + 1)."""
        k = obs.shape[-1]
        if (k - 1) % N_FEATURES:
            raise ValueError(f"observation: expected 4N + 1 entries (PhaseDrag-v0), got {k}")
        f = obs[:, :-1].reshape(obs.shape[0], -1, N_FEATURES).astype(np.float64)
        err = f[..., O_PHASE] * PHASE_SCALE_DEG
        drift = f[..., O_DRIFT] * DRIFT_SCALE_DEG_PER_DAY
        mag = np.abs(err)
        wanted = -np.sign(err) * np.minimum(self.k_p * mag, np.sqrt(2.0 * self.brake * mag))
        c = self.gain * (wanted - drift)
        share = np.clip(c - c.min(axis=1, keepdims=True), 0.0, 1.0)
        return (2.0 * share - 1.0).astype(np.float32)

    def act(self, obs: NDArray[np.float32], state: Any, episode_start: Any) -> tuple[NDArray[Any], Any]:
        return self.command(obs), state


__all__ = ["PhasePD"]
