algo: ppo
env_id: PhaseDrag-v0
seed: 0
env_kwargs: {}
wrappers: []
multiagent:
  reward: individual
uses: []
hyperparams:
  n_envs: 1
  n_timesteps: 438000
  policy: MlpPolicy
  normalize: true
  n_steps: 730
  batch_size: 2190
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
      pi:
      - 64
      - 64
      vf:
      - 64
      - 64
run:
  eval_freq: 43800
  checkpoint_freq: 87600
  eval_episodes: 2
