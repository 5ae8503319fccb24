spec: publish
variant: mpqdpg-n4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 4
  n_critics: 4
reward_scale: 1.0
trajectory: RT1
seed: 2
episode: 920
timesteps: 920000
eval_reward: -20302.771902047007
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -27217.623
  rms_error: 5.162
  max_error: 12.114
