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
episode: 950
timesteps: 950000
eval_reward: -92211.19367117295
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -90724.304
  rms_error: 9.467
  max_error: 20.545
