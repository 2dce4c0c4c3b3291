# PPO with parameter sharing on the flock (orbit_gym.multiagent's PettingZoo env through
# orbit_gym.sb3.SharedPolicyVecEnv): one policy, each satellite an agent on its local observation (its own
# phase error, drift, altitude and free share, its two ring neighbours', the time: 13 entries), each with its
# own reward terms (`reward: individual`: its slot-error progress and altitude, plus the shared success
# bonus). SB3 counts every agent's step, so 438,000 steps are 36,500 flock decisions (100 flocks), the same
# simulation as the centralised `ppo` entry; each update sees 12 x the samples. Not tuned (see ppo.yml's
# PhaseDrag-v0 entry for why). Used by agents/train.py --algo ppo --hyperparams agents/hyperparams/shared_ppo.yml.
PhaseDrag-v0:
  multiagent: {reward: individual}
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
      pi: [64, 64]
      vf: [64, 64]
