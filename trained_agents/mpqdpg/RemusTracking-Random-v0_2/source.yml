spec: tracking
variant: mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5-curvature
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
  gamma: 0.98
  critic_weight_decay: 0.0
  actor_learning_rate: 0.001
  target_tau: 0.005
  preactivation_penalty: 0.001
reward_scale: 1.0
trajectory: Random
seed: 0
episode: 130
timesteps: 130000
eval_reward: -167.80030535942805
eval_episodes: 20
run_episodes_so_far: 300
fixed_start_replay:
  total_reward: -39.391
  rms_error: 0.18
  max_error: 1.152
  tracking_cost: 32.425
  effort_cost: 6.967
  settled_rms_error: 0.029
  lag: 0.024
  offset: -0.017
