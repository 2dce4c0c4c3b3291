"""SlotKeepEnv: constellation slot keeping, an along-track window around a slot on the target orbit."""

from __future__ import annotations

from .env import TaskEnv
from .orbit_keep_vector import TaskVectorEnv
from .spec import SLOT_KEEP, SLOT_KEEP_V1


class SlotKeepEnv(TaskEnv):
    r"""
    ## Description

    Keep the satellite within +-`window_m` (10 km) along track of its slot,
    and its sma within a wider band, with the realistic spacecraft of
    OrbitKeepRealistic-v0 (real space weather, NRLMSIS, full force model,
    navigation error, solar-powered thruster with battery, minimum throttle,
    outages). The slot is a reference satellite on the circular target
    orbit in the satellite's orbit plane, propagated under the zonal gravity
    alone: it moves at the nominal mean motion with J2's secular rates.
    A sma error da drifts the slot error at -(3/2) n da (n the mean motion),
    so drag, which lowers the sma, makes the satellite run ahead ever
    faster: the slot error is a double integrator of the drag, an unknown
    disturbance that follows the space weather; ground-track and
    constellation keeping face this (Sentinel-1's 50 m RMS tube, Starlink
    slots).

    ## Action Space

    `Box(-1, 1, (3,), float32)`: RTN thrust as a fraction of `max_thrust_n`,
    as in OrbitKeepRealistic-v0.

    ## Observation Space

    `Box(low, high, (20,), float32)`, from the navigation estimate:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 | observed slot error (positive ahead) | -(window_box_multiple+1) | window_box_multiple+1 | window_m |
    | 1 | its change over the last decision | -2 | 2 | one step's drift at a one-band sma error (~1 km) |
    | 2 | observed sma error | -(box_multiple+1) | box_multiple+1 | band_m |
    | 3 | its change over the last decision | -2 | 2 | sma gain of a full-thrust step |
    | 4 | eccentricity of the estimate | 0 | 10 | 1e-3 |
    | 5-6 | sin, cos of the argument of latitude | -1 | 1 | - |
    | 7 | propellant left | 0 | 1 | fraction of propellant_kg |
    | 8 | time left | 0 | 1 | fraction of the episode |
    | 9-11 | thrust applied in the last step (R, T, N) | -1 | 1 | fraction of max_thrust_n |
    | 12-19 | the spacecraft's own state, as OrbitKeepRealistic-v0's entries 10-17 | | | |

    ## Rewards

    A sum of named terms, each in `info`, from the truth:
    `reward_in_window` = `reward_in_band` (1.0) while |slot error| <= window_m;
    `reward_tracking` = -`reward_tracking` (0.5) (slot error / window_m)^2,
    saturating at the window box; `reward_propellant` = -2 delta-v /
    full-step delta-v; `reward_terminal` = -100 on termination.

    ## Starting State

    As OrbitKeepRealistic-v0, plus the slot error uniform in
    +-`initial_slot_offset_fraction` (0.5) * window_m. `reset(options=...)`
    also pins `slot_offset_m` (the satellite's start ahead of the slot [m]).

    ## Episode End

    - Terminated: |slot error| > `window_box_multiple` * window_m (30 km),
      |sma error| > `box_multiple` * band_m (3 km), or below the floor.
    - Truncated: after `episode_days` (10 days, 1440 steps), by the env.

    ## Info

    The contract's keys (`in_band` for the sma band), OrbitKeepRealistic-v0's
    `sunlit`, `density_kg_m3`, `battery_wh`, `thruster_available`, and:

    | Key | Unit | Meaning |
    |---|---|---|
    | slot_error_m | m | true along-track distance from the slot, positive ahead (per step) |
    | in_window | bool | \|slot_error_m\| <= window_m |
    | reward_in_window, reward_tracking, reward_propellant, reward_terminal | - | this step's reward terms |

    ## Arguments

    Every field of `SlotKeepConfig`: OrbitKeepRealistic-v0's (band_m 1000 m
    here), and `window_m` (10 km), `window_box_multiple` (3),
    `initial_slot_offset_fraction` (0.5).

    ## Version History

    - v1 (SlotKeepV1Env): storm-time NRLMSIS without look-ahead, the density model's
      error as a process, the Ap forecast in the observation.
    - v0: initial version.
    """

    task = SLOT_KEEP


class SlotKeepVectorEnv(TaskVectorEnv):
    """`num_envs` SlotKeep-v0 satellites in one batched kernel (see `TaskVectorEnv`)."""

    task = SLOT_KEEP


class SlotKeepV1Env(SlotKeepEnv):
    r"""
    ## Description

    SlotKeep-v0's task with storms as they happen. Everything of
    SlotKeep-v0 holds (its docstring has the spacecraft, the forces, the
    rewards and the episode end), except:

    - **Storm-time NRLMSIS, never ahead of time.** The density is NRLMSIS
      2.1 in its storm-time mode (`NRLMSISTable(mode="storm")`): the previous
      day's F10.7, the day's 81-day mean and the 3-hourly ap history of the
      last 57 hours as it happened; -v0 interpolated the daily Ap between
      noons, so a storm's density began to rise up to a day before it (the
      2024-05-10 storm: from noon on 9 May). An index enters the hourly rows
      in the hour after its interval begins.
    - **The model's error as measured.** The air the spacecraft flies through
      is NRLMSIS x exp(x(t)), x a time-correlated process (12 h) with std 0.10
      when quiet and 0.35 in storms (ap >= 200), and a storm-time excess of
      +0.7 (mean): empirical models under-respond to storms
      (`physics.model_error` states the sources). -v0's hidden per-episode
      scale (0.8-1.25) stays on top. `info["density_model_error"]` reports
      truth / NRLMSIS at the spacecraft.
    - **The forecasts an operator gets.** The observation ends with a daily-Ap
      forecast issued at 00 UT for today, tomorrow and the day after, of the
      skill operational forecasts have (`physics.forecast`; measured in
      `benchmarks/bench_forecast.py`), and a storm watch.

    ## Action Space

    As SlotKeep-v0: `Box(-1, 1, (3,), float32)`, RTN thrust as a fraction of `max_thrust_n`.

    ## Observation Space

    `Box(low, high, (24,), float32)`: SlotKeep-v0's 20 entries, then:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 20 | forecast daily Ap of today (issued 00 UT) / 100 | 0 | 4 | 100 |
    | 21 | forecast daily Ap of tomorrow / 100 | 0 | 4 | 100 |
    | 22 | forecast daily Ap of the day after / 100 | 0 | 4 | 100 |
    | 23 | storm watch (a forecast reaches Ap 30) | 0 | 1 | - |

    ## Rewards

    As SlotKeep-v0.

    ## Starting State

    As SlotKeep-v0; the density error process starts from its stationary
    distribution, its draws and the forecast errors come from the episode's
    noise key (so from the env's `np_random`).

    ## Episode End

    As SlotKeep-v0.

    ## Info

    SlotKeep-v0's keys (OrbitKeep-v0's with `reward_in_window` for
    `reward_in_band`, the realistic tasks' `sunlit`, `density_kg_m3`,
    `battery_wh`, `thruster_available`, and `slot_error_m`, `in_window`), plus:

    | Key | Unit | Meaning |
    |---|---|---|
    | density_model_error | - | truth / NRLMSIS density at the spacecraft (error process x the episode's scale) |

    ## Arguments

    Every field of `SlotKeepV1Config`: -v0's, and the storm fields with
    their -v1 defaults: `atmosphere_mode` ("storm"), `density_error_quiet`
    (0.10), `density_error_storm` (0.35), `density_error_storm_bias` (0.7),
    `density_error_hours` (12), `forecast` (True). Setting them to -v0's
    ("interpolated", 0, 0, 0, -, False) gives -v0's dynamics and observation.

    ## Version History

    - v1: storm-time NRLMSIS driven by the 3-hourly ap history, no look-ahead
      in the indices, the density model's error as a process, the Ap forecast
      and storm watch in the observation.
    - v0: SlotKeep-v0 (daily indices interpolated between noons, a constant
      hidden density scale, no forecast).
    """

    task = SLOT_KEEP_V1


class SlotKeepV1VectorEnv(SlotKeepVectorEnv):
    """`num_envs` SlotKeep-v1 satellites in one batched kernel (see `TaskVectorEnv`)."""

    task = SLOT_KEEP_V1
