spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT2
seed: 2
episode: 1000
timesteps: 1000000
eval_reward: -28554.636122662912
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -28125.667
  rms_error: 5.183
  max_error: 10.666
