spec: tracking
variant: mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-mirror
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
  gamma: 0.98
  critic_weight_decay: 0.0
  actor_learning_rate: 0.001
  target_tau: 0.005
  mirror_probability: 0.5
reward_scale: 1.0
trajectory: RT2
seed: 1
episode: 140
timesteps: 140000
eval_reward: -524.4548254145963
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -156.817
  rms_error: 0.371
  max_error: 1.561
  tracking_cost: 137.67
  effort_cost: 19.147
  settled_rms_error: 0.244
  lag: 0.055
  offset: -0.033
