# PPO started from demonstrations (agents/demonstrations.py): behaviour cloning of the task's planner
# (`mpc` / `slot_mpc`) on the filter's estimate and the last 3 observations (the planner's pulses depend on
# what it fired before), then PPO fine-tuning with a small step size and little exploration noise, so the
# first updates refine the clone instead of undoing it. Values: chosen, not searched (docs/agents.md, "Tuning budgets").
# Used by agents/train.py --algo ppo --hyperparams agents/hyperparams/bc_ppo.yml (this file's `wrappers` and
# `demonstrations` keys are orbit_gym's, not rl-baselines3-zoo's).
OrbitKeepRealistic-v1: &realistic_v1
  wrappers:
    - {name: kalman}
    - {name: history, k: 3}
  demonstrations: {law: mpc, steps: 300000, epochs: 20, batch_size: 2048, learning_rate: 0.001}
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.00005
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    log_std_init: -2.3
    net_arch:
      pi: [128, 128]
      vf: [128, 128]

SlotKeep-v1:
  <<: *realistic_v1
  demonstrations: {law: slot_mpc, steps: 300000, epochs: 20, batch_size: 2048, learning_rate: 0.001}
