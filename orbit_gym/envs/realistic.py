"""OrbitKeepRealisticEnv: the sma band of OrbitKeep-v0 under real space weather, navigation error and a
solar-powered thruster with a small margin."""

from __future__ import annotations

from .env import TaskEnv
from .orbit_keep_vector import TaskVectorEnv
from .spec import ORBIT_KEEP_REALISTIC, ORBIT_KEEP_REALISTIC_V1


class OrbitKeepRealisticEnv(TaskEnv):
    r"""
    ## Description

    OrbitKeep-v0's task (keep the energy-based semi-major axis a_E within
    +-`band_m` of the target for `episode_days`, with little delta-v) as a
    small electric-propulsion spacecraft flies it at 300 km:

    - **Space weather through the episode.** Each episode starts at UTC
      midnight of a day drawn uniformly among the days of `start_date_range`
      (2000-2024) whose 81-day mean F10.7 is at least `start_f107a_min_sfu`
      (150 sfu: an active Sun, where the margin is small; 0 takes every
      day), and the density is NRLMSIS 2.1 (`physics.NRLMSISTable`)
      driven by the real F10.7, its 81-day mean and daily Ap of those days
      (CelesTrak's history; interpolated between the days' noons,
      `NRLMSISTable(mode="interpolated")`, which lets a storm in up to half
      a day early: -v1 takes the indices as they happened), with its
      day/night, latitude and season structure: storms happen when they
      happened (2003-10-29, 2024-05-10).
      A hidden scale in `density_scale_range` (0.8-1.25) stands for the
      model's own error.
    - **Full force model.** J2..J6 (EGM96), the Sun's and the Moon's gravity,
      radiation pressure on `srp_area_m2` in the Earth's conical shadow.
    - **Navigation error.** The observation is computed from an onboard
      estimate: truth + Gaussian errors of `nav_position_sigma_m` (10 m) and
      `nav_velocity_sigma_mps` (0.1 m/s) per axis, fresh each decision
      (real-time GNSS fixes; Montenbruck & Ramos-Bosch 2008): the observed
      sma error is off by ~174 m (1 sigma) against a 500 m band, its rate
      by ~250 m. `info` holds the truth, and the reward and termination use it.
    - **A solar-powered thruster.** Thrust needs power: 163 W at full thrust
      (jet power / `thruster_efficiency`), from a 180 W array in sunlight
      less a 40 W bus, or from the battery above its 70 % reserve (150 Wh,
      charged at <= 75 W); in the Earth's shadow (~38 % of the orbit at
      beta = 0) only the battery's ~22 Wh above the reserve, less the bus,
      is there. Commands below `min_throttle` (30 %) give no thrust, and
      neither does what the power allows if it is below that. The thrust
      is off by a hidden calibration factor (3 %, 1 sigma) and pointed with
      a 1 deg error per axis. Outages (0.2 a day, 2-8 h) are scheduled and
      visible in the observation ahead of time.
    - **Small margin.** Full thrust is 1e-4 m/s^2; drag at 300 km is
      ~1.5e-5 m/s^2 at solar minimum, ~6e-5 at maximum and 1e-4 and more in
      storms, while power limits the mean thrust to ~55 % of full.

    `RealisticConfig`'s docstring lists every default with its source.

    ## Action Space

    `Box(-1, 1, (3,), float32)`: the thrust command in RTN as a fraction of
    `max_thrust_n`, as in OrbitKeep-v0 (clipped per axis, norm limited to 1),
    held for the decision interval; power, the minimum throttle and outages
    decide what the thruster delivers, per integrator substep.

    ## Observation Space

    `Box(low, high, (18,), float32)`: OrbitKeep-v0's ten entries computed
    from the navigation estimate, then what the spacecraft knows of itself:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 | observed sma error (estimate) | -(box_multiple+1) | box_multiple+1 | band_m |
    | 1 | its change over the last decision | -2 | 2 | sma gain of a full-thrust step (~105 m) |
    | 2 | eccentricity of the estimate | 0 | 10 | 1e-3 |
    | 3-4 | sin, cos of the argument of latitude | -1 | 1 | - |
    | 5 | propellant left | 0 | 1 | fraction of propellant_kg |
    | 6 | time left | 0 | 1 | fraction of the episode |
    | 7-9 | thrust applied in the last step (R, T, N), as the spacecraft knows it | -1 | 1 | fraction of max_thrust_n |
    | 10 | sunlit (end state sees >= half the Sun's disc) | 0 | 1 | - |
    | 11 | time to the next shadow entry (predicted, cylindrical shadow) | 0 | 1 | orbital period |
    | 12 | time to the next shadow exit | 0 | 1 | orbital period |
    | 13 | battery state of charge | 0 | 1 | capacity |
    | 14 | thruster available (not in an outage) | 0 | 1 | - |
    | 15 | time to the next outage start (to its end during one) | 0 | 1 | day |
    | 16 | yesterday's observed F10.7, (F10.7 - 150) / 100 | -1 | 2.5 | 100 sfu |
    | 17 | yesterday's daily Ap / 100 | 0 | 4 | 100 |

    ## Rewards

    OrbitKeep-v0's named terms, from the true sma: `reward_in_band` (1 in
    band), `reward_tracking` (-0.5 (error / band)^2, saturating at the box),
    `reward_propellant` (-2 delta-v / full-step delta-v), `reward_terminal`
    (-100 on termination); their sum is the reward.

    ## Starting State

    As OrbitKeep-v0 (sma offset, eccentricity, phases, density scale), plus
    the start date, the battery charge (70-100 %), the thrust calibration and
    the episode's noise key, all from the env's `np_random`. `reset(options=...)`
    pins OrbitKeep-v0's keys and `start_date` (ISO date, UTC midnight),
    `thrust_scale`, `battery_charge_fraction`.

    ## Episode End

    - Terminated: the true sma error leaves the box (+-1.5 km), or the
      satellite falls below `reentry_altitude_km`.
    - Truncated: after `episode_days` (10 days, 1440 steps), by the env.

    ## Info

    OrbitKeep-v0's keys (true values; per step unless "cumulative": `delta_v_mps`,
    `drag_delta_v_mps` are cumulative), plus, per step at the end state:

    | Key | Unit | Meaning |
    |---|---|---|
    | sunlit | - | 1.0 if at least half the Sun's disc is visible, else 0.0 |
    | density_kg_m3 | kg/m^3 | true density at the spacecraft (scale included) |
    | battery_wh | Wh | battery energy |
    | thruster_available | - | 1.0 outside an outage, else 0.0 |

    ## Arguments

    Every field of `RealisticConfig` (OrbitKeep-v0's, with the defaults
    above, and the realism fields): `start_date_range`, `start_f107a_min_sfu`, `zonal_degree`,
    `third_bodies`, `srp_area_m2`, `nav_position_sigma_m`,
    `nav_velocity_sigma_mps`, `thrust_scale_sigma`, `pointing_sigma_deg`,
    `min_throttle`, `outage_rate_per_day`, `outage_hours`, `solar_power_w`,
    `bus_power_w`, `thruster_efficiency`, `battery_capacity_wh`,
    `battery_reserve_fraction`, `battery_charge_w`, `initial_charge_range`.
    Setting one to its OrbitKeep-v0 value switches that realism off. Bad
    values raise ValueError naming the parameter and its range; start dates
    outside the history name the covered range.

    ## Version History

    - v1 (OrbitKeepRealisticV1Env): storm-time NRLMSIS without look-ahead, the density model's
      error as a process, the Ap forecast in the observation.
    - v0: initial version.
    """

    task = ORBIT_KEEP_REALISTIC


class OrbitKeepRealisticVectorEnv(TaskVectorEnv):
    """`num_envs` OrbitKeepRealistic-v0 satellites in one batched kernel (see `TaskVectorEnv`)."""

    task = ORBIT_KEEP_REALISTIC


class OrbitKeepRealisticV1Env(OrbitKeepRealisticEnv):
    r"""
    ## Description

    OrbitKeepRealistic-v0's task with storms as they happen. Everything of
    OrbitKeepRealistic-v0 holds (its docstring has the spacecraft, the forces, the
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

    As OrbitKeepRealistic-v0: `Box(-1, 1, (3,), float32)`, RTN thrust as a fraction of `max_thrust_n`.

    ## Observation Space

    `Box(low, high, (22,), float32)`: OrbitKeepRealistic-v0's 18 entries, then:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 18 | forecast daily Ap of today (issued 00 UT) / 100 | 0 | 4 | 100 |
    | 19 | forecast daily Ap of tomorrow / 100 | 0 | 4 | 100 |
    | 20 | forecast daily Ap of the day after / 100 | 0 | 4 | 100 |
    | 21 | storm watch (a forecast reaches Ap 30) | 0 | 1 | - |

    ## Rewards

    As OrbitKeepRealistic-v0.

    ## Starting State

    As OrbitKeepRealistic-v0; the density error process starts from its stationary
    distribution, its draws and the forecast errors come from the episode's
    noise key (so from the env's `np_random`).

    ## Episode End

    As OrbitKeepRealistic-v0.

    ## Info

    OrbitKeepRealistic-v0's keys (OrbitKeep-v0's, and `sunlit`, `density_kg_m3`,
    `battery_wh`, `thruster_available`), plus:

    | Key | Unit | Meaning |
    |---|---|---|
    | density_model_error | - | truth / NRLMSIS density at the spacecraft (error process x the episode's scale) |

    ## Arguments

    Every field of `RealisticV1Config`: -v0's, and the storm fields with
    their -v1 defaults: `atmosphere_mode` ("storm"), `density_error_quiet`
    (0.10), `density_error_storm` (0.35), `density_error_storm_bias` (0.7),
    `density_error_hours` (12), `forecast` (True). Setting them to -v0's
    ("interpolated", 0, 0, 0, -, False) gives -v0's dynamics and observation.

    ## Version History

    - v1: storm-time NRLMSIS driven by the 3-hourly ap history, no look-ahead
      in the indices, the density model's error as a process, the Ap forecast
      and storm watch in the observation.
    - v0: OrbitKeepRealistic-v0 (daily indices interpolated between noons, a constant
      hidden density scale, no forecast).
    """

    task = ORBIT_KEEP_REALISTIC_V1


class OrbitKeepRealisticV1VectorEnv(OrbitKeepRealisticVectorEnv):
    """`num_envs` OrbitKeepRealistic-v1 satellites in one batched kernel (see `TaskVectorEnv`)."""

    task = ORBIT_KEEP_REALISTIC_V1
