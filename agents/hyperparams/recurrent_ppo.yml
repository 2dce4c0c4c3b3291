# RecurrentPPO (sb3-contrib) hyperparameters, keyed by env id in rl-baselines3-zoo's format (plain YAML, no
# eval). An LSTM gives the policy a memory: under navigation noise the last observation is not the state.
# Used by `agents/train.py --algo recurrent_ppo`, and by rl_zoo3 with --algo ppo_lstm.
OrbitKeep-v0: &orbit_keep
  n_envs: 16
  n_timesteps: 400000
  policy: MlpLstmPolicy
  normalize: true
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.5
    lstm_hidden_size: 64
    net_arch:
      pi: [64]
      vf: [64]

# The realistic tasks: a larger budget (800k steps, ~15-18 min here): they were still improving at 400k.
OrbitKeepRealistic-v0: &realistic_v0
  <<: *orbit_keep
  n_timesteps: 800000

SlotKeep-v0: &slot_v0
  <<: *orbit_keep
  n_timesteps: 800000

# The -v1 tasks (storms as they happen): -v0's values until a search on -v1; not trained or shipped yet
# (runs.TO_TRAIN), `agents/train.py --env OrbitKeepRealistic-v1` trains one.
OrbitKeepRealistic-v1: *realistic_v0
SlotKeep-v1: *slot_v0
