"""Test-suite settings: hypothesis draws the same examples on every run (the suite must be deterministic)."""

from hypothesis import settings

settings.register_profile("deterministic", derandomize=True, deadline=None, database=None)
settings.load_profile("deterministic")
