# MPQ-DPG with the tracking formulation (ours): python -m sb3_mpqdpg.zoo train --algo mpqdpg --env RemusTracking-RT1-v0 --conf-file zoo_configs/mpqdpg_tracking.yml
# The paper's MPQ-DPG (zoo_configs/mpqdpg.yml) on the env options of docs/environment.md, "The tracking formulation":
# the body-frame tracking observation and the -log(1 + cost) training reward, with the bounded precision term
# (precision_scale 0.5 m); every total reported stays eq. (15)'s. The launcher passes env_kwargs as rl_zoo3's
# --env-kwargs (saved in the run's args.yml, which enjoy and evaluate read back).
# RT1: experiments/tracking.yml's chosen configuration, avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3
# (tests/test_zoo.py holds each block equal to its variant's run): the deterministic policy acts with the
# actors' weight average (actor_averaging), the discount at 0.98, SB3's DDPG's stabilisers (no critic L2, the
# actors' learning rate at 1e-3, target networks with tau 0.005) and a penalty on the actors' pre-tanh outputs
# (docs/mpqdpg.md). RT2: avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-utd2, the same replaying each
# transition as its mirror image with probability 0.5 (the sine turns both ways; RT1's spiral one way, where the
# mirror cost precision) and taking two gradient steps per env step (docs/results/tracking.md).
# The random references (the generalist, which never sees RT1 or RT2): RT1's block with the mirrored replay on
# references down to 6.5 m with their radii drawn curvature-uniform, 450 episodes (...-general-radius6.5-curvature-mirror:
# LOS-PID's level on RT1 and RT2 over episodes 400-450 on two seeds of five; trained_agents/mpqdpg/RemusTracking-Random-v0_3
# is seed 4's final policy; RemusTracking-Random-v0_2 the run without the mirror at its episode 130).
# RemusTracking-v0: the earlier configuration, avg1e-4 (the paper's hyper-parameters with the weight average), with
# which the first generalist (trained_agents/mpqdpg/RemusTracking-Random-v0_1) was trained.
RemusTracking-RT1-v0: &chosen
  env_kwargs:
    observation: 'tracking'
    reward: 'log'
    precision_scale: 0.5            # ours: the bounded precision term (docs/environment.md)
  n_timesteps: !!float 1.5e5        # 150 episodes x 1000 steps: the goal's budget
  policy: 'MlpPolicy'
  n_actors: 2                       # the paper runs n = m = 2..6
  n_critics: 2
  critic_selection: 'eabe'          # 'random' is the ablation of Fig. 7
  learning_rate: !!float 1e-3       # critics
  actor_learning_rate: !!float 1e-3 # the paper: 1e-4
  critic_weight_decay: 0.0          # the paper: 1e-2
  target_tau: 0.005                 # ours (SB3's DDPG's); the paper's MPQ-DPG has no target networks
  preactivation_penalty: !!float 1e-3  # ours: against saturated tanh actors
  action_bounding: 'tanh'
  actor_averaging: !!float 1e-4     # ours: the deterministic policy's weight average
  gamma: 0.98                       # the paper: 0.99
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

RemusTracking-RT2-v0:
  <<: *chosen
  mirror_probability: 0.5           # ours: the task's port-starboard mirror image (docs/mpqdpg.md)
  gradient_steps: 2                 # two updates per env step (1.8x the wall time)
  actor_averaging: !!float 5e-5     # half the rate at twice the updates: the same ~10-episode average

RemusTracking-Random-v0:
  <<: *chosen
  mirror_probability: 0.5           # ours: references turn both ways; RT2 closer on both seeds run without it
  env_kwargs:
    observation: 'tracking'
    reward: 'log'
    precision_scale: 0.5
    random_min_radius: 6.5          # ours: curves down to 6.5 m (the vehicle turns in 6.05 m)
    random_radius_law: 'curvature'  # ours: 1 / R uniform, tight curves as often as wide ones
  n_timesteps: !!float 4.5e5        # 450 episodes

RemusTracking-v0: &remus
  env_kwargs:
    observation: 'tracking'
    reward: 'log'
  n_timesteps: !!float 1.5e5        # 150 episodes x 1000 steps: the goal's budget
  policy: 'MlpPolicy'
  n_actors: 2                       # the paper runs n = m = 2..6
  n_critics: 2
  critic_selection: 'eabe'          # 'random' is the ablation of Fig. 7
  learning_rate: !!float 1e-3       # critics
  actor_learning_rate: !!float 1e-4
  critic_weight_decay: 0.01
  action_bounding: 'tanh'           # the paper's actor output; 'inverting-gradients' is ours (learns_better.yml)
  actor_averaging: !!float 1e-4     # ours: the deterministic policy's weight average (tracking.yml: avg1e-4)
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

