spec: tracking
variant: mpqdpg-n2-avg1e-4-thrust0.08
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
  noise_std:
  - 0.08
  - 0.32
reward_scale: 1.0
trajectory: RT1
seed: 0
episode: 220
timesteps: 220000
eval_reward: -179.35427428811778
eval_episodes: 20
run_episodes_so_far: 300
fixed_start_replay:
  total_reward: -478.125
  rms_error: 0.605
  max_error: 3.507
  tracking_cost: 365.422
  effort_cost: 112.702
  settled_rms_error: 0.141
  lag: -0.061
  offset: 0.058
