spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT1
seed: 0
episode: 880
timesteps: 880000
eval_reward: -23701.829478522486
eval_episodes: 3
run_episodes_so_far: 1020
fixed_start_replay:
  total_reward: -22548.597
  rms_error: 4.559
  max_error: 11.412
