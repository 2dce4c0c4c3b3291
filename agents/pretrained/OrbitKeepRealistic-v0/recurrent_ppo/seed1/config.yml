algo: recurrent_ppo
env_id: OrbitKeepRealistic-v0
seed: 1
env_kwargs: {}
uses:
- recurrent
hyperparams:
  n_envs: 16
  n_timesteps: 802816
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
      pi:
      - 64
      vf:
      - 64
run:
  eval_freq: 80281
  checkpoint_freq: 160563
  eval_episodes: 8
