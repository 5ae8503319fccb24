# SB3's own TD3, as it is: --algo td3. Networks, noise, buffer and batch as in zoo_configs/mpqdpg.yml.
# SB3's TD3 has one learning rate for actor and critic and no critic-only weight decay, so it
# cannot carry the paper's 1e-4 / 1e-3 / L2 1e-2: use --algo ddpg_paper (zoo_configs/ddpg_paper.yml)
# for the paper's comparison. 1e-3 here is SB3's default.
RemusTracking-RT1-v0: &remus
  n_timesteps: !!float 1.5e6
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  # tau, policy_delay and target smoothing: SB3's TD3 defaults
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
  buffer_size: 200000
  batch_size: 256
  learning_starts: 1000
  noise_type: 'normal'
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[256, 256])"
