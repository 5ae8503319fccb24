spec: tracking
variant: td3
algo: td3
conf: td3.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT1
seed: 1
episode: 80
timesteps: 80000
eval_reward: -188.2117153776181
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -483.651
  rms_error: 0.592
  max_error: 3.45
