# PPO on the last k observations (orbit_gym.wrappers.History): end-to-end with memory, no filter, planner or
# demonstrations inside. Values (k among them): Optuna TPE, 8 trials x 1M steps on training seeds per task,
# ranked on 20 tuning episodes (seeds 100-119): benchmarks/tune_entrants.py (docs/agents.md, "Tuning budgets").
# Used by agents/train.py --algo ppo --hyperparams agents/hyperparams/history_ppo.yml (this file's
# `wrappers` key is orbit_gym's, not rl-baselines3-zoo's).
OrbitKeepRealistic-v0: &realistic_v0
  wrappers:
    - {name: history, k: 8}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.000125
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.81
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

SlotKeep-v0: &slot_v0
  wrappers:
    - {name: history, k: 4}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.000289
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -1.37
    net_arch:
      pi: [64, 64]
      vf: [64, 64]

# The -v1 tasks (storms as they happen): -v0's searched values (the -v1 observation adds the forecast's four
# entries; no search of its own) with three times the budget: -v0's learning curves still rose at 1 M steps,
# and 3 M steps take ~8 min here (the 60 min bar allows far more).
# OrbitKeepRealistic-v1 burns in pulses (orbit_gym.wrappers.Pulse: on/off at half thrust, the dead band's
# level) with a wider initial noise: of five variants at 3 M steps, seed 0 each, on the 20 tuning episodes
# (seeds 100-119; deadband 879.0, the continuous action 739.1): pulses at 0.5, log_std -1.81 803.7; -0.7 819.7
# (k 8); levels 0.5 and 1.0 785.8 (k 8), 789.3 (k 16); without the history 595.8. A second screen of the
# history's length with these pulses: k 32 859.3 (this entry), k 64 830.1, k 32 with gamma 0.995 and
# gae_lambda 0.98 851.0.
# The policy is a snapshot ensemble (agents/ensemble.py): the mean action of the final model and the
# checkpoints at 2.2, 2.4, 2.6 and 2.8 M steps, each with its own statistics. On seed 0's run (this host),
# against the mean of its five members alone, on the 20 tuning episodes and 32 training-side episodes
# (seeds 10000-10031): 859.7 vs 840.3 and 807.9 vs 792.2 on OrbitKeepRealistic-v1 (deadband 879.0, 806.9),
# 708.8 vs 702.3 and 627.5 vs 620.4 on SlotKeep-v1 (slot_deadband 657.5, 524.3); averaging the same
# members' weights instead: 858.6, 788.3, 680.6, 580.6.
# SlotKeep-v1 flies the same recipe (on the tuning episodes 723.5; slot_deadband 657.5). At -v0's slot values
# (k 4, learning rate 2.9e-4, 10 epochs, 64-unit layers) the pulses scored 561.6 against the continuous
# action's 578.8: training peaked at 0.4 M steps and then fell away.
OrbitKeepRealistic-v1: &realistic_v1
  <<: *realistic_v0
  wrappers:
    - {name: history, k: 32}
    - {name: pulse, levels: [0.5]}
  n_timesteps: 3000000
  ensemble: 5
  policy_kwargs:
    log_std_init: -0.7
    net_arch:
      pi: [128, 128]
      vf: [128, 128]
# SlotKeep-v1's shipped run is also a seed ensemble (agents/ensemble.py): three trainings (seeds k, k + 100,
# k + 200), each its snapshot ensemble, their 15 members flying as one. Screened on the three runs shipped
# before, each alone against the three as one: 714.6 (mean) vs 774.6 on the 20 tuning episodes, 629.9 vs 667.4
# on 32 training-side episodes (seeds 10000-10031; slot_deadband 657.5, 524.3). On OrbitKeepRealistic-v1 the
# same screen gave 828.0 vs 864.4 and 776.4 vs 774.3 (deadband 879.0, 806.9): no gain on the training side,
# and three times the training, so that entry keeps one run.
SlotKeep-v1:
  <<: *realistic_v1
  ensemble_seeds: 3
