# RLlib PPO (new API stack), keyed by env id. Used by agents/train_rllib.py --algo ppo: `training` goes to
# PPOConfig.training(...), `model` to DefaultModelConfig(...), `iterations` is the default budget and
# `initial_log_std` the Gaussian's starting log std (SB3's log_std_init). The settings are the SB3 PPO
# entry's (agents/hyperparams/ppo.yml) in RLlib's names; there is no VecNormalize: the observation is already
# of order one, and the value clip is off (RLlib's default of 10 clips returns of order 100).
OrbitKeep-v0: &orbit_keep
  iterations: 300              # x 4096 env steps = 1.2 M, the SB3 budget
  initial_log_std: -1.5        # small exploration noise: random thrust wastes delta-v and drives the orbit out
  training:
    train_batch_size_per_learner: 4096
    minibatch_size: 512
    num_epochs: 10
    gamma: 0.99
    lambda_: 0.95
    lr: 0.0003
    clip_param: 0.2
    vf_clip_param: 1.0e+6
    entropy_coeff: 0.0
    vf_loss_coeff: 0.5
    grad_clip: 0.5
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: tanh
    vf_share_layers: false

OrbitKeepRealistic-v0:
  <<: *orbit_keep
  iterations: 500              # 2 M steps, as SB3's

SlotKeep-v0:
  <<: *orbit_keep
  iterations: 500
