import math

import numpy as np
import pytest

from orbit_gym.physics import coe_to_rv, rot313, rtn_matrix
from orbit_gym.physics.elements import perifocal_matrix
from orbit_gym.physics.frames import local_orbital_matrix, lvlh_matrix

from .helpers import leo_state, state_from_elements


def _assert_rotation(m: np.ndarray) -> None:
    np.testing.assert_allclose(m @ np.swapaxes(m, -1, -2), np.broadcast_to(np.eye(3), m.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(m), 1.0, atol=1e-14)


def test_rtn_rows_on_a_circular_orbit() -> None:
    s = leo_state(400e3, 51.6, nu=0.7, raan=0.3)
    r, v = s[:3], s[3:]
    m = rtn_matrix(r, v)
    _assert_rotation(m)
    np.testing.assert_allclose(m[0], r / np.linalg.norm(r), atol=1e-15)
    np.testing.assert_allclose(m[1], v / np.linalg.norm(v), atol=1e-12)  # T along v when circular
    h = np.cross(r, v)
    np.testing.assert_allclose(m[2], h / np.linalg.norm(h), atol=1e-15)
    np.testing.assert_allclose(np.cross(m[2], m[0]), m[1], atol=1e-15)  # T = N x R


def test_rtn_on_an_eccentric_orbit_keeps_t_in_plane_but_off_v() -> None:
    s = state_from_elements(9e6, 0.3, 0.5, nu=1.0)
    m = rtn_matrix(s[:3], s[3:])
    _assert_rotation(m)
    v_rtn = m @ s[3:]
    assert v_rtn[0] > 0.0 and v_rtn[1] > 0.0  # outbound: radial speed > 0
    assert v_rtn[2] == pytest.approx(0.0, abs=1e-9)


def test_rot313_maps_perifocal_to_the_orbit() -> None:
    raan, i, argp = 0.8, 1.1, 2.0
    q = rot313(raan, i, argp)
    _assert_rotation(q)
    r, v = coe_to_rv(8e6, 0.2, i, raan, argp, 0.0)  # at periapsis: r along p1, v along p2
    np.testing.assert_allclose(q[:, 0], r / np.linalg.norm(r), atol=1e-14)
    np.testing.assert_allclose(q[:, 1], v / np.linalg.norm(v), atol=1e-14)
    # Its third column is the orbit normal, whose z component is cos i.
    assert q[2, 2] == pytest.approx(math.cos(i))
    # The lecture's inverse, T313(-argp, -i, -raan), is its transpose.
    r3 = lambda t: np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])  # noqa: E731
    r1 = lambda t: np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])  # noqa: E731
    np.testing.assert_allclose(q, r3(raan) @ r1(i) @ r3(argp), atol=1e-15)


def test_perifocal_matrix_rows() -> None:
    s = state_from_elements(9e6, 0.3, 0.5, raan=1.0, argp=0.4, nu=2.5)
    pf = perifocal_matrix(s[:3], s[3:])
    _assert_rotation(pf)
    ecc_dir = pf[0]
    r_pf = pf @ s[:3]
    assert r_pf[2] == pytest.approx(0.0, abs=1e-6)
    assert math.atan2(r_pf[1], r_pf[0]) % (2 * math.pi) == pytest.approx(2.5, abs=1e-12)
    assert np.dot(ecc_dir, s[:3]) / np.linalg.norm(s[:3]) == pytest.approx(math.cos(2.5), abs=1e-12)


def test_lvlh_and_local_orbital_frames() -> None:
    s = state_from_elements(9e6, 0.3, 0.5, nu=1.0)
    r, v = s[:3], s[3:]
    lv = lvlh_matrix(r, v)
    lo = local_orbital_matrix(r, v)
    _assert_rotation(lv)
    _assert_rotation(lo)
    np.testing.assert_allclose(lv[2], r / np.linalg.norm(r), atol=1e-15)  # l3 local vertical
    np.testing.assert_allclose(lo[0], v / np.linalg.norm(v), atol=1e-15)  # o1 along v
    np.testing.assert_allclose(lv[1], lo[1], atol=1e-15)  # both: orbit pole
    assert np.dot(lv[0], v) > 0.0  # l1 along the motion


def test_frames_broadcast() -> None:
    r = np.tile([7e6, 0.0, 0.0], (4, 2, 1))
    v = np.array([0.0, 7.5e3, 1e2])
    assert rtn_matrix(r, v).shape == (4, 2, 3, 3)
    assert rot313(np.zeros(5), 0.1, 0.2).shape == (5, 3, 3)


def test_frames_reject_rectilinear_motion() -> None:
    with pytest.raises(ValueError, match="h: must be non-zero"):
        rtn_matrix([7e6, 0, 0], [1e3, 0, 0])
    with pytest.raises(ValueError, match="r: must be non-zero"):
        rtn_matrix([0, 0, 0], [1e3, 0, 0])
