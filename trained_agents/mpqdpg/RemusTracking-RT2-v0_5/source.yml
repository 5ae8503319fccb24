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
episode: 1190
timesteps: 1190000
eval_reward: -18404.044529691837
eval_episodes: 3
run_episodes_so_far: 1500
fixed_start_replay:
  total_reward: -18174.935
  rms_error: 4.11
  max_error: 9.415
