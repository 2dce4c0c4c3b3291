# PPO on the observation plus the onboard Kalman filter's estimate and its sigmas
# (orbit_gym.wrappers.KalmanEstimate: the filter of orbit_gym.controllers.estimation, fed from the observation).
# Values: Optuna TPE, 8 trials x 1M steps on training seeds per task, ranked on 20 tuning episodes (seeds
# 100-119): benchmarks/tune_entrants.py (docs/agents.md, "Tuning budgets").
# Used by agents/train.py --algo ppo --hyperparams agents/hyperparams/kalman_ppo.yml (this file's
# `wrappers` key is orbit_gym's, not rl-baselines3-zoo's).
OrbitKeepRealistic-v0: &realistic_v0
  wrappers:
    - {name: kalman}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.000422
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -0.53
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

SlotKeep-v0: &slot_v0
  wrappers:
    - {name: kalman}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.000239
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.46
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

# The -v1 tasks (storms as they happen): -v0's values until a search on -v1; not trained or shipped yet
# (runs.TO_TRAIN), `agents/train.py --env OrbitKeepRealistic-v1` trains one.
OrbitKeepRealistic-v1: *realistic_v0
SlotKeep-v1: *slot_v0
