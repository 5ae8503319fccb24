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
episode: 1460
timesteps: 1460000
eval_reward: -2869.073716760411
eval_episodes: 3
run_episodes_so_far: 1500
fixed_start_replay:
  total_reward: -3220.412
  rms_error: 1.674
  max_error: 3.779
