"""The invariants of free motion: energy, angular momentum and the eccentricity vector, conserved over ten
orbits — and what J2 does to them.

The restricted two-body problem conserves the specific energy
E = v^2/2 - mu/r, the angular momentum h = r x v and the eccentricity vector
e = (v x h)/mu - r/r (lecture Sec. 3). `propagate` (DOP853, 60 s steps)
integrates a Molniya-like orbit for ten periods; the invariants drift only by
the integrator's error. With J2 on, the energy including the J2 potential
stays constant while h and e turn (the node and the periapsis drift).

    python examples/invariants.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from _publish import publish

from orbit_gym.physics import (
    ForceModel,
    angular_momentum,
    coe_to_rv,
    eccentricity_vector,
    period,
    propagate,
    specific_energy,
)
from orbit_gym.physics.forces import j2_energy


def main(out: Path) -> dict[str, float]:
    a, e = 26_570e3, 0.7
    r, v = coe_to_rv(a * (1 - e**2), e, math.radians(63.4), 0.3, math.radians(270.0), 0.0)
    state = np.concatenate([r, v])
    t_orbit = float(period(a))
    n = 400
    dt = 10 * t_orbit / n
    runs = {}
    for name, fm in (("two-body", ForceModel(j2=0.0)), ("two-body + J2", ForceModel())):
        traj = [state]
        for _ in range(n):
            traj.append(propagate(traj[-1], dt, fm, method="dop853", step=60.0))
        runs[name] = np.array(traj)
    free = runs["two-body"]
    energy = specific_energy(free[:, :3], free[:, 3:])
    h = angular_momentum(free[:, :3], free[:, 3:])
    ecc = eccentricity_vector(free[:, :3], free[:, 3:])
    drift = {
        "energy": float(np.max(np.abs(energy / energy[0] - 1))),
        "angular_momentum": float(np.max(np.linalg.norm(h - h[0], axis=1)) / np.linalg.norm(h[0])),
        "eccentricity_vector": float(np.max(np.linalg.norm(ecc - ecc[0], axis=1))),
    }
    for name, value in drift.items():
        assert value < 1e-12, (name, value)  # conserved to the integrator's error over ten orbits
    j2 = runs["two-body + J2"]
    fm = ForceModel()
    e_j2 = np.array([j2_energy(s, fm.mu, fm.r_earth, fm.j2) for s in j2])
    h_j2 = angular_momentum(j2[:, :3], j2[:, 3:])
    assert float(np.max(np.abs(e_j2 / e_j2[0] - 1))) < 1e-9  # the energy with J2's potential is still conserved
    assert abs(h_j2[-1, 2] / h_j2[0, 2] - 1) < 1e-9  # and h_z: J2 is symmetric about the pole
    turn = math.degrees(math.acos(np.dot(h_j2[0], h_j2[-1]) / np.linalg.norm(h_j2[0]) / np.linalg.norm(h_j2[-1])))
    assert turn > 0.01  # while h turns about the pole: the node regresses

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 3.6), dpi=100)
    FigureCanvasAgg(fig)
    ax_inv, ax_j2 = fig.subplots(1, 2)
    orbits = np.arange(n + 1) * dt / t_orbit
    ax_inv.semilogy(orbits, np.abs(energy / energy[0] - 1) + 1e-18, label="|E / E0 - 1|")
    ax_inv.semilogy(orbits, np.linalg.norm(h - h[0], axis=1) / np.linalg.norm(h[0]) + 1e-18, label="|h - h0| / |h0|")
    ax_inv.semilogy(orbits, np.linalg.norm(ecc - ecc[0], axis=1) + 1e-18, label="|e - e0|")
    ax_inv.set(title="two-body: conserved to the integrator's error", xlabel="orbits", ylim=(1e-18, 1e-6))
    ax_inv.legend(fontsize=8)
    e_vec = eccentricity_vector(j2[:, :3], j2[:, 3:])
    ax_j2.plot(orbits, np.degrees(np.arctan2(h_j2[:, 0], -h_j2[:, 1])) - np.degrees(0.3), label="node (from h)")
    ax_j2.plot(orbits, np.linalg.norm(e_vec, axis=1) - e, label="|e| - 0.7")
    ax_j2.set(title="with J2: h turns, |e| swings, E (with J2's potential) holds", xlabel="orbits")
    ax_j2.legend(fontsize=8)
    publish(out, "invariants", fig)
    for k, val in drift.items():
        print(f"max relative drift of {k} over 10 orbits: {val:.2e}")
    print(f"with J2: h turned {turn:.3f} deg in 10 orbits")
    return drift


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
