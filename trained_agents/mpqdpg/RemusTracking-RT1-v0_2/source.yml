spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT1
seed: 2
episode: 910
timesteps: 910000
eval_reward: -10968.927388815908
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -14069.094
  rms_error: 3.601
  max_error: 11.972
