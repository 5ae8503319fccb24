spec: tracking
variant: ddpg
algo: ddpg
conf: ddpg.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT1
seed: 1
episode: 140
timesteps: 140000
eval_reward: -178.7115349721699
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -471.984
  rms_error: 0.587
  max_error: 3.481
