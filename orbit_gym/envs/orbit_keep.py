"""OrbitKeepEnv: station keeping of a low-Earth-orbit satellite against drag, with J2 (the ideal task)."""

from __future__ import annotations

from .env import TaskEnv, history_record
from .spec import ORBIT_KEEP


class OrbitKeepEnv(TaskEnv):
    r"""
    ## Description

    A small satellite on a low Earth orbit loses altitude to atmospheric drag;
    its electric thruster can give it back. Keep the orbit's semi-major axis
    inside a station-keeping band around the target for ten days while
    spending as little delta-v as possible. The physics is `orbit_gym.physics`:
    Cowell propagation of two-body gravity + J2 + drag in an exponential-layer
    atmosphere (Vallado, *Fundamentals of Astrodynamics and Applications*,
    Table 8-4) that co-rotates with the Earth, its density taken at the
    height over the WGS-84 ellipsoid (within 2.1 m of the geodetic height),
    with fixed-step DOP853 at 200 s (~4 mm a day). Solar activity is unknown
    to the agent: each episode scales the density by a random factor in
    [0.3, 3].

    **Tracked quantity.** The osculating semi-major axis swings by ~12 km
    twice an orbit under J2, which would drown a 500 m band. The env tracks
    the *energy-based* semi-major axis a_E = -mu / (2E), E = v^2/2 - mu/r +
    mu J2 R^2 (3 z^2/r^2 - 1) / (2 r^3): the energy including the J2
    potential is exactly conserved by gravity, so a_E moves only under drag
    and thrust. `info["sma_error_m"]` is a_E minus the target
    (R_EARTH + target_altitude_km).

    ## Action Space

    `Box(-1, 1, (3,), float32)`: the thrust command in the satellite's RTN
    frame (R radial, T = N x R along-track, N orbit normal) as a fraction of
    `max_thrust_n`, held for the decision interval while the frame turns with
    the orbit. Each axis is clipped to [-1, 1], then the vector's norm is
    limited to 1 (one thruster that can point anywhere): thrust magnitude
    = min(|a|, 1) * max_thrust_n. Propellant falls by the rocket equation
    (m_dot = -F / (Isp g0)); when it runs out within a step the thrust is cut
    to what is left, and with none left thrust is zero. NaN or inf, or a shape
    other than (3,), raises ValueError and leaves the state unchanged.

    | Num | Action | Min | Max | Unit |
    |-----|--------|-----|-----|------|
    | 0 | radial thrust | -1 | 1 | fraction of max_thrust_n |
    | 1 | along-track thrust | -1 | 1 | fraction of max_thrust_n |
    | 2 | normal thrust | -1 | 1 | fraction of max_thrust_n |

    ## Observation Space

    `Box(low, high, (10,), float32)`, every entry scaled to order one and
    clipped to its bounds:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 | tracked sma error a_E - a_target | -(box_multiple+1) | box_multiple+1 | band_m |
    | 1 | its change over the last decision interval | -2 | 2 | sma gain of a full-thrust step (~105 m) |
    | 2 | osculating eccentricity (carries J2's short-period ripple, ~1e-3) | 0 | 10 | 1e-3 |
    | 3 | sin of the argument of latitude | -1 | 1 | - |
    | 4 | cos of the argument of latitude | -1 | 1 | - |
    | 5 | propellant left | 0 | 1 | fraction of propellant_kg |
    | 6 | time left in the episode | 0 | 1 | fraction of the episode |
    | 7-9 | thrust applied in the last step (R, T, N) | -1 | 1 | fraction of max_thrust_n |

    Entry 1 with entries 7-9 lets a policy separate its own effect from
    drag's. Time left is measured against `episode_days`, the horizon at
    which the env truncates (10 days: 1440 steps).

    ## Rewards

    A sum of named terms, each in `info` (weights are constructor kwargs):

    - `reward_in_band` = `reward_in_band` (1.0) while |sma error| <= band_m, else 0;
    - `reward_tracking` = -`reward_tracking` (0.5) * (sma error / band_m)^2, the
      error saturating at the outer box (beyond it the episode ends anyway);
    - `reward_propellant` = -`reward_propellant` (2.0) * step delta-v / delta-v of
      one step at full thrust;
    - `reward_terminal` = -`terminal_penalty` (100) on the step that terminates.

    Every term is bounded, so every reward is finite: between
    -(`reward_tracking` * box_multiple^2 + `reward_propellant` * wet/dry mass +
    `terminal_penalty`) and `reward_in_band`. Holding the band is worth ~1 a
    step, so spending what drag takes (~6 % of full thrust at nominal density,
    ~0.12 a step) always pays; every m/s beyond that, or thrust in a useless
    direction, costs. The best policy stays centred in the band with the
    least delta-v.

    ## Starting State

    A near-circular orbit at `target_inclination_deg` whose tracked sma is the
    target plus an offset uniform in +-`initial_offset_fraction` * band_m,
    with eccentricity uniform in [0, `eccentricity_max`], argument of latitude,
    RAAN and argument of perigee uniform in [0, 2 pi), and a density scale
    log-uniform in `density_scale_range`; mass `wet_mass_kg`. All draws come
    from the env's `np_random`. `reset(options=...)` pins any of them:
    `density_scale`, `sma_offset_m`, `argument_of_latitude_rad`, `raan_rad`,
    `eccentricity`, `argp_rad`.

    ## Episode End

    - Terminated: |sma error| > `box_multiple` * band_m (the outer box, 1.5 km
      by default), or altitude below `reentry_altitude_km`, checked after every
      integrator step: the episode ends at the step that crossed the floor
      (`info["sim_time_s"]` says when; thrust and propellant stop there too).
      Below the floor the air is held at its floor density, so that step
      stays finite; a step that broke down anyway (a last safety net; no
      valid scenario reaches it) is undone and ends the episode.
    - Truncated: after `episode_days` of decisions (1440 steps: 10 days of
      10-minute decisions), by the env itself, however it is built (`gym.make`,
      `gym.make_vec`, the SB3 bridge); a `max_episode_steps` given to
      `gym.make` adds a TimeLimit that can only end episodes earlier.

    ## Info

    Every step's (and reset's) `info`, true values (the observation is built
    from them):

    | Key | Unit | Meaning |
    |---|---|---|
    | sma_error_m | m | tracked (energy-based) sma minus the target |
    | altitude_m | m | altitude at the end of the step (geodetic by default) |
    | in_band | bool | \|sma_error_m\| <= band_m |
    | delta_v_mps | m/s | delta-v spent by thrust, cumulative over the episode |
    | drag_delta_v_mps | m/s | delta-v drag took, cumulative over the episode (what a perfect keeper gives back) |
    | propellant_kg | kg | propellant left |
    | sim_time_s | s | simulated time since reset (where the episode ended, if it ended inside the step) |
    | reward_in_band, reward_tracking, reward_propellant, reward_terminal | - | this step's reward terms (their sum) |
    | step_delta_v_mps | m/s | delta-v spent in this step |
    | density_scale | - | the episode's density scale |
    | eccentricity | - | osculating eccentricity |

    ## Arguments

    `gym.make("OrbitKeep-v0", render_mode=None, **kwargs)`; every kwarg is a
    field of `OrbitKeepConfig` (units in the names):

    | Argument | Default | Unit | Meaning |
    |---|---|---|---|
    | j2, drag, rotating_atmosphere | True | - | force-model switches |
    | geodetic_height | True | - | density, altitude, floor at the geodetic height (False: radius - R_EARTH) |
    | atmosphere | "piecewise" | - | "piecewise" (Vallado Table 8-4) or "exponential" (fitted at the target) |
    | wet_mass_kg | 100 | kg | mass at the start, propellant included |
    | propellant_kg | 5 | kg | propellant at the start |
    | drag_area_m2, drag_coefficient | 1.0, 2.2 | m^2, - | C_D A / m = 0.022 m^2/kg |
    | max_thrust_n, isp_s | 0.01, 1500 | N, s | electric thruster |
    | target_altitude_km, target_inclination_deg | 350, 51.6 | km, deg | target orbit |
    | band_m, box_multiple | 500, 3 | m, - | band half-width; termination at box_multiple bands |
    | reentry_altitude_km | 120 | km | termination floor |
    | decision_interval_s, integrator_step_s, integrator | 600, 200, "dop853" | s, s, - | time stepping |
    | episode_days | 10 | days | episode length: the env truncates there (and time left counts down to it) |
    | reward_in_band, reward_tracking, reward_propellant, terminal_penalty | 1, 0.5, 2, 100 | - | reward weights |
    | density_scale_range | (0.3, 3.0) | - | solar-activity randomisation |
    | initial_offset_fraction, eccentricity_max, randomize_phase | 0.5, 5e-4, True | -, -, - | start randomisation |
    | start_date_range, start_f107a_min_sfu | None, 0 | -, sfu | start days: a range, an activity floor (off) |
    | zonal_degree, third_bodies, srp_area_m2 | 2, False, 0 | -, -, m^2 | space environment (off) |
    | nav_position_sigma_m, nav_velocity_sigma_mps | 0, 0 | m, m/s | navigation error (off) |
    | thrust_scale_sigma, pointing_sigma_deg, min_throttle | 0, 0, 0 | -, deg, - | thruster errors and limits (off) |
    | outage_rate_per_day, outage_hours | 0, (2, 8) | 1/day, h | thruster outages (off) |
    | solar_power_w, bus_power_w, thruster_efficiency | 0, 0, 0.45 | W, W, - | power (0 W: unlimited) |
    | battery_capacity_wh, battery_reserve_fraction | 100, 0 | Wh, - | battery (unused without a power limit) |
    | battery_charge_w, initial_charge_range | 1e6, (1, 1) | W, - | charging limit, charge at reset |
    | atmosphere_mode, forecast | "interpolated", False | -, - | storms (NRLMSIS only; -v1 of the realistic tasks) |
    | density_error_quiet, density_error_storm | 0, 0 | -, - | the density model's error process (off) |
    | density_error_storm_bias, density_error_hours | 0, 12 | -, h | its storm-time excess, its correlation time |

    The last nine rows are the realism of OrbitKeepRealistic-v0 and -v1
    (whose docstrings explain them), off here: OrbitKeep-v0 is the ideal case.

    Invalid values raise ValueError at construction naming the parameter and
    its valid range: every number has a physical range (`OrbitKeepConfig`'s
    `RANGES`: e.g. band_m in [1, 1e5] m, decision_interval_s in [1, 86400] s,
    density scales in [0.01, 100]), bools and strings are not numbers, and
    the combination must be one the propagation can follow
    (`orbit_gym.physics.limits`): integrator_step_s at most 0.4 rad (DOP853)
    or 0.1 rad (RK4) of the lowest orbit the box allows, max_thrust_n at most
    gravity at the floor on the dry mass (~1 g), drag resolved at the floor
    (h rho B v <= 1 at the top of density_scale_range), and every start
    orbit's perigee above the floor (eccentricity_max < 0.034 at the
    defaults). A rejected `reset(options=...)` (a dict; each value a real
    number in its range) changes nothing, not even the random stream.
    `render_mode` is "rgb_array" (the orbit, the tracked error against the
    band, delta-v spent against drag delta-v) or "human".

    ## Version History

    - v0: initial version. Since then, without a version bump (scores of valid
      v0 scenarios are unchanged but for the terminal step below): every kwarg
      has a physical range and must be a real number; re-entry is checked
      after every integrator step, with the air held at its floor density
      below the floor; the tracking term saturates at the outer box; start
      orbits keep their perigee above the floor; a rejected reset leaves the
      random stream untouched. Density, `altitude_m` and the re-entry floor
      are now at the height over the WGS-84 ellipsoid (they were at |r| - R, 0-13 km
      lower over a 51.6 deg orbit: +13.5 % density on average); decay is ~10 %
      slower at 350-420 km. `geodetic_height=False` gives the previous physics.
      The env truncates by itself at `episode_days` (registered without a
      TimeLimit): before, `gym.make` stopped at 1440 steps whatever the
      decision interval, while the vector env and the SB3 bridge followed
      `episode_days`. Thrust is now held per integrator substep (the power
      model of the realistic tasks switches it within a step): returns move
      by ~1e-6.
    """

    task = ORBIT_KEEP


__all__ = ["OrbitKeepEnv", "history_record"]
