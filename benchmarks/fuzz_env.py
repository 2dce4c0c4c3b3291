"""Fuzz every task over its whole documented parameter space for 10^6 steps (a script, not a test).

    .venv/bin/python benchmarks/fuzz_env.py [--steps 1000000] [--seed 0]

The contract and the strategies are tests/envs/fuzzing.py's (the CI fuzz test
runs them for a few seconds): kwargs over every parameter's documented range,
reset options inside and outside theirs, actions inside and far outside
[-1, 1] and now and then NaN, a string or a complex number; single env
through gym.make, native vector env of 3, and of 64 on the parallel kernel, and
OrbitKeepRealistic-v0 and SlotKeep-v0 through gym.make (the kwargs over their defaults);
first, --flock-steps (10^5) steps of PhaseDrag-v0 over its own kwargs (small flocks).
Every observation, reward and info value must be finite and every
observation inside its space on every step; the only exceptions allowed are
ValueErrors naming the input. Hypothesis draws at random here (seeded by
--seed) and, on a violation, shrinks it to a minimal example and prints it.
Prints the counts of what ran and what was refused.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root, for tests.envs.fuzzing

from tests.envs.fuzzing import env_kwargs, flock_kwargs, fuzz, fuzz_flock, reset_options

BUDGET = {"single": 6_000, "vector3": 20_000, "vector64": 60_000, "realistic": 6_000, "slot": 6_000}
"""Satellite-substeps of work per configuration (a configuration with more substeps takes fewer steps)."""


KINDS = ("single", "vector3", "single", "vector64", "realistic", "slot")
"""Env kinds, one per round in turn (hypothesis would favour the first of a sampled_from)."""


def fuzz_round(round_seed: int, kind: str, counts: Counter[str], examples: int = 100) -> None:
    """`examples` random cases of `kind` drawn by hypothesis from `round_seed`, tallied into `counts`."""

    @seed(round_seed)
    @settings(max_examples=examples, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(
        kwargs=env_kwargs(),
        options=reset_options(),
        case_seed=st.integers(0, 2**31 - 1),
    )
    def run(kwargs: dict[str, Any], options: dict[str, Any] | None, case_seed: int) -> None:
        fuzz(kind, kwargs, options, case_seed, BUDGET[kind], counts, invalid_actions=True)

    run()


def flock_round(round_seed: int, counts: Counter[str], examples: int = 50) -> None:
    """`examples` random PhaseDrag-v0 cases (`tests.envs.fuzzing.flock_kwargs`), 40 steps each at most."""

    @seed(round_seed)
    @settings(max_examples=examples, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(
        kwargs=flock_kwargs(),
        start=st.one_of(st.none(), st.dates().map(lambda d: d.isoformat())),
        case_seed=st.integers(0, 2**31 - 1),
    )
    def run(kwargs: dict[str, Any], start: str | None, case_seed: int) -> None:
        fuzz_flock(kwargs, start, case_seed, 40, counts)

    run()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--flock-steps", type=int, default=100_000, help="PhaseDrag-v0 steps (0: none)")
    args = parser.parse_args()
    counts: Counter[str] = Counter()
    t0 = time.perf_counter()
    rounds = 0
    while counts["flock steps"] < args.flock_steps:
        try:
            flock_round(args.seed * 1_000_003 + rounds, counts)
        except Exception:
            print("VIOLATION (hypothesis printed the minimal failing example above)")
            raise
        rounds += 1
    while counts["steps"] < args.steps:
        try:
            fuzz_round(args.seed * 1_000_003 + rounds, KINDS[rounds % len(KINDS)], counts)
        except Exception:
            print("VIOLATION (hypothesis printed the minimal failing example above)")
            raise
        rounds += 1
    elapsed = time.perf_counter() - t0
    total = sum(v for k, v in counts.items() if k.startswith("configurations run")) + counts["configurations refused"]
    flock = counts["flock configurations run"] + counts["flock configurations refused"]
    print(
        f"# Fuzzed every task: {counts['steps']:,} steps, {total:,} configurations; PhaseDrag-v0 "
        f"{counts['flock steps']:,} steps, {flock:,} configurations; {elapsed:.0f} s\n"
    )
    print("| count | value |\n|---|---|")
    for key in sorted(counts):
        print(f"| {key} | {counts[key]:,} |")
    print("| non-finite values, observations outside the space, exceptions other than named ValueErrors | 0 |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
