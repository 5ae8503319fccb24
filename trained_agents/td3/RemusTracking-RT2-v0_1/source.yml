spec: tracking
variant: td3
algo: td3
conf: td3.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT2
seed: 2
episode: 140
timesteps: 140000
eval_reward: -557.2666970141512
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -188.206
  rms_error: 0.411
  max_error: 1.631
