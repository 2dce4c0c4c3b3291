# PPO hyperparameters, keyed by env id in rl-baselines3-zoo's format (plain YAML, no eval).
# Used by agents/train.py --algo ppo, and by `python -m rl_zoo3.train --algo ppo --env OrbitKeep-v0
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

# The realistic tasks take OrbitKeep-v0's settings (YAML merge keys; no tuning of their own) with a
# larger budget: 2 M steps, ~6 min here.
OrbitKeepRealistic-v0: &realistic_v0
  <<: *orbit_keep
  n_timesteps: 2000000

SlotKeep-v0: &slot_v0
  <<: *orbit_keep
  n_timesteps: 2000000

# The -v1 tasks (storms as they happen): -v0's values until a search on -v1; not trained or shipped yet
# (runs.TO_TRAIN), `agents/train.py --env OrbitKeepRealistic-v1` trains one.
OrbitKeepRealistic-v1: *realistic_v0
SlotKeep-v1: *slot_v0
