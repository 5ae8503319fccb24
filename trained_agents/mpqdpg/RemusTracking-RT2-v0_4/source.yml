spec: publish
variant: mpqdpg-n4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 4
  n_critics: 4
reward_scale: 1.0
trajectory: RT2
seed: 0
episode: 1480
timesteps: 1480000
eval_reward: -18784.239473162703
eval_episodes: 3
run_episodes_so_far: 1500
fixed_start_replay:
  total_reward: -20273.181
  rms_error: 4.446
  max_error: 8.598
