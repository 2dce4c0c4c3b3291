algo: sac
env_id: OrbitKeep-v0
seed: 2
env_kwargs: {}
uses: []
hyperparams:
  n_envs: 8
  n_timesteps: 250000
  policy: MlpPolicy
  normalize: true
  learning_rate: 0.0003
  buffer_size: 250000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto
  policy_kwargs:
    log_std_init: -2.0
    net_arch:
    - 64
    - 64
run:
  eval_freq: 25000
  checkpoint_freq: 50000
  eval_episodes: 8
