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
episode: 1890
timesteps: 1890000
eval_reward: -3949.725596425753
eval_episodes: 3
run_episodes_so_far: 2000
fixed_start_replay:
  total_reward: -3875.858
  rms_error: 1.956
  max_error: 3.599
