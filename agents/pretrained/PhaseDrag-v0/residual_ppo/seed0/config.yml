algo: ppo
env_id: PhaseDrag-v0
seed: 0
env_kwargs: {}
wrappers:
- name: residual
  law: phase_pd
  scale: 0.5
uses:
- planner
hyperparams:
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
      pi:
      - 128
      - 128
      vf:
      - 128
      - 128
run:
  eval_freq: 3650
  checkpoint_freq: 7300
  eval_episodes: 2
