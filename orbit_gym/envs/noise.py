"""A counter-based random stream inside the kernels, keyed from the env's np_random at reset.

Per-step noise (navigation error, thrust pointing, outage schedules) is drawn
inside the step kernel, so a vector env does not call a Python generator per
satellite per step. Each episode's key is an integer below 2^53 drawn from
the env's `np_random` at reset (so every number still comes from it, and a
seed reproduces the episode bit for bit); number k of the stream is
splitmix64(key * golden + k) (Steele, Lea & Flood 2014, "Fast splittable
pseudorandom number generators", OOPSLA; the finaliser of Java's
SplittableRandom), whose output passes BigCrush for sequential counters.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .layout import S_COUNTER, S_KEY

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
_TWO53 = 2.0**-53
KEY_LIMIT = 2**53
"""keys are integers in [0, KEY_LIMIT): exact in the float64 sim row"""


@njit(cache=True, error_model="numpy", inline="always")
def stream_uniform(key: float, counter: float) -> float:
    """Number `counter` of stream `key`, uniform in [0, 1) with 53 random bits."""
    z = np.uint64(key) * _GOLDEN + np.uint64(counter)
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    z = z ^ (z >> _S31)
    return float(z >> _S11) * _TWO53


@njit(cache=True, error_model="numpy", inline="always")
def uniform(sim: NDArray[np.float64]) -> float:
    """The next uniform number in [0, 1) of the satellite's stream."""
    x = stream_uniform(sim[S_KEY], sim[S_COUNTER])
    sim[S_COUNTER] += 1.0
    return x


@njit(cache=True, error_model="numpy", inline="always")
def normal_pair(sim: NDArray[np.float64]) -> tuple[float, float]:
    """Two independent standard normal numbers (Box-Muller on two uniforms)."""
    u1 = 1.0 - uniform(sim)  # in (0, 1]: the log is finite
    u2 = uniform(sim)
    r = math.sqrt(-2.0 * math.log(u1))
    return r * math.cos(2.0 * math.pi * u2), r * math.sin(2.0 * math.pi * u2)


@njit(cache=True, error_model="numpy", inline="always")
def keyed_normal(key: float, counter: float) -> float:
    """A standard normal number from numbers `counter` and `counter` + 1 of stream `key` (Box-Muller), for
    draws addressed by what they are for (an hour, a day) rather than by their place in the sequence."""
    u1 = 1.0 - stream_uniform(key, counter)  # in (0, 1]: the log is finite
    u2 = stream_uniform(key, counter + 1.0)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True, error_model="numpy", inline="always")
def exponential(sim: NDArray[np.float64], mean: float) -> float:
    """An exponentially distributed number of the given mean."""
    return -mean * math.log(1.0 - uniform(sim))
