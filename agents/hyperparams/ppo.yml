# PPO hyperparameters, keyed by env id in rl-baselines3-zoo's format (plain YAML, no eval).
# Used by agents/train.py --algo ppo, and by `python -m rl_zoo3.train --algo ppo --env OrbitKeep-v0
# --gym-packages orbit_gym --conf-file agents/hyperparams/ppo.yml`.
_base: &orbit_keep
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

# OrbitKeep-v0's policy commands the along-track thrust alone (orbit_gym.wrappers.AlongTrack, an action map
# that reads nothing; rl-baselines3-zoo's own `env_wrapper` key, so the zoo reads this entry too): with
# three free entries PPO spent 1.6 % more delta-v than drag took (efficiency 0.984) on radial and normal
# commands its mean never zeroed. The realistic -v0 entries keep the three entries their shipped runs were
# trained with; the -v1 ones take AlongTrack too.
# Values: Optuna TPE, 8 trials x 1.2M steps on training seeds, ranked on 20 tuning episodes (seeds 100-119):
# benchmarks/tune_entrants.py (docs/agents.md, "Tuning budgets").
OrbitKeep-v0:
  <<: *orbit_keep
  env_wrapper: orbit_gym.wrappers.AlongTrack
  n_epochs: 5
  learning_rate: 0.000589
  policy_kwargs:
    log_std_init: -0.73
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

# The realistic tasks take OrbitKeep-v0's settings (YAML merge keys; no tuning of their own) with a
# larger budget: 2 M steps, ~6 min here.
OrbitKeepRealistic-v0: &realistic_v0
  <<: *orbit_keep
  n_timesteps: 2000000

SlotKeep-v0: &slot_v0
  <<: *orbit_keep
  n_timesteps: 2000000

# The -v1 tasks (storms as they happen): -v0's values (no search on -v1), along-track thrust only.
OrbitKeepRealistic-v1:
  <<: *realistic_v0
  env_wrapper: orbit_gym.wrappers.AlongTrack
SlotKeep-v1:
  <<: *slot_v0
  env_wrapper: orbit_gym.wrappers.AlongTrack

# PhaseDrag-v0 (the flock, centralised): one policy sets the 12 satellites' high-drag shares from the whole
# flock's observation. A flock day costs ~10-20 ms here (12 satellites x 200 DOP853 steps of NRLMSIS drag,
# one core), so the budget is small in episodes: 36,500 decisions (100 flocks of 365 days, ~15 min a seed,
# two at a time). Not tuned (no budget left for a search at this cost): rollouts of two flocks' whole
# episodes, a horizon of ~200 days (gamma 0.995: phasing takes 250), a small initial noise (a random share
# is a random altitude loss).
PhaseDrag-v0:
  n_envs: 2
  n_timesteps: 36500
  policy: MlpPolicy
  normalize: true
  n_steps: 365
  batch_size: 365
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.0
    net_arch:
      pi: [128, 128]
      vf: [128, 128]
