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
episode: 1570
timesteps: 1570000
eval_reward: -13068.926676794363
eval_episodes: 3
run_episodes_so_far: 1670
fixed_start_replay:
  total_reward: -12967.167
  rms_error: 3.545
  max_error: 7.251
