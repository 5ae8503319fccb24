spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT1
seed: 2
episode: 760
timesteps: 760000
eval_reward: -14299.214901794243
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -14442.373
  rms_error: 3.661
  max_error: 10.912
