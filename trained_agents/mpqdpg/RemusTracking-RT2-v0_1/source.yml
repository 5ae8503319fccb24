spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT2
seed: 0
episode: 630
timesteps: 630000
eval_reward: -1552737.0242938849
eval_episodes: 3
run_episodes_so_far: 820
fixed_start_replay:
  total_reward: -1563874.257
  rms_error: 39.515
  max_error: 69.936
