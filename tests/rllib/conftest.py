"""RLlib tests run where the rllib extra is installed (CI's second step); elsewhere they skip.

`.ci/run` sets ORBIT_GYM_REQUIRE_RLLIB=1 in that step, so a broken install fails there instead of skipping.
"""

import os

if os.environ.get("ORBIT_GYM_REQUIRE_RLLIB"):
    import ray.rllib  # noqa: F401
