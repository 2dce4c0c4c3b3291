algo: ppo
env_id: SlotKeep-v1
seed: 0
env_kwargs: {}
wrappers:
- name: history
  k: 32
- name: pulse
  levels:
  - 0.5
ensemble: 5
ensemble_seeds: 3
uses:
- history
hyperparams:
  n_envs: 16
  n_timesteps: 3002368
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
    log_std_init: -0.7
    net_arch:
      pi:
      - 128
      - 128
      vf:
      - 128
      - 128
run:
  eval_freq: 100000
  checkpoint_freq: 200000
  eval_episodes: 8
member_seeds:
- 0
- 100
- 200
