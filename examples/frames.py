"""The reference frames of the lecture, drawn on one orbit: the geocentric equatorial (ECI) frame, the
perifocal frame, and the local frames that ride with the satellite (RTN / LVLH, the local orbital frame).

`rtn_matrix`, `lvlh_matrix`, `local_orbital_matrix` and `perifocal_matrix`
give each frame's unit vectors as rows in ECI; `rot313` is the perifocal ->
ECI rotation R3(-RAAN) R1(-i) R3(-argp) (lecture Sec. 6-7). Checked here: each
is a rotation (orthonormal, det +1); R points along r, N along h; the
perifocal p1 points at periapsis and p3 along h; LVLH is RTN reordered.

    python examples/frames.py [OUT_DIR]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from orbit_gym.physics import (
    coe_to_rv,
    eccentricity_vector,
    local_orbital_matrix,
    lvlh_matrix,
    perifocal_matrix,
    rot313,
    rtn_matrix,
)


def main(out: Path) -> dict[str, float]:
    a, e, i, raan, argp = 12_000e3, 0.35, math.radians(50.0), math.radians(40.0), math.radians(60.0)
    p = a * (1 - e**2)
    nus = np.radians(np.linspace(0, 360, 361))
    r, v = coe_to_rv(p, e, i, raan, argp, nus)
    worst = 0.0
    for m in (rtn_matrix(r, v), lvlh_matrix(r, v), local_orbital_matrix(r, v), perifocal_matrix(r, v)):
        eye = m @ np.swapaxes(m, -1, -2)
        worst = max(worst, float(np.max(np.abs(eye - np.eye(3)))))
        assert np.allclose(np.linalg.det(m), 1.0, atol=1e-12)  # right-handed rotations
    assert worst < 1e-12
    rtn = rtn_matrix(r, v)
    h = np.cross(r, v)
    assert np.allclose(rtn[:, 0], r / np.linalg.norm(r, axis=1, keepdims=True), atol=1e-14)  # R along r
    assert np.allclose(rtn[:, 2], h / np.linalg.norm(h, axis=1, keepdims=True), atol=1e-14)  # N along h
    assert np.array_equal(lvlh_matrix(r, v), rtn[:, [1, 2, 0]])  # LVLH: l1 = T, l2 = N, l3 = R
    pf = perifocal_matrix(r[0], v[0])
    ecc = eccentricity_vector(r[0], v[0])
    assert np.allclose(pf[0], ecc / np.linalg.norm(ecc), atol=1e-12)  # p1 toward periapsis
    assert np.allclose(pf, rot313(raan, i, argp).T, atol=1e-12)  # rows of the perifocal frame = R313^T

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 6), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    km = 1e3
    ax.plot(*(r.T / km), color="k", lw=1, label="orbit")
    scale = 5000.0
    for vec, color, label in zip(np.eye(3), ("tab:red", "tab:green", "tab:blue"), ("I", "J", "K"), strict=True):
        ax.quiver(0, 0, 0, *(vec * scale * 1.6), color=color, lw=1.5)
        ax.text(*(vec * scale * 1.75), f"{label} (ECI)", color=color, fontsize=8)
    for row, label in zip(pf, ("p1 (periapsis)", "p2", "p3 (h)"), strict=True):
        ax.quiver(0, 0, 0, *(row * scale), color="tab:purple", lw=1)
        ax.text(*(row * scale * 1.1), label, color="tab:purple", fontsize=8)
    for k in (30, 150, 250):
        base = r[k] / km
        for row, color, label in zip(rtn[k], ("tab:orange", "tab:cyan", "tab:olive"), ("R", "T", "N"), strict=True):
            ax.quiver(*base, *(row * 2500), color=color, lw=1)
            if k == 30:
                ax.text(*(base + row * 2800), label, color=color, fontsize=8)
    ax.set(title="ECI, perifocal and RTN on one orbit (a = 12,000 km, e = 0.35, i = 50 deg)",
           xlabel="x [km]", ylabel="y [km]", zlabel="z [km]")  # fmt: skip
    ax.title.set_fontsize(9)
    ax.set_box_aspect((1, 1, 0.8))
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "frames.png")
    print(f"largest departure from orthonormality over 361 positions and 4 frames: {worst:.1e}")
    return {"orthonormality": worst}


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples/_output"))
