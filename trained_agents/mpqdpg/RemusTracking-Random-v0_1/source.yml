spec: tracking
variant: mpqdpg-n2-avg1e-4-general
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
reward_scale: 1.0
trajectory: Random
seed: 1
episode: 150
timesteps: 150000
eval_reward: -209.91749237168307
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -89.024
  rms_error: 0.265
  max_error: 1.152
