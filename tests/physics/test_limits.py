"""propagate() refuses what a fixed step cannot follow and stops at re-entry (issue "Robustness first", 3, 5, 10)."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from orbit_gym.physics import (
    MU_EARTH,
    R_EARTH,
    VALLADO_TABLE,
    ForceModel,
    PiecewiseExponential,
    ReentryError,
    coe_to_rv,
    kepler_propagate,
    propagate,
)
from orbit_gym.physics import propagator as propagator_module
from orbit_gym.physics.atmosphere import density_kernel, floored_table
from orbit_gym.physics.limits import STEP_ANGLE, max_step

from .helpers import leo_state

README_MODEL = ForceModel(atmosphere=PiecewiseExponential(), ballistic_coefficient=0.022)


# --- 3. re-entry -----------------------------------------------------------------------------


def test_a_decaying_orbit_raises_at_the_karman_line_instead_of_returning_garbage() -> None:
    state = leo_state(200e3, 51.6)
    with pytest.raises(ReentryError, match=r"state 0 fell below the floor \(100000 m altitude\) after") as caught:
        propagate(state, 86400.0, README_MODEL)  # used to give |r| = 2.6e37 km
    err = caught.value
    assert err.stopped.shape == () and bool(err.stopped)
    altitude = np.linalg.norm(err.states[:3]) - R_EARTH
    assert 80e3 < altitude < 100e3 and np.all(np.isfinite(err.states))
    assert 10 * 3600 < float(err.times) < 86400.0
    # The crossing time does not depend on the step, to within a step.
    with pytest.raises(ReentryError) as finer:
        propagate(state, 86400.0, README_MODEL, step=5.0)
    assert abs(float(finer.value.times) - float(err.times)) <= 10.0


def test_a_fall_from_rest_raises_at_the_surface() -> None:
    r0 = R_EARTH + 100e3
    with pytest.raises(ReentryError, match=r"floor \(0 m altitude\)") as caught:
        propagate([r0, 0.0, 0.0, 0.0, 0.0, 0.0], 3000.0, ForceModel(j2=0.0))
    # Free fall from rest: t = sqrt(r0^3 / 2 mu) (arccos(sqrt(x)) + sqrt(x (1 - x))), x = R / r0.
    x = R_EARTH / r0
    t_fall = math.sqrt(r0**3 / (2 * MU_EARTH)) * (math.acos(math.sqrt(x)) + math.sqrt(x * (1 - x)))
    assert t_fall <= float(caught.value.times) <= t_fall + 10.0


def test_a_state_below_the_floor_is_refused() -> None:
    with pytest.raises(ValueError, match=r"state: state 0 is at altitude -6.37814e\+06 m, below the floor of 0 m"):
        propagate([1.0, 0.0, 0.0, 0.0, 7e3, 0.0], 60.0)


def test_a_batch_reports_which_states_reentered_and_when() -> None:
    batch = np.stack([leo_state(400e3), leo_state(200e3), leo_state(400e3, 97.0)]).reshape(3, 1, 6)
    with pytest.raises(ReentryError, match=r"1 of 3 states re-entered") as caught:
        propagate(batch, 2 * 86400.0, README_MODEL, method="dop853")
    err = caught.value
    assert err.stopped.shape == (3, 1) and err.stopped[:, 0].tolist() == [False, True, False]
    assert err.states.shape == (3, 1, 6)
    t = err.times[:, 0]
    assert t[0] == t[2] >= t[1] > 0.0  # the others were propagated to the end of the call's chunk


def test_min_altitude_moves_the_floor_and_is_checked() -> None:
    state = leo_state(200e3, 51.6)
    with pytest.raises(ReentryError, match=r"floor \(150000 m altitude\)"):
        propagate(state, 86400.0, README_MODEL, method="dop853", min_altitude=150e3)
    with pytest.raises(ValueError, match=r"min_altitude: at 20000 m the drag slows the satellite"):
        propagate(state, 60.0, README_MODEL, min_altitude=20e3)
    with pytest.raises(ValueError, match=r"min_altitude: must be >= -r_earth"):
        propagate(state, 60.0, min_altitude=-7e6)
    # Without drag the default floor is the surface; a point mass may go lower if asked.
    propagate([R_EARTH - 1e3, 0.0, 0.0, 0.0, 7.9e3, 0.0], 60.0, ForceModel(j2=0.0), min_altitude=-1e4)


def test_the_floored_table_holds_the_density_below_the_floor_only() -> None:
    for floor in (100e3, 120e3, 123.4e3):
        table = floored_table(VALLADO_TABLE, floor)
        for h in np.linspace(floor, 1500e3, 301):
            assert density_kernel(h, table) == pytest.approx(density_kernel(h, VALLADO_TABLE), rel=1e-13)
        at_floor = density_kernel(floor, VALLADO_TABLE)
        for h in (-1e6, 0.0, 50e3, floor - 1.0):
            assert density_kernel(h, table) == at_floor
    assert floored_table(VALLADO_TABLE, 120e3) is floored_table(VALLADO_TABLE, 120e3)  # cached


# --- 5. hangs and overflows ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"duration": 1e12}, r"duration: 1e\+12 s in steps of at most 10 s needs 1e\+11 steps; one call takes at most"),
        ({"duration": 86400.0, "step": 1e-6}, r"needs 8.64e\+10 steps"),
        ({"duration": 1e300, "step": 1e-300}, r"needs inf steps"),
        ({"duration": 5400.0, "step": 5400.0, "method": "dop853"}, r"step: 5400 s covers more than 0.4 rad"),
        ({"duration": 600.0, "step": 600.0}, r"step: 600 s covers more than 0.1 rad of orbit .* 'rk4' step may take"),
    ],
)
def test_step_counts_and_step_sizes_are_bounded(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        propagate(leo_state(), **kwargs)  # type: ignore[arg-type]


def test_the_step_limit_is_taken_at_the_lowest_point_of_the_orbit() -> None:
    a, e = R_EARTH + 2000e3, 0.2
    r, v = coe_to_rv(a * (1 - e * e), e, 0.5, 0.0, 0.0, math.pi)  # at apogee (3,700 km); perigee at 324 km
    rp = a * (1 - e)
    limit = max_step("dop853", rp, MU_EARTH)
    assert limit == pytest.approx(STEP_ANGLE["dop853"] * math.sqrt(rp**3 / MU_EARTH))
    propagate(np.concatenate([r, v]), 0.999 * limit, ForceModel(), method="dop853", step=0.999 * limit)
    with pytest.raises(ValueError, match=r"step: .* covers more than 0.4 rad"):
        propagate(np.concatenate([r, v]), 1.01 * limit, ForceModel(), method="dop853", step=1.01 * limit)


def test_thrust_stronger_than_gravity_at_the_floor_is_refused() -> None:
    with pytest.raises(ValueError, match=r"thrust: 20 m/s\^2 is more than gravity at the floor \(9.498 m/s\^2\)"):
        propagate(leo_state(), 60.0, README_MODEL, thrust=[0.0, 20.0, 0.0], thrust_frame="rtn")
    propagate(leo_state(), 60.0, README_MODEL, thrust=[0.0, 9.0, 0.0], thrust_frame="rtn")


def test_long_propagations_run_in_chunks_with_bit_identical_results(monkeypatch: pytest.MonkeyPatch) -> None:
    states = np.stack([leo_state(400e3, 51.6), leo_state(600e3, 97.0, e=0.01)])
    whole = propagate(states, 20000.0, README_MODEL)
    monkeypatch.setattr(propagator_module, "_EVALS_PER_CALL", 4 * 2 * 7)  # 7 steps a kernel call
    assert np.array_equal(propagate(states, 20000.0, README_MODEL), whole)


@pytest.mark.slow
def test_a_long_propagation_stops_at_ctrl_c() -> None:
    code = (
        "import numpy as np, sys\n"
        "from orbit_gym.physics import R_EARTH, propagate\n"
        "s = np.array([R_EARTH + 800e3, 0, 0, 0, 7450.0, 0])\n"
        "print('go', flush=True)\n"
        "try:\n"
        "    propagate(s, 9e9, step=10.0)\n"  # 9e8 RK4 steps: minutes of work
        "except KeyboardInterrupt:\n"
        "    sys.exit(130)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None and proc.stdout.readline().strip() == "go"
    time.sleep(2.0)
    proc.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    assert proc.wait(timeout=60) == 130  # a chunk is ~0.5 s of work: the interrupt lands within seconds
    assert time.monotonic() - t0 < 60


# --- 10. near-parabolic Kepler ---------------------------------------------------------------


@pytest.mark.parametrize("one_minus_e", [3e-16, 1e-12, 1e-9, 5e-7])
def test_kepler_propagate_refuses_orbits_too_close_to_a_parabola(one_minus_e: float) -> None:
    e = 1.0 - one_minus_e
    r, v = coe_to_rv((R_EARTH + 400e3) * (1 + e), e, 0.9, 0.3, 0.2, -0.3)
    with pytest.raises(ValueError, match=r"kepler_propagate needs an elliptic orbit with e < 1 - 1e-06"):
        kepler_propagate(np.concatenate([r, v]), 3600.0)


def test_kepler_propagate_still_moves_an_eccentric_ellipse_accurately() -> None:
    e = 1.0 - 1e-5
    r, v = coe_to_rv((R_EARTH + 400e3) * (1 + e), e, 0.9, 0.3, 0.2, -0.3)
    s = np.concatenate([r, v])
    exact = kepler_propagate(s, 3600.0)
    integrated = propagate(s, 3600.0, ForceModel(j2=0.0), method="dop853", step=5.0)
    assert np.linalg.norm(exact[:3] - s[:3]) > 2e7  # it moved 27,000 km
    assert np.linalg.norm(exact[:3] - integrated[:3]) < 1.0
