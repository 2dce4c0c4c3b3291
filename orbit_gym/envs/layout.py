"""Where every number of a satellite's simulation lives: the rows the numba kernels read and write.

A satellite's whole state is one float64 row `sim` (indices `S_*`), the
scenario one float64 vector `cfg` (`C_*`, built by `pack.pack_config`), the
reset draws one vector (`D_*`, drawn in Python from the env's np_random), the
info one float64 row (`I_*`; each task names the entries it reports). One
layout for every task: a task ignores the slots it does not use.
"""

from __future__ import annotations

from orbit_gym.physics.forces import N_PARAMS

# --- sim row -------------------------------------------------------------------------------
S_MASS = 6  # [kg]; 0..5 hold the ECI state [m, m/s]
S_TIME = 7  # simulated time since reset [s]
S_DV = 8  # delta-v delivered by thrust [m/s]
S_DRAG_DV = 9  # delta-v drag took along the velocity [m/s]
S_A_PREV = 10  # tracked semi-major axis the spacecraft observed at the previous decision [m]
S_RHO = 11  # density scale factor of the episode [-]
S_LAST = 12  # 12..14: last applied thrust (RTN, fraction of the maximum thrust)
S_EPOCH = 15  # episode start [s since J2000 UTC] (0 without a calendar)
S_BATTERY = 16  # battery energy [J]
S_THRUST_SCALE = 17  # the thruster's hidden calibration factor of the episode [-]
S_OUT_START, S_OUT_END = 18, 19  # the next (or current) outage window [s since reset]
S_KEY, S_COUNTER = 20, 21  # the noise stream's key (an integer < 2^53) and how many numbers it gave
S_EPH_K = 22  # hour index (since reset) of the first row of the ephemeris window
S_SLOT_PREV = 23  # observed slot error at the previous decision [m]
S_REF = 24  # 24..29: the slot's reference satellite, ECI state [m, m/s]
S_SUNLIT = 30  # visible fraction of the Sun's disc at the end of the last step [-]
S_ERR_Z, S_ERR_K = 31, 32  # the density error's unit process at its last hourly row, and that row's hour index
N_SIM = 33

# --- cfg vector ----------------------------------------------------------------------------
C_MU, C_RE, C_J2, C_OMEGA, C_CDA, C_DRY, C_FMAX, C_VE, C_WET = 0, 1, 2, 3, 4, 5, 6, 7, 8
C_A_TARGET, C_INC, C_BAND, C_BOX, C_R_FLOOR, C_DT, C_NSUB, C_METHOD, C_HORIZON = 9, 10, 11, 12, 13, 14, 15, 16, 17
C_W_IN, C_W_TRACK, C_W_PROP, C_W_TERM, C_DV_SCALE, C_RATE_SCALE, C_E_SCALE, C_SMA_OBS_MAX = (
    18,
    19,
    20,
    21,
    22,
    23,
    24,
    25,
)
C_PROP0 = 26
C_GEODETIC = 27  # 1: density and altitude at the height over the WGS-84 ellipsoid, 0: at |r| - R
C_TASK = 28  # which task's observation, reward and termination (`TASK_*`)
C_EPHEMERIS = 29  # 1: Sun, Moon and NRLMSIS rows in a moving window (needs a calendar)
C_FIRST_DAY = 30  # first day of the space-weather history [s since J2000]
C_NAV_R, C_NAV_V = 31, 32  # navigation error, 1 sigma per axis [m], [m/s]
C_POINTING = 33  # thrust pointing error, 1 sigma per axis [rad]
C_MIN_THROTTLE = 34  # smallest thrust fraction the thruster runs at [-]
C_SOLAR_W, C_BUS_W, C_THRUSTER_W = 35, 36, 37  # array power in full Sun, bus load, thruster input at full [W]
C_BATTERY_J, C_BATTERY_MIN_J, C_CHARGE_W = 38, 39, 40  # capacity, reserve thrust may not use [J], charge limit [W]
C_OUT_RATE, C_OUT_MIN, C_OUT_MAX = 41, 42, 43  # outages per second [1/s], shortest and longest [s]
C_WINDOW, C_WINDOW_BOX, C_SLOT_RATE_SCALE = 44, 45, 46  # slot window, its termination box [m], slot-rate unit [m]
C_OBSERVE_SPACECRAFT = 47  # 1: the observation ends with the spacecraft's own state (`sensors`)
C_ATM_MODE = 48  # how the history drives NRLMSIS (physics.nrlmsis.MODES)
C_ERR_QUIET, C_ERR_STORM, C_ERR_BIAS, C_ERR_PHI = 49, 50, 51, 52  # the density error process (physics.model_error)
C_FORECAST = 53  # 1: the observation ends with the Ap forecast and the storm watch (`sensors.observe_forecast`)
C_PARAMS = 54  # 54..68: the ForceModel's packed parameters (physics.forces.P_*); the mass sets P_BC each step
N_CFG = C_PARAMS + N_PARAMS

TASK_BAND, TASK_SLOT = 0, 1

# --- reset draws ---------------------------------------------------------------------------
D_RHO, D_OFFSET, D_ARG_LAT, D_RAAN, D_ECC, D_ARGP = 0, 1, 2, 3, 4, 5
D_EPOCH, D_THRUST_SCALE, D_KEY, D_SLOT, D_CHARGE = 6, 7, 8, 9, 10
N_DRAWS = 11

# --- info row ------------------------------------------------------------------------------
I_SMA, I_ALT, I_IN_BAND, I_DV, I_DRAG_DV, I_PROP, I_TIME = 0, 1, 2, 3, 4, 5, 6
I_R_IN, I_R_TRACK, I_R_PROP, I_R_TERM, I_STEP_DV, I_RHO, I_ECC = 7, 8, 9, 10, 11, 12, 13
I_SUNLIT, I_DENSITY, I_BATTERY, I_AVAILABLE, I_SLOT, I_IN_WINDOW = 14, 15, 16, 17, 18, 19
I_REWARD, I_TERMINATED = 20, 21  # returned by step(), not put in the info dict
I_MODEL_ERROR = 22  # truth density / NRLMSIS density at the spacecraft [-]
N_INFO = 23

# --- observation ---------------------------------------------------------------------------
RATE_OBS_MAX = 2.0
ECC_OBS_MAX = 10.0
ECC_SCALE = 1e-3
N_SPACECRAFT_OBS = 8
"""entries `sensors.observe_spacecraft` appends in the realistic tasks"""
N_FORECAST_OBS = 4
"""entries `sensors.observe_forecast` appends in the -v1 realistic tasks"""

OK = 0
NONFINITE_ACTION = 1
