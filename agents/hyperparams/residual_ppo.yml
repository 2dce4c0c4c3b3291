# PPO as a residual on the task's planner (orbit_gym.wrappers.Residual): the env flies `mpc` / `slot_mpc`,
# and the policy adds a bounded along-track correction (scale x action, action in [-1, 1]); it sees the
# observation, the law's command and the planner's state. With a zero correction it is the law, so it starts
# from the classical floor. Values: Optuna TPE, 8 trials x 300k steps on training seeds per task, ranked on
# 20 tuning episodes (seeds 100-119): benchmarks/tune_entrants.py (docs/agents.md, "Tuning budgets").
# Used by agents/train.py --algo ppo --hyperparams agents/hyperparams/residual_ppo.yml (this file's
# `wrappers` key is orbit_gym's, not rl-baselines3-zoo's).
OrbitKeepRealistic-v0: &realistic_v0
  wrappers:
    - {name: residual, law: mpc, scale: 0.2}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.000142
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -2.29
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

SlotKeep-v0: &slot_v0
  wrappers:
    - {name: residual, law: slot_mpc, scale: 0.5}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.000331
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -2.38
    net_arch:
      pi: [64, 64]
      vf: [64, 64]

# The -v1 tasks (storms as they happen): their own searches, 12 trials x 300k steps each on training seeds,
# ranked on 20 tuning episodes (seeds 100-119), studies in agents/pretrained/tuning/<env id>/residual_ppo/
# (there `mpc` scores 900.2 and `slot_mpc` 821.1; the best trials 901.2 and 837.8).
OrbitKeepRealistic-v1:
  <<: *realistic_v0
  learning_rate: 0.000354
  gamma: 0.98
  n_epochs: 10
  policy_kwargs:
    log_std_init: -1.62
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

SlotKeep-v1:
  <<: *slot_v0
  wrappers:
    - {name: residual, law: slot_mpc, scale: 0.1}
  learning_rate: 0.000573
  gamma: 0.98
  n_epochs: 10
  policy_kwargs:
    log_std_init: -1.02
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

# The flock (centralised): phase_pd flies every satellite, and the policy adds a bounded correction to each
# satellite's duty action (scale 0.5: up to a quarter of the day's high-drag share). The budget of ppo.yml's
# PhaseDrag-v0 entry (36,500 flock decisions); its settings with a smaller exploration noise, since every
# correction flies on top of a law that phases. Not tuned (no budget left for a search at this cost).
PhaseDrag-v0:
  wrappers:
    - {name: residual, law: phase_pd, scale: 0.5}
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
    log_std_init: -1.5
    net_arch:
      pi: [128, 128]
      vf: [128, 128]
