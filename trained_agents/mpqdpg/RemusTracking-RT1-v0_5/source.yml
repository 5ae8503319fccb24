spec: pilot
variant: mpqdpg-n2-reward-x0.01
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 0.01
trajectory: RT1
seed: 0
episode: 610
timesteps: 610000
eval_reward: -5115.011753586089
eval_episodes: 3
run_episodes_so_far: 1500
fixed_start_replay:
  total_reward: -5195.311
  rms_error: 2.198
  max_error: 4.092
