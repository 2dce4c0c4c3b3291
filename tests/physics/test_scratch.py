"""The compiled kernels' stack scratch, block update and vector exponential, and the NRLMSIS kernel that is built
on them, against plain references."""

from __future__ import annotations

import math

import mpmath
import numpy as np
from numba import carray, njit

from orbit_gym.physics import NRLMSISTable, seconds_since_j2000
from orbit_gym.physics.geodesy import geodetic_kernel
from orbit_gym.physics.nrlmsis import (
    _M_MEAN_BASE,
    _ZETA_HOLD,
    AMU,
    AO_DH,
    AO_H0,
    G0,
    K_B,
    N_AO,
    N_COEF,
    N_OUT,
    N_SPATIAL,
    ZETA_B_HEIGHT,
    bates_terms,
    geopotential_difference,
    msis_density,
    profile_density,
    spatial_values,
)
from orbit_gym.physics.scratch import BLOCK, EXP_LANES, EXP_MAX, EXP_MIN, add_scaled_block, exp_block, stack_pointer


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


@njit
def _exp_blocks(x: np.ndarray) -> np.ndarray:
    out = np.empty_like(x)
    buf = stack_pointer(EXP_LANES)
    view = carray(buf, (EXP_LANES,))
    for i in range(0, x.size, EXP_LANES):
        view[:] = x[i : i + EXP_LANES]
        exp_block(buf)
        out[i : i + EXP_LANES] = view
    return out


def test_the_vector_exponential_is_within_one_ulp_of_the_correctly_rounded_one() -> None:
    """Against exp in 40 digits (mpmath) at random arguments over the whole range and near the reduction's
    boundaries (x log2(e) at half-integers), and the clamped ends: normal, finite results."""
    rng = np.random.default_rng(11)
    x = np.concatenate(
        [
            rng.uniform(EXP_MIN, EXP_MAX, 1600),
            rng.uniform(-40.0, 0.0, 1600),  # where the density's log amplitudes live
            (np.arange(-40, 40) + 0.5) / math.log2(math.e) + rng.uniform(-1e-12, 1e-12, 80),
            np.zeros(8),
            -np.zeros(8),
        ]
    )
    x = x[: x.size // EXP_LANES * EXP_LANES]
    with mpmath.workdps(40):
        exact = np.array([float(mpmath.exp(mpmath.mpf(float(v)))) for v in x])
    ulps = np.abs(_exp_blocks(x) - exact) / np.spacing(exact)
    assert ulps.max() <= 1.0, (x[ulps.argmax()], ulps.max())
    assert np.all(_exp_blocks(np.zeros(EXP_LANES)) == 1.0)
    ends = _exp_blocks(np.array([-1e300, -800.0, EXP_MIN, 0.0, EXP_MAX, 800.0, 1e300, -1.0]))
    assert np.all(np.isfinite(ends)) and np.all(ends > 0.0)
    assert ends[0] == ends[1] == ends[2] and ends[4] == ends[5] == ends[6]
    assert math.isclose(ends[2], math.exp(EXP_MIN), rel_tol=5e-16)
    assert math.isclose(ends[7], math.exp(-1.0), rel_tol=3e-16)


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


def _profile_with_libm(h: float, s2: float, p: np.ndarray, row: np.ndarray, ao0: int) -> float:
    """`profile_density` as written before its vector exponential: each exp a libm call, the factor below the
    base applied only there."""
    t_inf = min(max(p[0], 300.0), 6000.0)
    t_b = min(max(p[1], 100.0), t_inf - 1.0)
    sigma = min(max(p[2] * 1e-3 / (t_inf - t_b), 1e-7), 1e-3)
    zeta = geopotential_difference(h, ZETA_B_HEIGHT, s2)
    below = max(zeta, _ZETA_HOLD) if zeta < 0.0 else 0.0
    lg, w = bates_terms(max(zeta, 0.0), t_inf, t_b, sigma)
    rho = sum(math.exp(min(p[3 + 3 * g] + p[4 + 3 * g] * lg + p[5 + 3 * g] * w, 0.0)) for g in range(4))
    u = (h - AO_H0) / AO_DH
    k = min(max(math.floor(u), 0), N_AO - 2)
    rho += math.exp(min(p[15] + row[ao0 + k] + (u - k) * (row[ao0 + k + 1] - row[ao0 + k]), 0.0))
    if below < 0.0:
        rho *= math.exp(-below * (_M_MEAN_BASE * AMU * G0) / (K_B * t_b))
    return rho


def test_the_profile_exponentiates_every_species_and_the_base_factor() -> None:
    """The profile with its eight-lane exponential against the scalar libm form, from below the held floor
    (80 km) through the base (120 km, where the factor below it starts) to 1500 km: the lanes carry the four
    species, anomalous O and the factor below the base, and nothing else."""
    t0 = seconds_since_j2000("2024-05-10")
    rows = NRLMSISTable().coefficient_rows(t0 + 3600.0 * np.arange(2))
    rng = np.random.default_rng(8)
    for h in np.concatenate([np.linspace(80e3, 130e3, 51), rng.uniform(130e3, 1500e3, 200)]):
        r = rng.normal(size=3)
        s = r[2] / np.linalg.norm(r)
        basis = spatial_values(math.asin(s), math.atan2(r[1], r[0]))
        p = rows[0, :N_COEF].reshape(N_SPATIAL, N_OUT).T @ basis
        got = profile_density(h, s * s, p, rows[0], N_COEF)
        expected = _profile_with_libm(h, s * s, p, rows[0], N_COEF)
        assert math.isclose(got, expected, rel_tol=2e-15), (h, got, expected)
