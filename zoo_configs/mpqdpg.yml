# MPQ-DPG, rl_zoo3 format: python -m sb3_mpqdpg.zoo train --algo mpqdpg --env RemusTracking-RT1-v0 --conf-file zoo_configs/mpqdpg.yml
# The paper's settings (Shi et al., Appendix B and Section V); they equal MPQDPG's class defaults
# (tests/test_zoo.py holds the two together). Where the paper is silent the value is ours:
# learning_starts (one minibatch) and noise_dt (the DDPG paper's OU discretisation).
RemusTracking-RT1-v0: &remus
  n_timesteps: !!float 1.5e6        # 1500 episodes x 1000 steps
  policy: 'MlpPolicy'
  n_actors: 2                       # the paper runs n = m = 2..6
  n_critics: 2
  critic_selection: 'eabe'          # 'random' is the ablation of Fig. 7
  learning_rate: !!float 1e-3       # critics
  actor_learning_rate: !!float 1e-4
  critic_weight_decay: 0.01
  action_bounding: 'tanh'           # the paper's actor output; 'inverting-gradients' is ours (learns_better.yml)
  gamma: 0.99
  buffer_size: 10000
  batch_size: 64
  learning_starts: 64               # ours
  train_freq: 1
  gradient_steps: 1
  noise_type: 'ornstein-uhlenbeck'  # theta 0.15
  noise_std: 0.32
  noise_dt: 1.0                     # ours (rl_zoo3's OU default would be 1e-2)
  policy_kwargs: "dict(net_arch=[400, 300])"
  callback:
    - sb3_mpqdpg.callbacks.TrackingMetricsCallback
    - sb3_mpqdpg.callbacks.TrackingEvalCallback:
        eval_freq: 10000

RemusTracking-RT2-v0: *remus
RemusTracking-v0: *remus
RemusTracking-Random-v0: *remus

# Quick checks on a classic-control task (not the paper's)
Pendulum-v1:
  n_timesteps: 20000
  policy: 'MlpPolicy'
  n_actors: 2
  n_critics: 2
  learning_rate: !!float 1e-3
  actor_learning_rate: !!float 1e-3
  critic_weight_decay: 0.0
  buffer_size: 200000
  batch_size: 256
  learning_starts: 1000
  noise_type: 'normal'
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[256, 256])"
