spec: publish
variant: mpqdpg-n4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 4
  n_critics: 4
reward_scale: 1.0
trajectory: RT1
seed: 1
episode: 950
timesteps: 950000
eval_reward: -37881.5042996283
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -40802.362
  rms_error: 6.333
  max_error: 12.977
