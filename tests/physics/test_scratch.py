"""The compiled kernels' stack scratch and block update, and the NRLMSIS kernel that is built on them, against
plain references."""

from __future__ import annotations

import math

import numpy as np
from numba import carray, njit

from orbit_gym.physics import NRLMSISTable, seconds_since_j2000
from orbit_gym.physics.geodesy import geodetic_kernel
from orbit_gym.physics.nrlmsis import N_COEF, N_OUT, N_SPATIAL, msis_density, profile_density, spatial_values
from orbit_gym.physics.scratch import BLOCK, add_scaled_block, stack_pointer


@njit(fastmath={"contract"})
def _blocked(xs: np.ndarray, src: np.ndarray, first: int) -> np.ndarray:
    acc = stack_pointer(BLOCK)
    view = carray(acc, (BLOCK,))
    for i in range(BLOCK):
        view[i] = 0.0
    for j in range(xs.size):
        add_scaled_block(acc, xs[j], src, first + j * BLOCK)
    return view.copy()


@njit(fastmath={"contract"})
def _scalar(xs: np.ndarray, src: np.ndarray, first: int) -> np.ndarray:
    out = np.zeros(BLOCK)
    for j in range(xs.size):
        for i in range(BLOCK):
            out[i] += xs[j] * src[first + j * BLOCK + i]
    return out


def test_the_block_update_gives_the_scalar_loops_bits() -> None:
    """16 sums, each in order over j, with the multiply and add contracted as the scalar loop's are: the same
    bits (here 44 terms at an odd offset, as the NRLMSIS rows are read in the time table)."""
    rng = np.random.default_rng(3)
    xs, src = rng.normal(size=44), rng.normal(size=7 + 44 * BLOCK + 5)
    np.testing.assert_array_equal(_blocked(xs, src, 7), _scalar(xs, src, 7))
    reference = (xs[:, None] * src[7 : 7 + 44 * BLOCK].reshape(44, BLOCK)).sum(axis=0)
    np.testing.assert_allclose(_blocked(xs, src, 7), reference, rtol=1e-12, atol=1e-12)


def test_the_density_kernel_matches_the_model_evaluated_with_numpy() -> None:
    """`msis_density` (the block update over the spatial-major rows, interpolated in time) against the same
    model written out with numpy: the 16 profile parameters as matrix products of the spatial functions with
    the two rows, lerped, then the profile. Agreement to rounding checks the rows' layout and the kernel."""
    t0 = seconds_since_j2000("2024-05-10")
    rows = NRLMSISTable().coefficient_rows(t0 + 3600.0 * np.arange(3))
    rng = np.random.default_rng(5)
    for _ in range(50):
        r = rng.normal(size=3)
        r *= (6.378e6 + rng.uniform(200e3, 700e3)) / np.linalg.norm(r)
        t = rng.uniform(0.0, 2.0) * 3600.0
        s, c, h, _ = geodetic_kernel(*r)
        basis = spatial_values(math.atan2(s, c), math.atan2(r[1], r[0]))
        k, w = int(t // 3600.0), (t % 3600.0) / 3600.0
        a, b = (rows[i, :N_COEF].reshape(N_SPATIAL, N_OUT).T @ basis for i in (k, k + 1))
        p = a + w * (b - a)
        expected = profile_density(h, s * s, p, rows[k], N_COEF)
        got = msis_density(r[0], r[1], r[2], t0 + t, t0, 3600.0, rows, 0)
        assert math.isclose(got, expected, rel_tol=1e-12), (got, expected)
