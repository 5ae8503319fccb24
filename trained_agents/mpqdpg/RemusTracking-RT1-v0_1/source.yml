spec: tracking
variant: mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
  gamma: 0.98
  critic_weight_decay: 0.0
  actor_learning_rate: 0.001
  target_tau: 0.005
reward_scale: 1.0
trajectory: RT1
seed: 0
episode: 120
timesteps: 120000
eval_reward: -166.72380555537262
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -451.523
  rms_error: 0.572
  max_error: 3.471
  tracking_cost: 327.733
  effort_cost: 123.79
  settled_rms_error: 0.085
  lag: -0.031
  offset: -0.038
