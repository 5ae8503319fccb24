spec: publish
variant: mpqdpg-n4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 4
  n_critics: 4
reward_scale: 1.0
trajectory: RT1
seed: 0
episode: 930
timesteps: 930000
eval_reward: -39935.92103793762
eval_episodes: 3
run_episodes_so_far: 950
fixed_start_replay:
  total_reward: -37159.876
  rms_error: 6.013
  max_error: 12.587
