# RLlib SAC (new API stack), keyed by env id; agents/train_rllib.py --algo sac. The SB3 SAC entry's settings
# (agents/hyperparams/sac.yml) in RLlib's names. An iteration samples at least 1,000 env steps.
OrbitKeep-v0: &orbit_keep
  iterations: 250              # 250 k steps, the SB3 budget
  training:
    actor_lr: 0.0003
    critic_lr: 0.0003
    alpha_lr: 0.0003
    gamma: 0.99
    tau: 0.005
    train_batch_size_per_learner: 256
    num_steps_sampled_before_learning_starts: 10000
    replay_buffer_config:
      type: EpisodeReplayBuffer
      capacity: 300000
  reporting:
    min_sample_timesteps_per_iteration: 1000
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: relu

OrbitKeepRealistic-v0:
  <<: *orbit_keep

SlotKeep-v0:
  <<: *orbit_keep
