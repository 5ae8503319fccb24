# MPQ-DPG with the tracking formulation (ours): python -m sb3_mpqdpg.zoo train --algo mpqdpg --env RemusTracking-RT1-v0 --conf-file zoo_configs/mpqdpg_tracking.yml
# The paper's hyper-parameters (zoo_configs/mpqdpg.yml; tests/test_zoo.py holds the two equal but for env_kwargs,
# n_timesteps and actor_averaging) on the env options of docs/environment.md, "The tracking formulation": the
# body-frame tracking observation and the -log(1 + cost) training reward; the deterministic policy acts with the
# actors' weight average (actor_averaging, docs/mpqdpg.md), chosen by experiments/tracking.yml. Every total reported
# stays eq. (15)'s. The launcher passes env_kwargs as rl_zoo3's --env-kwargs (saved in the run's args.yml, which
# enjoy and evaluate read back). RT1's published MPQ-DPG agent (trained_agents/mpqdpg/RemusTracking-RT1-v0_1) is
# this with a quarter of the noise on the thrust for 300 episodes: --hyperparams "noise_std:[0.08,0.32]"
# n_timesteps:300000 (experiments/tracking.yml, avg1e-4-thrust0.08; its source.yml names the run).
RemusTracking-RT1-v0: &remus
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

RemusTracking-RT2-v0: *remus
RemusTracking-v0: *remus
RemusTracking-Random-v0: *remus
