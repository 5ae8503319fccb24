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
episode: 950
timesteps: 950000
eval_reward: -52534.304366405704
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -49646.73
  rms_error: 6.986
  max_error: 16.564
