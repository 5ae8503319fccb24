# DDPG as the MPQ-DPG paper compares it: --algo ddpg_paper (sb3_mpqdpg.baselines.PaperDDPG, SB3's DDPG
# with the paper's separate actor learning rate and critic-only L2 weight decay). Networks, noise,
# buffer, batch and learning rates are identical to zoo_configs/mpqdpg.yml, as in the paper.
# tau is ours (the DDPG paper's 0.001; the MPQ-DPG paper gives none).
RemusTracking-RT1-v0: &remus
  n_timesteps: !!float 1.5e6
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3       # critic
  actor_learning_rate: !!float 1e-4
  critic_weight_decay: 0.01
  tau: 0.001                        # ours
  gamma: 0.99
  buffer_size: 10000
  batch_size: 64
  learning_starts: 64
  train_freq: 1
  gradient_steps: 1
  noise_type: 'ornstein-uhlenbeck'
  noise_std: 0.32
  noise_dt: 1.0
  policy_kwargs: "dict(net_arch=[400, 300])"
  callback:
    - sb3_mpqdpg.callbacks.TrackingMetricsCallback
    - sb3_mpqdpg.callbacks.TrackingEvalCallback:
        eval_freq: 10000

RemusTracking-RT2-v0: *remus
RemusTracking-v0: *remus
RemusTracking-Random-v0: *remus

Pendulum-v1:
  n_timesteps: 20000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  actor_learning_rate: !!float 1e-3
  critic_weight_decay: 0.0
  buffer_size: 200000
  batch_size: 256
  learning_starts: 1000
  noise_type: 'normal'
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[256, 256])"
