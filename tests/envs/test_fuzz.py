"""Fuzzing over the whole documented kwarg and reset-option space, single and vector env (hypothesis, derandomised).

Every observation, reward and info value is finite and every observation
inside its space on every step, or the input is refused at construction or
reset with a ValueError naming it (the contract in `fuzzing.py`).
benchmarks/fuzz_env.py runs the same contract for 10^6 steps.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orbit_gym.envs import parameter_names
from orbit_gym.envs.config import FLAGS, PAIRS, RANGES

from .fuzzing import env_kwargs, flock_kwargs, fuzz, fuzz_flock, reset_options

TALLY: Counter[str] = Counter()


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kwargs=env_kwargs(), options=reset_options(), seed=st.integers(0, 2**31 - 1))
def test_single_env_fuzz(kwargs: dict[str, Any], options: dict[str, Any] | None, seed: int) -> None:
    fuzz("single", kwargs, options, seed, 6000, TALLY, invalid_actions=True)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    kwargs=env_kwargs(),
    options=reset_options(),
    seed=st.integers(0, 2**31 - 1),
    kind=st.sampled_from(["vector64", "vector3"]),  # hypothesis favours the first: the parallel kernel
)
def test_vector_env_fuzz(kwargs: dict[str, Any], options: dict[str, Any] | None, seed: int, kind: str) -> None:
    fuzz(kind, kwargs, options, seed, 20000, TALLY, invalid_actions=True)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kwargs=env_kwargs(), options=reset_options(), seed=st.integers(0, 2**31 - 1))
def test_realistic_task_fuzz(kwargs: dict[str, Any], options: dict[str, Any] | None, seed: int) -> None:
    fuzz("realistic", kwargs, options, seed, 6000, TALLY, invalid_actions=True)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kwargs=env_kwargs(), options=reset_options(), seed=st.integers(0, 2**31 - 1))
def test_slot_task_fuzz(kwargs: dict[str, Any], options: dict[str, Any] | None, seed: int) -> None:
    fuzz("slot", kwargs, options, seed, 6000, TALLY, invalid_actions=True)


def test_the_fuzzers_ran_valid_configurations_of_both_kinds() -> None:
    # Runs after the two fuzz tests (file order): the fuzzing must not be vacuous (~half the drawn
    # configurations are valid; the rest check the refusals).
    assert TALLY["configurations run (single)"] >= 20 and TALLY["configurations run (vector64)"] >= 5, TALLY
    assert TALLY["configurations run (slot)"] >= 5 and TALLY["configurations run (realistic)"] >= 5, TALLY
    # Work done in satellite-steps: which examples hypothesis draws depends on the tests that ran before
    # (derandomised, yet with tests/envs/test_orbit_keep_render.py first the draws favour 64-satellite vector
    # envs: 7,323 env steps, 79,150 satellite-steps; alone 46,947 and 51,374).
    assert TALLY["configurations refused"] >= 10 and TALLY["satellite-steps"] >= 10_000, TALLY


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    kwargs=flock_kwargs(),
    start=st.one_of(st.none(), st.dates().map(lambda d: d.isoformat())),
    seed=st.integers(0, 2**31 - 1),
)
def test_flock_fuzz(kwargs: dict[str, Any], start: str | None, seed: int) -> None:
    fuzz_flock(kwargs, start, seed, 15, TALLY)


def test_the_flock_fuzzer_ran_valid_configurations() -> None:
    assert TALLY["flock configurations run"] >= 10 and TALLY["flock configurations refused"] >= 2, TALLY
    assert TALLY["flock steps"] >= 100, TALLY


def test_the_fuzz_space_is_the_documented_one() -> None:
    # Every numeric kwarg has a range the fuzzers draw from; the rest are flags and choices.
    others = {*FLAGS, *PAIRS, "atmosphere", "atmosphere_mode", "integrator", "zonal_degree"}
    assert set(RANGES) | others == set(parameter_names())
