# PPO hyperparameters, keyed by env id in rl-baselines3-zoo's format (plain YAML, no eval).
# Used by agents/train_ppo.py, and by `python -m rl_zoo3.train --algo ppo --env OrbitKeep-v0
# --gym-packages orbit_gym --conf-file agents/hyperparams/ppo.yml`.
OrbitKeep-v0: &orbit_keep
  n_envs: 16
  n_timesteps: 1200000
  policy: MlpPolicy
  normalize: true            # VecNormalize: observations and rewards
  n_steps: 256               # 16 envs x 256 = 4096 steps a rollout
  batch_size: 512
  n_epochs: 10
  gamma: 0.99                # ~100 decisions (17 hours) of look-ahead: several band crossings
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.5       # small exploration noise: random thrust wastes delta-v and drives the orbit out
    net_arch:
      pi: [64, 64]
      vf: [64, 64]

# The realistic tasks start from OrbitKeep-v0's settings (YAML merge keys); not tuned for them yet.
OrbitKeepRealistic-v0:
  <<: *orbit_keep

SlotKeep-v0:
  <<: *orbit_keep
