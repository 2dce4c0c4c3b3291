# SAC hyperparameters, keyed by env id in rl-baselines3-zoo's format (plain YAML, no eval).
# Used by `agents/train.py --algo sac`. Eight satellites step together; two gradient steps per
# vector step (one per four transitions) keep a run within the 30-minute budget on two cores.
OrbitKeep-v0: &orbit_keep
  n_envs: 8
  n_timesteps: 250000
  policy: MlpPolicy
  normalize: true
  learning_rate: 0.0003
  buffer_size: 250000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto
  policy_kwargs:
    log_std_init: -2.0
    net_arch: [64, 64]

OrbitKeepRealistic-v0: &realistic_v0
  <<: *orbit_keep

SlotKeep-v0: &slot_v0
  <<: *orbit_keep

# The -v1 tasks (storms as they happen): -v0's values until a search on -v1; not trained or shipped yet
# (runs.TO_TRAIN), `agents/train.py --env OrbitKeepRealistic-v1` trains one.
OrbitKeepRealistic-v1: *realistic_v0
SlotKeep-v1: *slot_v0
