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
eval_reward: -5322.429440421382
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -5718.263
  rms_error: 2.342
  max_error: 4.099
