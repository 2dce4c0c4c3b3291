"""The benchmark's statistics: rliable's IQM with its stratified-bootstrap interval, a bootstrap interval of a
mean (paired differences), and the return columns every task's rows share."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np


def iqm_interval(scores: np.ndarray, reps: int) -> tuple[float, float, float]:
    """(IQM, low, high) of a (runs, 1) score matrix: rliable's stratified bootstrap, 95 %, fixed seed (Agarwal
    et al., "Deep RL at the edge of the statistical precipice", NeurIPS 2021)."""
    from rliable import library as rly
    from rliable import metrics

    with warnings.catch_warnings():  # rliable 1.2 hands arch its random_state, which arch 7 deprecates
        warnings.filterwarnings("ignore", "random_state is deprecated", FutureWarning)
        point, interval = rly.get_interval_estimates(
            {"x": scores},
            lambda x: np.array([metrics.aggregate_iqm(x)]),
            reps=reps,
            random_state=np.random.RandomState(0),
        )
    return float(point["x"][0]), float(interval["x"][0, 0]), float(interval["x"][1, 0])


def mean_interval(values: np.ndarray, reps: int) -> tuple[float, float, float]:
    """(mean, low, high): percentile bootstrap of the mean, 95 %, fixed seed."""
    rng = np.random.default_rng(0)
    means = values[rng.integers(0, len(values), (reps, len(values)))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(values.mean()), float(low), float(high)


def return_columns(runs: list[str], iqm: tuple[float, float, float], returns: np.ndarray) -> dict[str, Any]:
    """A policy's return columns: its runs, IQM [95 % CI] (`iqm`), mean, mean per run, and the (runs,
    episodes) returns themselves."""
    return {
        "runs": runs,
        "return_iqm": iqm[0],
        "return_iqm_ci95": [iqm[1], iqm[2]],
        "return_mean": float(returns.mean()),
        "return_mean_per_run": returns.mean(axis=1).tolist(),
        "returns": returns.tolist(),
    }
